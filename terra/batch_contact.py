r"""Eqs. (14)–(17) and the side force for k wheels in one pass: the hot path of a rover's right-hand side.

The same quadrature as :func:`terra.contact_forces` (region-wise Gauss–Legendre, cube substitution at the power-law
ends, four pieces where a skidding wheel's shear reverses) and :func:`terra.lateral.lateral_force` (two regions of
16 nodes), fused so that the pressure–sinkage law is called **once** for every node of both rules and for the
bottom of the rim, with the soil constants precomputed (:class:`SoilConstants`) and no input re-validation (the
callers validate at construction; :mod:`terra.interface` checks the shapes). The sums are those of the module
docstrings of :mod:`terra.contact` and :mod:`terra.lateral`; ``tests/terra/test_interface.py`` compares them to
those public functions to 1e-12.

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python              meaning                                          unit
=========  ==================  ===============================================  ======
theta_1    ``theta_1``         entry angle                                      rad
theta_2    ``theta_2``         exit angle (magnitude)                           rad
theta_m    ``theta_m``         angle of maximum stress                          rad
i          ``slip``            signed slip                                      --
beta       ``beta``            slip angle                                       rad
sigma      ``sigma``           Wong–Reece normal stress                         Pa
j, j_y     ``j``, ``j_y``      longitudinal, lateral shear displacement         m
tau        ``tau``, ``tau_y``  Janosi–Hanamoto shear stress                     Pa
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

import numpy as np

from terra import contact as _contact
from terra import lateral as _lateral
from terra.shear_displacement import shear_reversal_angle
from terra.stress_distribution import equivalent_front_angle

_add = np.add.reduce          # ndarray.sum without the Python wrapper (hot path)

_NC, _NP, _NL = _contact.N_NODES, _contact.N_PLAIN, _lateral.N_NODES
# cube-substituted nodes of both rules, front region: contact (24) then lateral (16)
_U3_ALL = np.concatenate([_contact._U3, _lateral._U3])
_DW_ALL = np.concatenate([_contact._DW, _lateral._DW])
_U3L = _lateral._U3


@dataclass(frozen=True)
class SoilConstants:
    """Constants of one soil (floats) or of k soils (arrays of shape (k, 1)) for :func:`soft_soil_forces`.

    ``bekker`` is k_c/b + k_phi (Eq. 1 for the wheel width b), ``tan_phi`` = tan(phi), ``D_1``, ``D_2`` the
    bulldozing coefficients of :func:`terra.lateral.bulldozing_coefficients`.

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

    @classmethod
    def of(cls, soil, wheel) -> "SoilConstants":
        """The constants of ``soil`` under ``wheel``."""
        D_1, D_2 = _lateral.bulldozing_coefficients(max(soil.phi, 1e-9))
        return cls(soil.k_c / wheel.width + soil.k_phi, soil.n, soil.c, math.tan(soil.phi), soil.K, soil.a_0,
                   soil.a_1, D_1, D_2)

    @classmethod
    def stack(cls, items) -> "SoilConstants":
        """Per-wheel constants (arrays of shape (k, 1)) from a list of k SoilConstants."""
        names = cls.__dataclass_fields__
        return cls(**{f: np.array([getattr(s, f) for s in items], dtype=float)[:, None] for f in names})


def _expand(n_s: int, twice: bool, lateral: bool, _cache={}) -> np.ndarray:
    """Column index that spreads p at the stress angles onto all nodes: [contact (twice?), lateral front x 2]."""
    key = (n_s, twice, lateral)
    if key not in _cache:
        contact = list(range(n_s)) * (2 if twice else 1)
        side = list(range(n_s, n_s + _NL)) * 2 if lateral else []
        _cache[key] = np.array(contact + side, dtype=np.intp)
    return _cache[key]


def _may_reverse(t1, i, t2, ratio) -> bool:
    """False when no wheel's shear displacement changes sign on its arc: the pre-checks of
    :func:`terra.shear_displacement.shear_reversal_angle`, same formulas, without its root search."""
    if not (i < 0).any():          # only skidding (k = v/(r omega) > 1) can reverse the shear
        return False
    k = ratio
    finite = np.isfinite(k)
    candidate = finite & (k > 1.0) & (k * np.cos(t1) < 1.0)
    if not candidate.any():
        return False
    # g(theta) = (theta_1 - theta) - k (sin theta_1 - sin theta) rises from -theta_2 to arccos(1/k)
    k_f = np.where(finite, k, 0.0)
    theta_star = np.minimum(np.where(candidate, np.arccos(np.clip(1.0 / np.where(candidate, k, 2.0), -1, 1)), t1),
                            t1)
    g_lo = (t1 + t2) - k_f * (np.sin(t1) - np.sin(-t2))
    g_hi = (t1 - theta_star) - k_f * (np.sin(t1) - np.sin(theta_star))
    return bool((candidate & (g_lo < 0) & (g_hi > 0)).any())


