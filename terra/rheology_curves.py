r"""Loading curves of the rheological soil at a prescribed sinkage rate: Eq. (22) of the ASTRA 2006 paper, its
quasi-static limit and its steady-rolling part.

The element of :mod:`terra.rheology` (Eqs. 18–21, with Eqs. 23–24: z_el = z) driven at a sinkage rate given in
advance rather than by a wheel's dynamics:

* the closed form Eq. (22) (errata form): p_dyn at constant sinkage velocity from virgin soil at p_dyn = 0;
* the quasi-static curve p_qs(z), the steady state of Eq. (21) at vanishing rate, straight with slope
  c_f mu_v / (c_f + mu_v) and a threshold sinkage z_0 = -mu_p / mu_v where a convex fit (mu_p < 0) starts to
  carry (:func:`quasi_static_law` carries that kink for the contact quadrature; :func:`quasi_static_curve` is the
  same curve as a function of z alone, for the rover's contact);
* the steady part of Eq. (22), linear in the rate, at the rate z' = v tan(theta) the front of a wheel rolling at
  speed v imposes: the pressure law of a rolling wheel on the rheological soil.

Symbol table
------------
==========  ==============  ==============================================================  =========
symbol      Python          meaning                                                         unit
==========  ==============  ==============================================================  =========
z           ``z``           sinkage                                                         m
z'          ``z_dot``       sinkage rate (velocity), > 0 when sinking                       m/s
p_dyn       ``p_dyn``       dynamic soil pressure (closed form Eq. 22)                      Pa
p_qs        ``p_qs``        quasi-static pressure                                           Pa
p           ``p``           pressure of steadily loaded soil                                Pa
z_0         ``z_0``         threshold sinkage -mu_p / mu_v (0 if mu_p >= 0)                 m
c_f         ``c_f``         stiffness of the elastic part                                   Pa/m
eta         ``eta``         Newtonian viscosity of the elastic part                         Pa s/m
mu_v        ``mu_v``        compression constant of the plastic part                        Pa/m
mu_p        ``mu_p``        yield constant of the plastic part                              Pa
theta_1     ``theta_1``     entry angle of the wheel                                        rad
theta       (inline)        rim angle where the local sinkage is z                          rad
r           ``radius``      wheel radius                                                    m
v           ``speed``       travel speed of the wheel                                       m/s
==========  ==============  ==============================================================  =========

References
----------
.. [1] ASTRA 2006 paper, Eqs. (21)–(24) and Fig. 5, after C. Bolling (rheological soil model).
.. [2] Errata to the paper (project file ``errata.md``): corrected closed form of Eq. (22).
"""
from __future__ import annotations

import numpy as np

from terra._checks import check_range
from terra.quadrature import KinkedLaw
from terra.rheology import RheologicalSoil


def steady_rolling_pressure(z, z_dot, soil: RheologicalSoil):
    r"""Pressure of soil loaded at a steady sinkage rate, the steady part of Eq. (22): additive and linear in
    the rate.

    .. math:: p = p_{qs}(z) + \left(\frac{\mu_v}{c_f + \mu_v}\right)^2 \eta\,\dot z

    Eq. (22) at constant :math:`\dot z` once its transient has died out, :math:`(c_f + \mu_v) z \gg \eta\dot z`
    (for MER's defaults, z >> 1e-2 s x z'); a rolling wheel loads the soil under its front at
    :math:`\dot z = v\tan\theta` (:func:`rolling_sinkage_rate`), so this is the rheological soil's own
    rate-dependence of a wheel rolling at speed v. z' = 0 gives the quasi-static curve.

    Parameters
    ----------
    z : float or ndarray
        Sinkage, m.
    z_dot : float or ndarray
        Sinkage rate, m/s, >= 0.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        p, Pa.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> late = closed_form_pressure(0.05, 0.01, s)                   # Eq. 22 after its transient
    >>> bool(np.isclose(steady_rolling_pressure(0.05, 0.01, s), late, rtol=1e-12))
    True
    """
    z_dot = check_range("sinkage rate z_dot", z_dot, 0.0, unit="m/s")
    # Eq. (22) for (c_f + mu_v) z >> eta z': p = p_qs(z) + (mu_v / (c_f + mu_v))^2 eta z'
    p = quasi_static_pressure(z, soil) + (soil.mu_v / (soil.c_f + soil.mu_v)) ** 2 * soil.eta * z_dot
    return p


