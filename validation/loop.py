"""The closed loop: fit the baseline, cross-validate, diagnose the held-out residuals, add the effect that
explains them, repeat until no candidate helps.

1. **Baseline**: terra's steady-state Wong–Reece wheel (:mod:`validation.wheel_model`) with the physics the file
   declares (slip angle, velocity, pass index, grousers: :mod:`validation.loop_setup`), fitted by multi-start
   least squares run to convergence (:mod:`validation.multistart`: the declared soil plus Sobol starts; how many
   starts reached the best cost is reported, a fit reached by fewer than two is flagged). With plate tests
   k_eq and n come from the plates and c, phi, K are fitted to the wheel.
2. **Held-out residuals**: K-fold cross-validation (:mod:`validation.crossval`), the same folds for every model.
3. **Diagnosis**: bias t test and polynomial F tests against every covariate, Holm-adjusted
   (:mod:`validation.diagnosis`).
4. **Candidates** (:mod:`validation.candidates`): the library effects and the parameter-dependence family
   (:mod:`validation.dependence`) that match a structured pair, screened by a score test at the current optimum;
   the picked ones fitted by multi-start, judged by the rule of :mod:`validation.acceptance` against the current
   model refitted from their own optimum (:mod:`validation.trial`): held-out gain >= ``min_gain``, paired
   Wilcoxon p < ``alpha``, Delta AIC < 0, and the likelihood-ratio test of the effect's null at ``alpha``. The
   passing candidate with the lowest held-out score is accepted (a named physical effect within the held-out
   noise of it is preferred).
5. **Report**: held-out RMSE per channel before and after, the effects with their parameters, standard errors
   and profile-likelihood intervals (:mod:`validation.intervals`), every candidate's verdict, the rows the model
   could not carry, and the structured pairs that remain (``unexplained``).

Symbols
-------
=======  ================  ===================================================  ======
symbol   Python name       meaning                                              unit
=======  ================  ===================================================  ======
E        ``score``         mean normalised squared held-out error               -
S        ``cost``          sum of squared normalised residuals (full fit)       -
Lambda   ``lr``            likelihood ratio of candidate against reference      -
=======  ================  ===================================================  ======
"""
from __future__ import annotations

import dataclasses
import sys
import time

from validation.acceptance import ALPHA, MIN_GAIN, AcceptanceRule
from validation.candidates import MAX_BATCHES, MAX_FITTED, SCREEN_ALPHA, batches, candidates, rank, screen
from validation.crossval import FAILED_LOSS, CrossValidation, cross_validate_many
from validation.diagnosis import diagnose
from validation.fitting import Budget
from validation.intervals import LEVEL, profile_intervals
from validation.loop_records import EffectRecord, LoopStep, effect_record, step_of
from validation.loop_setup import DEFAULT_SOIL, prepare, wheel_and_soil  # noqa: F401 (public here too)
from validation.measured import SI_UNITS, MeasuredData
from validation.multistart import AGREEMENT, MIN_AGREEING, N_SPACE, FitJob, fit_many, starts_for
from validation.parallel import make_executor, resolve_workers
from validation.trial import choose, run_trials, screened_out
from validation.wheel_model import BASELINE_UNITS

ACCEPTANCE_RULE = ("a candidate is judged against the current model refitted from the candidate's own optimum "
                   "with the effect at its null (the better of that and the current fit); it passes if (a) its "
                   "held-out score E drops >= min_gain, (b) a one-sided Wilcoxon signed-rank test on paired "
                   "per-point held-out losses (channels the effect acts on) gives p < alpha, (c) Delta AIC < 0 and "
                   "(d) the likelihood-ratio test of the effect's null value (one Gaussian variance per channel, "
                   "chi2 with the effect's parameter count) gives p < alpha; the passing candidate with the lowest "
                   "E is accepted, a named physical effect within two standard errors of it preferred")
DIAGNOSIS_RULE = ("bias t test and polynomial (degree <= 3) F tests against every covariate, Holm-adjusted, "
                  "structured if p_adjusted < alpha")


