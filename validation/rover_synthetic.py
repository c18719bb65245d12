r"""Synthetic rover-level data: the rover loop's own model with chosen effects, plus Gaussian noise on the slip.

The data the rover loop must explain: :class:`validation.rover_loop_model.RoverSlipModel` with ``effects``
(``{name: value}``, e.g. ``{"grousers": 0.0075}``) at the given slopes (the rover's pitch), plus
:math:`\epsilon_k \sim N(0, \sigma_s^2)` on each slip (seeded). A slope the hidden model does not climb
keeps its slip 1 (plus noise, clipped into the file's range [-1, 1]). With ``sinkage_noise`` the file also carries
the mean wheel sinkage at each slope, :math:`z_k + \eta_k`, :math:`\eta_k \sim N(0, \sigma_z^2)` (a slope the
hidden model does not climb has no sinkage: NaN, not measured; a draw below 0 is recorded as 0).

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python name         meaning                                          unit
=========  ==================  ===============================================  ======
vartheta   ``slopes_deg``      slopes as the rover's pitch                      deg
sigma_s    ``noise``           standard deviation of the slip noise             1
sigma_z    ``sinkage_noise``   standard deviation of the sinkage noise          m
=========  ==================  ===============================================  ======
"""
from __future__ import annotations

import numpy as np

import terra
from validation.rover_loop_model import EFFECTS, RoverSlipModel
from validation.rover_measured import RoverLevelData

__all__ = ["synthetic_rover_data"]


def synthetic_rover_data(rover: str, soil, gravity: float, slopes_deg, effects: dict | None = None,
                         noise: float = 0.0, seed: int = 0, soil_name: str = "dry_sand",
                         sinkage_noise: float | None = None) -> RoverLevelData:
    """Slip-vs-slope data of ``rover`` on ``soil`` (a terra.Soil, its phi and K the truth) with hidden ``effects``.

    Examples
    --------
    >>> d = synthetic_rover_data("scarecrow", terra.soils.get("dry_sand"), 9.81, [4.0, 8.0], {"grousers": 0.0075})
    >>> d.rover, d.kind, d.metadata["soil"], bool(d.columns["slip"][0] < d.columns["slip"][1])
    ('scarecrow', 'slip_vs_slope', 'dry_sand', True)
    >>> z = synthetic_rover_data("scarecrow", terra.soils.get("dry_sand"), 9.81, [4.0, 8.0], {"slip_sinkage": 0.4},
    ...                          sinkage_noise=0.0).columns["sinkage"]
    >>> bool(0.0 < z[0] < z[1] < 0.25)
    True
    """
    effects = dict(effects or {})
    unknown = [e for e in effects if e not in EFFECTS]
    if unknown:
        raise ValueError(f"unknown hidden effect(s) {unknown}; known: {', '.join(EFFECTS)}")
    if not (np.isfinite(noise) and 0.0 <= noise <= 0.2):
        raise ValueError(f"noise = {noise!r} must lie in [0, 0.2]")
    if sinkage_noise is not None and not (np.isfinite(sinkage_noise) and 0.0 <= sinkage_noise <= 0.05):
        raise ValueError(f"sinkage_noise = {sinkage_noise!r} m must lie in [0, 0.05] m")
    model = RoverSlipModel(rover, soil, gravity, tuple(effects))
    values = model.start_values()
    for name, value in effects.items():
        for p in EFFECTS[name].parameters:
            values[p.name] = float(value)
    slope = np.radians(np.asarray(slopes_deg, dtype=float))
    truth = model.predict(values, {"slope": slope})
    rng = np.random.default_rng(seed)
    # slip + epsilon, epsilon ~ N(0, sigma_s^2)
    slip = np.clip(truth["slip"] + noise * rng.standard_normal(slope.size), -1.0, 1.0)
    columns = {"slope": slope, "slip": slip}
    if sinkage_noise is not None:
        # z + eta, eta ~ N(0, sigma_z^2) (drawn after the slip noise: the slip column does not depend on it)
        columns["sinkage"] = np.maximum(truth["sinkage"] + sinkage_noise * rng.standard_normal(slope.size), 0.0)
    label = ", ".join(f"{k}={v:g}" for k, v in effects.items()) or "baseline"
    meta = {"rover": rover, "gravity_m_s2": gravity, "soil": soil_name,
            "source": f"synthetic: {label}, noise {noise:g}"
                      + ("" if sinkage_noise is None else f", sinkage noise {sinkage_noise:g} m") + f", seed {seed}"}
    return RoverLevelData(f"synthetic:{label}", rover, float(gravity), None, columns, meta, {})
