r"""The loop at rover level: fit the quasi-static rover to a slip-vs-slope test, add the effects the held-out
slopes ask for, by the single-wheel loop's acceptance rule (:mod:`validation.acceptance`).

Baseline
    :class:`validation.rover_loop_model.RoverSlipModel` without effects: the quasi-static climb (rover statics
    with load transfer, terra at every wheel, one common slip) with smooth wheels on fresh soil, the file's soil
    (or ``soil``) with phi and K fitted by :mod:`validation.multistart` (the declared soil and
    :data:`BASELINE_SOBOL` Sobol starts; ``n_agree`` reported). Residuals are slip errors in units of
    :data:`SLIP_SCALE` (the rule's tests are ratios: the scale cancels).

Held-out scheme: fit the lower half, predict the upper half
    The rows sorted by slope, the lower ``n // 2`` are fitted and the upper ones predicted. The slip curve is
    monotone and steepens towards the climb limit: K-fold over slopes would only interpolate between
    neighbours, while a model that holds must extrapolate up the slope, which is what a prediction for an
    untested slope asks of it. The held-out score E is the mean squared normalised error of the upper half; the
    per-slope losses feed the Wilcoxon test, so the upper half needs at least :func:`min_held_out` slopes
    (a one-sided signed-rank test of n pairs cannot reach p < 2^-n).

Candidates and acceptance
    Every effect of :data:`validation.rover_loop_model.EFFECTS` not yet in the model (grousers h_g, slip-sinkage
    n_1, multipass switch, phi or ln K linear in the slope) is fitted on all rows, from the current optimum with
    its parameter moved off its null (a signed one the way the cost falls) and from ``candidate_sobol`` Sobol
    points. Its *reference* is the better of the current fit
    and the current model refitted from the candidate's optimum with the effect at its null (a gain that nested
    model also reaches is the optimizer's). :func:`validation.acceptance.judge_full_fit` (Delta AIC < 0,
    likelihood-ratio p < alpha) screens it on these full-data fits; then the candidate and its reference are
    fitted on the lower half (the reference again the better of the current model's lower-half fit and its refit
    from the candidate's lower-half optimum) and :func:`validation.acceptance.judge` applies the whole rule
    (held-out gain >= min_gain, Wilcoxon p < alpha). Greedy: the accepted candidate with the largest held-out
    gain is added, the rest tried again, up to ``max_effects``.

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python name         meaning                                          unit
=========  ==================  ===============================================  ======
vartheta   ``slope``           slope as the rover's pitch                       rad
s          ``slip``            travel slip                                      1
sigma_s    ``SLIP_SCALE``      slip unit of the normalised residuals            1
S          ``fit.cost``        full-data (or lower-half) cost                   -
E          ``score``           mean squared normalised held-out error           -
Lambda     ``lr.statistic``    likelihood-ratio statistic                       -
=========  ==================  ===============================================  ======
"""
from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

import terra
from rovers.config import ROVERS
from validation.acceptance import AcceptanceRule, delta_aic, describe, judge, judge_full_fit, likelihood_ratio
from validation.fitting import Budget
from validation.multistart import FitJob, fit_many, starts_for
from validation.parallel import make_executor
from validation.rover_loop_model import EFFECTS, RoverSlipModel

__all__ = ["SLIP_SCALE", "BASELINE_SOBOL", "BUDGET", "IMPROVED", "HeldOut", "RoverTrial", "RoverStep",
           "RoverLoopResult", "RoverLoopSetup", "min_held_out", "rover_loop_setup", "run_rover_loop"]

#: slip unit of the normalised residuals
SLIP_SCALE = 0.01
#: Sobol starts of the baseline fit (besides the declared soil)
BASELINE_SOBOL = 4
#: convergence of every fit (relative cost change 1e-5: Lambda moves by about 1e-5 n, far below any threshold)
BUDGET = Budget(tolerance=1.0e-5, evaluations_per_parameter=15)
#: relative cost drop by which a nested refit replaces the current fit as the reference (validation.trial's)
IMPROVED = 1.0e-3
#: the channel fitted
CHANNEL = "slip"
#: step of an effect's parameter off its null for the informed start (fraction of its box)
START_STEP = 0.1


