r"""The loop at rover level: fit the quasi-static rover to a slip-vs-slope test, add the effects the held-out
slopes ask for, by the single-wheel loop's acceptance rule (:mod:`validation.acceptance`).

Baseline
    :class:`validation.rover_loop_model.RoverSlipModel` without effects: the quasi-static climb (rover statics
    with load transfer, terra at every wheel, one common slip) with smooth wheels on fresh soil, the file's soil
    (or ``soil``) with phi and K fitted by :mod:`validation.multistart` (the declared soil and
    :data:`BASELINE_SOBOL` Sobol starts; ``n_agree`` reported). Residuals are slip errors in units of
    :data:`SLIP_SCALE` (the rule's tests are ratios: the scale cancels). A file with the mean wheel sinkage at each
    slope adds the channel ``sinkage`` (and k_phi to the fitted baseline, which sets the sinkage's level); its
    scale is SLIP_SCALE times the ratio of the two channels' noise, each estimated from the data alone by the
    difference-based estimator of Gasser, Sroka & Jennen-Steinmetz (1986) (:func:`noise_estimate`), so that the
    fit weighs each channel by its noise (weighted least squares), whatever the model; the likelihood ratio carries
    one residual
    variance per channel (the scales cancel in it).

Held-out scheme: K-fold over the slopes, interleaved (default), or the upper half predicted from the lower
    ``held_out="kfold"``: the rows sorted by slope, the lowest and the highest slope stay in every training set
    and interior row k (1 <= k <= n - 2) is held out in fold (k - 1) mod K (``folds``, default :data:`FOLDS`):
    every training set spans the whole slope range and every interior slope is predicted once, inside the range
    its fit saw, by a model that did not see it (a test of the curve's shape; holding out the highest slope would
    ask a fit to extrapolate towards the climb limit, where a small change of the parameters moves the slope at
    which the rover embeds, slip 1, past a measured slope: one such cell outweighs every other). The curvature of the slip curve near the climb limit is where the candidate
    effects differ from a change of phi and K: a scheme whose training sets never reach the high-slip end
    cannot identify them (the upper-half scheme on synthetic data: 0 of 12 hidden effects named, because the
    lower half, slips below 0.2, leaves n_1 or the rut's gain unidentified). ``held_out="upper_half"``: the
    lower ``n // 2`` slopes fitted, the upper ones predicted, a test of extrapolation up the slope, kept as an
    option. The held-out score E is the mean squared normalised error over the held-out slopes; their per-slope
    losses feed the paired test (b), so at least :func:`min_held_out` slopes must be held out (a one-sided
    sign-flip or signed-rank test of n pairs cannot reach p < 2^-n).

Candidates and acceptance
    Every effect of :data:`validation.rover_loop_model.EFFECTS` not yet in the model (grousers h_g, slip-sinkage
    n_1, multipass switch, phi or ln K linear in the slope) is fitted on all rows, from the current optimum with
    its parameter moved off its null (a signed one the way the cost falls) and from ``candidate_sobol`` Sobol
    points. Its *reference* is the better of the current fit
    and the current model refitted from the candidate's optimum with the effect at its null (a gain that nested
    model also reaches is the optimizer's). :func:`validation.acceptance.judge_full_fit` (Delta AIC < 0,
    likelihood-ratio p < alpha) screens it on these full-data fits; then the candidate and its reference are
    fitted on each training set (the reference, fold by fold, the better of the current model's fold fit and its
    refit from the candidate's fold optimum) and :func:`validation.acceptance.judge` applies the whole rule
    (held-out gain >= min_gain, the paired test's p < alpha). Criterion (b)'s paired test is the exact sign-flip
    test of the per-slope loss drops (:func:`validation.acceptance.sign_flip_p`, ``paired_test="sign_flip"``, the
    default here; the single-wheel loop's Wilcoxon test with ``paired_test="wilcoxon"``): on the 7-15 held-out
    slopes of a rover test Wilcoxon's ranks decide without the sizes of the drops. Measured on synthetic data
    (docs/rover_level.md) the two make the same decision in all held-out trials but those of one case, where
    Wilcoxon names the wrong effect. Greedy: the accepted candidate with the largest held-out gain is added, the
    rest tried again, up to ``max_effects``.

Symbol table
------------
=========  ==================  ===============================================  ======
symbol     Python name         meaning                                          unit
=========  ==================  ===============================================  ======
vartheta   ``slope``           slope as the rover's pitch                       rad
s          ``slip``            travel slip                                      1
sigma_s    ``SLIP_SCALE``      slip unit of the normalised residuals            1
S          ``fit.cost``        full-data (or training-set) cost                -
E          ``score``           mean squared normalised held-out error           -
Lambda     ``lr.statistic``    likelihood-ratio statistic                       -
=========  ==================  ===============================================  ======
"""
from __future__ import annotations