def rolling_sinkage_rate(z, theta_1, radius: float, speed):
    r"""Sinkage rate of the soil under the front of a wheel rolling at speed v: :math:`\dot z = v\tan\theta`
    at the rim angle θ where the local sinkage is z, :math:`\cos\theta = \cos\theta_1 + z/r` (Fig. 1).

    Examples
    --------
    >>> round(float(rolling_sinkage_rate(0.13 * (np.cos(0.2) - np.cos(0.4)), 0.4, 0.13, 0.05)), 12)
    0.010135501775
    """
    cos = np.minimum(np.cos(theta_1) + np.asarray(z, dtype=float) / radius, 1.0)
    # z' = v tan(theta): the rim descends onto a soil column as the wheel approaches it
    z_dot = speed * np.sqrt(np.maximum(1.0 - cos * cos, 0.0)) / cos
    return z_dot


def rolling_pressure_law(soil: RheologicalSoil, theta_1, radius: float, speed):
    r"""The pressure–sinkage law p(z) of a wheel with entry angle θ_1 rolling at speed v on the rheological
    soil: :func:`steady_rolling_pressure` at the rate :func:`rolling_sinkage_rate` (a ``pressure`` hook for
    :func:`terra.contact_forces`, :func:`terra.steady_state` at that entry angle).

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=2e6, mu_v=1.2e6, mu_p=2e3)
    >>> law = rolling_pressure_law(s, 0.4, 0.13, 0.05)
    >>> bool(law(0.01) > quasi_static_pressure(0.01, s))
    True
    """
    return lambda z: steady_rolling_pressure(z, rolling_sinkage_rate(np.maximum(z, 0.0), theta_1, radius, speed),
                                             soil) * (np.asarray(z) > 0.0)


def quasi_static_law(soil: RheologicalSoil) -> KinkedLaw:
    """The quasi-static curve p_qs as a pressure law with its kink: the threshold sinkage z_0 = -mu_p / mu_v
    below which a convex fit (mu_p < 0) carries nothing (the contact quadrature splits there).

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=-1.2e3)
    >>> law = quasi_static_law(s)
    >>> round(float(law.kink), 12), float(law(0.0005)), bool(law(0.002) > 0)
    (0.001, 0.0, True)
    """
    z_0 = max(-soil.mu_p / soil.mu_v, 0.0)
    return KinkedLaw(lambda z: quasi_static_pressure(z, soil), z_0)


def closed_form_pressure(z, z_dot, soil: RheologicalSoil):
    r"""Eq. (22) as corrected in the errata: p_dyn at constant sinkage velocity from z = 0, p_dyn = 0.

    .. math::
        p_{dyn} = \left[\left(\frac{\mu_v}{c_f+\mu_v}\right)^2 \eta \dot z + \frac{c_f \mu_p}{c_f+\mu_v}\right]
                  \left[1 - e^{-\frac{(c_f+\mu_v) z}{\eta \dot z}}\right] + \frac{c_f \mu_v}{c_f+\mu_v} z

    Assumptions: Eqs. (23)–(24) (z_el = z, the whole sinkage is seen by the elastic part), z' constant and > 0,
    and the plastic element yields from the first instant (Eq. 21 holds throughout).

    Parameters
    ----------
    z : float or ndarray
        Sinkage reached, m.
    z_dot : float or ndarray
        Constant sinkage velocity, m/s, > 0.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        p_dyn, Pa.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> float(closed_form_pressure(0.0, 0.01, s))
    0.0
    """
    z_dot = check_range("sinkage velocity z_dot", z_dot, 0.0, lo_open=True, unit="m/s")
    c_f, eta, mu_v, mu_p = soil.c_f, soil.eta, soil.mu_v, soil.mu_p
    amplitude = (mu_v / (c_f + mu_v)) ** 2 * eta * z_dot + c_f * mu_p / (c_f + mu_v)
    # Eq. (22), errata form: transient term with exponent -(c_f+mu_v) z/(eta z') plus quasi-static slope
    p_dyn = amplitude * (-np.expm1(-(c_f + mu_v) * np.asarray(z) / (eta * z_dot))) + c_f * mu_v / (c_f + mu_v) * z
    return p_dyn


