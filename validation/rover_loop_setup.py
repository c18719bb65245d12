r"""What the rover loop runs on: the rover-level data checked and sorted by slope, its channels and their
scales, the held-out folds, the rule and the budget (:func:`rover_loop_setup`, before any fit).

The held-out schemes, the channels' weighting and why are in :mod:`validation.rover_loop`'s docstring; this
module holds their arithmetic: :func:`held_out_folds`, :func:`min_held_out` (a one-sided paired test of n pairs
cannot reach p < 2^-n), :func:`noise_estimate` (Gasser, Sroka & Jennen-Steinmetz 1986, Eqs. 2-3).

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python name         meaning                                          unit
=========  ==================  ===============================================  ======
vartheta   ``slope``           slope as the rover's pitch                       rad
s          ``slip``            travel slip                                      1
sigma_s    ``SLIP_SCALE``      slip unit of the normalised residuals            1
sigma      ``noise_estimate``  noise standard deviation of a channel            1 or m
K          ``folds``           folds of the K-fold scheme                       -
=========  ==================  ===============================================  ======
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

import terra
from rovers.config import ROVERS
from validation.acceptance import AcceptanceRule
from validation.rover_loop_model import EFFECTS

__all__ = ["SLIP_SCALE", "BASELINE_SOBOL", "CHANNEL", "FOLDS", "SCHEMES", "MIN_TRAIN", "min_held_out",
           "held_out_folds", "RoverLoopSetup", "rover_loop_setup", "noise_estimate"]

#: slip unit of the normalised residuals
SLIP_SCALE = 0.01
#: Sobol starts of the baseline fit (besides the declared soil)
BASELINE_SOBOL = 4
#: the channel always fitted (``sinkage`` beside it when the file has it)
CHANNEL = "slip"
#: folds of the default held-out scheme (K-fold over the slopes, interleaved)
FOLDS = 5
#: the held-out schemes (module docstring)
SCHEMES = ("kfold", "upper_half")
#: fewest slopes a training set must hold (two parameters fitted, the effect's third, one to spare)
MIN_TRAIN = 4


def min_held_out(alpha: float) -> int:
    """Fewest held-out slopes with which a one-sided paired test (sign-flip or Wilcoxon) can reach p < alpha
    (p >= 2^-n).

    Examples
    --------
    >>> min_held_out(0.01), min_held_out(0.05)
    (7, 5)
    """
    return int(math.floor(math.log2(1.0 / alpha))) + 1


def held_out_folds(n: int, scheme: str = "kfold", folds: int = FOLDS) -> tuple:
    """The held-out rows of each fold of ``n`` rows sorted by slope (module docstring).

    Examples
    --------
    >>> [f.tolist() for f in held_out_folds(9, "kfold", 3)]
    [[1, 4, 7], [2, 5], [3, 6]]
    >>> [f.tolist() for f in held_out_folds(7, "upper_half")]
    [[3, 4, 5, 6]]
    """
    if scheme == "kfold":
        # interior row k held out in fold (k - 1) mod K; rows 0 and n - 1 always fitted
        return tuple(np.arange(1 + k, n - 1, folds) for k in range(folds))
    return (np.arange(n // 2, n),)


@dataclasses.dataclass(frozen=True)
class RoverLoopSetup:
    """What the loop runs on: the rows sorted by slope, the held-out folds, the rule, the budget.

    Attributes
    ----------
    source, rover : str
    gravity : float
    soil_name : str
    soil : terra.Soil
    columns : dict
        ``slope`` [rad], ``slip`` and, if the file has it, ``sinkage`` [m], sorted by slope.
    channels : tuple of str
        ``("slip",)`` or ``("slip", "sinkage")``.
    scales : dict
        Channel -> residual unit (:data:`SLIP_SCALE` for slip; module docstring for sinkage).
    scheme : str
        One of :data:`SCHEMES`.
    folds : tuple of (k,) int arrays
        The rows held out in each fold (:func:`held_out_folds`); each fold is fitted on the other rows.
    rule : validation.acceptance.AcceptanceRule
    max_effects : int
    candidates : tuple of str
        The effects tried (default all of :data:`validation.rover_loop_model.EFFECTS`).
    baseline_sobol : int
        Sobol starts of the baseline fit besides the declared soil.
    candidate_sobol : int
        Sobol starts of each candidate's full-data fit besides the informed ones.

    Examples
    --------
    >>> from validation.rover_level_scarecrow import scarecrow_data
    >>> s = rover_loop_setup(scarecrow_data()[0])
    >>> s.scheme, len(s.folds), s.held.size, s.train(0).size, s.rule.alpha, s.candidates[0]
    ('kfold', 5, 16, 14, 0.01, 'grousers')
    """

    source: str
    rover: str
    gravity: float
    soil_name: str
    soil: object
    columns: dict
    channels: tuple
    scales: dict
    scheme: str
    folds: tuple
    rule: AcceptanceRule
    max_effects: int
    candidates: tuple = tuple(EFFECTS)
    baseline_sobol: int = BASELINE_SOBOL
    candidate_sobol: int = 1

    def rows(self, idx) -> dict:
        """The columns at rows ``idx``."""
        return {k: v[idx] for k, v in self.columns.items()}

    @property
    def held(self) -> np.ndarray:
        """Every held-out row, in slope order."""
        return np.sort(np.concatenate(self.folds))

    def train(self, k: int) -> np.ndarray:
        """The rows fold ``k`` is fitted on (all but its held-out ones)."""
        return np.setdiff1d(np.arange(self.columns[CHANNEL].size), self.folds[k])

    @property
    def description(self) -> str:
        """The held-out scheme in words."""
        if self.scheme == "kfold":
            return (f"{len(self.folds)}-fold over the slopes, interleaved (the lowest and highest slope always fitted, "
                    f"interior slope k of the sorted list held out in fold (k - 1) mod {len(self.folds)}): every "
                    "interior slope predicted once by a fit that did not see it")
        return "the lower half of the slopes fitted, the upper half predicted (extrapolation up the slope)"


def rover_loop_setup(data, soil: str | None = None, alpha: float = 0.01, min_gain: float = 0.1,
                     max_effects: int = 2, candidates=tuple(EFFECTS), baseline_sobol: int = BASELINE_SOBOL,
                     candidate_sobol: int = 1, held_out: str = "kfold", folds: int = FOLDS,
                     paired_test: str = "sign_flip") -> RoverLoopSetup:
    """Check rover-level ``data`` (:class:`validation.rover_measured.RoverLevelData`) and the options, before any
    work; ValueError naming the quantity, its value and what is allowed.

    Examples
    --------
    >>> from validation.rover_level_scarecrow import scarecrow_data
    >>> s = rover_loop_setup(scarecrow_data()[0])
    >>> s.rover, s.soil_name, [f.size for f in s.folds], round(float(np.degrees(s.columns["slope"][s.folds[1][0]])), 6)
    ('scarecrow', 'dry_sand', [4, 3, 3, 3, 3], 6.0)
    >>> u = rover_loop_setup(scarecrow_data()[0], held_out="upper_half")
    >>> u.train(0).size, u.held.size, round(float(np.degrees(u.columns["slope"][u.held[0]])), 6)
    (9, 9, 13.0)
    >>> rover_loop_setup(scarecrow_data()[1])
    Traceback (most recent call last):
    ...
    ValueError: ...: the rover loop needs slip against slope ('slope_deg' and 'slip' columns); this file is sinkage_vs_slip
    """
    rule = AcceptanceRule(alpha=alpha, min_gain=min_gain, paired_test=paired_test)
    if isinstance(max_effects, bool) or not isinstance(max_effects, int) or max_effects < 0:
        raise ValueError(f"max_effects = {max_effects!r} must be a whole number >= 0")
    for name, value in (("baseline_sobol", baseline_sobol), ("candidate_sobol", candidate_sobol)):
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 64:
            raise ValueError(f"{name} = {value!r} must be a whole number in [0, 64]")
    if held_out not in SCHEMES:
        raise ValueError(f"held_out = {held_out!r} must be one of {', '.join(SCHEMES)}")
    if isinstance(folds, bool) or not isinstance(folds, int) or not 2 <= folds <= 20:
        raise ValueError(f"folds = {folds!r} must be a whole number in [2, 20]")
    unknown = [c for c in candidates if c not in EFFECTS]
    if unknown or len(set(candidates)) != len(candidates):
        raise ValueError(f"candidates {list(candidates)}: unknown or repeated; known: {', '.join(EFFECTS)}")
    if data.kind != "slip_vs_slope":
        raise ValueError(f"{data.source}: the rover loop needs slip against slope ('slope_deg' and 'slip' columns); "
                         f"this file is {data.kind}")
    if data.rover not in ROVERS and not data.rover.endswith(".toml"):
        raise ValueError(f"{data.source}: rover {data.rover!r} is not a shipped rover ({', '.join(ROVERS)}) nor a "
                         "rover file (.toml)")
    name = soil or data.metadata.get("soil") or "dry_sand"
    the_soil = terra.soils.get(name)
    _check_split(data, held_out, folds, alpha)
    order = np.argsort(data.columns["slope"], kind="stable")
    cols = {c: np.asarray(data.columns[c], float)[order] for c in ("slope", "slip", "sinkage") if c in data.columns}
    if np.unique(cols["slope"]).size < data.n_points:
        raise ValueError(f"{data.source}: repeated slopes; the rover loop needs one slip per slope")
    channels, scales = _channels(data.source, cols)
    return RoverLoopSetup(data.source, data.rover, float(data.gravity), name, the_soil, cols, channels, scales,
                          held_out,
                          held_out_folds(data.n_points, held_out, folds), rule, max_effects, tuple(candidates),
                          baseline_sobol, candidate_sobol)


def noise_estimate(x, y) -> float:
    r"""Standard deviation of the noise of ``y`` (sorted by ``x``, distinct x) from the data alone, by the
    difference-based estimator of Gasser, Sroka & Jennen-Steinmetz (1986, Biometrika 73, 625-633, Eqs. 2-3):
    each interior point against the line through its neighbours,

    .. math:: \tilde e_i = a_i y_{i-1} + b_i y_{i+1} - y_i, \quad a_i = \frac{x_{i+1} - x_i}{x_{i+1} - x_{i-1}},
              \quad b_i = 1 - a_i, \qquad
              \hat\sigma^2 = \frac{1}{n - 2} \sum_i \frac{\tilde e_i^2}{a_i^2 + b_i^2 + 1}

    (unbiased for a curve that is linear between neighbours; the curvature adds a bias of order h^4 y''^2).

    Examples
    --------
    >>> x = np.linspace(0.0, 1.0, 400)
    >>> y = 0.3 * x + 0.01 * np.random.default_rng(0).standard_normal(400)
    >>> round(noise_estimate(x, y), 3), noise_estimate(x, 0.3 * x) < 1e-15
    (0.01, True)
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    a = (x[2:] - x[1:-1]) / (x[2:] - x[:-2])
    b = 1.0 - a
    # e_i = a_i y_(i-1) + b_i y_(i+1) - y_i
    e = a * y[:-2] + b * y[2:] - y[1:-1]
    # sigma^2 = mean of e_i^2 / (a_i^2 + b_i^2 + 1)
    return float(math.sqrt(np.mean(e ** 2 / (a ** 2 + b ** 2 + 1.0))))


