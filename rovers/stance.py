r"""Friction-limited stance of a rover on a tilted table: does any admissible set of contact forces exist?

The contact-polygon angle (:func:`rovers.statics.tip_over_angle`) assumes the wheels can take any tangential
force. With friction they cannot, and an articulated rover may lose its stance well before the polygon angle:
on a longitudinal tilt MER's bogies stand on their rear wheels once the middle wheels lift, each bogie then
passes its rear-wheel force along the line through its pivot, and the front wheels must carry the rest of the
downhill pull within their friction limit. Whether *some* distribution of contact forces and brake torques
holds the rover is a linear feasibility problem (Bretl & Lall 2008 for one rigid body; here over every
generalized speed of the mbs model, so the suspension joints and the differential are included).

Equilibrium at rest
    With u = 0 and zero accelerations Kane's equations :math:`F_r + F_r^* = 0` reduce to the generalized active
    forces of gravity, contact forces and brake torques, linear in each:

    .. math:: Q = G\,\mathbf g + \sum_i A_i \mathbf F_i + \sum_i B_i \tau_i = 0

    with G, A_i, B_i read off the numeric system (``System.forcing`` at u = 0 with unit loads). The contact
    force F_i = (T_ix, T_iy, N_i) of wheel i acts at its lowest rim point (table frame, z normal to the table).

Admissible forces
    .. math:: N_i \ge 0, \qquad \hat d_k \cdot T_i \le \mu N_i \ (k = 1..n_f), \qquad |\tau_i| \le \tau_{max}

    The n_f facets circumscribe the friction cone |T_i| <= mu N_i (d_k at angles 2 pi k / n_f), so the
    polyhedral set contains the cone: an infeasible pyramid problem proves that no force inside the cone holds
    the rover either.

Friction stance angle
    alpha_f is the largest table angle for which the problem is feasible, gravity
    :math:`\mathbf g(\alpha) = g(\sin\alpha\,\hat e_{down} - \cos\alpha\,\hat z)`. It is an *upper* bound on the
    angle a rover with these contacts can stand at: beyond it the rover must move. The bound is attained when
    the stance is statically determinate (MER after its middle wheels lift); while more wheels are loaded than
    the equilibrium needs, the problem may use self-equilibrated (internal) tangential forces that compliant
    contacts do not build up, and the rover loses its stance earlier (it lifts a wheel: the statics of
    :func:`rovers.statics.first_lift_angle` are then the sharper estimate).

Symbol table
------------
============  =====================  =================================================  ==========
symbol        Python name            meaning                                            SI unit
============  =====================  =================================================  ==========
Q             --                     generalized active forces at rest                  N, N m
G             ``matrices.G``         Q per unit gravity component, (n_u, 3)             kg m, kg m^2
A_i           ``matrices.A``         Q per unit contact force component, (n_u, 18)      1, m
B_i           ``matrices.B``         Q per unit brake torque, (n_u, 6)                  1
F_i           ``forces[i]``          contact force on wheel i (T_x, T_y, N), table      N
tau_i         ``torques[i]``         brake torque on wheel i's spin joint               N m
mu            ``mu``                 peak friction coefficient of the table             1
tau_max       ``tau_max``            brake torque limit                                 N m
n_f           ``n_facets``           facets of the friction pyramid                     1
alpha_f       ``angle``              friction stance angle                              rad
============  =====================  =================================================  ==========

References
----------
T. Bretl, S. Lall (2008). Testing static equilibrium for legged robots. IEEE Transactions on Robotics 24(4),
794-807.
T. R. Kane, D. A. Levinson (1985). Dynamics: Theory and Applications. McGraw-Hill (generalized active forces).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["StanceMatrices", "AdmissibleForces", "stance_matrices", "admissible_forces",
           "friction_stance_angle"]

N_FACETS = 16  # facets of the circumscribed friction pyramid: its corners reach mu / cos(pi / 16) = 1.02 mu
ANGLE_TOLERANCE = 1e-5  # rad: bisection tolerance of the stance angle
SCAN_STEP = math.radians(1.0)  # rad: the coarse scan that brackets the first infeasible angle


@dataclass(frozen=True)
class StanceMatrices:
    """The linear map from loads to generalized active forces at rest, Q = G g + A F + B tau.

    Attributes
    ----------
    G : (n_u, 3) array
        Generalized forces per unit gravity component (world = table axes).
    A : (n_u, 3 n_c) array
        Generalized forces per unit contact force component, contact after contact (T_x, T_y, N).
    B : (n_u, n_b) array
        Generalized forces per unit brake torque on each braked spin joint.

    Examples
    --------
    A box resting on two points at x = -1 and x = 1 (planar rows: F_x, F_z, moment about y through the centre
    of mass) has its weight on the points: the equations hold with N = m g / 2 each.

    >>> m = StanceMatrices(G=[[1.0, 0, 0], [0, 0, 1.0], [0, 0, 0]],
    ...                    A=[[1, 0, 0, 1, 0, 0], [0, 0, 1, 0, 0, 1], [0, 0, 1.0, 0, 0, -1.0]], B=np.zeros((3, 2)))
    >>> m.n_contacts, bool(np.allclose(m.G @ [0, 0, -9.81] + m.A @ [0, 0, 4.905, 0, 0, 4.905], 0))
    (2, True)
    >>> StanceMatrices(G=np.zeros((3, 3)), A=np.zeros((3, 5)), B=np.zeros((3, 2)))
    Traceback (most recent call last):
        ...
    ValueError: A must have shape (3, 3 n_contacts), three columns per contact, got (3, 5)
    """

    G: np.ndarray
    A: np.ndarray
    B: np.ndarray

    def __post_init__(self):
        G, A, B = (np.asarray(v, dtype=float) for v in (self.G, self.A, self.B))
        if G.ndim != 2 or G.shape[1] != 3:
            raise ValueError(f"G must have shape (n_u, 3), got {G.shape}")
        if B.ndim != 2 or B.shape[0] != G.shape[0]:
            raise ValueError(f"B must have shape ({G.shape[0]}, n_brakes), got {B.shape}")
        if A.ndim != 2 or A.shape[0] != G.shape[0] or A.shape[1] % 3:
            raise ValueError(f"A must have shape ({G.shape[0]}, 3 n_contacts), three columns per contact, "
                             f"got {A.shape}")
        if not (np.all(np.isfinite(G)) and np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
            raise ValueError("G, A and B must be finite")
        for name, v in (("G", G), ("A", A), ("B", B)):
            object.__setattr__(self, name, v)

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return int(self.A.shape[1] // 3)


@dataclass(frozen=True)
class AdmissibleForces:
    """One admissible set of loads that holds the rover at rest (the solution of the feasibility problem).

    Attributes
    ----------
    forces : (n_c, 3) array
        Contact forces (T_x, T_y, N) [N], table axes.
    torques : (n_b,) array
        Brake torques [N m].

    Examples
    --------
    >>> AdmissibleForces(np.zeros((6, 3)), np.zeros(6)).forces.shape
    (6, 3)
    """

    forces: np.ndarray
    torques: np.ndarray


def stance_matrices(rover, q, qp=None, contacts=None) -> StanceMatrices:
    r"""G, A and B of :class:`StanceMatrices` for a rover (:class:`rovers.rover_models.RoverModel`) in pose q.

    Each column is the generalized active force of one unit load at rest (u = 0), from the numeric system:
    gravity per world axis (the system with gravity e_k), a unit force along world axis k at the lowest rim point
    of wheel i (applied at the wheel centre with the moment (p_i - c_i) x e_k), a unit torque on wheel i's spin
    joint (:meth:`mbs.System.generalized_joint_forces`). ``contacts`` (indices, FL..RR order; default all six)
    selects the wheels on the ground; every wheel keeps its brake.

    .. math:: Q_r = \sum_P \mathbf v^P_r \cdot \mathbf F_P + \sum_B \boldsymbol\omega^B_r \cdot \mathbf T_B

    Examples
    --------
    MER at rest on level ground: the weight on the six wheels as the level statics give it (the suspension
    statics of :func:`rovers.statics.static_wheel_loads`) satisfies Q = 0 in every generalized speed.

    >>> from rovers.rover_models import load_rover
    >>> from rovers.statics import static_wheel_loads, statics_model
    >>> mer = load_rover("mer", (0.0, 0.0, -3.71))
    >>> q, _ = mer.rest_state()
    >>> qp = np.zeros(mer.system.n_p)
    >>> m = stance_matrices(mer, q, qp)
    >>> N = static_wheel_loads(statics_model(mer, q, qp), 3.71)
    >>> F = np.column_stack([np.zeros(6), np.zeros(6), N]).ravel()
    >>> m.A.shape, m.B.shape, bool(np.abs(m.G @ [0, 0, -3.71] + m.A @ F).max() < 1e-9)
    ((15, 18), (15, 6), True)
    >>> stance_matrices(mer, q, qp, contacts=[0, 1, 4, 5]).n_contacts
    4
    """
    system = rover.system
    n_u = system.n_u
    qp = np.zeros(system.n_p) if qp is None else np.asarray(qp, dtype=float)
    wheels = list(range(len(rover.wheel_point))) if contacts is None else [int(i) for i in contacts]
    if not wheels or any(not 0 <= i < len(rover.wheel_point) for i in wheels) or len(set(wheels)) != len(wheels):
        raise ValueError(f"contacts must be distinct wheel indices in 0..{len(rover.wheel_point) - 1}, "
                         f"got {contacts!r}")
    u0 = np.zeros(n_u)
    zeros = np.zeros(system.n_p)
    G = np.column_stack([system.with_gravity(e).forcing(q, u0, qp, zeros, zeros) for e in np.eye(3)])
    free = system.with_gravity((0.0, 0.0, 0.0))
    A = np.zeros((n_u, 3 * len(wheels)))
    rim = np.array([0.0, 0.0, -rover.radius])  # lowest rim point relative to the wheel centre (table z)
    for c, i in enumerate(wheels):
        p = rover.wheel_point[i]
        for k, e in enumerate(np.eye(3)):
            F = np.zeros((system.n_points, 3))
            T = np.zeros((system.n_points, 3))
            F[p] = e
            # a force e at the rim point = the force at the centre c plus the moment (p - c) x e
            T[p] = np.cross(rim, e)
            A[:, 3 * c + k] = free.forcing(q, u0, qp, zeros, zeros, point_force=F, point_torque=T)
    B = np.column_stack([free.generalized_joint_forces({j: 1.0}) for j in rover.spin_joint])
    return StanceMatrices(G, A, B)


def _check(mu, tau_max, n_facets):
    if not (math.isfinite(mu) and mu > 0.0):
        raise ValueError(f"friction coefficient mu must be finite and > 0, got {mu!r}")
    if not (tau_max > 0.0):  # inf allowed: no brake limit
        raise ValueError(f"brake torque limit tau_max must be > 0 N m (inf for none), got {tau_max!r}")
    if int(n_facets) != n_facets or n_facets < 3:
        raise ValueError(f"n_facets must be an integer >= 3, got {n_facets!r}")


def _solve(matrices: StanceMatrices, gravity, mu: float, tau_max: float, n_facets: int, least: bool):
    """The LP in x = [F (3 n_c), tau (n_b)] (feasibility) or x = [F, tau, s (n_c)] minimising sum s (``least``).

    Returns x, or None when infeasible. HiGHS's dual simplex is tried first, its interior-point method if the
    simplex ends undecided (it may, right at the boundary of the feasible angles).
    """
    from scipy.optimize import linprog

    n_c, n_b = matrices.n_contacts, matrices.B.shape[1]
    n_s = n_c if least else 0
    n_x = 3 * n_c + n_b + n_s
    phi = 2.0 * math.pi * np.arange(int(n_facets)) / int(n_facets)
    rows = []
    for i in range(n_c):
        block = np.zeros((phi.size, n_x))
        block[:, 3 * i], block[:, 3 * i + 1] = np.cos(phi), np.sin(phi)
        if least:
            # circumscribed friction pyramid through its norm s_i: d_k . T_i <= s_i <= mu N_i
            block[:, 3 * n_c + n_b + i] = -1.0
            cap = np.zeros(n_x)
            cap[3 * n_c + n_b + i], cap[3 * i + 2] = 1.0, -mu
            rows += [block, cap[None]]
        else:
            # circumscribed friction pyramid: d_k . T_i - mu N_i <= 0
            block[:, 3 * i + 2] = -mu
            rows.append(block)
    A_ub = np.vstack(rows)
    # equilibrium at rest: A F + B tau = -G g (each row scaled to unit norm: forces and moments mix)
    A_eq = np.hstack([matrices.A, matrices.B, np.zeros((matrices.A.shape[0], n_s))])
    b_eq = -matrices.G @ np.asarray(gravity, dtype=float)
    scale = np.linalg.norm(A_eq, axis=1)
    scale[scale == 0.0] = 1.0
    limit = None if math.isinf(tau_max) else tau_max
    bounds = ([(None, None), (None, None), (0.0, None)] * n_c + [(-limit if limit else None, limit)] * n_b
              + [(0.0, None)] * n_s)
    cost = np.concatenate([np.zeros(3 * n_c + n_b), np.ones(n_s)])
    for method in ("highs-ds", "highs-ipm"):
        res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(A_ub.shape[0]), A_eq=A_eq / scale[:, None],
                      b_eq=b_eq / scale, bounds=bounds, method=method)
        if res.status == 2:
            return None
        if res.status == 0:
            return res.x
    raise RuntimeError(f"stance feasibility problem not solved: {res.message}")


def admissible_forces(matrices: StanceMatrices, gravity, mu: float, tau_max: float,
                      n_facets: int = N_FACETS) -> AdmissibleForces | None:
    r"""Admissible contact forces and brake torques holding the rover under ``gravity`` (None if there are none).

    Solves the feasibility problem of the module docstring with :func:`scipy.optimize.linprog` (HiGHS) and
    returns a set with the least total tangential force in the pyramid norm s_i of T_i (so no large
    self-equilibrated friction forces). While the stance is statically indeterminate the set is not unique, and
    it is not the distribution a compliant rover takes; at the friction stance angle it is nearly determinate.

    .. math:: \min \sum_i s_i \quad\text{s.t.}\quad A F + B \tau = -G \mathbf g, \quad N_i \ge 0, \quad
              \hat d_k \cdot T_i \le s_i \le \mu N_i, \quad |\tau_i| \le \tau_{max}

    Examples
    --------
    The two-point box of :class:`StanceMatrices` on a 30 deg slope needs friction tan 30 deg = 0.577; with
    enough of it the two points share the weight and the downhill pull m g sin 30 deg:

    >>> m = StanceMatrices(G=[[1.0, 0, 0], [0, 0, 1.0], [0, 0, 0]],
    ...                    A=[[1, 0, 0, 1, 0, 0], [0, 0, 1, 0, 0, 1], [0, 0, 1.0, 0, 0, -1.0]], B=np.zeros((3, 2)))
    >>> g = 9.81 * np.array([-math.sin(math.radians(30)), 0.0, -math.cos(math.radians(30))])
    >>> admissible_forces(m, g, 0.5, math.inf) is None
    True
    >>> f = admissible_forces(m, g, 0.6, math.inf).forces
    >>> round(float(f[:, 0].sum()), 6), round(float(f[:, 2].sum()), 6), round(float(np.abs(f[:, 1]).max()), 6)
    (4.905, 8.495709, 0.0)
    """
    _check(mu, tau_max, n_facets)
    x = _solve(matrices, gravity, mu, tau_max, n_facets, least=True)
    if x is None:
        return None
    n_c, n_b = matrices.n_contacts, matrices.B.shape[1]
    return AdmissibleForces(x[:3 * n_c].reshape(n_c, 3), x[3 * n_c:3 * n_c + n_b])


def _gravity(g, angle, downhill):
    # table tilted by alpha towards e_down: g = g (sin(alpha) e_down - cos(alpha) z)
    return g * np.array([math.sin(angle) * downhill[0], math.sin(angle) * downhill[1], -math.cos(angle)])


def friction_stance_angle(matrices: StanceMatrices, g: float, downhill, mu: float, tau_max: float,
                          n_facets: int = N_FACETS, start: float = 0.0) -> float:
    r"""Friction stance angle alpha_f [rad]: the largest table angle at which admissible forces exist.

    The table tilts towards the unit vector ``downhill`` (x, y) of the table plane. A scan in 1 deg steps from
    ``start`` [rad] (a pose with a wheel lifted may be in equilibrium only on the slope it settled on) brackets
    the first infeasible angle, and bisection refines it to 1e-5 rad; if the rover is not held at ``start`` but
    is on the level table, the bisection runs between the two. Returns pi/2 if the rover is held at every angle
    up to 90 deg; raises ValueError if it is held neither at ``start`` nor on the level.

    Examples
    --------
    The two-point box with its centre of mass at height h = 0.5 above points 1 m either side slides at
    atan(mu) when mu < L / h = 2 and tips at atan(L / h) = 63.4 deg otherwise:

    >>> h = 0.5
    >>> m = StanceMatrices(G=[[1.0, 0, 0], [0, 0, 1.0], [0, 0, 0]],
    ...                    A=[[1, 0, 0, 1, 0, 0], [0, 0, 1, 0, 0, 1], [-h, 0, 1.0, -h, 0, -1.0]], B=np.zeros((3, 2)))
    >>> round(math.degrees(friction_stance_angle(m, 9.81, (-1.0, 0.0), 0.8, math.inf)), 3)
    38.66
    >>> round(math.degrees(friction_stance_angle(m, 9.81, (-1.0, 0.0), 5.0, math.inf)), 3)
    63.435
    """
    if not (math.isfinite(g) and g > 0.0):
        raise ValueError(f"gravity g must be finite and > 0 m/s^2, got {g!r}")
    d = np.asarray(downhill, dtype=float)[:2]
    if not (np.all(np.isfinite(d)) and np.linalg.norm(d) > 0.0):
        raise ValueError(f"downhill must be a finite non-zero (x, y) vector, got {downhill!r}")
    d = d / np.linalg.norm(d)
    _check(mu, tau_max, n_facets)
    if not (math.isfinite(start) and 0.0 <= start < 0.5 * math.pi):
        raise ValueError(f"start angle must be in [0, pi/2) rad, got {start!r}")

    def held(angle):
        return _solve(matrices, _gravity(g, angle, d), mu, tau_max, n_facets, least=False) is not None

    if held(start):
        lo = start
        while lo + SCAN_STEP < 0.5 * math.pi and held(lo + SCAN_STEP):
            lo += SCAN_STEP
        hi = min(lo + SCAN_STEP, 0.5 * math.pi)
        if hi >= 0.5 * math.pi and held(hi):
            return 0.5 * math.pi
    elif start > 0.0 and held(0.0):  # the bound lies below the start angle
        lo, hi = 0.0, start
    else:
        raise ValueError(f"the rover is not held at rest at the start angle {math.degrees(start):.2f} deg "
                         "(nor on the level table): no admissible contact forces")
    while hi - lo > ANGLE_TOLERANCE:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if held(mid) else (lo, mid)
    return lo
