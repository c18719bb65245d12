r"""Synthetic rover-level data: the rover loop's own model with chosen effects, plus Gaussian noise on the slip.

The data the rover loop must explain: :class:`validation.rover_loop_model.RoverSlipModel` with ``effects``
(``{name: value}``, e.g. ``{"grousers": 0.0075}``) at the given slopes (the rover's pitch), plus
:math:`\epsilon_k \sim N(0, \sigma_s^2)` on each slip (seeded). A slope the hidden model does not climb
keeps its slip 1 (plus noise, clipped into the file's range [-1, 1]).

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python name         meaning                                          unit
=========  ==================  ===============================================  ======
vartheta   ``slopes_deg``      slopes as the rover's pitch                      deg
sigma_s    ``noise``           standard deviation of the slip noise             1
=========  ==================  ===============================================  ======
"""
from __future__ import annotations

import numpy as np

import terra
from validation.rover_loop_model import EFFECTS, RoverSlipModel
from validation.rover_measured import RoverLevelData

__all__ = ["synthetic_rover_data"]


def synthetic_rover_data(rover: str, soil, gravity: float, slopes_deg, effects: dict | None = None,
                         noise: float = 0.0, seed: int = 0, soil_name: str = "dry_sand") -> RoverLevelData:
    """Slip-vs-slope data of ``rover`` on ``soil`` (a terra.Soil, its phi and K the truth) with hidden ``effects``.

    Examples
    --------
    >>> d = synthetic_rover_data("scarecrow", terra.soils.get("dry_sand"), 9.81, [4.0, 8.0], {"grousers": 0.0075})
    >>> d.rover, d.kind, d.metadata["soil"], bool(d.columns["slip"][0] < d.columns["slip"][1])
    ('scarecrow', 'slip_vs_slope', 'dry_sand', True)
    """
    effects = dict(effects or {})
    unknown = [e for e in effects if e not in EFFECTS]
    if unknown:
        raise ValueError(f"unknown hidden effect(s) {unknown}; known: {', '.join(EFFECTS)}")
    if not (np.isfinite(noise) and 0.0 <= noise <= 0.2):
        raise ValueError(f"noise = {noise!r} must lie in [0, 0.2]")
    model = RoverSlipModel(rover, soil, gravity, tuple(effects))
    values = model.start_values()
    for name, value in effects.items():
        for p in EFFECTS[name].parameters:
            values[p.name] = float(value)
    slope = np.radians(np.asarray(slopes_deg, dtype=float))
    slip = model.predict(values, {"slope": slope})["slip"]
    # slip + epsilon, epsilon ~ N(0, sigma_s^2)
    slip = np.clip(slip + noise * np.random.default_rng(seed).standard_normal(slope.size), -1.0, 1.0)
    label = ", ".join(f"{k}={v:g}" for k, v in effects.items()) or "baseline"
    meta = {"rover": rover, "gravity_m_s2": gravity, "soil": soil_name,
            "source": f"synthetic: {label}, noise {noise:g}, seed {seed}"}
    return RoverLevelData(f"synthetic:{label}", rover, float(gravity), None, {"slope": slope, "slip": slip}, meta,
                          {})