import dataclasses
import functools
import math
import time

import numpy as np

from validation.acceptance import delta_aic, describe, judge, judge_full_fit, likelihood_ratio
from validation.fitting import PENALTY, Budget, residual_vector
from validation.multistart import FitJob, fit_many, starts_for
from validation.parallel import make_executor
from validation.rover_diagnosis import rover_diagnosis
from validation.rover_loop_model import EFFECTS, RoverSlipModel
# the setup (data checked, channels, folds) lives in its own module; its names stay importable from here
from validation.rover_loop_setup import (BASELINE_SOBOL, CHANNEL, FOLDS, MIN_TRAIN, SCHEMES, SLIP_SCALE,  # noqa: F401
                                         RoverLoopSetup, held_out_folds, min_held_out, noise_estimate,
                                         rover_loop_setup)

__all__ = ["SLIP_SCALE", "BASELINE_SOBOL", "BUDGET", "IMPROVED", "FOLDS", "SCHEMES", "POWER_SLOPES", "power_note",
           "held_out_folds",
           "noise_estimate", "HeldOut", "RoverTrial", "RoverStep",
           "RoverLoopResult", "RoverLoopSetup", "min_held_out", "rover_loop_setup", "run_rover_loop"]

#: convergence of every fit (relative cost change 1e-5: Lambda moves by about 1e-5 n, far below any threshold)
BUDGET = Budget(tolerance=1.0e-5, evaluations_per_parameter=15)
#: relative cost drop by which a nested refit replaces the current fit as the reference (validation.trial's)
IMPROVED = 1.0e-3
#: step of an effect's parameter off its null for the informed start (fraction of its box)
START_STEP = 0.1
#: fewer slopes than this and the loop says that an effect it did not name may still be there (measured:
#: benchmarks/bench_rover_loop.py, docs/rover_level.md)
POWER_SLOPES = 25


def power_note(n_slopes: int):
    """What a verdict of "no effect" is worth with ``n_slopes`` slopes: a sentence below :data:`POWER_SLOPES`,
    None from there on.

    Examples
    --------
    >>> power_note(25) is None, power_note(18).startswith("18 slopes")
    (True, True)
    """
    if n_slopes >= POWER_SLOPES:
        return None
    return (f"{n_slopes} slopes: a candidate not accepted is not shown absent. An effect that bends only the upper "
            f"part of the slip curve is carried by few held-out slopes there, and the point-by-point criterion (b) "
            f"often refuses it below {POWER_SLOPES} slopes (synthetic benchmark, docs/rover_level.md)")