def quasi_static_pressure(z, soil: RheologicalSoil):
    r"""Loading curve at vanishing sinkage velocity (steady state of Eq. 21 with z' = 0; broadcasts).

    .. math:: p_{qs}(z) = \max\left(0, \frac{c_f (\mu_v z + \mu_p)}{c_f + \mu_v}\right), \quad z > 0;
              \qquad 0, \quad z \le 0

    Parameters
    ----------
    z : float or ndarray
        Sinkage, m.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        p_qs, Pa.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> round(float(quasi_static_pressure(0.01, s)), 3)
    13916.501
    """
    z = np.asarray(z, dtype=float)
    # steady state of Eq. (21): 0 = -(c_f+mu_v) p + c_f mu_v z + c_f mu_p (no tension: p >= 0)
    p_qs = np.where(z > 0.0, np.maximum(soil.c_f * (soil.mu_v * z + soil.mu_p) / (soil.c_f + soil.mu_v), 0.0), 0.0)
    return p_qs


def quasi_static_curve(rheology: RheologicalSoil):
    r"""The quasi-static curve p_qs(z) of ``rheology`` (:func:`quasi_static_pressure`, the same numbers) as a
    function of z alone, for the contact's hot path (:class:`terra.interface.RheologicalContact`; moved here from
    :mod:`terra.interface`): with mu_p <= 0 the curve is <= 0 wherever z <= 0, so the clamp at 0 alone is the law
    there (no mask).

    .. math::

        p_{qs}(z) = \max\left(0, \frac{c_f (\mu_v z + \mu_p)}{c_f + \mu_v}\right) \quad (z > 0), \qquad
        p_{qs}(z) = 0 \quad (z \le 0)

    Steady state of Eq. (21) of the ASTRA 2006 paper.

    Parameters
    ----------
    rheology : terra.rheology.RheologicalSoil

    Returns
    -------
    callable
        p_qs(z) on arrays of z [m], Pa.

    Examples
    --------
    >>> from terra.rheology import RheologicalSoil
    >>> soil = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=-1.2e3)
    >>> z = np.array([-0.01, 0.0, 0.0005, 0.002])
    >>> bool(np.array_equal(quasi_static_curve(soil)(z), quasi_static_pressure(z, soil)))
    True
    """
    c_f, mu_v, mu_p, c_sum = rheology.c_f, rheology.mu_v, rheology.mu_p, rheology.c_f + rheology.mu_v
    if mu_p > 0.0:
        def p_qs(z):
            # steady state of Eq. (21): p_qs = max(0, c_f (mu_v z + mu_p) / (c_f + mu_v)) for z > 0, else 0
            return np.where(z > 0.0, np.maximum(c_f * (mu_v * z + mu_p) / c_sum, 0.0), 0.0)
    else:
        def p_qs(z):
            # steady state of Eq. (21): p_qs = max(0, c_f (mu_v z + mu_p) / (c_f + mu_v)) (<= 0 for z <= 0)
            return np.maximum(c_f * (mu_v * z + mu_p) / c_sum, 0.0)
    return p_qs