@dataclasses.dataclass(frozen=True, repr=False)
class LoopResult:
    """Outcome of :func:`run_loop` (see :meth:`to_json` for the loop.json layout).

    Attributes
    ----------
    data : MeasuredData
    channels : tuple of str
    scales : dict of str -> float
        Channel scales sigma_c (standard deviation of the measured channel).
    folds : list of ndarray
    baseline, final : CrossValidation
    diagnoses : list of list of StructureTest
        Diagnosis of the baseline, then after every accepted effect (last one = final model).
    steps : list of LoopStep
    effects_added : tuple of str
    unexplained : list of dict
        ``{"channel", "covariate"}`` of the structured pairs left in the final diagnosis.
    notes : tuple of str
        Assumptions made (start soil, missing metadata, declared physics, plate transfer), rows not modelled.
    settings : dict
    runtime_s : float
    effects : tuple of EffectRecord
        Each accepted effect: law, meaning, parameters with standard errors and profile-likelihood intervals.
    rows_not_modelled : dict
        Rows (0-based) the baseline and final models cannot carry, on the full-data fit and held out.

    Examples
    --------
    A loop with no effect allowed (``max_effects=0``): the final model is the baseline.

    >>> from validation.synthetic import synthetic_data
    >>> r = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> r.n_points, r.effects_added, r.final is r.baseline, len(r.folds)
    (8, (), True, 2)
    >>> doc = r.to_json()
    >>> doc["baseline"]["model"], sorted(doc["baseline"]["parameters"])
    ('baseline', ['K', 'a_0', 'a_1', 'c', 'k_eq', 'n', 'phi'])
    >>> doc["baseline"]["parameters"]["phi"]["fitted"], doc["baseline"]["parameters"]["c"]["fitted"]
    (True, False)
    >>> doc["baseline"]["convergence"]["n_starts"] >= 2, doc["baseline"]["at_bound"]
    (True, [])
    >>> repr(r).startswith("LoopResult(n_points=8, effects_added=[], rmse_before=(drawbar_pull=")
    True
    """

    data: MeasuredData
    channels: tuple
    scales: dict
    folds: list
    baseline: CrossValidation
    final: CrossValidation
    diagnoses: list
    steps: list
    effects_added: tuple
    unexplained: list
    notes: tuple
    settings: dict
    runtime_s: float
    effects: tuple = ()
    rows_not_modelled: dict = dataclasses.field(default_factory=dict)

    @property
    def n_points(self) -> int:
        """Rows of the data set."""
        return self.data.n_points

    def to_json(self) -> dict:
        """The loop.json content (plain JSON types)."""
        return {
            "source": self.data.source, "n_points": self.n_points, "channels": list(self.channels),
            "units": {c: SI_UNITS[c] for c in self.channels}, "scales": self.scales,
            "folds": len(self.folds), "settings": self.settings, "notes": list(self.notes),
            "baseline": _model_json(self.baseline),
            "diagnosis": [t.as_dict() for t in self.diagnoses[0]],
            "diagnosis_final": [t.as_dict() for t in self.diagnoses[-1]],
            "steps": [s.as_dict() for s in self.steps],
            "effects_added": list(self.effects_added),
            "effects": [e.as_dict() for e in self.effects],
            "final": _model_json(self.final),
            "unexplained": self.unexplained, "rows_not_modelled": self.rows_not_modelled,
            "runtime_s": self.runtime_s,
        }

    def __repr__(self) -> str:
        b = ", ".join(f"{c}={v:.3g}" for c, v in self.baseline.rmse.items())
        f = ", ".join(f"{c}={v:.3g}" for c, v in self.final.rmse.items())
        return (f"LoopResult(n_points={self.n_points}, effects_added={list(self.effects_added)}, "
                f"rmse_before=({b}), rmse_after=({f}), unexplained={self.unexplained})")


def _model_json(cv: CrossValidation) -> dict:
    """A model's loop.json record (``baseline`` / ``final``)."""
    conv = cv.fit.convergence
    return {"model": cv.model.name, "parameters": parameters_json(cv), "rmse": cv.rmse, "nrmse": cv.nrmse,
            "score": cv.score, "poorly_identified": list(cv.fit.poorly_identified),
            "at_bound": list(cv.fit.at_bound), "convergence": conv.as_dict() if conv is not None else None,
            "cost": cv.fit.cost, "rows_not_carried": list(cv.fit.not_carried),
            "rows_not_predicted_held_out": list(cv.not_modelled)}