def min_held_out(alpha: float) -> int:
    """Fewest held-out slopes with which a one-sided Wilcoxon test can reach p < alpha (p >= 2^-n).

    Examples
    --------
    >>> min_held_out(0.01), min_held_out(0.05)
    (7, 5)
    """
    return int(math.floor(math.log2(1.0 / alpha))) + 1


@dataclasses.dataclass(frozen=True)
class RoverLoopSetup:
    """What the loop runs on: the rows sorted by slope, the split, the rule, the budget.

    Attributes
    ----------
    source, rover : str
    gravity : float
    soil_name : str
    soil : terra.Soil
    columns : dict
        ``slope`` [rad] and ``slip``, sorted by slope.
    train, test : (k,) int arrays
        Lower and upper half rows.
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
    >>> s.rows(s.test)["slip"].size, s.rule.alpha, s.candidates[0]
    (9, 0.01, 'grousers')
    """

    source: str
    rover: str
    gravity: float
    soil_name: str
    soil: object
    columns: dict
    train: np.ndarray
    test: np.ndarray
    rule: AcceptanceRule
    max_effects: int
    candidates: tuple = tuple(EFFECTS)
    baseline_sobol: int = BASELINE_SOBOL
    candidate_sobol: int = 1

    def rows(self, idx) -> dict:
        """The columns at rows ``idx``."""
        return {k: v[idx] for k, v in self.columns.items()}


def rover_loop_setup(data, soil: str | None = None, alpha: float = 0.01, min_gain: float = 0.1,
                     max_effects: int = 2, candidates=tuple(EFFECTS), baseline_sobol: int = BASELINE_SOBOL,
                     candidate_sobol: int = 1) -> RoverLoopSetup:
    """Check rover-level ``data`` (:class:`validation.rover_measured.RoverLevelData`) and the options, before any
    work; ValueError naming the quantity, its value and what is allowed.

    Examples
    --------
    >>> from validation.rover_level_scarecrow import scarecrow_data
    >>> s = rover_loop_setup(scarecrow_data()[0])
    >>> s.rover, s.soil_name, len(s.train), len(s.test), round(float(np.degrees(s.columns["slope"][s.test[0]])), 6)
    ('scarecrow', 'dry_sand', 9, 9, 13.0)
    >>> rover_loop_setup(scarecrow_data()[1])
    Traceback (most recent call last):
    ...
    ValueError: ...: the rover loop needs slip against slope ('slope_deg' and 'slip' columns); this file is sinkage_vs_slip
    """
    rule = AcceptanceRule(alpha=alpha, min_gain=min_gain)
    if isinstance(max_effects, bool) or not isinstance(max_effects, int) or max_effects < 0:
        raise ValueError(f"max_effects = {max_effects!r} must be a whole number >= 0")
    for name, value in (("baseline_sobol", baseline_sobol), ("candidate_sobol", candidate_sobol)):
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 64:
            raise ValueError(f"{name} = {value!r} must be a whole number in [0, 64]")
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
    order = np.argsort(data.columns["slope"], kind="stable")
    n, need = data.n_points, min_held_out(alpha)
    n_train = n // 2
    if n - n_train < need or n_train < 4:
        raise ValueError(f"{data.source}: {n} slopes are too few to split: the upper half must hold at least {need} "
                         f"slopes (a Wilcoxon test of fewer cannot reach p < alpha = {alpha}) and the lower half "
                         f"at least 4 (three parameters fitted); give at least {max(2 * need - 1, 8)} slopes")
    cols = {"slope": np.asarray(data.columns["slope"], float)[order], "slip": np.asarray(data.columns["slip"],
                                                                                         float)[order]}
    if np.unique(cols["slope"]).size < n:
        raise ValueError(f"{data.source}: repeated slopes; the rover loop needs one slip per slope")
    return RoverLoopSetup(data.source, data.rover, float(data.gravity), name, the_soil, cols, np.arange(n_train),
                          np.arange(n_train, n), rule, max_effects, tuple(candidates), baseline_sobol, candidate_sobol)


