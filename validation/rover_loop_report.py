"""The rover loop's outputs: strict ``loop.json`` (every null with its reason) and ``report.html`` (slip against
slope: data, baseline, final; the candidates' table), and the pieces the validation report reuses.

Curves are the full-data fits evaluated on a fine slope grid over the data's range (:data:`CURVE_POINTS`
slopes); the held-out predictions (each held-out slope by the fit of the fold that left it out: what the
held-out score measures) are drawn as points beside the data. A file with sinkage gets a second row of panels.
"""
from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from rovers import strict_json
from validation import html as H
from validation.acceptance import delta_aic
from validation.loop_tables import diagnosis_table
from validation.rover_diagnosis import structured_pairs, unexplained_sentence
from validation.rover_indication import fails_paired_test_alone, indication, no_indication_reason
from validation.rover_loop import POWER_SLOPES, SLIP_SCALE, power_note
from validation.rover_loop_model import EFFECTS, PITCH_STEPS

__all__ = ["CURVE_POINTS", "Curves", "loop_curves", "rms_all", "rover_loop_document", "candidates_rows",
           "candidates_table", "diagnosis_tables", "loop_figure", "write_rover_loop_report", "interval95"]

#: slopes of the plotted curves
CURVE_POINTS = 40
#: normal quantile of a two-sided 95 % Wald interval
_Z95 = 1.959963984540054


@dataclasses.dataclass(frozen=True)
class Curves:
    """Slip (and sinkage, when fitted) of the baseline and final full-data fits on a fine slope grid (rad).

    Examples
    --------
    >>> c = Curves(np.radians([2.0, 4.0]), {"slip": np.array([0.1, 0.2])}, {"slip": np.array([0.1, 0.25])})
    >>> c.final["slip"][1]
    np.float64(0.25)
    """

    slope: np.ndarray
    baseline: dict
    final: dict
    indicated: dict | None = None


def _indicated_trial(result):
    """The last step's trial of the indicated effect (:func:`validation.rover_indication.indication`), or None."""
    ind = indication(result)
    if ind is None:
        return None
    return next(t for t in result.steps[-1].trials if t.effect == ind.effect)


def loop_curves(result) -> Curves:
    """The curves of ``result`` (a :class:`validation.rover_loop.RoverLoopResult`) on :data:`CURVE_POINTS`
    slopes spanning its data, channel by channel.

    Examples
    --------
    On a loop's result ``r`` (two model evaluations, about a second):

    >>> c = loop_curves(r)                                                    # doctest: +SKIP
    >>> c.slope.size, sorted(c.baseline)                                      # doctest: +SKIP
    (40, ['slip'])
    """
    s = result.setup.columns["slope"]
    grid = {"slope": np.linspace(float(s.min()), float(s.max()), CURVE_POINTS)}

    def curves(model, fit):
        out = model.predict(fit.values, grid)
        return {c: out[c] for c in result.setup.channels}

    t = _indicated_trial(result)
    # the indicated candidate (not added): the final model with its effect, at its full-data fit
    indicated = None if t is None else curves(result.final.with_effect(t.effect), t.fit)
    return Curves(grid["slope"], curves(result.baseline, result.baseline_fit), curves(result.final, result.final_fit),
                  indicated)


def interval95(fit, name):
    """Wald 95 % interval [lo, hi] of a fitted parameter, or None (on a bound: no standard error).

    Examples
    --------
    >>> import types
    >>> fit = types.SimpleNamespace(values={"n_1": 0.4, "h_g": 0.0}, stderr={"n_1": 0.05, "h_g": None})
    >>> [round(x, 4) for x in interval95(fit, "n_1")], interval95(fit, "h_g")
    ([0.302, 0.498], None)
    """
    se = fit.stderr.get(name)
    if se is None or not math.isfinite(se):
        return None
    v = fit.values[name]
    # value +- z_0.975 standard error
    return [v - _Z95 * se, v + _Z95 * se]


