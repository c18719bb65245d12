r"""terra's steady state on the rows of a data set, with the rows the soil cannot carry set apart.

:func:`terra.steady_state` raises for the whole batch when one load exceeds what the soil carries before the
wheel sinks to its axle. The loop must fit through such parameter regions (a start on a soft soil) and report
such rows (a fitted soil too soft for the heaviest load), so :func:`solve_rows` splits them off: the load
capacity of every row is the normal force at the deepest entry angle, Eq. (15) at θ_1 = π/2
(:func:`terra.contact_forces`), and the rows with W above it are returned as *not carried*, with their overload
ratio W / F_cap, the others solved in one batch.

:class:`PressureLaw` is the pressure–sinkage law the loop hands to terra's ``pressure`` hook: Bekker's Eq. (1)
at the wheel width with a per-row modulus factor and exponent, optionally a steady-rolling rate term and Wong's
reloading line in a rut (terra.multipass):

.. math::

    p(z) = f\,k_{eq}\,z^{n} \;+\; \eta_v\,v\tan\theta(z) \qquad\text{(virgin soil)}, \qquad
    p_{rut}(z_e) = p_{reload}(z_s + z_e;\ z_u, p_u, k_u) \qquad\text{(in a rut)}

Symbols
-------
=========  =================  ==========================================================  ==========
symbol     Python name        meaning                                                     SI unit
=========  =================  ==========================================================  ==========
k_eq       ``k_eq``           Bekker modulus at this width, k_c / b + k_phi               N/m^(n+2)
n          ``n``              per-row sinkage exponent, shape (N, 1)                      -
f          ``factor``         per-row modulus factor, shape (N, 1)                        -
eta_v      ``eta_v``          steady-rolling viscous coefficient of the rate term         Pa s/m
v          ``velocity``       travel velocity, shape (N, 1)                               m/s
theta_1    ``theta_1``        entry angle the rate term's sinkage rate is evaluated at    rad
z_s, z_u   ``z_s, z_u``       rut depth, largest depth so far (reloading), shape (N, 1)   m
p_u, k_u   ``p_u, k_u``       pressure at z_u, unloading slope                            Pa, Pa/m
F_cap      ``capacity``       normal force at theta_1 = pi/2 (deepest contact)            N
=========  =================  ==========================================================  ==========
"""
from __future__ import annotations

import dataclasses

import numpy as np

import terra
from terra.multipass import reloading_law
from terra.rheology_curves import rolling_sinkage_rate
from validation.row_soil import subset_soil


@dataclasses.dataclass(frozen=True)
class PressureLaw:
    """Pressure–sinkage law p(z) per row (a callable for terra's ``pressure`` hook); arrays shape (N, 1).

    Examples
    --------
    >>> law = PressureLaw(k_eq=1.0e6, n=np.full((2, 1), 1.0), factor=np.array([[1.0], [2.0]]))
    >>> law(np.array([[0.01], [0.01]])).ravel().tolist()    # f k_eq z^n
    [10000.0, 20000.0]
    >>> law.subset(np.array([1]))(np.array([[0.01]])).ravel().tolist()
    [20000.0]
    """

    k_eq: object          # float, or one value per row (N, 1)
    n: np.ndarray
    factor: np.ndarray
    eta_v: float = 0.0
    velocity: np.ndarray | None = None
    theta_1: np.ndarray | None = None
    radius: float = 1.0
    rut: tuple | None = None      # (z_s, z_u, p_u, k_u), each shape (N, 1)

    def virgin(self, z):
        """The virgin loading curve: Bekker's Eq. (1) at this width plus the steady-rolling rate term."""
        # Bekker, Eq. (1), at this width, with the per-row exponent and modulus factor of the effects
        p = self.factor * self.k_eq * np.power(np.maximum(z, 0.0), self.n)
        if self.eta_v > 0.0 and self.velocity is not None and self.theta_1 is not None:
            # Eq. (22), steady rolling: Delta p = eta_v z', z' = v tan(theta) (terra.rheology), none above the soil
            z_dot = rolling_sinkage_rate(np.maximum(z, 0.0), self.theta_1, self.radius, self.velocity)
            p = p + np.where(np.asarray(z) > 0.0, self.eta_v * z_dot, 0.0)
        return p

    def hook(self):
        """The law as terra's ``pressure`` hook: in a rut terra's :func:`terra.multipass.reloading_law` (Wong's
        reloading line with its kink, where terra's quadrature splits the arc), else this law."""
        if self.rut is None:
            return self
        z_s, z_u, p_u, k_u = self.rut
        # Wong's repetitive loading (terra.multipass): depth below the original surface is z_s + z_e
        return reloading_law(z_s, z_u, p_u, k_u, self.virgin)

    def __call__(self, z):
        return self.virgin(z) if self.rut is None else self.hook()(z)

    def subset(self, index) -> "PressureLaw":
        """The same law on the rows ``index``."""
        pick = (lambda a: None if a is None else np.asarray(a)[index])
        rut = None if self.rut is None else tuple(pick(a) for a in self.rut)
        k_eq = pick(self.k_eq) if np.ndim(self.k_eq) else self.k_eq
        return dataclasses.replace(self, k_eq=k_eq, n=pick(self.n), factor=pick(self.factor),
                                   velocity=pick(self.velocity),
                                   theta_1=pick(self.theta_1), rut=rut)


