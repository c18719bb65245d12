"""The rover loop's outputs: strict ``loop.json`` (every null with its reason) and ``report.html`` (slip against
slope: data, baseline, final; the candidates' table), and the pieces the validation report reuses.

Curves are the fitted models evaluated on a fine slope grid over the data's range (:data:`CURVE_POINTS` slopes):
the full-data fits, and the lower-half fits extrapolated over the upper half (what the held-out score measures).
"""
from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from rovers import strict_json
from validation import html as H
from validation.rover_loop import SLIP_SCALE
from validation.rover_loop_model import EFFECTS, PITCH_STEPS

__all__ = ["CURVE_POINTS", "Curves", "loop_curves", "rover_loop_document", "candidates_rows", "candidates_table",
           "loop_figure", "write_rover_loop_report", "interval95"]

#: slopes of the plotted curves
CURVE_POINTS = 40
#: normal quantile of a two-sided 95 % Wald interval
_Z95 = 1.959963984540054


@dataclasses.dataclass(frozen=True)
class Curves:
    """Slip of the baseline and final models on a fine slope grid (rad), full-data and lower-half fits.

    Examples
    --------
    >>> c = Curves(np.radians([2.0, 4.0]), np.array([0.1, 0.2]), np.array([0.1, 0.2]), np.array([0.1, 0.25]),
    ...            np.array([0.1, 0.2]))
    >>> c.baseline_held_out[1]
    np.float64(0.25)
    """

    slope: np.ndarray
    baseline: np.ndarray
    final: np.ndarray
    baseline_held_out: np.ndarray
    final_held_out: np.ndarray


def loop_curves(result) -> Curves:
    """The four curves of ``result`` (a :class:`validation.rover_loop.RoverLoopResult`) on :data:`CURVE_POINTS`
    slopes spanning its data.

    Examples
    --------
    On a loop's result ``r`` (four model evaluations, about 2 s):

    >>> c = loop_curves(r)                                                    # doctest: +SKIP
    >>> c.slope.size                                                          # doctest: +SKIP
    40
    """
    s = result.setup.columns["slope"]
    grid = {"slope": np.linspace(float(s.min()), float(s.max()), CURVE_POINTS)}

    def slip(model, fit):
        return model.predict(fit.values, grid)["slip"]

    return Curves(grid["slope"], slip(result.baseline, result.baseline_fit), slip(result.final, result.final_fit),
                  slip(result.baseline, result.baseline_held_out.fit), slip(result.final, result.final_held_out.fit))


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


def _fit_record(model, fit, ho):
    conv = fit.convergence.as_dict() if fit.convergence is not None else None
    return {"model": model.name, "effects": list(model.effects), "values": dict(fit.values),
            "stderr": {p.name: fit.stderr.get(p.name) for p in model.parameters},
            "interval95": {p.name: interval95(fit, p.name) for p in model.parameters},
            "cost": fit.cost, "rms_slip_all": SLIP_SCALE * math.sqrt(fit.cost / fit.n_residuals),
            "convergence": conv, "warnings": list(fit.poorly_identified),
            "held_out": {"rms_slip": ho.rms_slip, "score": ho.score, "predicted_slip": ho.predicted,
                         "lower_half_values": dict(ho.fit.values)}}