def _arc(t1, i, t2, theta_m, span_f, ratio, lateral: bool):
    """Nodes theta, weights w and the stress angles of both rules (contact as :func:`terra.contact._nodes`, then
    the lateral rule of :func:`terra.lateral.lateral_force`); returns (theta, w, angles, n_c, index) with
    p(z(angles))[:, index] the stress at every node and n_c the number of contact nodes."""
    all_in = bool((t1 > 0).all())
    # the rear arc exists only behind a wheel that has sunk in (theta_1 > 0)
    rear = 1.0 if all_in else np.where(t1 > 0, 1.0, 0.0)
    has = False
    if _may_reverse(t1, i, t2, ratio):
        # split where a skidding wheel's shear reverses (tau has a kink in its 2nd derivative there)
        theta_0, has = shear_reversal_angle(t1, i, t2)
    span_r = theta_m + t2
    if has is False or not has.any():
        # two pieces per rule, both clustered at their power-law ends; the rear node u carries the stress of the
        # front node u (Wong-Reece theta* maps one onto the other)
        u3, dw = (_U3_ALL, _DW_ALL) if lateral else (_contact._U3, _contact._DW)
        front, rear_th = t1 - span_f * u3, -t2 + span_r * u3
        w_f, w_r = dw * span_f, (dw * span_r if all_in else rear * dw * span_r)
        if lateral:
            theta = np.concatenate([front[:, :_NC], rear_th[:, :_NC], front[:, _NC:], rear_th[:, _NC:]], axis=1)
            w = np.concatenate([w_f[:, :_NC], w_r[:, :_NC], w_f[:, _NC:], w_r[:, _NC:]], axis=1)
        else:
            theta, w = np.concatenate([front, rear_th], axis=1), np.concatenate([w_f, w_r], axis=1)
        return theta, w, front, 2 * _NC, _expand(_NC, True, lateral)
    theta_0f = np.where(has & (theta_0 > theta_m), theta_0, theta_m)
    theta_0r = np.where(has & (theta_0 < theta_m), theta_0, theta_m)
    parts = [t1 - (t1 - theta_0f) * _contact._U3, theta_m + (theta_0f - theta_m) * _contact._V,
             -t2 + (theta_0r + t2) * _contact._U3, theta_0r + (theta_m - theta_0r) * _contact._V]
    weights = [_contact._DW * (t1 - theta_0f), _contact._WV * (theta_0f - theta_m),
               rear * _contact._DW * (theta_0r + t2), rear * _contact._WV * (theta_m - theta_0r)]
    n_front = _NC + _NP
    # Wong-Reece rear region: sigma_2 = p(z(theta*))
    theta_star = equivalent_front_angle(np.concatenate(parts[2:], axis=1), t1, theta_m, t2)
    angles = [parts[0], parts[1], theta_star]
    if lateral:
        lat_front = t1 - span_f * _U3L
        parts += [lat_front, -t2 + span_r * _U3L]
        weights += [_lateral._DW * span_f, rear * _lateral._DW * span_r]
        angles.append(lat_front)
    return (np.concatenate(parts, axis=1), np.concatenate(weights, axis=1), np.concatenate(angles, axis=1),
            2 * n_front, _expand(2 * n_front, False, lateral))