def rms_all(fit, channel, scales) -> float:
    """RMS error of ``channel`` over every slope of a full-data ``fit`` (its unit: slip 1, sinkage m).

    Examples
    --------
    >>> import types
    >>> fit = types.SimpleNamespace(channel_cost={"slip": 8.0}, channel_rows={"slip": 2})
    >>> rms_all(fit, "slip", {"slip": 0.01})
    0.02
    """
    # scale * sqrt(S_c / n_c)
    return float(scales[channel] * math.sqrt(fit.channel_cost[channel] / fit.channel_rows[channel]))


def _fit_record(model, fit, ho, scales):
    conv = fit.convergence.as_dict() if fit.convergence is not None else None
    held = {"score": ho.score, "fold_values": [dict(f.values) for f in ho.fits]}
    for c in ho.predicted:
        held.update({f"rms_{c}": ho.rms(c), f"predicted_{c}": ho.predicted[c]})
    return {"model": model.name, "effects": list(model.effects), "values": dict(fit.values),
            "stderr": {p.name: fit.stderr.get(p.name) for p in model.parameters},
            "interval95": {p.name: interval95(fit, p.name) for p in model.parameters},
            "cost": fit.cost, **{f"rms_{c}_all": rms_all(fit, c, scales) for c in scales},
            "convergence": conv, "warnings": list(fit.poorly_identified), "held_out": held}


def _trial_record(t):
    v = t.verdict
    return {"effect": t.effect, "stage": t.stage, "accepted": t.accepted, "values": dict(t.fit.values),
            "stderr": dict(t.fit.stderr), "reference": t.reference_label,
            "likelihood_ratio": t.lr.as_dict(), "delta_aic": delta_aic(t.lr),
            "held_out_gain": None if v is None else v.gain, "paired_p": None if v is None else v.p_value,
            "held_out_rms_slip": None if t.held_out is None else t.held_out.rms_slip,
            "reference_held_out_rms_slip": None if t.reference_held_out is None else t.reference_held_out.rms_slip,
            **({} if t.fit.channel_rows.get("sinkage") is None else {
                "held_out_rms_sinkage": None if t.held_out is None else t.held_out.rms_sinkage,
                "reference_held_out_rms_sinkage": None if t.reference_held_out is None else
                t.reference_held_out.rms_sinkage}),
            "reason": t.reason}


def _reasons(doc, found, path="", out=None):
    """{json path: reason} of every None of the plain document (the convention of :mod:`rovers.strict_json`);
    ``found`` holds the reasons of the non-finite numbers made None; any other None must have a rule here."""
    out = {} if out is None else out
    if isinstance(doc, dict):
        for k, v in doc.items():
            _reasons(v, found, f"{path}.{k}" if path else k, out)
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            _reasons(v, found, f"{path}[{i}]", out)
    elif doc is None and path in found:
        out[path] = found[path]
    elif doc is None:
        leaf = path.rsplit(".", 1)[-1]
        parent = path.rsplit(".", 2)[-2] if path.count(".") >= 1 else ""
        if leaf in ("held_out_gain", "paired_p", "held_out_rms_slip", "reference_held_out_rms_slip",
                    "held_out_rms_sinkage", "reference_held_out_rms_sinkage"):
            out[path] = "not held out: the candidate failed (c) or (d) on the full-data fits"
        elif parent in ("stderr", "interval95"):
            out[path] = "parameter on a bound of its interval: no standard error or interval"
        elif leaf == "speed_m_s":
            out[path] = "the file gives no commanded speed (the quasi-static model does not need it)"
        elif leaf == "added":
            out[path] = "no candidate passed the rule at this step"
        elif leaf == "convergence":
            out[path] = "a single-start fit (no multi-start record)"
        elif path == "power_note":
            out[path] = f"{POWER_SLOPES} slopes or more: no caveat on the verdicts' power"
        else:
            raise ValueError(f"rover loop.json: null at {path} has no reason")
    return out