def _channels(source, cols):
    """(channels, scales): slip alone, or slip and sinkage when at least MIN_TRAIN slopes carry a sinkage; the
    sinkage's unit is SLIP_SCALE times the ratio of the channels' noise estimates (module docstring)."""
    if "sinkage" not in cols or np.count_nonzero(np.isfinite(cols["sinkage"])) < MIN_TRAIN:
        cols.pop("sinkage", None)
        return (CHANNEL,), {CHANNEL: SLIP_SCALE}
    ok = np.isfinite(cols["sinkage"])
    sigma_z = noise_estimate(cols["slope"][ok], cols["sinkage"][ok])
    sigma_s = noise_estimate(cols["slope"], cols[CHANNEL])
    # zero to round-off (1e-9 of the channel's size): the channel lies on a straight line
    if not (sigma_z > 1e-9 * np.max(np.abs(cols["sinkage"][ok])) and sigma_s > 1e-9 * np.max(np.abs(cols[CHANNEL]))):
        raise ValueError(f"{source}: the noise of the sinkage ({sigma_z:.3g} m) and of the slip ({sigma_s:.3g}) "
                         "estimated from the data must be > 0 to weigh the two channels (a channel on a straight "
                         "line carries no noise to weigh it by); leave the sinkage column out")
    # sigma_z' = sigma_s' sigma_z / sigma_s: each channel weighs by its noise
    return (CHANNEL, "sinkage"), {CHANNEL: SLIP_SCALE, "sinkage": SLIP_SCALE * sigma_z / sigma_s}


def _check_split(data, scheme, folds, alpha):
    """Enough slopes for the scheme: min_held_out(alpha) held out, MIN_TRAIN in every training set."""
    n, need = data.n_points, min_held_out(alpha)
    if scheme == "kfold":
        held, train = n - 2, n - math.ceil((n - 2) / folds)
        fewest = max(need + 2, folds + 2, MIN_TRAIN + 1)
        what = f"{folds}-fold over the slopes"
    else:
        held, train = n - n // 2, n // 2
        fewest = max(2 * need - 1, 2 * MIN_TRAIN)
        what = "the upper half held out"
    if held < need or train < MIN_TRAIN or held < len(held_out_folds(n, scheme, folds)):
        raise ValueError(f"{data.source}: {n} slopes are too few for {what}: at least {need} slopes must be held out "
                         f"(a paired test of fewer cannot reach p < alpha = {alpha}) and every training set must "
                         f"hold at least {MIN_TRAIN}; give at least {fewest} slopes")
