r"""Side force of a rigid wheel on soft soil at a slip angle: lateral shear plus side-wall bulldozing.

After Ishigami et al. (2007), with the shear of :mod:`terra.combined_shear`. A wheel whose centre moves at the
slip angle β to its heading shears the soil under the rim sideways and pushes soil with its side wall:

.. math::

    j_y(\theta) &= -r\,\frac{v_y}{r\omega}\,(\theta_1 - \theta)
        \qquad \left(\frac{v_y}{r\omega} = \frac{v_x}{r\omega}\tan\beta;\ \frac{v_x}{r\omega} = 1 - i
        \text{ driving}, \tfrac{1}{1+i} \text{ skidding}\right) \\
    \boldsymbol\tau &= \left(c + \sigma\tan\phi\right)\left(1 - e^{-|\mathbf j|/K}\right)\mathbf j/|\mathbf j|,
        \qquad \mathbf j = (j_x, j_y) \\
    R_b(h) &= D_1\left(c\,h + \tfrac12 D_2\,\gamma\,h^2\right), \quad
    D_1 = \cot X_c + \tan(X_c + \phi), \quad D_2 = \cot X_c + \frac{\cot^2 X_c}{\cot\phi}, \quad
    X_c = \frac{\pi}{4} - \frac{\phi}{2} \\
    F_y &= r b \int_{-\theta_2}^{\theta_1} \tau_y\,d\theta
        - \sin\beta \int_{-\theta_2}^{\theta_1} R_b(h(\theta))\,\bigl(r - h(\theta)\cos\theta\bigr)\,d\theta

with the local sinkage :math:`h(\theta) = r(\cos\theta - \cos\theta_1)` and σ(θ) the Wong–Reece normal stress of
:mod:`terra.stress_distribution`. The side force opposes the lateral velocity, so it is odd in β and zero at
β = 0.

Ishigami et al. let the lateral shear saturate on its own, :math:`\tau_y = (c + \sigma\tan\phi)(1 - e^{-|j_y|
/K_y})`, beside the longitudinal one; together they exceed the Mohr–Coulomb limit (a locked wheel at 45° got
1.4 times its shear capacity, and at 1° half its traction sideways). Here both are components of one stress
along one displacement vector (isotropic shear; an anisotropic K_y ≠ K scales the lateral displacement),
the lateral displacement is built from the lateral slip velocity v_y / (r ω), and side-wall bulldozing stays a
separate term.

Deviation from Ishigami et al.: their bulldozing term acts in full whenever β != 0; here it is scaled by
sin β, the share of the wheel's velocity that sweeps the side wall, so that the force is continuous at
β = 0 (a regularisation needed by an integrator) and equals theirs at β = 90 deg.

Symbol table
------------
=========  ================  ==========================================================  =========
symbol     Python            meaning                                                     unit
=========  ================  ==========================================================  =========
beta       ``slip_angle``    slip angle, atan(v_y / v_x), positive when moving to the left rad
j_y        ``j_y``           lateral shear displacement                                  m
K_y        ``K_y``           lateral shear deformation modulus                           m
tau_y      ``tau_y``         lateral shear stress                                        Pa
R_b        ``R_b``           bulldozing resistance per unit length of side wall          N/m
gamma      ``unit_weight``   soil unit weight rho g                                      N/m^3
X_c        ``X_c``           angle of the soil failure wedge                             rad
h          ``h``             local sinkage of the rim                                    m
F_y        ``lateral_force`` side force on the wheel, in the contact frame's y axis     N
=========  ================  ==========================================================  =========

References
----------
.. [1] G. Ishigami, A. Miwa, K. Nagatani, K. Yoshida, "Terramechanics-based model for steering maneuver of
       planetary exploration rovers on loose soil", Journal of Field Robotics 24(3), 233–250, 2007.
.. [2] M. G. Bekker, *Introduction to Terrain-Vehicle Systems*, University of Michigan Press, 1969
       (bulldozing resistance coefficients D_1, D_2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from terra._checks import check_range, check_scalar
from terra.contact import _integrate, _slip_kinematics, bekker_law
from terra.quadrature import contact_rule
from terra.stress_distribution import max_stress_angle


@dataclass(frozen=True)
class LateralSoil:
    """Soil parameters used only by the side force.

    Parameters
    ----------
    K_y : float
        Lateral shear deformation modulus, m, > 0 (Ishigami et al. use a value close to the longitudinal K;
        K_y = K gives isotropic shear).
    unit_weight : float
        gamma = rho g of the soil, N/m^3, >= 0 (e.g. 1600 kg/m^3 * 3.71 m/s^2 on Mars).

    Examples
    --------
    >>> LateralSoil(K_y=0.01, unit_weight=1600 * 9.81).unit_weight
    15696.0
    """

    K_y: float
    unit_weight: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "K_y", check_scalar("lateral shear modulus K_y", self.K_y, 0.0, lo_open=True,
                                                     unit="m"))
        object.__setattr__(self, "unit_weight", check_scalar("soil unit weight gamma", self.unit_weight, 0.0,
                                                             unit="N/m^3"))


@dataclass(frozen=True)
class LateralForce:
    """Side force parts (floats or arrays of the broadcast input shape), N, along the contact frame's y axis.

    Attributes
    ----------
    shear : float or ndarray
        Lateral shear under the rim, r b int tau_y dtheta, with the sign of the side force.
    bulldozing : float or ndarray
        Side-wall bulldozing, sin beta int R_b (r - h cos theta) dtheta, same sign.
    lateral_force : float or ndarray
        F_y = shear + bulldozing.

    Examples
    --------
    >>> import terra
    >>> f = lateral_force(terra.wheels.MER, terra.soils.get("dry_sand"), LateralSoil(0.01, 1600 * 3.71), 0.4, 0.2,
    ...                   math.radians(5))
    >>> f.lateral_force == f.shear + f.bulldozing, f.shear < 0, f.bulldozing < 0   # moving left: pushed right
    (True, True, True)
    """

    shear: object
    bulldozing: object
    lateral_force: object


def bulldozing_coefficients(phi: float) -> tuple[float, float]:
    r"""Bekker's D_1, D_2 for a soil failure wedge at :math:`X_c = \pi/4 - \phi/2` (phi > 0).

    Parameters
    ----------
    phi : float or ndarray
        Internal friction angle, rad, > 0 (an array: one wedge per element).

    Returns
    -------
    (float, float) or (ndarray, ndarray)
        D_1 and D_2 (dimensionless).

    Examples
    --------
    >>> D_1, D_2 = bulldozing_coefficients(math.radians(30))
    >>> round(D_1, 4), round(D_2, 4)
    (3.4641, 3.4641)
    """
    X_c = math.pi / 4 - phi / 2
    # Bekker / Ishigami bulldozing coefficients: D_1 = cot X_c + tan(X_c + phi), D_2 = cot X_c + cot^2 X_c / cot phi
    D_1 = 1.0 / np.tan(X_c) + np.tan(X_c + phi)
    D_2 = 1.0 / np.tan(X_c) + np.tan(phi) / np.tan(X_c) ** 2
    return (float(D_1), float(D_2)) if np.ndim(D_1) == 0 else (D_1, D_2)


def side_wall_bulldozing(wheel, soil, lateral: LateralSoil, entry_angle, lateral_share, *, exit_angle=0.0):
    r"""Side-wall bulldozing force :math:`-s_\beta \int R_b(h)(r - h\cos\theta)\,d\theta` (Ishigami et al. 2007,
    Bekker's R_b), with the lateral share of the travel :math:`s_\beta = \sin\beta = v_y/|v|`; broadcasts.

    Parameters
    ----------
    wheel, soil : terra.Wheel, terra.Soil
    lateral : LateralSoil
    entry_angle : float or ndarray
        theta_1, rad, in [0, pi/2].
    lateral_share : float or ndarray
        sin beta in [-1, 1] (v_y / |v|; positive when moving to the left).
    exit_angle : float or ndarray
        theta_2, rad, in [0, pi/2).

    Returns
    -------
    float or ndarray
        N, along the axle (opposes the side slip).

    Examples
    --------
    >>> import terra
    >>> f = side_wall_bulldozing(terra.wheels.MER, terra.soils.get("dry_sand"), LateralSoil(0.01, 6000.0), 0.4,
    ...                          np.array([0.5, -0.5]))
    >>> bool(f[0] < 0 and f[0] == -f[1])
    True
    """
    theta_1 = check_range("entry angle theta_1", entry_angle, 0.0, np.pi / 2, unit="rad")
    share = check_range("lateral share sin(beta)", lateral_share, -1.0, 1.0)
    theta_2 = check_range("exit angle theta_2", exit_angle, 0.0, np.pi / 2, hi_open=True, unit="rad")
    theta_1, share, theta_2 = (a[..., None] for a in np.broadcast_arrays(theta_1, share, theta_2))
    r = wheel.radius
    # the side wall is below the surface on [-min(theta_2, theta_1), theta_1] (h = 0 beyond: a kink); there the
    # integrand is smooth, and the contact rule without breaks (theta_m at zero slip) integrates it exactly
    none = np.zeros(theta_1.shape[:-1] + (0,))
    theta, w = contact_rule(theta_1, max_stress_angle(theta_1, 0.0, soil.a_0, soil.a_1),
                            np.minimum(theta_2, theta_1), none, none)
    # local sinkage of the rim h = r (cos theta - cos theta_1), no soil above the surface
    h = np.maximum(r * (np.cos(theta) - np.cos(theta_1)), 0.0)
    # (phi may be per row, (k, 1): the validation loop's per-row soils)
    D_1, D_2 = bulldozing_coefficients(np.maximum(soil.phi, 1e-9))
    # Bekker bulldozing resistance on the side wall: R_b = D_1 (c h + D_2 gamma h^2 / 2)
    R_b = D_1 * (soil.c * h + 0.5 * D_2 * lateral.unit_weight * h**2)
    # swept by the lateral share of the travel, opposing it
    force = -share[..., 0] * np.sum(w * R_b * (r - h * np.cos(theta)), axis=-1)
    return float(force) if np.ndim(force) == 0 else force


def lateral_force(wheel, soil, lateral: LateralSoil, entry_angle, slip, slip_angle, *, exit_angle=0.0,
                  pressure=None) -> LateralForce:
    """Side force at a slip angle (Ishigami et al. 2007 with the combined shear, see module docstring);
    broadcasts.

    Parameters
    ----------
    wheel : terra.Wheel
    soil : terra.Soil
    lateral : LateralSoil
    entry_angle : float or ndarray
        theta_1, rad, in [0, pi/2].
    slip : float or ndarray
        Signed longitudinal slip in [-1, 1].
    slip_angle : float or ndarray
        beta, rad, in (-pi/2, pi/2).
    exit_angle : float or ndarray
        theta_2, rad, in [0, pi/2).
    pressure : callable, optional
        Pressure–sinkage law p(z) (default Bekker's Eq. 1), as in :func:`terra.contact_forces`.

    Returns
    -------
    LateralForce

    Examples
    --------
    >>> import terra
    >>> w, s, lat = terra.wheels.MER, terra.soils.get("dry_sand"), LateralSoil(0.01, 1600 * 9.81)
    >>> f = lateral_force(w, s, lat, 0.4, 0.2, np.radians([-10.0, 0.0, 10.0]))
    >>> bool(f.lateral_force[0] == -f.lateral_force[2] and f.lateral_force[1] == 0 and f.lateral_force[2] < 0)
    True
    """
    theta_1 = check_range("entry angle theta_1", entry_angle, 0.0, np.pi / 2, unit="rad")
    i = check_range("slip", slip, -1.0, 1.0)
    beta = check_range("slip angle beta", slip_angle, -np.pi / 2, np.pi / 2, lo_open=True, hi_open=True, unit="rad")
    theta_2 = check_range("exit angle theta_2", exit_angle, 0.0, np.pi / 2, hi_open=True, unit="rad")
    theta_1, i, beta, theta_2 = np.broadcast_arrays(theta_1, i, beta, theta_2)
    law = bekker_law(wheel, soil, i) if pressure is None else pressure
    # the lateral shear of the combined stress (terra.contact, terra.combined_shear)
    shear = _integrate(wheel, soil, theta_1, i, theta_2, law, kinematics=_slip_kinematics(i, beta),
                       lateral_modulus=lateral.K_y)[5]
    bulldozing = side_wall_bulldozing(wheel, soil, lateral, theta_1, np.sin(beta), exit_angle=theta_2)
    out = (lambda a: float(a) if np.ndim(a) == 0 else a)
    return LateralForce(shear=out(shear), bulldozing=out(bulldozing), lateral_force=out(shear + bulldozing))