def parameters_json(cv: CrossValidation) -> dict:
    """Fitted and fixed parameters of a model's full-data fit, with units, standard errors, bound flags.

    Examples
    --------
    >>> from validation.synthetic import synthetic_data
    >>> r = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1, n_starts=1)
    >>> p = parameters_json(r.baseline)
    >>> p["phi"]["fitted"], p["phi"]["unit"], p["k_eq"]["fitted"]
    (True, 'rad', False)
    """
    units = {p.name: p.unit for p in cv.model.parameters}
    out = {}
    for k, v in cv.fit.values.items():
        out[k] = {"value": float(v), "stderr": cv.fit.stderr.get(k), "unit": units.get(k, BASELINE_UNITS.get(k, "")),
                  "fitted": k in cv.fit.stderr, "at_bound": k in cv.fit.at_bound}
    return out


def run_loop(data: MeasuredData, *, soil: str | None = None, plates=None, folds: int = 5, alpha: float = ALPHA,
             min_gain: float = MIN_GAIN, max_effects: int = 4, fitted: tuple | None = None,
             max_nfev: int | None = None, seed: int = 0, progress=None, workers: int | None = None,
             n_starts: int = N_SPACE, intervals: bool = True) -> LoopResult:
    """Run the loop on measured single-wheel data.

    Parameters
    ----------
    data : MeasuredData
    soil : str, optional
        Start soil from :mod:`terra.soils` (overrides the file's ``soil`` key).
    plates : BekkerFit, optional
        Plate fit: fixes k_eq = k_c / b + k_phi and n, so that only c, phi, K are fitted to the wheel.
    folds : int
        K of the K-fold cross-validation, a whole number in [2, n_points].
    alpha, min_gain : float
        Significance level (diagnosis and acceptance) and minimum relative gain of the held-out score.
    max_effects : int
        Stop after this many accepted effects.
    fitted : tuple of str, optional
        Baseline parameters to fit (default: c, phi, K with plates; k_eq, n, c, phi, K without, n only when
        sinkage is measured; plus the declared physics' parameters).
    max_nfev : int, optional
        Cap on the iterations of each least-squares run (default: the convergence budget of
        :class:`validation.fitting.Budget`, a safety net only).
    seed : int
        Seed of the folds and of the Sobol starts.
    progress : callable(str), optional
        Called with progress messages (the CLI prints them to stderr).
    workers : int, optional
        Worker processes for the independent fits (default: min(2, cores); 1 runs in-line).
    n_starts : int
        Sobol starts of the baseline fit (besides the declared soil).
    intervals : bool
        Compute profile-likelihood intervals of the accepted effects' parameters.

    Returns
    -------
    LoopResult

    Examples
    --------
    >>> from validation.synthetic import synthetic_data
    >>> r = run_loop(synthetic_data("offset_drawbar_pull", n_points=16, seed=0), folds=2, fitted=("phi",),
    ...              max_effects=1, workers=1, n_starts=1)
    >>> r.effects_added, r.final.rmse["drawbar_pull"] < 0.5 * r.baseline.rmse["drawbar_pull"]
    (('offset_drawbar_pull',), True)
    >>> r.effects[0].parameters["delta_drawbar_pull"]["interval"]["method"]
    'profile likelihood'

    """
    t0 = time.perf_counter()

    def say(msg: str) -> None:
        if progress is not None:
            progress(f"{msg} [{time.perf_counter() - t0:.1f} s]")

    rule = AcceptanceRule(alpha=alpha, min_gain=min_gain)
    if isinstance(max_effects, bool) or not isinstance(max_effects, int) or max_effects < 0:
        raise ValueError(f"max_effects = {max_effects!r} must be a whole number >= 0")
    if isinstance(n_starts, bool) or not isinstance(n_starts, int) or n_starts < 1:
        raise ValueError(f"n_starts = {n_starts!r} must be a whole number >= 1")
    n_workers = resolve_workers(workers)
    setup = prepare(data, soil, plates, fitted, folds, seed)
    budget = Budget() if max_nfev is None else Budget(max_iterations=int(max_nfev))
    executor = make_executor(n_workers)
    try:
        outcome = _run(setup, rule, budget, executor, max_effects, n_starts, seed, intervals, say)
    finally:
        executor.shutdown()
    baseline, current, diagnoses, steps, added, records, notes = outcome
    unexplained = [{"channel": t.channel, "covariate": t.covariate} for t in diagnoses[-1] if t.structured]
    rows = _rows_not_modelled(baseline, current)
    notes = list(setup.notes) + notes + _row_notes(rows, data.n_points)
    if not added:
        notes.append(_no_effect_note(unexplained, rows, bool(steps), max_effects, diagnoses[-1], alpha))
    settings = {"folds": len(setup.folds), "alpha": alpha, "min_gain": min_gain, "max_effects": max_effects,
                "fitted": list(setup.model.fitted), "start_soil": setup.soil_name, "seed": seed,
                "acceptance_rule": ACCEPTANCE_RULE, "diagnosis_rule": DIAGNOSIS_RULE, "workers": n_workers,
                "n_starts": n_starts, "start_agreement": AGREEMENT, "min_agreeing_starts": MIN_AGREEING,
                "budget": dataclasses.asdict(budget), "screen_alpha": SCREEN_ALPHA, "max_fitted": MAX_FITTED,
                "max_batches": MAX_BATCHES,
                "interval_method": f"profile likelihood, {100 * LEVEL:.0f} %" if intervals else "none",
                "declared": {"lateral": setup.model.declared.lateral, "rate": setup.model.declared.rate,
                             "repetitive": setup.model.declared.repetitive is not None},
                "failed_loss": FAILED_LOSS}
    return LoopResult(data=data, channels=setup.channels, scales=setup.scales, folds=setup.folds,
                      baseline=baseline, final=current, diagnoses=diagnoses, steps=steps, effects_added=tuple(added),
                      unexplained=unexplained, notes=tuple(notes), settings=settings,
                      runtime_s=time.perf_counter() - t0, effects=tuple(records), rows_not_modelled=rows)


