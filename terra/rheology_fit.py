r"""The rheological soil fitted to Bekker's pressure–sinkage law, Eq. (1) of the ASTRA 2006 paper.

A plate (pressure–sinkage) test identifies only the straight quasi-static loading curve of the rheological soil
(:func:`terra.rheology_curves.quasi_static_pressure`), its slope S and offset P_0. They are fitted by linear
least squares in the relative error to Bekker's p_B(z) over a sinkage range; the elastic stiffness c_f and the
creep time tau = eta / c_f come from unloading and rate tests and are inputs. The parameters follow as

.. math:: \mu_v = \frac{S c_f}{c_f - S}, \qquad \mu_p = \frac{P_0 (c_f + \mu_v)}{c_f}, \qquad \eta = \tau c_f

Symbol table
------------
==========  =========================  ===================================================  =========
symbol      Python                     meaning                                              unit
==========  =========================  ===================================================  =========
z_i         ``z``                      sinkages of the fit                                  m
p_B         ``p_b``                    Bekker pressure, Eq. (1)                             Pa
b           ``b`` (``width``)          Bekker's plate (wheel) width                         m
S           ``slope``                  slope of the quasi-static curve                      Pa/m
P_0         ``offset``                 offset of the quasi-static curve                     Pa
c_f         ``c_f``                    stiffness of the elastic part (an input)             Pa/m
tau         ``tau``                    creep time eta / c_f (an input)                      s
eta         ``eta``                    Newtonian viscosity of the elastic part              Pa s/m
mu_v        ``mu_v``                   compression constant of the plastic part             Pa/m
mu_p        ``mu_p``                   yield constant of the plastic part                   Pa
==========  =========================  ===================================================  =========

References
----------
.. [1] ASTRA 2006 paper, Eq. (1) (Bekker) and Eqs. (18)–(21) (rheological soil, after C. Bolling).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from terra._checks import check_scalar
from terra.pressure_sinkage import bekker_pressure
from terra.rheology import RheologicalSoil
from terra.rheology_curves import quasi_static_pressure


@dataclass(frozen=True)
class RheologyFit:
    """Result of :func:`fit_to_bekker`.

    Attributes
    ----------
    soil : RheologicalSoil
        Fitted parameters.
    sinkage : ndarray, shape (n_points,)
        Sinkages at which the fit was made, m.
    max_relative_error, rms_relative_error : float
        Error of the quasi-static curve against the Bekker pressure over ``sinkage`` (e.g. 0.02 = 2 %).

    Examples
    --------
    >>> import terra
    >>> fit = fit_to_bekker(terra.soils.get("dry_sand"), 0.16, (0.01, 0.04), 5e6, 0.2)
    >>> float(fit.sinkage[0]), float(fit.sinkage[-1]), bool(fit.max_relative_error < 0.03), fit.soil.c_f
    (0.01, 0.04, True, 5000000.0)
    """

    soil: RheologicalSoil
    sinkage: np.ndarray
    max_relative_error: float
    rms_relative_error: float

    def __repr__(self) -> str:
        return (f"RheologyFit(soil={self.soil!r}, sinkage=[{self.sinkage[0]:g} .. {self.sinkage[-1]:g}] m, "
                f"max_relative_error={self.max_relative_error:.4g}, rms_relative_error={self.rms_relative_error:.4g})")


def fit_to_bekker(soil, width: float, sinkage_range: tuple[float, float], elastic_stiffness: float,
                  relaxation_time: float, n_points: int = 50) -> RheologyFit:
    r"""Fit c_f, eta, mu_v, mu_p so that the quasi-static curve matches Bekker's Eq. (1) over a sinkage range.

    Only slope :math:`S = c_f\mu_v/(c_f+\mu_v)` and offset :math:`P_0 = c_f\mu_p/(c_f+\mu_v)` of the loading curve
    are identifiable from a pressure–sinkage (plate) test. They are fitted by linear least squares in the relative
    error, :math:`\min \sum_i ((S z_i + P_0)/p_B(z_i) - 1)^2`; the elastic stiffness c_f (the unloading slope, e.g.
    Wong's k_u or an SCM elastic stiffness) and the creep time tau = eta/c_f come from unloading and
    rate tests and are inputs. Then :math:`\mu_v = S c_f/(c_f - S)`, :math:`\mu_p = P_0 (c_f+\mu_v)/c_f`,
    :math:`\eta = \tau c_f`.

    Parameters
    ----------
    soil : terra.Soil
        The Bekker soil (k_c, k_phi, n are used).
    width : float
        Bekker's b (the wheel width), m.
    sinkage_range : (float, float)
        Sinkage interval of the fit, m, 0 < z_min < z_max.
    elastic_stiffness : float
        c_f, Pa/m; must exceed the fitted slope S.
    relaxation_time : float
        tau = eta / c_f, s, > 0.
    n_points : int
        Number of sinkages (evenly spaced), >= 3.

    Examples
    --------
    >>> import terra.soils
    >>> fit = fit_to_bekker(terra.soils.get("dry_sand"), 0.16, (0.01, 0.04), 2e8, 1e-3)
    >>> fit.max_relative_error < 0.03
    True
    """
    b = check_scalar("wheel width b", width, 0.0, lo_open=True, unit="m")
    z_min = check_scalar("sinkage_range[0]", sinkage_range[0], 0.0, lo_open=True, unit="m")
    z_max = check_scalar("sinkage_range[1]", sinkage_range[1], z_min, lo_open=True, unit="m")
    c_f = check_scalar("elastic_stiffness c_f", elastic_stiffness, 0.0, lo_open=True, unit="Pa/m")
    tau = check_scalar("relaxation_time tau", relaxation_time, 0.0, lo_open=True, unit="s")
    n_points = int(check_scalar("n_points", n_points, 3))
    z = np.linspace(z_min, z_max, n_points)
    p_b = bekker_pressure(z, soil.k_c, soil.k_phi, soil.n, b)
    # relative-error least squares for p_qs = S z + P_0
    design = np.column_stack([z / p_b, 1.0 / p_b])
    (slope, offset), *_ = np.linalg.lstsq(design, np.ones_like(z), rcond=None)
    if slope <= 0.0:
        raise ValueError(f"the Bekker curve over sinkage {z_min:g}..{z_max:g} m fits a line with slope {slope:g} "
                         "Pa/m; need slope > 0")
    if c_f <= slope:
        raise ValueError(f"elastic_stiffness c_f = {c_f:g} Pa/m is outside the allowed range ({slope:g}, inf) "
                         "(must exceed the fitted quasi-static slope)")
    mu_v = slope * c_f / (c_f - slope)
    mu_p = offset * (c_f + mu_v) / c_f
    fitted = RheologicalSoil(c_f=c_f, eta=tau * c_f, mu_v=mu_v, mu_p=mu_p)
    rel = quasi_static_pressure(z, fitted) / p_b - 1.0
    return RheologyFit(fitted, z, float(np.max(np.abs(rel))), float(math.sqrt(np.mean(rel**2))))