@dataclasses.dataclass(frozen=True)
class HeldOut:
    """A model fitted on the lower half, scored on the upper half.

    Attributes
    ----------
    fit : validation.fitting.Fit
        The lower-half fit.
    predicted : (k,) array
        Predicted slip at the held-out slopes.
    losses : (k,) array
        Squared normalised errors there.

    Examples
    --------
    >>> h = HeldOut(None, np.array([0.3, 0.5]), np.array([1.0, 4.0]))
    >>> h.score, h.channel_loss["slip"].tolist(), round(h.rms_slip, 6)
    (2.5, [1.0, 4.0], 0.015811)
    """

    fit: object
    predicted: np.ndarray
    losses: np.ndarray

    @property
    def score(self) -> float:
        """E, the mean squared normalised held-out error."""
        return float(np.mean(self.losses))

    @property
    def rms_slip(self) -> float:
        """RMS held-out slip error [-]."""
        return float(SLIP_SCALE * math.sqrt(self.score))

    @property
    def channel_loss(self) -> dict:
        """Per-slope losses by channel (validation.acceptance's interface)."""
        return {CHANNEL: self.losses}

    @property
    def point_loss(self) -> np.ndarray:
        """Per-slope losses."""
        return self.losses


@dataclasses.dataclass(frozen=True)
class RoverTrial:
    """One candidate at one step: its fits, its reference, the likelihood ratio and the verdict.

    ``stage``: ``"rejected on the full-data fit"`` (held_out, verdict None) or ``"held out"``.

    Examples
    --------
    >>> from validation.acceptance import LikelihoodRatio
    >>> t = RoverTrial("grousers", None, None, "current fit", LikelihoodRatio(0.1, 1, 0.75),
    ...                "rejected on the full-data fit", "rejected: (c), (d)")
    >>> t.accepted, t.gain
    (False, None)
    """

    effect: str
    fit: object
    reference_fit: object
    reference_label: str
    lr: object
    stage: str
    reason: str
    held_out: HeldOut | None = None
    reference_held_out: HeldOut | None = None
    verdict: object = None

    @property
    def accepted(self) -> bool:
        """The whole rule holds."""
        return bool(self.verdict is not None and self.verdict.accepted)

    @property
    def gain(self):
        """Held-out gain (None when not held out)."""
        return None if self.verdict is None else self.verdict.gain


@dataclasses.dataclass(frozen=True)
class RoverStep:
    """One greedy step: the model it started from, every trial, the effect added (or None).

    Examples
    --------
    >>> RoverStep("baseline", (), None).added is None
    True
    """

    model: str
    trials: tuple
    added: str | None


@dataclasses.dataclass(frozen=True, repr=False)
class RoverLoopResult:
    """The rover loop's run: baseline and final fits and held-out scores, every step, the runtime.

    Attributes
    ----------
    setup : RoverLoopSetup
    baseline, final : validation.rover_loop_model.RoverSlipModel
    baseline_fit, final_fit : validation.fitting.Fit
        Full-data fits.
    baseline_held_out, final_held_out : HeldOut
    steps : tuple of RoverStep
    runtime_s : float
    evaluations : int
        Model evaluations of every fit (solver iterations; Jacobians counted by validation.fitting's rule).

    Examples
    --------
    Made by :func:`run_rover_loop` (minutes on the Scarecrow file):

    >>> from validation.rover_level_scarecrow import scarecrow_data
    >>> r = run_rover_loop(scarecrow_data()[0], workers=2)                     # doctest: +SKIP
    >>> r.effects_added, r.baseline_fit.convergence.n_starts                  # doctest: +SKIP
    ((), 5)
    """

    setup: RoverLoopSetup
    baseline: RoverSlipModel
    final: RoverSlipModel
    baseline_fit: object
    final_fit: object
    baseline_held_out: HeldOut
    final_held_out: HeldOut
    steps: tuple
    runtime_s: float
    evaluations: int

    @property
    def effects_added(self) -> tuple:
        """The accepted effects, in order."""
        return self.final.effects

    def __repr__(self):
        return (f"RoverLoopResult({self.setup.rover}, effects {list(self.effects_added)}, held-out RMS slip "
                f"{self.baseline_held_out.rms_slip:.4f} -> {self.final_held_out.rms_slip:.4f}, "
                f"{self.runtime_s:.0f} s)")