def soft_soil_forces(wheel, sc: SoilConstants, theta_1, slip, beta, theta_2: float, pressure, lateral, z):
    r"""Eqs. (14)–(17) and the side force for k wheels, the pressure law evaluated once for all nodes.

    Parameters
    ----------
    wheel : terra.Wheel
    sc : SoilConstants
        One soil (floats) or one per wheel (arrays (k, 1)).
    theta_1, slip, beta : ndarray, shape (k,)
        Entry angle in [0, pi/2], slip in [-1, 1], slip angle in (-pi/2, pi/2) (not checked again).
    theta_2 : float
        Exit angle, rad.
    pressure : callable
        p(z) on arrays of shape (k, m) (per-wheel parameters as (k, 1) arrays), Pa.
    lateral : terra.lateral.LateralSoil or None
        None: no side force (F_y = 0).
    z : ndarray, shape (k,)
        Sinkage at the bottom of the rim, m (``p_bottom`` = p(z)).

    Returns
    -------
    tuple of ndarray, shape (k,)
        (F_z, F_d, M, R, F_y, p_bottom): normal force, drawbar pull, torque (Eqs. 15, 16, 17), compaction
        resistance (Eq. 2), side force, pressure at the bottom.

    Examples
    --------
    >>> import terra
    >>> w, s = terra.wheels.MER, terra.soils.get("dry_sand")
    >>> law = terra.contact.bekker_law(w, s)
    >>> t1, i = np.array([0.3, 0.4]), np.array([0.2, -0.3])
    >>> F_z, F_d, M, R, F_y, p = soft_soil_forces(w, SoilConstants.of(s, w), t1, i, np.zeros(2), 0.0, law,
    ...                                           None, 0.13 * (1 - np.cos(t1)))
    >>> ref = terra.contact_forces(w, s, t1, i)
    >>> bool(np.allclose(F_z, ref.normal_force, rtol=1e-12) and np.allclose(M, ref.torque, rtol=1e-12))
    True
    """
    r, r_s, b = wheel.radius, wheel.shear_radius, wheel.width
    t1, i, t2 = theta_1[:, None], slip[:, None], theta_2
    driving = bool((i >= 0).all())
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # Eq. (6): v_w/(r theta_w') = 1 - i (driving); skidding: 1/(1 + i) (inf for a locked wheel)
        ratio = 1.0 - i if driving else np.where(i >= 0, 1.0 - i, 1.0 / (1.0 + np.where(i >= 0, 0.0, i)))
    # Wong-Reece maximum-stress angle: theta_m = (a_0 + a_1 i) theta_1
    theta_m = (sc.a_0 + sc.a_1 * i) * t1
    span_f = t1 - theta_m
    theta, w_all, angles, n_c, index = _arc(t1, i, t2, theta_m, span_f, ratio, lateral is not None)
    # geometry of Fig. 1: z(theta) = r (cos theta - cos theta_1), as a product of sines; bottom z appended
    z_nodes = 2.0 * r * np.sin(0.5 * (t1 + angles)) * np.sin(0.5 * (t1 - angles))
    # Wong-Reece: sigma(theta) = p(z(theta)) for every node of both rules and the bottom of the rim
    p_all = pressure(np.concatenate([np.maximum(z_nodes, 0.0), z[:, None]], axis=1))
    sigma = p_all[:, index]
    cos, sin = np.cos(theta), np.sin(theta)
    arc = t1 - theta
    # Janosi-Hanamoto limit c + sigma tan phi, shared by the longitudinal and the lateral shear
    tau_max = sc.c + sigma * sc.tan_phi
    arc_c, chord, w = arc[:, :n_c], np.sin(t1) - sin[:, :n_c], w_all[:, :n_c]
    # Eq. (12): j = r_s [(theta_1 - theta) - (v/(r omega))(sin theta_1 - sin theta)]
    if driving:
        j = r_s * (arc_c - ratio * chord)
    else:
        with np.errstate(invalid="ignore"):
            j = r_s * (arc_c - np.where(chord == 0.0, 0.0, ratio * chord))
    # Eq. (13), Janosi-Hanamoto: tau = (c + sigma tan phi)(1 - exp(-|j|/K)), odd in j
    tau = np.sign(j) * tau_max[:, :n_c] * (-np.expm1(-np.abs(j) / sc.K))
    # weighted sums of sigma and tau against cos and sin: one batched product, (k, 2, n) @ (k, n, 2)
    sums = (np.concatenate([(w * sigma[:, :n_c])[:, None], (w * tau)[:, None]], axis=1)
            @ np.concatenate([cos[:, :n_c, None], sin[:, :n_c, None]], axis=2))
    # Eq. (15): F_z = r b int sigma cos + r_s b int tau sin
    F_z = r * b * sums[:, 0, 0] + r_s * b * sums[:, 1, 1]
    # Eq. (14): F = r_s b int tau cos;  Eq. (2): R = r b int sigma sin;  Eq. (16): F_d = F - R
    F = r_s * b * sums[:, 1, 0]
    R = r * b * sums[:, 0, 1]
    # Eq. (17): M = r_s^2 b int tau
    M = r_s**2 * b * _add(w * tau, axis=1)
    p_bottom = p_all[:, -1]
    if lateral is None:
        return F_z, F - R, M, R, np.zeros_like(F_z), p_bottom
    F_y = _side_force(r, r_s, b, sc, lateral, t1, ratio, beta, driving, w_all[:, n_c:], arc[:, n_c:],
                      cos[:, n_c:], tau_max[:, n_c:])
    return F_z, F - R, M, R, F_y, p_bottom


def _side_force(r, r_s, b, sc, lateral, t1, ratio, beta, driving, w, arc, cos, tau_max):
    """Ishigami's side force (see :mod:`terra.lateral`) on its 16 + 16 nodes (w, arc, cos, tau_max there)."""
    # Ishigami lateral shear displacement: j_y = r (v/(r omega)) (theta_1 - theta) tan(beta), v/(r omega) capped
    # at LATERAL_RATIO_CAP (terra.lateral: a locked wheel's infinite ratio would make F_y jump at beta = 0)
    j_y = r_s * np.minimum(ratio, _lateral.LATERAL_RATIO_CAP) * arc * np.tan(np.abs(beta))[:, None]
    # Janosi-Hanamoto in the lateral direction: tau_y = (c + sigma tan phi)(1 - exp(-|j_y| / K_y))
    tau_y = tau_max * -np.expm1(-j_y / lateral.K_y)
    shear = r_s * b * _add(w * tau_y, axis=1)
    # local sinkage of the rim h = r (cos theta - cos theta_1), no soil above the surface
    h = np.maximum(r * (cos - np.cos(t1)), 0.0)
    # Bekker bulldozing resistance on the side wall: R_b = D_1 (c h + D_2 gamma h^2 / 2)
    R_b = sc.D_1 * (sc.c * h + 0.5 * sc.D_2 * lateral.unit_weight * h**2)
    bulldozing = np.abs(np.sin(beta)) * _add(w * R_b * (r - h * cos), axis=1)
    # the side force opposes the lateral velocity
    return -np.sign(beta) * (shear + bulldozing)