@dataclasses.dataclass(frozen=True)
class HeldOut:
    """A model fitted on each fold's training set, scored on the slopes it held out.

    Attributes
    ----------
    fits : tuple of validation.fitting.Fit
        One fit per fold.
    rows : (k,) int array
        The held-out rows, in slope order (:attr:`RoverLoopSetup.held`).
    predicted : dict of str -> (k,) array
        Predicted channels at those rows, each row by the fit of the fold that held it out.
    losses : dict of str -> (k,) array
        Squared normalised errors there (0 where the channel is not measured; PENALTY^2 where the model gives
        no value, the fit's charge: the rover embeds).
    scales : dict of str -> float
        The channels' residual units.

    Examples
    --------
    >>> h = HeldOut((None,), np.array([3, 4]), {"slip": np.array([0.3, 0.5])}, {"slip": np.array([1.0, 4.0])},
    ...             {"slip": 0.01})
    >>> h.score, h.channel_loss["slip"].tolist(), round(h.rms_slip, 6), h.rms_sinkage
    (2.5, [1.0, 4.0], 0.015811, None)
    """

    fits: tuple
    rows: np.ndarray
    predicted: dict
    losses: dict
    scales: dict

    @property
    def score(self) -> float:
        """E, the mean squared normalised held-out error over every channel's cells."""
        return float(np.mean(np.concatenate(list(self.losses.values()))))

    def rms(self, channel):
        """RMS held-out error of ``channel`` in its unit (slip 1, sinkage m), or None if it is not a channel."""
        if channel not in self.losses:
            return None
        return float(self.scales[channel] * math.sqrt(np.mean(self.losses[channel])))

    @property
    def rms_slip(self) -> float:
        """RMS held-out slip error [-]."""
        return self.rms(CHANNEL)

    @property
    def rms_sinkage(self):
        """RMS held-out sinkage error [m], or None without a sinkage channel."""
        return self.rms("sinkage")

    @property
    def channel_loss(self) -> dict:
        """Per-slope losses by channel (validation.acceptance's interface)."""
        return self.losses

    @property
    def point_loss(self) -> np.ndarray:
        """Per-slope losses summed over the channels."""
        return sum(self.losses.values())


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

    @functools.cached_property
    def baseline_diagnosis(self) -> list:
        """:func:`validation.rover_diagnosis.rover_diagnosis` of the baseline's held-out residuals (computed once:
        loop.json, the report and the CLI read it)."""
        return rover_diagnosis(self.setup, self.baseline_held_out)

    @functools.cached_property
    def final_diagnosis(self) -> list:
        """The same diagnosis of the final model's held-out residuals."""
        return rover_diagnosis(self.setup, self.final_held_out)

    def __repr__(self):
        return (f"RoverLoopResult({self.setup.rover}, effects {list(self.effects_added)}, held-out RMS slip "
                f"{self.baseline_held_out.rms_slip:.4f} -> {self.final_held_out.rms_slip:.4f}, "
                f"{self.runtime_s:.0f} s)")


def _fit(executor, jobs):
    return fit_many(jobs, executor)


def _job(setup, model, rows, starts):
    cols = setup.rows(rows)
    return FitJob(model, cols, setup.channels, setup.scales, tuple(starts), BUDGET)


def _starts(model, informed, n_space=0, seed=0, declared=False):
    return starts_for(model, informed=informed, n_space=n_space, seed=seed, declared=declared)


def _held_out(setup, model, fits) -> HeldOut:
    """``model`` with one fit per fold: each fold's held-out slopes predicted by its own fit."""
    n = setup.columns[CHANNEL].size
    predicted = {c: np.full(n, np.nan) for c in setup.channels}
    for rows, fit in zip(setup.folds, fits):
        out = model.predict(fit.values, setup.rows(rows))
        for c in setup.channels:
            predicted[c][rows] = out[c]
    held, losses = setup.held, {}
    for c in setup.channels:
        y, p = setup.columns[c][held], predicted[c][held]
        # squared normalised held-out error of each held-out slope (PENALTY^2: no prediction; 0: not measured)
        loss = np.where(np.isfinite(p), ((y - p) / setup.scales[c]) ** 2, PENALTY ** 2)
        losses[c] = np.where(np.isfinite(y), loss, 0.0)
    return HeldOut(tuple(fits), held, {c: predicted[c][held] for c in setup.channels}, losses, setup.scales)