def _fit(executor, jobs):
    return fit_many(jobs, executor)


def _job(setup, model, rows, starts):
    cols = setup.rows(rows)
    return FitJob(model, cols, (CHANNEL,), {CHANNEL: SLIP_SCALE}, tuple(starts), BUDGET)


def _starts(model, informed, n_space=0, seed=0, declared=False):
    return starts_for(model, informed=informed, n_space=n_space, seed=seed, declared=declared)


def _held_out(setup, model, fit) -> HeldOut:
    test = setup.rows(setup.test)
    predicted = model.predict(fit.values, test)[CHANNEL]
    # squared normalised held-out error of each upper-half slope
    losses = ((test[CHANNEL] - predicted) / SLIP_SCALE) ** 2
    return HeldOut(fit, predicted, losses)


def _off_null(setup, model, rows, effect: str, values: dict) -> list:
    """The informed start: the current optimum with the effect's parameter moved off its null by
    :data:`START_STEP` of its box; a signed parameter (null inside its box) is moved the way the cost falls, which
    two model evaluations at +-step tell (the direction a score test would give), so that one start suffices."""
    e = EFFECTS[effect]
    if e.parameter is None:
        return [("current", dict(values))]
    p = e.parameter
    u0 = p.to_unit(e.null)
    up = (f"current, {p.name} + step", dict(values, **{p.name: p.from_unit(min(u0 + START_STEP, 1.0))}))
    if u0 <= START_STEP:
        return [up]
    down = (f"current, {p.name} - step", dict(values, **{p.name: p.from_unit(u0 - START_STEP)}))
    cols = setup.rows(rows)

    def cost(start):
        # S = sum of squared normalised slip residuals at the start
        r = (cols[CHANNEL] - model.predict(start[1], cols)[CHANNEL]) / SLIP_SCALE
        return float(r @ r)

    return [min((up, down), key=cost)]


def _nested(values, current) -> dict:
    """The candidate's optimum restricted to the current model's parameters (the effect at its null)."""
    return {p.name: values[p.name] for p in current.parameters}


def _better(a, b):
    """``(fit, label)`` of the nested refit ``b`` when it beats the current ``a`` by IMPROVED, else ``a``."""
    return (b, "refit from the candidate's optimum") if b.cost < a.cost * (1.0 - IMPROVED) else (a, "current fit")


def _trials(setup, executor, current, current_fit, current_ho, say) -> tuple:
    """Every remaining candidate against the current model (module docstring)."""
    names = [e for e in setup.candidates if e not in current.effects]
    cands = [current.with_effect(e) for e in names]
    everything = np.arange(setup.columns[CHANNEL].size)
    say(f"rover loop: fitting {len(cands)} candidates on all {everything.size} slopes")
    informed = [_off_null(setup, c, everything, e, current_fit.values) for e, c in zip(names, cands)]
    fits = _fit(executor, [_job(setup, c, everything, _starts(c, start, setup.candidate_sobol, seed=3))
                           for c, start in zip(cands, informed)])
    nested = _fit(executor, [_job(setup, current, everything, _starts(current, [("candidate's optimum",
                                                                                 _nested(f.values, current))]))
                             for f in fits])
    trials, pending = [], []
    for e, c, f, nf in zip(names, cands, fits, nested):
        ref, label = _better(current_fit, nf)
        lr = likelihood_ratio(ref, f, EFFECTS[e].dof)
        failed = judge_full_fit(setup.rule, lr)
        if failed:
            reason = (describe(list(failed), setup.rule) + f"likelihood ratio {lr.statistic:.3g} (chi2_{lr.dof} p = "
                      f"{lr.p_value:.2g}), Delta AIC = {delta_aic(lr):.1f}; not held out")
            trials.append(RoverTrial(e, f, ref, label, lr, "rejected on the full-data fit", reason))
        else:
            pending.append((e, c, f, ref, label, lr))
    if pending:
        say(f"rover loop: holding out {[p[0] for p in pending]} (fit the lower half, predict the upper)")
        lower = _fit(executor, [_job(setup, c, setup.train, _starts(c, [("full-data optimum", f.values)] +
                                                                     _off_null(setup, c, setup.train, e,
                                                                               current_ho.fit.values)))
                                for e, c, f, *_ in pending])
        lower_nested = _fit(executor, [_job(setup, current, setup.train,
                                            _starts(current, [("candidate's optimum", _nested(lf.values, current))]))
                                       for lf in lower])
        for (e, c, f, ref, label, lr), lf, lnf in zip(pending, lower, lower_nested):
            ref_fit, _ = _better(current_ho.fit, lnf)
            ref_ho = current_ho if ref_fit is current_ho.fit else _held_out(setup, current, ref_fit)
            ho = _held_out(setup, c, lf)
            v = judge(setup.rule, ref_ho, ho, lr, [CHANNEL])
            trials.append(RoverTrial(e, f, ref, label, lr, "held out", v.reason, ho, ref_ho, v))
    order = {e: k for k, e in enumerate(names)}
    return tuple(sorted(trials, key=lambda t: order[t.effect]))


