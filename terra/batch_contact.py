r"""Eqs. (14)–(17) and the side force for k wheels in one pass: the hot path of a rover's right-hand side.

The same laws and the same quadrature as :func:`terra.contact.contact_forces_at_velocities` (the contact rule of
:mod:`terra.quadrature`, split at θ_m, at a skidding wheel's shear reversal and at a kink of the pressure law),
the shear of :mod:`terra.combined_shear` (one displacement vector, Janosi–Hanamoto on its magnitude; in a rut
the history of :mod:`terra.repetitive_shear`) and the side-wall bulldozing of :func:`terra.lateral.
side_wall_bulldozing`, fused so that the pressure–sinkage law is called **once** for every node and for the
bottom of the rim (the rear node u shares the stress of the front node u where the Wong–Reece map allows), with
the soil constants precomputed (:class:`SoilConstants`) and no input re-validation (the callers validate at
construction; :mod:`terra.interface` checks the shapes). ``tests/terra/test_batch_contact.py`` holds it equal to
the public laws to 1e-12 (hypothesis over soils, per-wheel soils, entry angles, slips and slip velocities).

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python              meaning                                          unit
=========  ==================  ===============================================  ======
theta_1    ``theta_1``         entry angle                                      rad
theta_2    ``theta_2``         exit angle (magnitude)                           rad
theta_m    ``theta_m``         angle of maximum stress                          rad
i          ``slip``            signed slip of the branch                        --
rho        ``rolling``         rolling ratio r omega / D                        --
s_x, s_y   ``slip_x, slip_y``  slip ratios (terra.combined_shear)               --
sigma      ``sigma``           Wong–Reece normal stress                         Pa
j_x, j_y   ``j_x``, ``j_y``    shear-displacement vector                        m
tau        ``tau_x, tau_y``    shear stress on the wheel                        Pa
h          ``h``               local sinkage of the rim                         m
R_b        ``R_b``             bulldozing resistance per unit length            N/m
=========  ==================  ===============================================  ======

References
----------
.. [1] ASTRA 2006 paper, Eqs. (12)–(17).
.. [2] G. Ishigami et al., Journal of Field Robotics 24(3), 2007 (side force).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from terra import lateral as _lateral
from terra.combined_shear import rim_entry_weight
from terra.quadrature import N_NODES, N_PLAIN, contact_rule, front_break, kink_sinkage, rear_image, \
    shared_stress_index
from terra.shear_displacement import reversal_angle_at_ratio
from terra.stress_distribution import equivalent_front_angle

_add = np.add.reduce          # ndarray.sum without the Python wrapper (hot path)
_TINY = 1e-300                # floor of |j| in the direction j / |j| (m)


@dataclass(frozen=True)
class SoilConstants:
    """Constants of one soil (floats) or of k soils (arrays of shape (k, 1)) for :func:`soft_soil_forces`.

    ``bekker`` is k_c/b + k_phi (Eq. 1 for the wheel width b), ``tan_phi`` = tan(phi), ``D_1``, ``D_2`` the
    bulldozing coefficients of :func:`terra.lateral.bulldozing_coefficients`, ``n_1``, ``n_2`` the slip-sinkage
    coefficients (:mod:`terra.slip_sinkage`), ``slip_sinkage`` whether any of them is non-zero.

    Examples
    --------
    >>> import terra
    >>> sc = SoilConstants.of(terra.soils.get("dry_sand"), terra.wheels.MER)
    >>> s = terra.soils.get("dry_sand")
    >>> bool(sc.bekker == s.k_c / 0.16 + s.k_phi and sc.tan_phi == math.tan(s.phi))
    True
    >>> SoilConstants.stack([sc, sc]).bekker.shape
    (2, 1)
    """

    bekker: object
    n: object
    c: object
    tan_phi: object
    K: object
    a_0: object
    a_1: object
    D_1: object
    D_2: object
    n_1: object = 0.0
    n_2: object = 0.0
    slip_sinkage: bool = False

    @classmethod
    def of(cls, soil, wheel) -> "SoilConstants":
        """The constants of ``soil`` under ``wheel``."""
        D_1, D_2 = _lateral.bulldozing_coefficients(max(soil.phi, 1e-9))
        return cls(soil.k_c / wheel.width + soil.k_phi, soil.n, soil.c, math.tan(soil.phi), soil.K, soil.a_0,
                   soil.a_1, D_1, D_2, soil.n_1, soil.n_2, soil.slip_sinkage)

    @classmethod
    def stack(cls, items) -> "SoilConstants":
        """Per-wheel constants (arrays of shape (k, 1)) from a list of k SoilConstants."""
        names = [f for f in cls.__dataclass_fields__ if f != "slip_sinkage"]
        return cls(**{f: np.array([getattr(s, f) for s in items], dtype=float)[:, None] for f in names},
                   slip_sinkage=any(s.slip_sinkage for s in items))

    def take(self, rows) -> "SoilConstants":
        """The constants of the wheels ``rows`` (per-wheel constants only; one soil is returned as it is)."""
        if np.ndim(self.bekker) == 0:
            return self
        names = [f for f in self.__dataclass_fields__ if f != "slip_sinkage"]
        return SoilConstants(**{f: getattr(self, f)[rows] for f in names}, slip_sinkage=self.slip_sinkage)


@dataclass(frozen=True)
class Kinematics:
    """Slip of k wheels in one rolling branch (arrays of shape (k,)), for :func:`soft_soil_forces`.

    Attributes
    ----------
    rolling, slip_x, slip_y : ndarray
        Rolling ratio rho = r omega / D and slip ratios s_x, s_y of :func:`terra.combined_shear.slip_ratios` (or
        of the contact deflection, :mod:`terra.transient_shear`) in the branch's frame (the forward branch: as
        measured; the mirrored branch of a wheel travelling backwards: rho and s_x reversed).
    slip : ndarray
        Signed slip of the branch in [-1, 1] (theta_m, the slip-sinkage exponent).
    lateral_share : ndarray
        sin beta = v_y / |v| of the travel in [-1, 1] (side-wall bulldozing).
    history_x, history_y : ndarray or None
        Shear displacement already mobilised in the rut (:mod:`terra.repetitive_shear`), branch frame, m; None:
        virgin soil.

    Examples
    --------
    Two wheels driven at slip 0.2, the second sliding to the left at 1 cm/s (rim speed 0.05 m/s):

    >>> from terra.combined_shear import slip_ratios
    >>> rho, s_x, s_y = slip_ratios(np.array([0.05, 0.05]), np.array([0.04, 0.04]), np.array([0.0, 0.01]), 1e-3)
    >>> kin = Kinematics(rho, s_x, s_y, s_x, np.array([0.0, 0.24]))
    >>> kin.slip_y.tolist(), kin.history_x is None
    ([0.0, 0.2], True)
    """

    rolling: np.ndarray
    slip_x: np.ndarray
    slip_y: np.ndarray
    slip: np.ndarray
    lateral_share: np.ndarray
    history_x: object = None
    history_y: object = None


@dataclass(frozen=True)
class KernelForces:
    """Forces of :func:`soft_soil_forces`, arrays of shape (k,): normal force F_z (Eq. 15), drawbar pull F_d
    (Eq. 16), torque M (Eq. 17), compaction resistance R (Eq. 2), side force F_y (lateral shear plus side-wall
    bulldozing), pressure at the bottom of the rim p(z), and the shear displacement at the exit, (j_x, j_y) at
    -theta_2 (what a following wheel finds in the rut), m.

    Examples
    --------
    >>> import terra
    >>> w, s = terra.wheels.MER, terra.soils.get("dry_sand")
    >>> kin = Kinematics(np.ones(1), np.array([0.2]), np.zeros(1), np.array([0.2]), np.zeros(1))
    >>> f = soft_soil_forces(w, SoilConstants.of(s, w), np.array([0.4]), kin, 0.0, terra.contact.bekker_law(w, s),
    ...                      None, np.array([0.13 * (1 - np.cos(0.4))]))
    >>> bool(f.normal_force[0] > 0), bool(f.exit_shear_x[0] > 0)
    (True, True)
    """

    normal_force: np.ndarray
    drawbar_pull: np.ndarray
    torque: np.ndarray
    rolling_resistance: np.ndarray
    lateral_force: np.ndarray
    p_bottom: np.ndarray
    exit_shear_x: np.ndarray
    exit_shear_y: np.ndarray


def _reversal(t1, rolling, slip_x, e, t2, forward):
    """(theta_0, has) (k, 1) where a skidding wheel turning forwards (e = 1) has its shear reversal on the arc
    (``forward``: every wheel turns forwards, rho = 1)."""
    # only skidding (v_x / (r omega) > 1) can reverse the shear
    if not ((slip_x < 0.0) if forward else (slip_x < 0.0) & (rolling > 0.0)).any():
        return None, None
    # velocity ratio k = v_x / (r omega) = (rho - s_x) / rho
    ratio = np.where((e == 1.0) & (rolling > 0.0), (rolling - slip_x) / np.where(rolling > 0.0, rolling, 1.0), 0.0)
    theta_0, has = reversal_angle_at_ratio(t1[:, 0], ratio[:, 0], t2)
    if not has.any():
        return None, None
    return theta_0[:, None], has[:, None]


def _rule(t1, theta_m, t2, r, pressure, rolling, slip_x, e, forward):
    """Nodes, weights, the angles where p is evaluated and the column index that spreads it onto the nodes."""
    front, rear = [], []
    kink = kink_sinkage(pressure)
    if kink is not None:
        theta_k = front_break(t1, theta_m, kink, r)
        if (theta_k > theta_m).any():
            front.append(theta_k)
            rear.append(rear_image(theta_k, t1, theta_m, t2))
    shared = True
    theta_0, has = _reversal(t1, rolling, slip_x, e, t2, forward)
    if has is not None:
        # split where a skidding wheel's shear reverses (tau has a kink in its 2nd derivative there)
        shared = False
        front.append(np.where(has & (theta_0 > theta_m), theta_0, theta_m))
        rear.append(np.where(has & (theta_0 < theta_m), theta_0, theta_m))
    n_b = len(front)
    if n_b == 2:
        front = [np.maximum(*front), np.minimum(*front)]
        rear = [np.minimum(*rear), np.maximum(*rear)]
    k = t1.shape[0]
    if n_b == 1:
        front, rear = front[0], rear[0]
    else:
        front = np.concatenate(front, axis=1) if front else np.zeros((k, 0))
        rear = np.concatenate(rear, axis=1) if rear else np.zeros((k, 0))
    theta, w = contact_rule(t1, theta_m, t2, front, rear)
    n_half = N_NODES + n_b * N_PLAIN
    if shared:
        # the rear node u carries the stress of the front node u (the Wong-Reece map theta* sends one onto the other)
        return theta, w, theta[:, :n_half], shared_stress_index(n_b)
    # Wong-Reece rear region: sigma_2 = p(z(theta*))
    angles = np.concatenate([theta[:, :n_half], equivalent_front_angle(theta[:, n_half:], t1, theta_m, t2)], axis=1)
    return theta, w, angles, None


def soft_soil_forces(wheel, sc: SoilConstants, theta_1, kin: Kinematics, theta_2: float, pressure, lateral, z,
                     reload_displacement=None, exit_shear: bool = True) -> KernelForces:
    r"""Eqs. (14)–(17) and the side force for k wheels, the pressure law evaluated once for all nodes.

    Parameters
    ----------
    wheel : terra.Wheel
    sc : SoilConstants
        One soil (floats) or one per wheel (arrays (k, 1)).
    theta_1 : ndarray, shape (k,)
        Entry angle in [0, pi/2] (not checked again).
    kin : Kinematics
        Rolling and slip ratios of the branch (shape (k,) each).
    theta_2 : float
        Exit angle, rad.
    pressure : callable or terra.quadrature.KinkedLaw
        p(z) on arrays of shape (k, m) (per-wheel parameters as (k, 1) arrays), Pa.
    lateral : terra.lateral.LateralSoil or None
        None: a planar model (v_y ignored, F_y = 0).
    z : ndarray, shape (k,)
        Sinkage at the bottom of the rim, m (``p_bottom`` = p(z)).
    reload_displacement : float or ndarray, optional
        K_e of :mod:`terra.repetitive_shear`, m (needed with a shear history).
    exit_shear : bool
        Compute the shear displacement at the exit (for a rut's history); False: zeros (the right-hand side).

    Returns
    -------
    KernelForces

    Examples
    --------
    >>> import terra
    >>> w, s = terra.wheels.MER, terra.soils.get("dry_sand")
    >>> law = terra.contact.bekker_law(w, s)
    >>> t1, i = np.array([0.3, 0.4]), np.array([0.2, -0.3])
    >>> from terra.combined_shear import slip_ratios
    >>> rolling, s_x, s_y = slip_ratios(np.array([1.0, 0.7]), np.array([0.8, 1.0]), np.zeros(2), 1e-3)  # i 0.2, -0.3
    >>> kin = Kinematics(rolling, s_x, s_y, i, np.zeros(2))
    >>> f = soft_soil_forces(w, SoilConstants.of(s, w), t1, kin, 0.0, law, None, 0.13 * (1 - np.cos(t1)))
    >>> ref = terra.contact_forces(w, s, t1, i)
    >>> bool(np.allclose(f.normal_force, ref.normal_force, rtol=1e-12) and np.allclose(f.torque, ref.torque,
    ...                                                                                 rtol=1e-12))
    True
    """
    r, r_s, b = wheel.radius, wheel.shear_radius, wheel.width
    t1, t2 = theta_1[:, None], theta_2
    rolling, slip_x = kin.rolling[:, None], kin.slip_x[:, None]
    # Wong-Reece maximum-stress angle: theta_m = (a_0 + a_1 i) theta_1
    theta_m = (sc.a_0 + sc.a_1 * kin.slip[:, None]) * t1
    # rim points enter at the front edge, e = 1, where every wheel turns forwards (rho = 1); else the smoothed e
    forward = bool((rolling == 1.0).all())
    e = 1.0 if forward else rim_entry_weight(rolling)
    theta, w, angles, index = _rule(t1, theta_m, t2, r, pressure, rolling, slip_x, e, forward)
    # geometry of Fig. 1: z(theta) = r (cos theta - cos theta_1), as a product of sines; bottom z appended
    z_nodes = 2.0 * r * np.sin(0.5 * (t1 + angles)) * np.sin(0.5 * (t1 - angles))
    # Wong-Reece: sigma(theta) = p(z(theta)) at every node and at the bottom of the rim
    p_all = pressure(np.concatenate([np.maximum(z_nodes, 0.0), z[:, None]], axis=1))
    sigma = p_all[:, :-1] if index is None else p_all[:, index]
    cos, sin = np.cos(theta), np.sin(theta)
    tau_x, tau_y, exit_x, exit_y = _shear(r, r_s, sc, kin, lateral, t1, t2, theta, sin, forward, e, sigma,
                                          reload_displacement, exit_shear)
    # the integrands as rows (sigma, tau_x, then tau_y and the side wall's where they enter) ...
    rows = [sigma[:, None], tau_x[:, None]]
    wall = None
    if lateral is not None:
        if tau_y is not None:
            rows.append(tau_y[:, None])
        wall = _bulldozing(r, sc, lateral, t1, t2, cos)
        if wall is not None:
            rows.append(wall[:, None])
    # ... against the weights times cos, sin and 1 as columns: all weighted sums in one product, (k, m, n) @ (k, n, 3),
    # times r b (sigma), r_s b (tau_x, tau_y), r_s^2 b (tau_x against 1) and 1 (side wall)
    sums = np.concatenate(rows, axis=1) @ np.concatenate([(w * cos)[:, :, None], (w * sin)[:, :, None], w[:, :, None]],
                                                         axis=2)
    sums *= _sum_factors(r, r_s, b, tau_y is not None, wall is not None)
    # Eq. (15): F_z = r b int sigma cos + r_s b int tau sin
    F_z = sums[:, 0, 0] + sums[:, 1, 1]
    # Eq. (14): F = r_s b int tau cos;  Eq. (2): R = r b int sigma sin;  Eq. (16): F_d = F - R
    F, R = sums[:, 1, 0], sums[:, 0, 1]
    # Eq. (17): M = r_s^2 b int tau
    M = sums[:, 1, 2]
    if lateral is None:
        F_y = np.zeros_like(F_z)
    else:
        # side-wall bulldozing, swept by the lateral share sin(beta) of the travel and opposing it (on its own rule
        # where the rear arc reaches beyond -theta_1) ...
        F_y = -kin.lateral_share * (_wall_sum(r, sc, lateral, t1, t2) if wall is None else sums[:, -1, 2])
        if tau_y is not None:
            # ... plus the lateral shear r_s b int tau_y
            F_y = F_y + sums[:, 2, 2]
    return KernelForces(F_z, F - R, M, R, F_y, p_all[:, -1], exit_x, exit_y)


@lru_cache(maxsize=16)
def _sum_factors(r: float, r_s: float, b: float, lateral_shear: bool, side_wall: bool) -> np.ndarray:
    """Factors of the weighted sums of :func:`soft_soil_forces` (rows sigma, tau_x, then tau_y and the side wall
    where present; columns against cos, sin and 1): r b for sigma, r_s b for tau, r_s^2 b for M, 1 for the wall."""
    rows = [[r * b, r * b, 0.0], [r_s * b, r_s * b, r_s**2 * b]]
    if lateral_shear:
        rows.append([0.0, 0.0, r_s * b])
    if side_wall:
        rows.append([0.0, 0.0, 1.0])
    factors = np.array(rows)
    factors.setflags(write=False)
    return factors


def _shear(r, r_s, sc, kin, lateral, t1, t2, theta, sin, forward, e, sigma, reload_displacement, exit_shear):
    """Shear stress (tau_x, tau_y) at the nodes (terra.combined_shear, terra.repetitive_shear) and the shear
    displacement at the exit (-theta_2, or zeros unless ``exit_shear``), (k,) each. ``forward``: every wheel turns
    forwards (rho = e = 1)."""
    rolling, slip_x = (1.0 if forward else kin.rolling[:, None]), kin.slip_x[:, None]
    sin_1 = np.sin(t1)
    if forward:
        # rim points enter at the front edge (Eq. 12): turned angle theta_1 - theta, chord sin theta_1 - sin theta
        turned, chord = t1 - theta, sin_1 - sin
    else:
        # ... and at the rear edge for a wheel turning backwards, blended by e (terra.combined_shear.rim_path)
        turned = e * (t1 - theta) + (1.0 - e) * (theta + t2)
        chord = e * (sin_1 - sin) + (1.0 - e) * (sin + math.sin(t2))
    # Eq. (12) as a vector: j_x = r_s [(Delta - C) rho + C s_x] (rho = 1: the product is skipped)
    j_x = r_s * ((turned - chord if forward else (turned - chord) * rolling) + chord * slip_x)
    k = t1.shape[0]
    if exit_shear:
        # the same at the exit, theta = -theta_2
        exit_turned, exit_chord = (t1 + t2, sin_1 + math.sin(t2)) if forward else \
            (e * (t1 + t2), e * (sin_1 + math.sin(t2)))
        exit_x = (r_s * ((exit_turned - exit_chord) * rolling + exit_chord * slip_x))[:, 0]
    else:
        exit_x = np.zeros(k)
    exit_y = np.zeros(k)
    planar = lateral is None or not kin.slip_y.any()
    if planar:
        j_y, size = None, np.abs(j_x)
    else:
        # lateral shear: j_y = -r Delta s_y (the stress opposes the side slip)
        slip_y = kin.slip_y[:, None]
        j_y = -r * turned * slip_y
        if exit_shear:
            exit_y = (-r * exit_turned * slip_y)[:, 0]
        size = np.hypot(j_x, j_y)
    # the displacement that mobilises the stress: |j| (anisotropic: |(j_x / K, j_y / K_y)| K) ...
    isotropic = planar or (lateral.K_y == sc.K if getattr(sc.K, "ndim", 0) == 0 else bool(np.all(lateral.K_y == sc.K)))
    j_m = size if isotropic else sc.K * np.hypot(j_x / sc.K, j_y / lateral.K_y)
    if kin.history_x is not None:
        h_x, h_y = kin.history_x[:, None], kin.history_y[:, None]
        along_hist = h_x * j_x + (0.0 if j_y is None else h_y * j_y)
        # ... plus, in a rut, the history along j, recovered over K_e (terra.repetitive_shear)
        moving = size > 0.0
        along = np.maximum(np.where(moving, along_hist / np.where(moving, size, 1.0), 0.0), 0.0)
        j_m = j_m - along * np.expm1(size / -reload_displacement)
        if exit_shear:
            exit_x, exit_y = _exit_history(exit_x, exit_y, kin.history_x, kin.history_y, reload_displacement)
    # Janosi-Hanamoto, Eq. (13), on the magnitude, along j: tau = (c + sigma tan phi)(1 - exp(-j_m/K)) j/|j|
    # (where j = 0, j_m = 0 and tau = 0: the floored division gives 0), as -(c + sigma tan phi) expm1(-j_m/K)
    scale = (sigma * -sc.tan_phi - sc.c) * np.expm1(j_m / -sc.K) / np.maximum(size, _TINY)
    return scale * j_x, (None if j_y is None else scale * j_y), exit_x, exit_y


def _exit_history(exit_x, exit_y, h_x, h_y, reload_displacement):
    """The displacement a wheel leaves in the rut: j_m at its exit, along its own exit displacement."""
    size = np.hypot(exit_x, exit_y)
    safe = np.where(size > 0.0, size, 1.0)
    along = np.maximum(np.where(size > 0.0, (h_x * exit_x + h_y * exit_y) / safe, 0.0), 0.0)
    K_e = np.ravel(reload_displacement) if np.ndim(reload_displacement) else reload_displacement
    # repetitive shear: j_m = |j| + h_par (1 - exp(-|j| / K_e)), along j / |j|
    j_m = size + along * -np.expm1(-size / K_e)
    factor = np.where(size > 0.0, j_m / safe, 0.0)
    return factor * exit_x, factor * exit_y


def _bulldozing(r, sc, lateral, t1, t2, cos):
    """Integrand of the side-wall bulldozing (terra.lateral.side_wall_bulldozing), R_b (r - h cos theta), on the
    nodes of the contact rule; None where the rear arc reaches beyond -theta_1 (h = 0 there, a kink: see
    :func:`_wall_sum`)."""
    if t2 > 0.0 and (t2 > t1).any():
        return None
    return _wall_integrand(r, sc, lateral, t1, cos)


def _wall_sum(r, sc, lateral, t1, t2):
    """int R_b (r - h cos theta) on the rule of [-min(theta_2, theta_1), theta_1] (h = 0 beyond -theta_1)."""
    none = np.zeros((t1.shape[0], 0))
    theta, w = contact_rule(t1, sc.a_0 * t1, np.minimum(t2, t1), none, none)
    return _add(w * _wall_integrand(r, sc, lateral, t1, np.cos(theta)), axis=1)


def _wall_integrand(r, sc, lateral, t1, cos):
    """R_b (r - h cos theta) at nodes with cosines ``cos``."""
    # local sinkage of the rim h = r (cos theta - cos theta_1), no soil above the surface
    h = np.maximum(r * (cos - np.cos(t1)), 0.0)
    # Bekker bulldozing on the side wall: R_b = D_1 (c h + D_2 gamma h^2 / 2) = h (D_1 c + D_1 D_2 gamma h / 2)
    R_b = h * (sc.D_1 * sc.c + (0.5 * sc.D_1 * sc.D_2 * lateral.unit_weight) * h)
    return R_b * (r - h * cos)