def _trial_record(t):
    v = t.verdict
    return {"effect": t.effect, "stage": t.stage, "accepted": t.accepted, "values": dict(t.fit.values),
            "stderr": dict(t.fit.stderr), "reference": t.reference_label,
            "likelihood_ratio": t.lr.as_dict(), "delta_aic": -t.lr.statistic + 2.0 * t.lr.dof,
            "held_out_gain": None if v is None else v.gain, "wilcoxon_p": None if v is None else v.p_value,
            "held_out_rms_slip": None if t.held_out is None else t.held_out.rms_slip,
            "reference_held_out_rms_slip": None if t.reference_held_out is None else t.reference_held_out.rms_slip,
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
        if leaf in ("held_out_gain", "wilcoxon_p", "held_out_rms_slip", "reference_held_out_rms_slip"):
            out[path] = "not held out: the candidate failed (c) or (d) on the full-data fits"
        elif parent in ("stderr", "interval95"):
            out[path] = "parameter on a bound of its interval: no standard error or interval"
        elif leaf == "speed_m_s":
            out[path] = "the file gives no commanded speed (the quasi-static model does not need it)"
        elif leaf == "added":
            out[path] = "no candidate passed the rule at this step"
        elif leaf == "convergence":
            out[path] = "a single-start fit (no multi-start record)"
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
        "channels": ["slip"],
        "held_out_scheme": "fit the lower half of the slopes, predict the upper half (the slip curve is monotone: "
                           "K-fold would only interpolate)",
        "n_slopes": int(s.columns["slip"].size), "train_slopes_deg": deg(s.columns["slope"][s.train]),
        "held_out_slopes_deg": deg(s.columns["slope"][s.test]),
        "data": {"slope_deg": deg(s.columns["slope"]), "slip": s.columns["slip"]},
        "rule": {"alpha": s.rule.alpha, "min_gain": s.rule.min_gain, "max_delta_aic": s.rule.max_delta_aic},
        "settings": {"slip_scale": SLIP_SCALE, "baseline_sobol": s.baseline_sobol,
                     "candidate_sobol": s.candidate_sobol, "candidates": list(s.candidates),
                     "max_effects": s.max_effects, "pitch_steps": PITCH_STEPS,
                     "baseline": "smooth wheels, fresh soil, phi and K fitted; k_c, k_phi, n, c of the soil held"},
        "baseline": _fit_record(result.baseline, result.baseline_fit, result.baseline_held_out),
        "final": _fit_record(result.final, result.final_fit, result.final_held_out),
        "effects_added": list(result.effects_added),
        "steps": [{"model": st.model, "added": st.added, "trials": [_trial_record(t) for t in st.trials]}
                  for st in result.steps],
        "curves": {"slope_deg": deg(curves.slope), "baseline_slip": curves.baseline, "final_slip": curves.final,
                   "baseline_lower_half_slip": curves.baseline_held_out,
                   "final_lower_half_slip": curves.final_held_out},
        "runtime_s": result.runtime_s, "evaluations": result.evaluations,
    }


def _p(x):
    return None if x is None else float(x)


def candidates_rows(result) -> list:
    """Rows (step, effect, fitted value, held-out gain, Wilcoxon p, LR p, Delta AIC, verdict) of every trial.

    Examples
    --------
    >>> candidates_rows(r)[0][:3]                                             # doctest: +SKIP
    [1, 'grousers', 'h_g = 0.004402 m']
    """
    rows = []
    for k, st in enumerate(result.steps, start=1):
        for t in st.trials:
            p = EFFECTS[t.effect].parameter
            value = "switch on" if p is None else f"{p.name} = {t.fit.values[p.name]:.4g} {p.unit}"
            verdict = "accepted" + (" (added)" if st.added == t.effect else "") if t.accepted else t.reason
            rows.append([k, t.effect, value, None if t.verdict is None else t.verdict.gain,
                         None if t.verdict is None else t.verdict.p_value, t.lr.p_value,
                         -t.lr.statistic + 2.0 * t.lr.dof, verdict])
    return rows


def candidates_table(result) -> str:
    """HTML table of every candidate's trial.

    Examples
    --------
    >>> candidates_table(r).startswith("<table")                              # doctest: +SKIP
    True
    """
    return H.table(["step", "candidate", "fitted", "held-out gain", "Wilcoxon p", "LR p", "Delta AIC", "verdict"],
                   candidates_rows(result),
                   f"Candidates, one parameter each (multipass a switch). Rule: gain >= {result.setup.rule.min_gain} "
                   f"and Wilcoxon p < {result.setup.rule.alpha} on the upper half held out, LR p < "
                   f"{result.setup.rule.alpha} and Delta AIC < 0 on the full-data fits; empty cells: not held out.")