def rover_loop_document(result, curves: Curves) -> dict:
    """The loop.json document of ``result`` (plain types; None where a value does not apply).

    Examples
    --------
    >>> doc = rover_loop_document(r, loop_curves(r))                         # doctest: +SKIP
    >>> doc["kind"], doc["channels"]                                          # doctest: +SKIP
    ('rover_level', ['slip'])
    """
    s = result.setup
    deg = np.degrees
    return {
        "kind": "rover_level", "source": s.source, "rover": s.rover, "gravity_m_s2": s.gravity, "soil": s.soil_name,
        "channels": list(s.channels), "scales": dict(s.scales),
        "held_out_scheme": s.scheme, "held_out_description": s.description,
        "n_slopes": int(s.columns["slip"].size), "held_out_slopes_deg": deg(s.columns["slope"][s.held]),
        "folds_held_out_slopes_deg": [deg(s.columns["slope"][f]) for f in s.folds],
        "data": {"slope_deg": deg(s.columns["slope"]), **{c: s.columns[c] for c in s.channels}},
        "rule": {"alpha": s.rule.alpha, "min_gain": s.rule.min_gain, "max_delta_aic": s.rule.max_delta_aic,
                 "paired_test": s.rule.paired_test},
        "settings": {"slip_scale": SLIP_SCALE, "baseline_sobol": s.baseline_sobol,
                     "candidate_sobol": s.candidate_sobol, "candidates": list(s.candidates),
                     "max_effects": s.max_effects, "pitch_steps": PITCH_STEPS,
                     "baseline": "smooth wheels, fresh soil, phi and K fitted" + (
                         ", k_phi fitted (sinkage data); k_c, n, c of the soil held" if "sinkage" in s.channels
                         else "; k_c, k_phi, n, c of the soil held")},
        "baseline": _fit_record(result.baseline, result.baseline_fit, result.baseline_held_out, s.scales),
        "final": _fit_record(result.final, result.final_fit, result.final_held_out, s.scales),
        "effects_added": list(result.effects_added),
        # validation.diagnosis on the held-out residuals (reported, not a gate: validation.rover_diagnosis)
        "diagnosis": [t.as_dict() for t in result.baseline_diagnosis],
        "diagnosis_final": [t.as_dict() for t in result.final_diagnosis],
        "unexplained": structured_pairs(result.final_diagnosis),
        "steps": [{"model": st.model, "added": st.added, "trials": [_trial_record(t) for t in st.trials]}
                  for st in result.steps],
        "curves": {"slope_deg": deg(curves.slope), **{f"baseline_{c}": v for c, v in curves.baseline.items()},
                   **{f"final_{c}": v for c, v in curves.final.items()},
                   **{f"indicated_{c}": v for c, v in (curves.indicated or {}).items()}},
        "power_note": power_note(int(s.columns["slip"].size)),
        # a candidate of the last step that fails only (b): not added, not absent (validation.rover_indication)
        "indicated": None if (ind := indication(result)) is None else ind.as_dict(),
        "runtime_s": result.runtime_s, "evaluations": result.evaluations,
    }


def _p(x):
    return None if x is None else float(x)


def candidates_rows(result) -> list:
    """Rows (step, effect, fitted value, held-out gain, paired test p (b), LR p, Delta AIC, verdict) of every trial.

    Examples
    --------
    >>> candidates_rows(r)[0][:3]                                             # doctest: +SKIP
    [1, 'grousers', 'h_g = 0.004402 m']
    """
    rows, last = [], len(result.steps)
    for k, st in enumerate(result.steps, start=1):
        for t in st.trials:
            p = EFFECTS[t.effect].parameter
            value = "switch on" if p is None else f"{p.name} = {t.fit.values[p.name]:.4g} {p.unit}"
            verdict = "accepted" + (" (added)" if st.added == t.effect else "") if t.accepted else t.reason
            if k == last and st.added is None and fails_paired_test_alone(t):
                verdict = "indicated, not established (fails (b) alone); " + verdict
            rows.append([k, t.effect, value, None if t.verdict is None else t.verdict.gain,
                         None if t.verdict is None else t.verdict.p_value, t.lr.p_value,
                         delta_aic(t.lr), verdict])
    return rows