def _fold_fits(setup, executor, model, starts_of) -> list:
    """One fit of ``model`` per fold, on its training rows; ``starts_of(k)``: the informed starts of fold k."""
    return _fit(executor, [_job(setup, model, setup.train(k), starts_of(k)) for k in range(len(setup.folds))])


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
        # S = sum over the channels of the squared normalised residuals at the start
        r = residual_vector(model, start[1], cols, setup.channels, setup.scales)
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
        say(f"rover loop: holding out {[p[0] for p in pending]} ({setup.description})")
        K = len(setup.folds)
        fold = _fit(executor, [_job(setup, c, setup.train(k), _starts(c, [("full-data optimum", f.values)] +
                                                                    _off_null(setup, c, setup.train(k), e,
                                                                              current_ho.fits[k].values)))
                               for e, c, f, *_ in pending for k in range(K)])
        fold_nested = _fit(executor, [_job(setup, current, setup.train(k % K),
                                           _starts(current, [("candidate's optimum", _nested(cf.values, current))]))
                                      for k, cf in enumerate(fold)])
        for j, (e, c, f, ref, label, lr) in enumerate(pending):
            cand_fits, nested_fits = fold[j * K:(j + 1) * K], fold_nested[j * K:(j + 1) * K]
            ref_fits = [_better(cf, nf)[0] for cf, nf in zip(current_ho.fits, nested_fits)]
            same = all(r is cf for r, cf in zip(ref_fits, current_ho.fits))
            ref_ho = current_ho if same else _held_out(setup, current, ref_fits)
            ho = _held_out(setup, c, cand_fits)
            v = judge(setup.rule, ref_ho, ho, lr, list(setup.channels))
            trials.append(RoverTrial(e, f, ref, label, lr, "held out", v.reason, ho, ref_ho, v))
    order = {e: k for k, e in enumerate(names)}
    return tuple(sorted(trials, key=lambda t: order[t.effect]))


def run_rover_loop(data, soil: str | None = None, alpha: float = 0.01, min_gain: float = 0.1, max_effects: int = 2,
                   workers: int | None = 1, progress=None, candidates=tuple(EFFECTS),
                   baseline_sobol: int = BASELINE_SOBOL, candidate_sobol: int = 1, held_out: str = "kfold",
                   folds: int = FOLDS, paired_test: str = "sign_flip") -> RoverLoopResult:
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
    held_out : str
        ``"kfold"`` (default) or ``"upper_half"`` (module docstring).
    folds : int
        K of the K-fold scheme.
    paired_test : str
        Criterion (b)'s test: ``"sign_flip"`` (default) or ``"wilcoxon"``
        (:class:`validation.acceptance.AcceptanceRule`).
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
    setup = rover_loop_setup(data, soil, alpha, min_gain, max_effects, candidates, baseline_sobol, candidate_sobol,
                             held_out, folds, paired_test)
    say = progress or (lambda m: None)
    executor = make_executor(workers)
    try:
        base = RoverSlipModel(setup.rover, setup.soil, setup.gravity, fit_k_phi="sinkage" in setup.channels)
        everything = np.arange(setup.columns[CHANNEL].size)
        say(f"rover loop: baseline fit (phi, K; {setup.baseline_sobol + 1} starts)")
        base_fit = _fit(executor, [_job(setup, base, everything, _starts(base, (), setup.baseline_sobol,
                                                                         declared=True))])[0]
        base_ho = _held_out(setup, base, _fold_fits(setup, executor, base, lambda k: _starts(
            base, [("full-data optimum", base_fit.values)], declared=True)))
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
    fits = [base_fit, *base_ho.fits] + [f for s in steps for t in s.trials
                                        for f in (t.fit, *(t.held_out.fits if t.held_out else ()))]
    return RoverLoopResult(setup, base, current, base_fit, current_fit, base_ho, current_ho, tuple(steps),
                           time.perf_counter() - t0, int(sum(f.nfev for f in fits)))