def _run(setup, rule, budget, executor, max_effects, n_starts, seed, intervals, say):
    """The loop proper: baseline, then iterations until no candidate passes or max_effects is reached."""
    model = setup.model
    say(f"loop: {setup.data.n_points} points, channels {list(setup.channels)}, {len(setup.folds)} folds, start "
        f"soil '{setup.soil_name}', {len(model.parameters)} baseline parameters fitted")
    job = FitJob(model, setup.columns, setup.channels, setup.scales, starts_for(model, n_space=n_starts, seed=seed),
                 budget)
    base_fit = fit_many([job], executor)[0]
    current = cross_validate_many([(model, base_fit)], setup.columns, setup.channels, setup.scales, setup.folds,
                                  executor, budget)[0]
    conv = base_fit.convergence
    say(f"loop: baseline: {conv.n_agree} of {conv.n_starts} starts reached the best cost {conv.best_cost:.5g}; "
        f"held-out RMSE {_fmt(current.rmse)}")
    baseline, notes = current, []
    if conv.flagged:
        notes.append(f"baseline fit: only {conv.n_agree} of {conv.n_starts} starts reached the best cost (within "
                     f"{100 * AGREEMENT:.0f} %): its optimum may not be the global one")
    diagnoses = [diagnose(current.held_out, setup.covariates, rule.alpha)]
    steps, added, records = [], [], []
    iteration = 1
    while len(added) < max_effects:
        structured = {(t.channel, t.covariate) for t in diagnoses[-1] if t.structured}
        if not structured:
            say("loop: no structure left in the held-out residuals")
            break
        cands = candidates(setup, current.model, structured, slots=max_effects - len(added))
        if not cands:
            say(f"loop: structure {sorted(structured)} matches no candidate")
            break
        screened = screen(setup, current.fit, current.model, cands, executor)
        ranked, unrefined = rank(setup, current.fit, current.model, screened, executor) if screened else ([], [])
        trials, queue, fitted = [], batches(ranked), []
        for batch in queue:
            fitted += batch
            say(f"loop: iteration {iteration}: {len(cands)} candidates, fitting {[c.name for c, _, _ in batch]}")
            new, improved = run_trials(setup, current, batch, rule, executor, budget)
            trials += new
            if improved is not None:
                notes.append(f"iteration {iteration}: the {current.model.name} fit improved from a candidate's "
                             f"optimum (cost {current.fit.cost:.5g} -> {improved.fit.cost:.5g}); candidates judged "
                             "against it")
                if current is baseline:
                    baseline = improved
                current = improved
            if any(t.verdict is not None and t.verdict.accepted for t in new):
                break
        done = {id(entry) for entry in fitted}
        trials += [screened_out(c, s, lr, SCREEN_ALPHA) for c, s, lr in
                   [entry for entry in ranked if id(entry) not in done] + unrefined]
        best, preference = choose(trials, rule.alpha)
        for t in trials:
            say(f"loop: {t.candidate.name}: {t.reason}")
        ivs = {}
        if best is not None and intervals:
            held = best.candidate.held(best.score)
            names = [p.name for p in best.candidate.parameters if p.name not in held]
            say(f"loop: profile-likelihood intervals of {best.candidate.name}")
            ivs = profile_intervals(best.cv.model, setup.columns, setup.channels, setup.scales, best.fit, names,
                                    executor, budget=budget, hold=held)
        steps += [step_of(t, iteration, t is best, ivs if t is best else {}, preference if t is best else "")
                  for t in trials]
        if best is None:
            break
        added += [e.name for e in best.candidate.effects]
        records += [effect_record(e, best, ivs, preference) for e in best.candidate.effects]
        current = best.cv
        diagnoses.append(diagnose(current.held_out, setup.covariates, rule.alpha))
        iteration += 1
    return baseline, current, diagnoses, steps, added, records, notes