def candidates_table(result) -> str:
    """HTML table of every candidate's trial.

    Examples
    --------
    >>> candidates_table(r).startswith("<table")                              # doctest: +SKIP
    True
    """
    rule = result.setup.rule
    return H.table(["step", "candidate", "fitted", "held-out gain", f"{rule.test_name} p", "LR p", "Delta AIC",
                    "verdict"], candidates_rows(result),
                   f"Candidates, one parameter each (multipass a switch). Rule: gain >= {rule.min_gain} "
                   f"and {rule.test_name} p < {rule.alpha} (paired, per slope) on the held-out slopes "
                   f"({result.setup.description}), LR p < {rule.alpha} and Delta AIC < 0 on the full-data fits; "
                   "empty cells: not held out.")


def diagnosis_tables(result) -> list:
    """The diagnosis tables (:func:`validation.loop_report.diagnosis_table`) of the baseline's held-out residuals
    and, when an effect was added, of the final model's.

    Examples
    --------
    >>> len(diagnosis_tables(r))                                             # doctest: +SKIP
    1
    """
    what = (f"bias t test and a polynomial trend in the slope (F test), Holm-adjusted at alpha = "
            f"{result.setup.rule.alpha}; reported, not a gate: every candidate is tried and the rule decides")
    out = [diagnosis_table(result.baseline_diagnosis, f"Diagnosis of the baseline's held-out residuals ({what}).")]
    if result.effects_added:
        out.append(diagnosis_table(result.final_diagnosis, "Diagnosis of the final model's held-out residuals."))
    return out


_LABEL = {"slip": "travel slip [-]", "sinkage": "mean wheel sinkage [mm]"}
_UNIT = {"slip": 1.0, "sinkage": 1e3}


def loop_figure(result, curves: Curves, path=None) -> str:
    """Per channel (slip; sinkage when fitted) against slope: data with the baseline and final full-data fits
    (left) and the held-out predictions at the held-out slopes (right); the figure's HTML (and a PNG at ``path``).

    Examples
    --------
    >>> "<img" in loop_figure(r, loop_curves(r), "slip.png")                 # doctest: +SKIP
    True
    """
    s = result.setup
    fig, axes = H.figure(len(s.channels), 2, 11.0, 4.0 * len(s.channels))
    a, grid, held = np.degrees(s.columns["slope"]), np.degrees(curves.slope), s.held
    indicated = _indicated_trial(result) if curves.indicated is not None else None
    for row, c in enumerate(s.channels):
        y = _UNIT[c] * s.columns[c]
        left, right = axes[row, 0], axes[row, 1]
        left.plot(a, y, "ks", ms=5, label="data")
        left.plot(grid, _UNIT[c] * curves.baseline[c], "-", color="tab:blue", label="baseline")
        if result.effects_added:
            left.plot(grid, _UNIT[c] * curves.final[c], "-", color="tab:red", label=f"final ({result.final.name})")
        if indicated is not None:
            left.plot(grid, _UNIT[c] * curves.indicated[c], "--", color="tab:orange",
                      label=f"indicated, not added (+ {indicated.effect})")
        left.set_title(f"{c}: fitted on all slopes", fontsize=9)
        right.plot(a, y, "ks", ms=5, mfc="none", label="data")
        right.plot(a[held], _UNIT[c] * result.baseline_held_out.predicted[c], "x", color="tab:blue", ms=7,
                   label="baseline, held out")
        if result.effects_added:
            right.plot(a[held], _UNIT[c] * result.final_held_out.predicted[c], "+", color="tab:red", ms=8,
                       label="final, held out")
        if indicated is not None:
            right.plot(a[held], _UNIT[c] * indicated.held_out.predicted[c], "o", color="tab:orange", ms=4,
                       label=f"+ {indicated.effect} (indicated), held out")
        right.set_title(f"{c}: each held-out slope predicted by the fit that left it out", fontsize=9)
        for ax in (left, right):
            ax.set_xlabel("slope (rover pitch) [deg]")
            ax.set_ylabel(_LABEL[c])
            if c == "slip":
                ax.set_ylim(0.0, 1.05)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=90)
    rms = f"RMS slip {result.baseline_held_out.rms_slip:.4f} baseline, {result.final_held_out.rms_slip:.4f} final"
    if "sinkage" in s.channels:
        rms += (f"; sinkage {1e3 * result.baseline_held_out.rms_sinkage:.2f} mm baseline, "
                f"{1e3 * result.final_held_out.rms_sinkage:.2f} mm final")
    if indicated is not None:
        rms += (f"; dashed and circles: the indicated {indicated.effect}, not added, RMS slip held out "
                f"{indicated.held_out.rms_slip:.4f}")
    return H.figure_html(fig, f"{os.path.basename(s.source)}: the quasi-static rover model against slope (slip 1: no "
                              "steady climb). Left: fitted on all slopes; right: the held-out predictions, what the "
                              f"held-out score measures ({s.description}; {rms}).")


