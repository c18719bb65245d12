r"""Contact integrals of a rigid wheel on soft soil (Eqs. 2 and 14–17 of the ASTRA 2006 paper).

Given the entry angle θ_1 (hence the sinkage) and the slip, the forces follow from integrating the
Wong–Reece normal stress σ(θ) and the shear stress τ(θ) over the contact arc [−θ_2, θ_1]:

.. math::

    F   &= r b \int \tau_x(\theta)\cos\theta\,d\theta                                   && \text{(Eq. 14)}\\
    F_z &= r b \left[\int \sigma(\theta)\cos\theta\,d\theta + \int \tau_x(\theta)\sin\theta\,d\theta\right]
        && \text{(Eq. 15)}\\
    F_d &= r b \left[\int \tau_x(\theta)\cos\theta\,d\theta - \int \sigma(\theta)\sin\theta\,d\theta\right]
        && \text{(Eq. 16)}\\
    M   &= r^2 b \int \tau_x(\theta)\,d\theta                                            && \text{(Eq. 17)}\\
    R   &= r b \int \sigma(\theta)\sin\theta\,d\theta, \qquad F_d = F - R                && \text{(Eq. 2)}

and, at a slip angle, the lateral shear :math:`F_{y,s} = r b \int \tau_y\,d\theta`. The shear stress is that of
:mod:`terra.combined_shear`: one shear-displacement vector (Eq. 12 and its lateral counterpart) and
Janosi–Hanamoto (Eq. 13) on its magnitude, so that at zero slip angle τ_x is Eq. 13 of Eq. 12 exactly.

With grousers the soil is sheared at the grouser tips: the shear terms use the shear radius r_s = r + h_g
(Ding et al. 2011 with λ = 1) in place of r; the normal-stress terms keep r.

Two entry points: :func:`contact_forces` in the paper's variables (slip i, optional slip angle β), and
:func:`contact_forces_at_velocities` in the slip velocities themselves (rim speed r ω, centre velocity v_x, v_y),
which also covers a wheel moving purely sideways or turning against its travel. The quadrature is
:func:`terra.quadrature.contact_rule` (split at θ_m, at a skidding wheel's shear reversal and at a kink of the
pressure law).

Symbol table
------------
========  =====================  ==============================================  ======
symbol    Python                 meaning                                         unit
========  =====================  ==============================================  ======
r         ``r``                  wheel radius                                    m
r_s       ``r_s``                shear radius r + h_g                            m
b         ``b``                  wheel width                                     m
theta_1   ``theta_1``            entry angle                                     rad
theta_2   ``theta_2``            exit angle (magnitude)                          rad
beta      ``slip_angle``         slip angle                                      rad
F         ``tractive_effort``    tractive effort                                 N
F_z       ``normal_force``       vertical load carried                           N
F_d       ``drawbar_pull``       drawbar pull                                    N
R         ``rolling_resistance`` compaction (rolling) resistance                 N
M         ``torque``             driving torque                                  N m
F_y,s     ``lateral_shear``      lateral shear force (along the axle)            N
========  =====================  ==============================================  ======
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from terra._checks import check_range, check_scalar
from terra.bekker_law import BekkerLaw, bekker_law
from terra.combined_shear import isotropic_shear_stress, rim_entry_weight, shear_displacement_vector, slip_ratios
from terra.contact_frame import regularised_slip
from terra.parameters import Soil, Wheel
from terra.quadrature import KinkedLaw, contact_rule, front_break, kink_sinkage, rear_image, shared_stress_index
from terra.repetitive_shear import reloaded_displacement
from terra.shear_displacement import reversal_angle_at_ratio, shear_displacement, shear_reversal_angle
from terra.slip import velocity_ratio
from terra.stress_distribution import max_stress_angle, normal_stress, rim_sinkage


@dataclass(frozen=True)
class ContactForces:
    """Forces of the wheel–soil contact at a given entry angle and slip (floats or arrays of one shape).

    Attributes
    ----------
    normal_force : float or ndarray
        F_z, N (Eq. 15).
    tractive_effort : float or ndarray
        F, N (Eq. 14).
    rolling_resistance : float or ndarray
        R, N (Eq. 2).
    drawbar_pull : float or ndarray
        F_d = F - R, N (Eq. 16).
    torque : float or ndarray
        M, N m (Eq. 17), the driving torque the soil resists.
    max_stress_angle : float or ndarray
        θ_m, rad.
    sinkage : float or ndarray
        z_0 = r (1 - cos θ_1), m.
    lateral_shear : float or ndarray
        F_y,s = r_s b int tau_y, N, along the axle (0 at zero slip angle); opposes the side slip.

    Examples
    --------
    >>> import numpy as np, terra
    >>> f = contact_forces(terra.wheels.MER, terra.soils.get("dry_sand"), np.array([0.3, 0.4]), 0.2)
    >>> f.normal_force.shape
    (2,)
    >>> bool(np.allclose(f.sinkage, 0.13 * (1 - np.cos([0.3, 0.4]))))
    True
    >>> bool(f.normal_force[1] > f.normal_force[0])  # deeper entry carries more load
    True
    """

    normal_force: object
    tractive_effort: object
    rolling_resistance: object
    drawbar_pull: object
    torque: object
    max_stress_angle: object
    sinkage: object
    lateral_shear: object = 0.0


def _breaks(t1, theta_m, t2, r, pressure, rolling, slip_x, e):
    """Front and rear breaks of the rule: the shear reversal (wheels turning forwards, e = 1) and the kink of the
    pressure law; arrays (..., B) sorted as :func:`terra.quadrature.contact_rule` wants them."""
    front, rear = [], []
    kink = kink_sinkage(pressure)
    if kink is not None:
        theta_k = front_break(t1, theta_m, kink, r)
        front.append(theta_k)
        rear.append(rear_image(theta_k, t1, theta_m, t2))
    # velocity ratio k = v_x / (r omega) = (rho - s_x) / rho of a wheel turning forwards
    ratio = np.where((e == 1.0) & (rolling > 0.0), (rolling - slip_x) / np.where(rolling > 0.0, rolling, 1.0), 0.0)
    theta_0, has = reversal_angle_at_ratio(t1[..., 0], ratio[..., 0], np.broadcast_to(t2, t1.shape)[..., 0])
    if np.any(has):
        theta_0, has = theta_0[..., None], has[..., None]
        front.append(np.where(has & (theta_0 > theta_m), theta_0, theta_m))
        rear.append(np.where(has & (theta_0 < theta_m), theta_0, theta_m))
    shape = np.broadcast_shapes(t1.shape, theta_m.shape)
    if not front:
        return np.zeros(shape[:-1] + (0,)), np.zeros(shape[:-1] + (0,))
    front = np.sort(np.concatenate(np.broadcast_arrays(*front), axis=-1), axis=-1)[..., ::-1]
    rear = np.sort(np.concatenate(np.broadcast_arrays(*rear), axis=-1), axis=-1)
    return front, rear


def _integrate(wheel: Wheel, soil: Soil, theta_1, slip, theta_2, pressure, normal_only: bool = False,
               kinematics=None, lateral_modulus=None, history=None):
    """Eqs. (14)-(17) and the lateral shear by the rule of :mod:`terra.quadrature`; inputs already checked and
    broadcast. ``kinematics`` = (rolling, slip_x, slip_y) ratios of :func:`terra.combined_shear.slip_ratios`,
    arrays of the input shape (default: from the slip, zero slip angle); ``history`` = (h_x, h_y, K_e) of
    :mod:`terra.repetitive_shear` or None. Returns (F_z, F, R, M, theta_m, F_ys), or F_z alone with ``normal_only``.
    """
    r, r_s, b = wheel.radius, wheel.shear_radius, wheel.width
    t1, i, t2 = theta_1[..., None], slip[..., None], theta_2[..., None]
    if kinematics is None and history is None:
        return _integrate_planar(wheel, soil, t1, i, t2, pressure, normal_only)
    if kinematics is None:
        kinematics = _slip_kinematics(slip, np.zeros_like(slip))
    rolling, slip_x, slip_y = (np.asarray(a, dtype=float)[..., None] for a in kinematics)
    theta_m = max_stress_angle(t1, i, soil.a_0, soil.a_1)
    e = rim_entry_weight(rolling)
    front, rear = _breaks(t1, theta_m, t2, r, pressure, rolling, slip_x, e)
    theta, w = contact_rule(t1, theta_m, t2, front, rear)
    # Wong-Reece normal stress at every node (front: sigma_1, rear: sigma_2 at theta*)
    sigma = normal_stress(theta, t1, theta_m, r, pressure, t2)
    # Eq. (12) as a vector (terra.combined_shear); Eq. (13) on its magnitude, along it
    j_x, j_y = shear_displacement_vector(theta, t1, t2, rolling, slip_x, slip_y, r, r_s)
    K_y = soil.K if lateral_modulus is None else lateral_modulus
    # (np.all: K may be per row, (k, 1), in the validation loop's per-row soils)
    mobilised = None if np.all(np.equal(K_y, soil.K)) else soil.K * np.hypot(j_x / soil.K, j_y / K_y)
    if history is not None:
        # the shear the rut keeps (terra.repetitive_shear): j_m = |j| + h_par (1 - exp(-|j| / K_e))
        h_x, h_y, K_e = (np.asarray(a, dtype=float)[..., None] for a in history)
        extra = reloaded_displacement(j_x, j_y, h_x, h_y, K_e) - np.hypot(j_x, j_y)
        mobilised = (np.hypot(j_x, j_y) if mobilised is None else mobilised) + extra
    tau_x, tau_y = isotropic_shear_stress(sigma, j_x, j_y, soil.c, soil.phi, soil.K, mobilised)
    cos, sin = np.cos(theta), np.sin(theta)
    w_sigma, w_tau = w * sigma, w * tau_x
    # Eq. (15): F_z = r b [int sigma cos + int tau sin]
    F_z = r * b * np.sum(w_sigma * cos, axis=-1) + r_s * b * np.sum(w_tau * sin, axis=-1)
    if normal_only:
        return F_z
    # Eq. (14): F = r b int tau cos
    F = r_s * b * np.sum(w_tau * cos, axis=-1)
    # Eq. (2)/(16): R = r b int sigma sin, so that F_d = F - R
    R = r * b * np.sum(w_sigma * sin, axis=-1)
    # Eq. (17): M = r^2 b int tau
    M = r_s**2 * b * np.sum(w_tau, axis=-1)
    # lateral shear F_y,s = r b int tau_y (Ishigami et al. 2007, with the combined stress)
    F_ys = r_s * b * np.sum(w * tau_y, axis=-1)
    return F_z, F, R, M, theta_m[..., 0], F_ys


def _integrate_planar(wheel, soil, t1, i, t2, pressure, normal_only):
    """:func:`_integrate` at zero slip angle in the paper's variables (the steady-state solvers' path): Eq. (12) in
    its ratio form and Eq. (13), which is the combined law with j_y = 0. Where a skidding wheel's shear reverses on
    its arc, the arc is split there (:func:`_planar_group` with the reversal); the other wheels of the batch keep
    the shorter rule on which the rear node u shares the stress of the front node u."""
    shape = np.broadcast_shapes(t1.shape, i.shape, np.shape(t2))
    t1, i, t2 = (np.broadcast_to(a, shape).reshape(-1, 1) for a in (t1, i, t2))
    theta_0, has = shear_reversal_angle(t1[:, 0], i[:, 0], t2[:, 0], xtol=1e-10)
    kink = kink_sinkage(pressure)
    if has.all() or not has.any() or kink is not None:
        parts = _planar_group(wheel, soil, t1, i, t2, _flat_law(pressure, shape), normal_only, theta_0[:, None],
                              has[:, None])
    else:
        # two groups, so that the wheels without a reversal keep the shared-stress rule (half the pressure calls)
        rows = [np.flatnonzero(~has), np.flatnonzero(has)]
        groups = [_planar_group(wheel, _rows_soil(soil, k, len(has)), t1[k], i[k], t2[k], _rows_law(pressure, k, shape),
                                normal_only, theta_0[k][:, None], has[k][:, None]) for k in rows]
        parts = []
        for a, b in zip(*(g if isinstance(g, tuple) else (g,) for g in groups)):
            out = np.empty(len(has))
            out[rows[0]], out[rows[1]] = a, b
            parts.append(out)
        parts = parts[0] if normal_only else tuple(parts)
    if normal_only:
        return parts.reshape(shape[:-1])
    return tuple(p.reshape(shape[:-1]) for p in parts)


def _flat_law(pressure, shape):
    """The pressure law of a batch flattened to (n, 1) rows (``shape`` the batch shape with a trailing 1): Bekker's
    law and a kinked law flatten their per-element parameters; any other law may broadcast per-element parameters
    with the batch shape, so it is called in that shape.

    Examples
    --------
    >>> k = np.array([1.0, 2.0, 3.0])[:, None, None]                        # a (3, 1) batch's own moduli
    >>> law = _flat_law(lambda z: k * z, (3, 1, 1))
    >>> law(np.ones((3, 2))).tolist()
    [[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]
    """
    batch = tuple(shape[:-1])
    if len(batch) <= 1 or pressure is None:
        return pressure
    n = int(np.prod(batch))
    if isinstance(pressure, BekkerLaw):
        return pressure.rows(np.arange(n))
    if isinstance(pressure, KinkedLaw):
        kink = np.asarray(pressure.kink, dtype=float)
        kink = kink if kink.ndim == 0 else np.broadcast_to(kink, batch + (1,)).reshape(n, 1)
        return KinkedLaw(_flat_law(pressure.law, shape), kink)

    def law(z):
        return np.asarray(pressure(z.reshape(batch + z.shape[-1:])), dtype=float).reshape(n, -1)
    return law


def _rows_soil(soil, rows, n: int):
    """The soil of the rows ``rows`` of a batch of n: a soil whose parameters are per-row arrays (n, 1) (the
    validation loop's per-row soils) has them sliced with the batch; a scalar soil is shared."""
    fields = {name: value[rows] for name, value in vars(soil).items() if np.ndim(value) and np.shape(value)[0] == n}
    return dataclasses.replace(soil, **fields) if fields else soil


def _rows_law(pressure, rows, shape):
    """The pressure law of the rows ``rows`` of a batch: Bekker's law takes its rows; any other law may have
    per-element parameters broadcast with the batch shape, so the rows are taken from a full-batch call."""
    if isinstance(pressure, BekkerLaw):
        return pressure.rows(rows)
    n = int(np.prod(shape[:-1]))

    def law(z):
        full = np.zeros((n, z.shape[-1]))
        full[rows] = z
        return pressure(full.reshape(shape[:-1] + (z.shape[-1],))).reshape(n, -1)[rows]
    return law


def _planar_group(wheel, soil, t1, i, t2, pressure, normal_only, theta_0, has):
    """The planar contact integrals of one group of wheels (arrays (k, 1)); ``has`` marks a shear reversal at
    theta_0."""
    r, r_s, b = wheel.radius, wheel.shear_radius, wheel.width
    theta_m = max_stress_angle(t1, i, soil.a_0, soil.a_1)
    front, rear, shared = [], [], True
    kink = kink_sinkage(pressure)
    if kink is not None:
        theta_k = front_break(t1, theta_m, kink, r)
        front.append(theta_k)
        rear.append(rear_image(theta_k, t1, theta_m, t2))
    if np.any(has):
        # split where a skidding wheel's shear reverses (tau has a kink in its 2nd derivative there)
        shared = False
        front.append(np.where(has & (theta_0 > theta_m), theta_0, theta_m))
        rear.append(np.where(has & (theta_0 < theta_m), theta_0, theta_m))
    if len(front) == 2:
        front = [np.maximum(*front), np.minimum(*front)]
        rear = [np.minimum(*rear), np.maximum(*rear)]
    empty = np.zeros((t1.shape[0], 0))
    front = np.concatenate(np.broadcast_arrays(*front), axis=-1) if front else empty
    rear = np.concatenate(np.broadcast_arrays(*rear), axis=-1) if rear else empty
    theta, w = contact_rule(t1, theta_m, t2, front, rear)
    n_half = theta.shape[-1] // 2
    if shared:
        # Wong-Reece front region sigma_1 = p(z(theta)), carried over to the rear nodes
        sigma = pressure(rim_sinkage(theta[..., :n_half], t1, r))[..., shared_stress_index(front.shape[-1])]
    else:
        sigma = normal_stress(theta, t1, theta_m, r, pressure, t2)
    cos, sin = np.cos(theta), np.sin(theta)
    ratio = velocity_ratio(i)
    if np.isfinite(ratio).all():
        # Eq. (12): j = r_s [(theta_1 - theta) - (v/(r omega))(sin theta_1 - sin theta)] (no locked wheel)
        # (in place: two arrays instead of four, as below; large batches pay for fresh memory pages)
        j = t1 - theta
        chord = np.sin(t1) - sin
        chord *= ratio
        j -= chord
        j *= r_s
    else:
        j = shear_displacement(theta, t1, i, r_s)
    # (phi may be per row, (k, 1): the validation loop's batched Jacobian; math.tan only takes a scalar)
    # Eq. (13): Janosi-Hanamoto shear stress, odd in j: tau = sign(j) (c + sigma tan phi)(1 - exp(-|j|/K))
    tau = sigma * (math.tan(soil.phi) if np.ndim(soil.phi) == 0 else np.tan(soil.phi))
    tau += soil.c
    mobilised = np.abs(j)
    np.negative(mobilised, out=mobilised)
    mobilised /= soil.K
    np.expm1(mobilised, out=mobilised)
    np.negative(mobilised, out=mobilised)
    tau *= mobilised
    np.copysign(tau, j, out=tau)
    w_sigma = w * sigma
    tau *= w
    w_tau = tau
    dot = lambda a, c: np.einsum("...i,...i->...", a, c)
    # Eq. (15): F_z = r b [int sigma cos + int tau sin]
    F_z = r * b * dot(w_sigma, cos) + r_s * b * dot(w_tau, sin)
    if normal_only:
        return F_z
    # Eq. (14): F = r b int tau cos; Eq. (2)/(16): R = r b int sigma sin; Eq. (17): M = r^2 b int tau
    F = r_s * b * dot(w_tau, cos)
    R = r * b * dot(w_sigma, sin)
    M = r_s**2 * b * np.sum(w_tau, axis=-1)
    return F_z, F, R, M, theta_m[..., 0], np.zeros_like(F_z)


def _slip_kinematics(slip, slip_angle):
    """(rolling, slip_x, slip_y) ratios of the paper's slip i and slip angle beta, at unit reference speed:
    driving r omega = 1, v_x = 1 - i; skidding v_x = 1, r omega = 1 + i (Eq. 6, errata); v_y = v_x tan beta;
    no floor (a locked wheel is fully mobilised)."""
    i = np.asarray(slip, dtype=float)
    rim = np.where(i >= 0.0, 1.0, 1.0 + i)
    fwd = np.where(i >= 0.0, 1.0 - i, 1.0)
    return slip_ratios(rim, fwd, fwd * np.tan(slip_angle), 0.0)


def _out(x):
    return float(x) if np.ndim(x) == 0 else x


def _result(wheel, parts, theta_1) -> ContactForces:
    F_z, F, R, M, theta_m, F_ys = parts
    return ContactForces(
        normal_force=_out(F_z), tractive_effort=_out(F), rolling_resistance=_out(R),
        # Eq. (2): F_d = F - R
        drawbar_pull=_out(F - R), torque=_out(M), max_stress_angle=_out(theta_m),
        sinkage=_out(wheel.radius * (1.0 - np.cos(theta_1))), lateral_shear=_out(F_ys),
    )


def contact_forces(wheel: Wheel, soil: Soil, entry_angle, slip, *, exit_angle=0.0, pressure=None,
                   slip_angle=0.0) -> ContactForces:
    r"""Contact forces at a known entry angle and slip (Eqs. 2, 14–17); vectorised by broadcasting.

    This is the direct evaluation a dynamic model calls at every step, where the sinkage follows from the
    wheel's position.

    Parameters
    ----------
    wheel : Wheel
    soil : Soil
    entry_angle : float or ndarray
        θ_1, rad, in [0, π/2].
    slip : float or ndarray
        Signed slip i in [-1, 1].
    exit_angle : float or ndarray
        θ_2 (magnitude of the rear contact angle), rad, in [0, π/2).
    pressure : callable or terra.quadrature.KinkedLaw, optional
        Pressure–sinkage law p(z) replacing Bekker's Eq. (1) (with the soil's slip-sinkage exponent); called with
        arrays of shape ``broadcast_shape + (n,)``. A :class:`terra.quadrature.KinkedLaw` also names the
        sinkage of its kink, where the arc is split.
    slip_angle : float or ndarray
        β, rad, in (−π/2, π/2): the centre moves at v_y = v_x tan β along the axle; the shear turns with it
        (:mod:`terra.combined_shear`) and ``lateral_shear`` is its side force.

    Returns
    -------
    ContactForces

    Examples
    --------
    >>> import terra
    >>> f = contact_forces(terra.wheels.MER, terra.soils.get("dry_sand"), 0.4, 0.2)
    >>> bool(abs(f.drawbar_pull - (f.tractive_effort - f.rolling_resistance)) < 1e-12)
    True
    >>> round(f.sinkage, 6)
    0.010262
    >>> g = contact_forces(terra.wheels.MER, terra.soils.get("dry_sand"), 0.4, 0.2, slip_angle=0.2)
    >>> bool(g.lateral_shear < 0 < g.tractive_effort < f.tractive_effort)      # the shear turns sideways
    True
    """
    theta_1 = check_range("entry angle theta_1", entry_angle, 0.0, np.pi / 2, unit="rad")
    i = check_range("slip", slip, -1.0, 1.0)
    theta_2 = check_range("exit angle theta_2", exit_angle, 0.0, np.pi / 2, hi_open=True, unit="rad")
    beta = check_range("slip angle beta", slip_angle, -np.pi / 2, np.pi / 2, lo_open=True, hi_open=True,
                       unit="rad")
    theta_1, i, theta_2, beta = np.broadcast_arrays(theta_1, i, theta_2, beta)
    law = bekker_law(wheel, soil, i) if pressure is None else pressure
    # at zero slip angle the combined law is Eq. (12)-(13) (the planar path); else the shear-displacement vector
    kinematics = None if not beta.any() else _slip_kinematics(i, beta)
    parts = _integrate(wheel, soil, theta_1, i, theta_2, law, kinematics=kinematics)
    return _result(wheel, parts, theta_1)


def contact_forces_at_velocities(wheel: Wheel, soil: Soil, entry_angle, rim_speed, forward_speed, lateral_speed, *,
                                 speed_floor: float, exit_angle=0.0, pressure=None,
                                 lateral_modulus=None, shear_history=None) -> ContactForces:
    r"""Contact forces at a known entry angle and slip velocities: the rim speed r ω and the centre velocity
    (v_x along the heading, v_y along the axle), for a wheel whose leading edge is its front (θ_1).

    The shear displacement is :func:`terra.combined_shear.shear_displacement_vector` (rim points enter at the
    front edge when the wheel turns forwards, at the rear edge when it turns backwards), so this covers what the
    slip i cannot express: a wheel moving purely sideways (v_x = 0), one turning against its travel, a slowly
    creeping one (``speed_floor`` bounds the contact time). θ_m uses the slip
    :func:`terra.contact_frame.regularised_slip` of (v_x, r ω).

    Parameters
    ----------
    wheel : Wheel
    soil : Soil
    entry_angle : float or ndarray
        θ_1, rad, in [0, π/2].
    rim_speed, forward_speed, lateral_speed : float or ndarray
        r ω, v_x, v_y, m/s.
    speed_floor : float
        v_floor, m/s, > 0.
    exit_angle : float or ndarray
        θ_2, rad, in [0, π/2).
    pressure : callable or terra.quadrature.KinkedLaw, optional
        As in :func:`contact_forces`.
    lateral_modulus : float, optional
        K_y, m, > 0: a lateral shear modulus different from K makes the shear anisotropic (mobilisation
        |(j_x/K, j_y/K_y)|); default K (isotropic).
    shear_history : (float or ndarray, float or ndarray, float), optional
        (h_x, h_y, K_e): the shear displacement a rut keeps, in the contact frame, m, and its reloading
        displacement, m (:mod:`terra.repetitive_shear`); default virgin soil.

    Returns
    -------
    ContactForces

    Examples
    --------
    A wheel sliding sideways at 1 cm/s: the slower the rim turns, the longer the soil stays under it and the
    more side shear it mobilises:

    >>> import terra
    >>> w, s = terra.wheels.MER, terra.soils.get("dry_sand")
    >>> slow, fast = (contact_forces_at_velocities(w, s, 0.4, rim, 0.0, 0.01, speed_floor=1e-3).lateral_shear
    ...               for rim in (0.05, 0.2))
    >>> bool(slow < fast < 0)
    True
    """
    theta_1 = check_range("entry angle theta_1", entry_angle, 0.0, np.pi / 2, unit="rad")
    rim = check_range("rim speed", rim_speed, unit="m/s")
    v_x = check_range("forward speed v_x", forward_speed, unit="m/s")
    v_y = check_range("lateral speed v_y", lateral_speed, unit="m/s")
    floor = check_scalar("speed_floor", speed_floor, 0.0, lo_open=True, unit="m/s")
    theta_2 = check_range("exit angle theta_2", exit_angle, 0.0, np.pi / 2, hi_open=True, unit="rad")
    if lateral_modulus is not None:
        check_scalar("lateral shear modulus K_y", lateral_modulus, 0.0, lo_open=True, unit="m")
    theta_1, rim, v_x, v_y, theta_2 = np.broadcast_arrays(theta_1, rim, v_x, v_y, theta_2)
    i = regularised_slip(v_x, rim, 1.0, floor)[0]
    law = bekker_law(wheel, soil, i) if pressure is None else pressure
    parts = _integrate(wheel, soil, theta_1, i, theta_2, law, kinematics=slip_ratios(rim, v_x, v_y, floor),
                       lateral_modulus=lateral_modulus, history=shear_history)
    return _result(wheel, parts, theta_1)