@dataclasses.dataclass(frozen=True)
class RowsState:
    """Steady state of the carried rows (arrays over the carried rows only) and which rows they are.

    Attributes
    ----------
    carried : ndarray of bool, shape (N,)
        Rows the soil carries.
    overload : ndarray, shape (N,)
        W / F_cap (<= 1 where carried).
    state : terra.SteadyState or None
        terra's steady state of the carried rows (None when no row is carried).

    Examples
    --------
    >>> r = RowsState(carried=np.array([True, False]), overload=np.array([0.0, 3.2]), state=None)
    >>> int(r.carried.sum()), float(r.overload.max())
    (1, 3.2)
    """

    carried: np.ndarray
    overload: np.ndarray
    state: object


def load_capacity(wheel, soil, slip, exit_angle, law):
    """Largest load each row carries: the normal force of Eq. (15) at the deepest entry angle θ_1 = π/2.

    Examples
    --------
    >>> w, s = terra.wheels.MER, terra.soils.get("dry_sand")
    >>> cap = load_capacity(w, s, np.array([0.2]), np.zeros(1), terra.contact.bekker_law(w, s))
    >>> bool(cap[0] > terra.steady_state(w, s, 300.0, 0.2).normal_force)
    True
    """
    # Eq. (15) at theta_1 = pi/2: the load carried with the axle at the surface (per-row soils broadcast)
    f = terra.contact_forces(wheel, soil, np.full(np.shape(slip), np.pi / 2), slip, exit_angle=exit_angle,
                             pressure=law)
    return np.asarray(f.normal_force, dtype=float)


def solve_rows(wheel, soil, load, slip, exit_angle, law: PressureLaw) -> RowsState:
    """terra's steady state on every row it can carry; the other rows set apart with their overload ratio.

    Examples
    --------
    >>> w, s = terra.wheels.MER, terra.soils.get("dry_sand")
    >>> law = PressureLaw(k_eq=s.k_c / w.width + s.k_phi, n=np.full((2, 1), s.n), factor=np.ones((2, 1)))
    >>> r = solve_rows(w, s, np.array([60.0, 1e6]), np.array([0.2, 0.2]), np.zeros(2), law)
    >>> r.carried.tolist(), bool(r.overload[1] > 1), r.state.sinkage.shape
    ([True, False], True, (1,))
    """
    load, slip, exit_angle = (np.asarray(a, dtype=float) for a in (load, slip, exit_angle))
    N = load.shape[0]
    try:
        state = terra.steady_state(wheel, soil, load, slip, exit_angle=exit_angle, pressure=law.hook())
        return RowsState(carried=np.ones(N, dtype=bool), overload=np.zeros(N), state=state)
    except ValueError:
        pass
    cap = load_capacity(wheel, soil, slip, exit_angle, law.hook())
    overload = load / np.maximum(cap, 1e-300)
    carried = overload <= 1.0 - 1e-9
    idx = np.flatnonzero(carried)
    if idx.size:
        try:
            return RowsState(carried=carried, overload=overload, state=_steady(wheel, soil, load, slip, exit_angle,
                                                                                law, idx))
        except ValueError:
            pass
    # a row that fails for another reason (a jump of F_z across the load): row by row, the failing ones set apart
    for k in idx:
        try:
            _steady(wheel, soil, load, slip, exit_angle, law, np.array([k]))
        except ValueError:
            carried[k] = False
            overload[k] = max(overload[k], 1.0)
    idx = np.flatnonzero(carried)
    state = _steady(wheel, soil, load, slip, exit_angle, law, idx) if idx.size else None
    return RowsState(carried=carried, overload=overload, state=state)


def _steady(wheel, soil, load, slip, exit_angle, law, idx):
    """terra's steady state of the rows ``idx`` (per-row soil and law sliced alike)."""
    return terra.steady_state(wheel, subset_soil(soil, idx), load[idx], slip[idx],
                              exit_angle=exit_angle[idx], pressure=law.subset(idx).hook())