def run_rover_loop(data, soil: str | None = None, alpha: float = 0.01, min_gain: float = 0.1, max_effects: int = 2,
                   workers: int | None = 1, progress=None, candidates=tuple(EFFECTS),
                   baseline_sobol: int = BASELINE_SOBOL, candidate_sobol: int = 1) -> RoverLoopResult:
    """The rover loop on ``data`` (:class:`validation.rover_measured.RoverLevelData`, slip against slope).

    Parameters
    ----------
    data : RoverLevelData
    soil : str, optional
        Library soil to start from (default the file's ``soil`` key, else ``dry_sand``).
    alpha, min_gain : float
        The rule's thresholds (:class:`validation.acceptance.AcceptanceRule`).
    max_effects : int
        Stop after this many effects.
    candidates : tuple of str
        Effects tried (default all).
    baseline_sobol, candidate_sobol : int
        Sobol starts of the baseline fit and of each candidate's full-data fit (:class:`RoverLoopSetup`).
    workers : int or None
        Processes for the independent fits (1: in-line; None: min(2, cores)).
    progress : callable(str), optional

    Examples
    --------
    About a minute on the shipped Scarecrow file (docs/rover_level.md has the numbers):

    >>> from validation.rover_level_scarecrow import scarecrow_data
    >>> r = run_rover_loop(scarecrow_data()[0], max_effects=0)       # doctest: +SKIP
    >>> r.effects_added                                               # doctest: +SKIP
    ()
    """
    t0 = time.perf_counter()
    setup = rover_loop_setup(data, soil, alpha, min_gain, max_effects, candidates, baseline_sobol, candidate_sobol)
    say = progress or (lambda m: None)
    executor = make_executor(workers)
    try:
        base = RoverSlipModel(setup.rover, setup.soil, setup.gravity)
        everything = np.arange(setup.columns[CHANNEL].size)
        say(f"rover loop: baseline fit (phi, K; {setup.baseline_sobol + 1} starts)")
        base_fit = _fit(executor, [_job(setup, base, everything, _starts(base, (), setup.baseline_sobol,
                                                                         declared=True))])[0]
        lower = _fit(executor, [_job(setup, base, setup.train, _starts(base, [("full-data optimum", base_fit.values)],
                                                                      declared=True))])[0]
        base_ho = _held_out(setup, base, lower)
        current, current_fit, current_ho, steps = base, base_fit, base_ho, []
        for _ in range(max_effects):
            trials = _trials(setup, executor, current, current_fit, current_ho, say)
            accepted = [t for t in trials if t.accepted]
            best = max(accepted, key=lambda t: t.gain) if accepted else None
            steps.append(RoverStep(current.name, trials, None if best is None else best.effect))
            if best is None:
                break
            say(f"rover loop: added {best.effect}: {best.reason}")
            current, current_fit, current_ho = current.with_effect(best.effect), best.fit, best.held_out
            if len(current.effects) == len(setup.candidates):
                break
    finally:
        executor.shutdown()
    fits = [base_fit, lower] + [f for s in steps for t in s.trials for f in (t.fit, t.held_out and t.held_out.fit)
                                if f is not None]
    return RoverLoopResult(setup, base, current, base_fit, current_fit, base_ho, current_ho, tuple(steps),
                           time.perf_counter() - t0, int(sum(f.nfev for f in fits)))