def _summary(result) -> str:
    added = ", ".join(result.effects_added) or "none"
    b, f, s = result.baseline_fit, result.final_fit, result.setup
    k_phi = f", k_phi = {b.values['k_phi']:.4g} N/m^(n+2)" if "k_phi" in b.values else ""
    text = (f"Rover {s.rover} at g = {s.gravity:g} m/s^2 on {s.soil_name} (fitted: phi, K"
            f"{', k_phi' if k_phi else ''}; baseline phi = {math.degrees(b.values['phi']):.2f} deg, K = "
            f"{1000 * b.values['K']:.1f} mm{k_phi}, n_agree {b.convergence.n_agree} of {b.convergence.n_starts} "
            f"starts). Effects added: {added}. Held-out RMS slip ({s.description}): "
            f"{result.baseline_held_out.rms_slip:.4f} -> {result.final_held_out.rms_slip:.4f}; all slopes fitted: "
            f"RMS {rms_all(b, 'slip', s.scales):.4f} -> {rms_all(f, 'slip', s.scales):.4f}.")
    if "sinkage" in s.channels:
        text += (f" Sinkage, held out: {1e3 * result.baseline_held_out.rms_sinkage:.2f} -> "
                 f"{1e3 * result.final_held_out.rms_sinkage:.2f} mm.")
    ind = indication(result)
    for sentence in ([] if ind is None else [ind.sentence()]) + [unexplained_sentence(result.final_diagnosis)]:
        text += f" {sentence[0].upper()}{sentence[1:]}."
    note = power_note(int(s.columns["slip"].size))
    text += f" Runtime {result.runtime_s:.0f} s ({result.evaluations} solver iterations)."
    return text + ("" if note is None else f" Note: {note}.")


def write_rover_loop_report(result, out_dir) -> dict:
    """Write ``loop.json`` and ``report.html`` of ``result`` into ``out_dir``; returns {name: path}.

    Examples
    --------
    >>> sorted(write_rover_loop_report(r, "out"))                             # doctest: +SKIP
    ['loop.json', 'report.html']
    """
    curves = loop_curves(result)
    doc = rover_loop_document(result, curves)
    found = {} if doc["indicated"] is not None else {"indicated": no_indication_reason(result)}
    plain = strict_json.to_plain(doc, found)
    paths = {"loop.json": os.path.join(out_dir, "loop.json"), "report.html": os.path.join(out_dir, "report.html")}
    strict_json.write_json(paths["loop.json"], plain, indent=1, reasons=_reasons(plain, found))
    parts = [H.paragraph(_summary(result)), loop_figure(result, curves), candidates_table(result),
             *diagnosis_tables(result),
             H.paragraph(f"Held-out scheme: {result.setup.description}. Reference of each candidate, fold by fold: "
                         "the better of the current model's fit and its refit from the candidate's optimum with the "
                         "effect at its null.")]
    with open(paths["report.html"], "w", encoding="utf-8") as fh:
        fh.write(H.page(f"rovermob loop (rover level): {os.path.basename(result.setup.source)}", parts))
    return paths