def loop_figure(result, curves: Curves, path=None) -> str:
    """Slip against slope: data, baseline and final fits (left: all slopes; right: lower half fitted, upper half
    predicted); the figure's HTML (and a PNG at ``path`` if given).

    Examples
    --------
    >>> "<img" in loop_figure(r, loop_curves(r), "slip.png")                 # doctest: +SKIP
    True
    """
    s = result.setup
    fig, axes = H.figure(1, 2, 11.0, 4.0)
    a = np.degrees(s.columns["slope"])
    grid = np.degrees(curves.slope)
    for ax, (base, final), title in ((axes[0, 0], (curves.baseline, curves.final), "fitted on all slopes"),
                                     (axes[0, 1], (curves.baseline_held_out, curves.final_held_out),
                                      "fitted on the lower half, upper half predicted")):
        ax.plot(a[s.train], s.columns["slip"][s.train], "ks", ms=5, label="data (lower half)")
        ax.plot(a[s.test], s.columns["slip"][s.test], "ks", ms=5, mfc="none", label="data (upper half)")
        ax.plot(grid, base, "-", color="tab:blue", label=f"baseline ({result.baseline.name})")
        if result.effects_added:
            ax.plot(grid, final, "-", color="tab:red", label=f"final ({result.final.name})")
        ax.axvline(0.5 * (a[s.train[-1]] + a[s.test[0]]), color="0.6", ls=":", lw=1)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("slope (rover pitch) [deg]")
        ax.set_ylabel("travel slip [-]")
        ax.set_ylim(0.0, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    if path is not None:
        fig.savefig(path, dpi=90)
    return H.figure_html(fig, f"{os.path.basename(s.source)}: slip against slope, the quasi-static rover model "
                              "(slip 1: no steady climb). Left: fitted on all slopes; right: fitted on the lower "
                              "half and extrapolated over the upper half, which is what the held-out score "
                              f"measures (RMS {result.baseline_held_out.rms_slip:.4f} baseline, "
                              f"{result.final_held_out.rms_slip:.4f} final).")


def _summary(result) -> str:
    added = ", ".join(result.effects_added) or "none"
    b, f = result.baseline_fit, result.final_fit
    return (f"Rover {result.setup.rover} at g = {result.setup.gravity:g} m/s^2 on {result.setup.soil_name} (phi and K "
            f"fitted; baseline phi = {math.degrees(b.values['phi']):.2f} deg, K = {1000 * b.values['K']:.1f} mm, "
            f"n_agree {b.convergence.n_agree} of {b.convergence.n_starts} starts). Effects added: {added}. "
            f"Held-out RMS slip (upper half predicted from the lower): {result.baseline_held_out.rms_slip:.4f} -> "
            f"{result.final_held_out.rms_slip:.4f}; all slopes fitted: RMS "
            f"{SLIP_SCALE * math.sqrt(b.cost / b.n_residuals):.4f} -> "
            f"{SLIP_SCALE * math.sqrt(f.cost / f.n_residuals):.4f}."
            f" Runtime {result.runtime_s:.0f} s ({result.evaluations} solver iterations).")


def write_rover_loop_report(result, out_dir) -> dict:
    """Write ``loop.json`` and ``report.html`` of ``result`` into ``out_dir``; returns {name: path}.

    Examples
    --------
    >>> sorted(write_rover_loop_report(r, "out"))                             # doctest: +SKIP
    ['loop.json', 'report.html']
    """
    curves = loop_curves(result)
    doc = rover_loop_document(result, curves)
    found = {}
    plain = strict_json.to_plain(doc, found)
    paths = {"loop.json": os.path.join(out_dir, "loop.json"), "report.html": os.path.join(out_dir, "report.html")}
    strict_json.write_json(paths["loop.json"], plain, indent=1, reasons=_reasons(plain, found))
    parts = [H.paragraph(_summary(result)), loop_figure(result, curves), candidates_table(result),
             H.paragraph("Held-out scheme: the lower half of the slopes is fitted and the upper half predicted (the "
                         "slip curve is monotone and steepens towards the climb limit: K-fold over slopes would only "
                         "interpolate between neighbours). Reference of each candidate: the better of the current fit "
                         "and the current model refitted from the candidate's optimum with the effect at its null.")]
    with open(paths["report.html"], "w", encoding="utf-8") as fh:
        fh.write(H.page(f"rovermob loop (rover level): {os.path.basename(result.setup.source)}", parts))
    return paths
