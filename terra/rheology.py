r"""Rheological (elasto-visco-plastic) soil after Bolling: Eqs. (18)–(24) of the ASTRA 2006 paper.

The soil under a contact point is a spring ``c_f`` in parallel with a Newtonian damper ``eta`` (the elastic
part, Eq. 18), in series with a plastic element of yield constant ``mu_p`` that hardens with compression
constant ``mu_v`` (Eq. 19). The dynamic pressure ``p_dyn`` carried by the plastic element is the state; its rate
is Eq. (21) while the soil yields.

Symbol table
------------
==========  ==============  ==============================================================  =========
symbol      Python          meaning                                                         unit
==========  ==============  ==============================================================  =========
p_dyn       ``p_dyn``       dynamic soil pressure, carried by the plastic element (state)  Pa
p           ``p``           contact pressure the soil exerts on the wheel                  Pa
z           ``z``           sinkage (Eq. 24: z_el = z)                                      m
z'          ``z_dot``       sinkage velocity (Eq. 23: z_el' = z'), > 0 when sinking        m/s
z_pl        ``z_pl``        plastic sinkage (what stays: the rut the next wheel finds)      m
c_f         ``c_f``         stiffness of the elastic part                                   Pa/m
eta         ``eta``         Newtonian viscosity of the elastic part                         Pa s/m
mu_v        ``mu_v``        compression constant of the plastic part                        Pa/m
mu_p        ``mu_p``        yield constant of the plastic part                              Pa
tau         ``tau``         creep (retardation) time eta / c_f                              s
==========  ==============  ==============================================================  =========

Switching rule (loading / unloading)
------------------------------------
Eq. (19) holds only while the plastic element flows. Its flow is one-way (soil is not un-compacted), so

* the *trial* pressure is what the elastic part alone would carry with the plastic element locked,
  :math:`p_{tr} = c_f (z - z_{pl}) + \eta \dot z` with :math:`z_{pl} = (p_{dyn} - \mu_p)/\mu_v` (Eqs. 18, 19);
* **loading** (``p_tr > p_dyn``): the plastic element yields, ``d p_dyn/dt`` is Eq. (21), which equals
  :math:`\frac{\mu_v}{\eta}(p_{tr} - p_{dyn})`, and the contact pressure is ``p = p_dyn``;
* **unloading or elastic reloading** (``p_tr <= p_dyn``): the plastic element is locked, ``d p_dyn/dt = 0``,
  ``z_pl`` keeps its value, and the contact pressure is ``p = max(p_tr, 0)`` (the soil carries no tension).

The two branches meet continuously at ``p_tr = p_dyn``. Fresh soil starts at ``p_dyn = mu_p`` (``z_pl = 0``): it
responds elastically until the pressure reaches the yield constant. The paper's closed form Eq. (22) instead
starts from ``p_dyn = 0`` at ``z = 0`` (the plastic element yields from the first instant); both are available.

This module holds the parameters, the element (its state, rate and switching rule, alone and batched) and the time
constant of its creep under a load. The loading curves at a prescribed sinkage rate (the closed form Eq. 22, the
quasi-static curve, steady rolling) are :mod:`terra.rheology_curves`; the fit of the parameters to Bekker's law is
:mod:`terra.rheology_fit`.

References
----------
.. [1] ASTRA 2006 paper, Eqs. (18)–(24) and Fig. 5, after C. Bolling (rheological soil model).
.. [2] Errata to the paper (project file ``errata.md``): corrected closed form of Eq. (22).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terra._checks import check_scalar


@dataclass(frozen=True)
class RheologicalSoil:
    """Parameters of the rheological soil (Fig. 5 of the paper), SI units.

    Parameters
    ----------
    c_f : float
        Stiffness of the elastic part, Pa/m, > 0.
    eta : float
        Newtonian viscosity of the elastic part, Pa s/m, > 0 (small values approach the quasi-static limit).
    mu_v : float
        Compression (hardening) constant of the plastic part, Pa/m, > 0.
    mu_p : float
        Yield constant of the plastic part, Pa (finite). A negative value (from fitting a convex Bekker curve,
        n > 1) means the soil carries no pressure until the sinkage z_0 = -mu_p / mu_v.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> round(s.tau, 6)
    0.00015
    >>> RheologicalSoil(c_f=2e8, eta=0.0, mu_v=1.2e6, mu_p=2e3)
    Traceback (most recent call last):
    ...
    ValueError: rheology viscosity eta = 0 Pa s/m is outside the allowed range (0, inf)
    """

    c_f: float
    eta: float
    mu_v: float
    mu_p: float

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "c_f", check_scalar("rheology stiffness c_f", self.c_f, 0.0, lo_open=True, unit="Pa/m"))
        set_(self, "eta", check_scalar("rheology viscosity eta", self.eta, 0.0, lo_open=True, unit="Pa s/m"))
        set_(self, "mu_v", check_scalar("rheology compression constant mu_v", self.mu_v, 0.0, lo_open=True,
                                        unit="Pa/m"))
        set_(self, "mu_p", check_scalar("rheology yield constant mu_p", self.mu_p, unit="Pa"))

    @property
    def tau(self) -> float:
        """Creep time eta / c_f, s: sinkage relaxation time under constant pressure while yielding."""
        return self.eta / self.c_f

    @property
    def quasi_static_slope(self) -> float:
        """Slope of the quasi-static loading curve, c_f mu_v / (c_f + mu_v), Pa/m."""
        return self.c_f * self.mu_v / (self.c_f + self.mu_v)

    @property
    def quasi_static_offset(self) -> float:
        """Offset of the quasi-static loading curve, c_f mu_p / (c_f + mu_v), Pa."""
        return self.c_f * self.mu_p / (self.c_f + self.mu_v)

    def replace(self, **changes) -> "RheologicalSoil":
        """A copy with some parameters changed (validated again)."""
        from dataclasses import replace
        return replace(self, **changes)


def fresh_state(soil: RheologicalSoil) -> float:
    """State ``p_dyn`` of virgin soil: the plastic element is unstrained (z_pl = 0), so p_dyn = mu_p (Eq. 19).

    Parameters
    ----------
    soil : RheologicalSoil

    Returns
    -------
    float
        p_dyn = mu_p, Pa.

    Examples
    --------
    >>> fresh_state(RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3))
    2000.0
    """
    return float(soil.mu_p)


def plastic_sinkage(p_dyn, soil: RheologicalSoil):
    r"""Plastic sinkage from the state, Eq. (19) solved for z_pl.

    .. math:: z_{pl} = \frac{p_{dyn} - \mu_p}{\mu_v}

    Parameters
    ----------
    p_dyn : float or ndarray
        Dynamic pressure (the state), Pa.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        z_pl, m.

    Examples
    --------
    >>> float(plastic_sinkage(14e3, RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)))
    0.01
    """
    # Eq. (19): p_dyn = mu_v z_pl + mu_p, solved for z_pl
    z_pl = (np.asarray(p_dyn, dtype=float) - soil.mu_p) / soil.mu_v
    return z_pl


def pressure_rate(p_dyn, z, z_dot, soil: RheologicalSoil):
    r"""Rate of the dynamic pressure while the soil yields: Eq. (21) (broadcasts).

    .. math::
        \dot p_{dyn} = -\frac{c_f + \mu_v}{\eta} p_{dyn} + \mu_v \dot z_{el}
                       + \frac{c_f \mu_v}{\eta} z_{el} + \frac{c_f \mu_p}{\eta}, \qquad z_{el} = z,\ \dot z_{el} = \dot z

    This is the unswitched loading branch the paper writes; :func:`state_derivative` adds the unloading rule.

    Parameters
    ----------
    p_dyn : float or ndarray
        Dynamic pressure, Pa.
    z, z_dot : float or ndarray
        Sinkage, m, and sinkage velocity, m/s (Eqs. 23–24).
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        d p_dyn / dt, Pa/s.

    Examples
    --------
    >>> from terra.rheology_curves import quasi_static_pressure
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> p_qs = float(quasi_static_pressure(0.02, s))
    >>> abs(float(pressure_rate(p_qs, 0.02, 0.0, s))) < 1e-6 * p_qs / s.tau
    True
    """
    c_f, eta, mu_v, mu_p = soil.c_f, soil.eta, soil.mu_v, soil.mu_p
    # Eq. (21) with Eqs. (23)-(24): p_dyn' = -(c_f+mu_v)/eta p_dyn + mu_v z' + c_f mu_v/eta z + c_f mu_p/eta
    p_dot = -(c_f + mu_v) / eta * p_dyn + mu_v * z_dot + c_f * mu_v / eta * z + c_f * mu_p / eta
    return p_dot


def trial_pressure(p_dyn, z, z_dot, soil: RheologicalSoil):
    r"""Pressure of the elastic part with the plastic element locked, Eq. (18) with :math:`\dot z_{pl} = 0`.

    .. math:: p_{tr} = c_f (z - z_{pl}) + \eta \dot z

    Parameters
    ----------
    p_dyn : float or ndarray
        Dynamic pressure (the state), Pa.
    z, z_dot : float or ndarray
        Sinkage of the element, m, and its rate, m/s.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        p_tr, Pa (may be negative: the soil would pull).

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> float(trial_pressure(fresh_state(s), 1e-5, 0.0, s))
    2000.0
    """
    z_pl = plastic_sinkage(p_dyn, soil)
    # Eq. (18) with the plastic element locked (z_pl' = 0): p = c_f (z_el - z_pl) + eta z_el'
    p_tr = soil.c_f * (z - z_pl) + soil.eta * z_dot
    return p_tr


def state_derivative(p_dyn, z, z_dot, soil: RheologicalSoil):
    r"""``d p_dyn / dt`` with the loading/unloading switch: Eq. (21) while yielding, 0 while locked.

    .. math:: \dot p_{dyn} = \frac{\mu_v}{\eta} \max(0,\ p_{tr} - p_{dyn})

    which is identical to Eq. (21) on the loading branch (substitute Eqs. 18–19). Use it as the right-hand side
    of ``solve_ivp`` with z(t), z'(t) from the wheel's motion. Broadcasts.

    Parameters
    ----------
    p_dyn : float or ndarray
        Dynamic pressure (the state), Pa.
    z, z_dot : float or ndarray
        Sinkage of the element, m, and its rate, m/s.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        d p_dyn / dt, Pa/s, >= 0.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> p = 5e3
    >>> bool(np.isclose(state_derivative(p, 0.01, 0.001, s), pressure_rate(p, 0.01, 0.001, s)))
    True
    >>> float(state_derivative(p, 0.0, -0.001, s))   # unloading: plastic element locked
    0.0
    """
    p_tr = trial_pressure(p_dyn, z, z_dot, soil)
    # Eq. (20) with Eqs. (18)-(19): p_dyn' = mu_v z_pl', z_pl' = (p_tr - p_dyn)/eta while yielding, else 0
    p_dot = soil.mu_v / soil.eta * np.maximum(p_tr - p_dyn, 0.0)
    return p_dot


def contact_pressure(p_dyn, z, z_dot, soil: RheologicalSoil):
    """Pressure on the wheel: ``p_dyn`` while yielding, the elastic trial pressure (>= 0) while locked.

    Zero where ``z <= 0`` (no contact). Broadcasts.

    Parameters
    ----------
    p_dyn : float or ndarray
        Dynamic pressure (the state), Pa.
    z, z_dot : float or ndarray
        Sinkage of the element, m, and its rate, m/s.
    soil : RheologicalSoil

    Returns
    -------
    float or ndarray
        Pressure on the wheel, Pa, >= 0.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> float(contact_pressure(5e3, 0.01, 0.0, s))     # yielding: the plastic element's pressure
    5000.0
    >>> float(contact_pressure(5e3, -0.01, 0.0, s))    # lifted off
    0.0
    """
    p_tr = trial_pressure(p_dyn, z, z_dot, soil)
    # switching rule: p = p_dyn while yielding (p_tr > p_dyn), p = p_tr while locked; no tension, no contact above z = 0
    p = np.where(np.asarray(z) > 0.0, np.clip(np.minimum(p_tr, p_dyn), 0.0, None), 0.0)
    return p


def element_response(p_dyn, z, z_dot, soil: RheologicalSoil):
    r"""Contact pressure and state rate of the element in one pass: :func:`contact_pressure` and
    :func:`state_derivative` fused for k elements (the rover's hot path; broadcasts).

    .. math:: p_{tr} = c_f (z - z_{pl}) + \eta\dot z, \quad p = \max(\min(p_{tr}, p_{dyn}), 0)\ (z > 0), \quad
              \dot p_{dyn} = \frac{\mu_v}{\eta}\max(0, p_{tr} - p_{dyn})

    Parameters
    ----------
    p_dyn : ndarray
        Dynamic pressure (the state, or the larger of it and the soil's memory), Pa.
    z, z_dot : ndarray
        Sinkage of the element, m, and its rate, m/s.
    soil : RheologicalSoil

    Returns
    -------
    (p, p_dot) : ndarray
        Pressure on the wheel, Pa (0 where z <= 0), and d p_dyn / dt, Pa/s.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=2e3)
    >>> p, p_dot = element_response(np.array([5e3, 5e3]), np.array([0.01, -0.01]), np.array([1e-3, 0.0]), s)
    >>> bool(np.allclose(p, contact_pressure(5e3, np.array([0.01, -0.01]), np.array([1e-3, 0.0]), s)))
    True
    """
    c_f, eta, mu_v, mu_p = soil.c_f, soil.eta, soil.mu_v, soil.mu_p
    # Eq. (19) solved for z_pl; Eq. (18) with the plastic element locked: p_tr = c_f (z - z_pl) + eta z'
    p_tr = c_f * (z - (p_dyn - mu_p) / mu_v) + eta * z_dot
    # switching rule: p_dyn while yielding, p_tr (>= 0) while locked; nothing where the element is not loaded
    p = np.where(z > 0.0, np.maximum(np.minimum(p_tr, p_dyn), 0.0), 0.0)
    # Eq. (20) with Eqs. (18)-(19): p_dyn' = mu_v/eta max(0, p_tr - p_dyn)
    p_dot = mu_v / eta * np.maximum(p_tr - p_dyn, 0.0)
    return p, p_dot


def creep_time_constant(soil: RheologicalSoil, pressure_slope: float, yielding: bool) -> float:
    r"""Time constant of the sinkage transient of a contact carrying a constant load (linearised).

    Under a constant load the pressure the soil must carry is P(z) = W / G(z), G the effective contact area,
    with slope :math:`P' = dP/dz` at the final sinkage (``pressure_slope``). Neglecting the carried mass:

    * **locked** plastic element, Eq. (18) with :math:`\dot z_{pl} = 0`: :math:`\tau = \eta / (c_f - P')`
      (P' < c_f). A wheel's area grows with sinkage (P' < 0): the sinking contact relieves the plastic element,
      which by the switching rule cannot flow back, so a constant-load creep of a wheel runs on this branch;
    * **yielding** branch, Eq. (21) with :math:`p_{dyn} = P(z)`:
      :math:`\tau = \eta\,\dfrac{\mu_v - P'}{c_f\mu_v - (c_f + \mu_v) P'}`; yielding persists only while the
      pressure rises with the sinkage, 0 <= P' < c_f mu_v / (c_f + mu_v).

    Both tend to the creep time eta / c_f when c_f dominates.

    Parameters
    ----------
    soil : RheologicalSoil
    pressure_slope : float
        P' = dP/dz of the pressure the load requires, at the final sinkage, Pa/m.
    yielding : bool
        True for the yielding branch, False for the locked one.

    Returns
    -------
    float
        tau, s.

    Examples
    --------
    >>> s = RheologicalSoil(c_f=5e6, eta=1e6, mu_v=1.35e6, mu_p=-800.0)
    >>> round(creep_time_constant(s, 0.0, yielding=True), 6), round(creep_time_constant(s, -5e5, False), 6)
    (0.2, 0.181818)
    """
    c_f, eta, mu_v = soil.c_f, soil.eta, soil.mu_v
    if yielding:
        P_s = check_scalar("pressure slope P' (yielding)", pressure_slope, 0.0, soil.quasi_static_slope,
                           hi_open=True, unit="Pa/m")
        # Eq. (21) linearised with p_dyn = P(z): (P' - mu_v) z' = -(c_f+mu_v)/eta P + c_f mu_v/eta z + c_f mu_p/eta
        return eta * (mu_v - P_s) / (c_f * mu_v - (c_f + mu_v) * P_s)
    P_s = check_scalar("pressure slope P' (locked)", pressure_slope, hi=c_f, hi_open=True, unit="Pa/m")
    # Eq. (18) with z_pl locked: c_f (z - z_pl) + eta z' = P(z)
    return eta / (c_f - P_s)