def _rows_not_modelled(baseline, final) -> dict:
    """Rows the baseline and final models cannot carry (full-data fit; held out)."""
    return {"baseline_fit": list(baseline.fit.not_carried), "baseline_held_out": list(baseline.not_modelled),
            "final_fit": list(final.fit.not_carried), "final_held_out": list(final.not_modelled),
            "reason": "the fitted soil cannot carry the row's load before the wheel sinks to its axle (theta_1 = pi/2)"}


def _row_notes(rows, n_points) -> list:
    """Notes counting every row left out of the RMSE, and why."""
    out = []
    for key, what in (("baseline_fit", "the baseline's full-data fit"),
                      ("baseline_held_out", "the baseline, held out"),
                      ("final_fit", "the final model's full-data fit"),
                      ("final_held_out", "the final model, held out")):
        r = rows[key]
        if r:
            shown = ", ".join(str(k) for k in r[:12]) + (" ..." if len(r) > 12 else "")
            out.append(f"{len(r)} of {n_points} rows not modelled by {what} (rows {shown}, 0-based): {rows['reason']}; "
                       f"left out of the RMSE and charged {FAILED_LOSS:g} per cell in the held-out score")
    return out


def _no_effect_note(unexplained, rows, tried: bool, max_effects: int, diagnosis, alpha: float) -> str:
    """What 'no effect added' means here, as far as the run saw: never 'follows the baseline' while rows are not
    modelled; 'no candidate passed' only where candidates were judged; no structure is not the noise."""
    missing = sorted(set(rows["baseline_fit"]) | set(rows["baseline_held_out"]))
    if missing:
        return (f"no effect added, and the baseline does not describe all the data: {len(missing)} row(s) could not "
                "be modelled (see the notes above)")
    if unexplained:
        found = ", ".join(f"{u['channel']} ~ {u['covariate']}" for u in unexplained)
        if tried:
            return f"no effect added: no candidate passed the acceptance rule (structure left: {found})"
        if max_effects == 0:
            return f"no effect added: max_effects = 0, no candidate was tried (structure left: {found})"
        return f"no effect added: the structure found ({found}) matches no candidate effect"
    tested = sorted({t.covariate for t in diagnosis} - {"constant"})
    trends = [c for c in tested if "*" not in c]
    pairs = [c for c in tested if "*" in c]
    looked = "a bias" + (f", trends in {', '.join(trends)}" if trends else "") + (
        f", the interactions {', '.join(pairs)}" if pairs else "")
    return (f"no effect added: the held-out residuals show no structure ({looked}; Holm-adjusted p >= {alpha:g}); "
            "whether their size is the measurement noise is not judged (the data carry no noise estimate)")


def _fmt(d: dict) -> str:
    return ", ".join(f"{k} {v:.4g}" for k, v in d.items())


def stderr_progress(msg: str) -> None:
    """Progress printer for the CLI (stderr).

    Parameters
    ----------
    msg : str
        One line, printed to ``sys.stderr`` and flushed at once.

    Examples
    --------
    >>> import contextlib, io; buf = io.StringIO()
    >>> with contextlib.redirect_stderr(buf):
    ...     stderr_progress("iteration 1: 6 candidates")
    >>> buf.getvalue()
    'iteration 1: 6 candidates\\n'
    """
    print(msg, file=sys.stderr, flush=True)
