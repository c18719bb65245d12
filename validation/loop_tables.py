"""The loop report's tables (HTML): errors before and after, fitted parameters, diagnosis, the loop's steps, the
effects accepted, the plate fit. Used by :mod:`validation.loop_report` and :mod:`validation.rover_loop_report`.
"""
from __future__ import annotations

import numpy as np

from validation import html as H
from validation.measured import SI_UNITS
from validation.wheel_model import BASELINE_UNITS

__all__ = ["error_table", "parameter_table", "diagnosis_table", "steps_table", "effects_table", "plates_table"]


def error_table(result) -> str:
    """Held-out RMSE per channel before and after, and normalised by the channel scale.

    Parameters
    ----------
    result : LoopResult

    Returns
    -------
    str
        HTML table, one row per channel.

    Examples
    --------
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> result = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> s = error_table(result)
    >>> s.count("<tr>") - 1, "<td>sinkage</td><td>m</td>" in s
    (3, True)
    >>> s.count("<td>+0.0 %</td>")   # no effect added: final model = baseline
    3
    """
    rows = []
    for c in result.channels:
        b, f = result.baseline.rmse[c], result.final.rmse[c]
        change = f"{100 * (f - b) / b:+.1f} %" if np.isfinite(b) and np.isfinite(f) and b > 0 else "-"
        rows.append([c, SI_UNITS[c], b, f, result.baseline.nrmse[c], result.final.nrmse[c], change])
    return H.table(["channel", "unit", "RMSE before", "RMSE after", "NRMSE before", "NRMSE after", "change"], rows,
                   "Held-out (cross-validated) error per channel: baseline vs final model. NRMSE = RMSE / standard "
                   "deviation of the measured channel.")


def parameter_table(cv, caption: str) -> str:
    """Parameters of a fit: value, standard error (Jacobian), unit, fitted or fixed.

    Parameters
    ----------
    cv : CrossValidation
        Its full-data fit and model supply values, standard errors and units.
    caption : str

    Returns
    -------
    str
        HTML table, one row per parameter; a notice follows when some are poorly identified.

    Examples
    --------
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> result = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> s = parameter_table(result.baseline, "Baseline.")
    >>> s.count("<tr>") - 1 == len(result.baseline.fit.values), s.count("<td>fitted</td>")
    (True, 1)
    >>> "<tr><td>phi</td>" in s and "<td>rad</td><td>fitted</td>" in s
    True
    """
    units = {p.name: p.unit for p in cv.model.parameters}
    rows = []
    for k, v in cv.fit.values.items():
        status = ("fitted, on its bound" if k in cv.fit.at_bound else "fitted") if k in cv.fit.stderr else "fixed"
        rows.append([k, v, cv.fit.stderr.get(k), units.get(k, BASELINE_UNITS.get(k, "")), status])
    text = H.table(["parameter", "value", "std. error", "unit", "status"], rows, caption)
    conv = cv.fit.convergence
    if conv is not None:
        text += H.paragraph(f"Multi-start fit: {conv.n_agree} of {conv.n_starts} starts reached the best cost "
                            f"{conv.best_cost:.5g} (within {100 * conv.agreement:.0f} %), best from "
                            f"'{conv.labels[conv.best]}'; {sum(conv.converged)} of {conv.n_starts} starts converged "
                            f"within the budget, {sum(conv.nfev)} iterations in all.")
    if cv.fit.poorly_identified:
        text += H.notice("Poorly identified by these data: " + "; ".join(cv.fit.poorly_identified))
    return text


def diagnosis_table(tests, caption: str) -> str:
    """The diagnosis: statistic, raw and Holm-adjusted p-value, verdict.

    Parameters
    ----------
    tests : list of StructureTest
        From :func:`validation.diagnosis.diagnose`.
    caption : str

    Returns
    -------
    str
        HTML table, one row per test.

    Examples
    --------
    >>> import numpy as np
    >>> from validation.diagnosis import diagnose
    >>> x = np.linspace(0.0, 1.0, 20)
    >>> tests = diagnose({"sinkage": 0.01 * x}, {"slip": x})
    >>> s = diagnosis_table(tests, "Residuals.")
    >>> s.count("<tr>") - 1 == len(tests), "<caption>Residuals.</caption>" in s, "<td>yes</td>" in s
    (True, True, True)
    """
    rows = [[t.channel, t.covariate, t.test, t.statistic, t.p_value, t.p_adjusted, t.structured] for t in tests]
    return H.table(["channel", "covariate", "test", "statistic", "p", "p (Holm)", "structured"], rows, caption)


def steps_table(result) -> str:
    """Every candidate tried, with its parameters, held-out score and verdict.

    Parameters
    ----------
    result : LoopResult

    Returns
    -------
    str
        HTML table, one row per :class:`~validation.loop.LoopStep`.

    Examples
    --------
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> result = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> s = steps_table(result)
    >>> result.steps, s.count("<tr>")   # no candidate tried: the header row only
    ([], 1)
    """
    rows = []
    for s in result.steps:
        pars = "; ".join(_parameter_text(k, v) for k, v in s.parameters.items())
        lr = s.likelihood_ratio or {}
        rows.append([s.iteration, s.effect, s.stage, (s.score_test or {}).get("p_value"), pars, s.score,
                     f"{100 * s.gain:+.1f} %" if s.gain is not None else "-", s.p_value, lr.get("statistic"),
                     lr.get("p_value"), s.delta_aic, s.accepted, s.reason])
    return H.table(["iteration", "candidate", "stage", "score-test p", "parameters (95 % profile interval)",
                    "held-out score E", "gain (a)", "Wilcoxon p (b)", "likelihood ratio", "LR p (d)",
                    "Delta AIC (c)", "accepted", "reason"], rows,
                   "Candidates at each iteration (the diagnosis pointed at them): screened by a score test at the "
                   "current optimum, the best fitted by multi-start and judged against the current model refitted "
                   "from their own optimum.")


def _parameter_text(name, v) -> str:
    """'name = value +- stderr unit [lo, hi]' of a step's parameter record."""
    text = f"{name} = {H.fmt(v['value'])} +- {H.fmt(v['stderr'], 2)} {v['unit']}"
    iv = v.get("interval")
    if iv:
        text += f" [{H.fmt(iv['lower'], 3)}{' (bound)' if iv['lower_on_bound'] else ''}, " \
                f"{H.fmt(iv['upper'], 3)}{' (bound)' if iv['upper_on_bound'] else ''}]"
    if v.get("at_bound"):
        text += " (on its bound)"
    if v.get("held"):
        text += " (held at its null: these data have no row it acts on)"
    return text


def effects_table(result) -> str:
    """The accepted effects: what each says about the data, its law, parameters with profile intervals.

    Examples
    --------
    >>> from validation.loop import run_loop
    >>> from validation.synthetic import synthetic_data
    >>> result = run_loop(synthetic_data(n_points=8), folds=2, fitted=("phi",), max_effects=0, workers=1)
    >>> effects_table(result).count("<tr>")   # none accepted: the header row only
    1
    """
    rows = []
    for e in result.effects:
        pars = "; ".join(_parameter_text(k, v) for k, v in e.parameters.items())
        lr = e.likelihood_ratio
        rows.append([e.name, e.description + (f" ({e.preference})" if e.preference else ""), e.law, pars,
                     f"{lr['statistic']:.3g} (p = {lr['p_value']:.2g})"])
    return H.table(["effect", "finding", "law", "parameters +- std. error [95 % profile-likelihood interval]",
                    "likelihood ratio"], rows,
                   "Effects accepted: standard errors from the Jacobian, intervals from the profile likelihood "
                   "(the other parameters refitted at each point; an end on a bound means the data do not reject "
                   "the bound).")


def plates_table(plates) -> str:
    """The Bekker plate fit the loop started from (values, Jacobian and jackknife standard errors).

    Parameters
    ----------
    plates : BekkerFit

    Returns
    -------
    str
        HTML table with rows k_c, k_phi, n.

    Examples
    --------
    >>> import numpy as np
    >>> from validation.plate_fit import BekkerFit
    >>> se = {"k_c": 10.0, "k_phi": 2.0e4, "n": 0.01}
    >>> fit = BekkerFit(k_c=-500.0, k_phi=1.5e6, n=1.25, stderr=se, stderr_jackknife=se, correlation=np.eye(3),
    ...                 rmse=120.0, n_points=300, n_runs=6, n_excluded=12, condition_number=40.0,
    ...                 poorly_identified=())
    >>> s = plates_table(fit)
    >>> "<tr><td>k_phi</td><td>1.5e+06</td><td>2e+04</td><td>2e+04</td>" in s, s.count("<tr>") - 1
    (True, 3)
    >>> "from 6 plate records (300 samples, 12 excluded), pressure RMSE 120 Pa" in s
    True
    """
    se, sj = plates.stderr, plates.stderr_jackknife
    rows = [[k, getattr(plates, k), se[k], sj[k], u] for k, u in (("k_c", "N/m^(n+1)"), ("k_phi", "N/m^(n+2)"),
                                                                   ("n", "-"))]
    return H.table(["parameter", "value", "std. error (Jacobian)", "std. error (leave-one-record-out)", "unit"], rows,
                   f"Bekker Eq. (1) from {plates.n_runs} plate records ({plates.n_points} samples, {plates.n_excluded} "
                   f"excluded), pressure RMSE {plates.rmse:.4g} Pa.")
