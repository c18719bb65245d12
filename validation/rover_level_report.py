"""Validation report section "Rover-level validation": Scarecrow on Dumont Dunes, predicted, then checked.

The quasi-static prediction (:mod:`validation.rover_level_scarecrow`) under each stated assumption, scored
against the paper's fit (RMS slip error over 4-21 deg, highest slope climbed against about 21 deg) and Fig. 13
(sinkage against slip), and a reduced dynamic sweep (:mod:`validation.rover_level_sweep`: fresh-soil runs of
:data:`DYNAMIC_DURATION` s at :data:`REPORT_SLOPES_DEG`) against the quasi-static climb on fresh soil. The full
sweep (0-22 deg every 2 deg) is ``benchmarks/bench_rover_level.py``; its numbers are in docs/rover_level.md.
Then the rover loop on the same file (:mod:`validation.rover_level_loop`: held-out RMS slip before and after,
the accepted effects with 95 % intervals, the candidates' table) and the dynamic model re-run with the loop's
final wheel and soil against the final quasi-static curve (within :data:`QS_TOLERANCE`).
"""
from __future__ import annotations

import math

import numpy as np

from validation import html as H

__all__ = ["rover_level_section", "VARIANTS", "REPORT_SLOPES_DEG", "DYNAMIC_DURATION", "QS_TOLERANCE"]

#: terrain slopes of the report's reduced dynamic sweep [deg]
REPORT_SLOPES_DEG = (0.0, 5.0, 10.0, 15.0)
#: simulated time of each dynamic run [s]: the chassis travels less than Scarecrow's front-to-middle wheel
#: spacing (1.18 m) before the window ends, so every wheel stays on fresh soil (fresh_soil_duration)
DYNAMIC_DURATION = 24.0
#: the issue's tolerance of the quasi-static model against the dynamic sweep, in slip
QS_TOLERANCE = 0.02
#: (label, grousers, multipass, shear history kept) of the quasi-static variants, the prediction first
VARIANTS = (("grousers, fresh soil (prediction)", True, False, True),
            ("smooth wheels, fresh soil", False, False, True),
            ("grousers, ruts, no shear history", True, True, False),
            ("grousers, ruts with shear history", True, True, True))


def _options(grousers, multipass, history):
    from rovers.quasi_static import QuasiStaticOptions
    from rovers.wheel_ground import REPETITIVE
    from terra.multipass import RepetitiveLoading
    from validation.rover_level_scarecrow import EMBED_SLIP

    law = RepetitiveLoading(*REPETITIVE) if history else RepetitiveLoading(*REPETITIVE, shear_reload=1e9)
    return QuasiStaticOptions(grousers=grousers, multipass=multipass, max_slip=EMBED_SLIP, repetitive=law)


def _json(x):
    return None if x is None or not math.isfinite(x) else float(x)


def _predictions(say):
    from rovers.rover_models import load_rover
    from validation.rover_level_scarecrow import G_EARTH, scarecrow_prediction

    sc = load_rover("scarecrow", (0.0, 0.0, -G_EARTH))
    out = []
    for label, grousers, multipass, history in VARIANTS:
        say(f"validate: rover level, quasi-static Scarecrow ({label})")
        out.append((label,) + scarecrow_prediction(sc, _options(grousers, multipass, history)))
    return out


def _dynamic(ctx, prediction, say):
    """Reduced dynamic sweep and its difference from the fresh-soil prediction at the same pitch."""
    from validation.rover_level_scarecrow import G_EARTH
    from validation.rover_level_sweep import dynamic_sweep

    say(f"validate: rover level, dynamic Scarecrow sweep ({len(REPORT_SLOPES_DEG)} runs of {DYNAMIC_DURATION:g} s)")
    points = dynamic_sweep("scarecrow", "dry_sand", G_EARTH, REPORT_SLOPES_DEG, DYNAMIC_DURATION,
                           executor=ctx.get("executor"), workers=ctx.get("workers"))
    ok = np.isfinite(prediction.slip)
    qs = [float(np.interp(p.pitch_deg, np.degrees(prediction.pitch[ok]), prediction.slip[ok], right=math.nan))
          if math.isfinite(p.pitch_deg) else math.nan for p in points]
    return points, qs


def _figure(preds, points, sinkage):
    from validation.rover_level_scarecrow import FIT_RANGE_DEG, heverly_fit

    fig, axes = H.figure(1, 2, 11.0, 4.0)
    ax, bx = axes[0, 0], axes[0, 1]
    a = np.linspace(*FIT_RANGE_DEG, 60)
    ax.plot(a, heverly_fit(a), "k-", lw=2.5, alpha=0.5, label="Heverly et al. 2013 fit (4-21 deg)")
    styles = ("tab:red", "tab:orange", "tab:green", "tab:blue")
    for (label, p, _), col in zip(preds, styles):
        ax.plot(np.degrees(p.pitch), p.slip, "o-", color=col, ms=3, label=f"quasi-static: {label}")
        bx.plot(p.slip, 1000 * p.grouser_sinkage, "o-", color=col, ms=3, label=label)
    climbed = [p for p in points if p.climbed]
    stuck = [p for p in points if not p.climbed and math.isfinite(p.travel_slip)]
    if climbed:
        ax.plot([p.pitch_deg for p in climbed], [p.travel_slip for p in climbed], "kx", ms=9, mew=2,
                label="dynamic climb (fresh soil)")
        h_g = 0.0075  # Scarecrow's grousers: the rim depth to the grouser tips
        bx.plot([p.travel_slip for p in climbed], [1000 * (p.sinkage_m + h_g) for p in climbed], "kx", ms=9,
                mew=2, label="dynamic climb (rim depth + 7.5 mm)")
    if stuck:
        ax.plot([p.pitch_deg for p in stuck], [p.travel_slip for p in stuck], "ko", ms=8, mfc="none",
                label="dynamic, not climbed (immobile)")
    ax.set_xlabel("rover pitch [deg]")
    ax.set_ylabel("travel slip 1 - travelled / commanded [-]")
    ax.set_ylim(0.0, 1.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    bx.plot(sinkage.columns["slip"], 1000 * sinkage.columns["sinkage"], "ks", ms=7, label="Fig. 13 (approx. readings)")
    bx.set_xlabel("travel slip [-]")
    bx.set_ylabel("mean sinkage to the grouser tips [mm]")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7)
    return H.figure_html(fig, "Scarecrow on Dumont Dunes sand at 1 g: predicted travel slip against the rover's "
                              "pitch (left) and mean grouser-tip sinkage against slip (right), against the paper's "
                              "fit and Fig. 13. What to see: how far each assumption moves the curve, and that no "
                              "variant sinks deeper with slip as the measured wheels do.")


ASSUMPTIONS = (
    "Soil: the library's dry_sand (Wong 2008, LLL dry sand, second-hand) as a STAND-IN for Dumont Dunes sand; no "
    "published characterisation of the site was found; never fitted to the slope data.",
    "Rover: rovers/data/scarecrow.toml (340 kg at 1 g; Chrono's Curiosity geometry unscaled; mass split and "
    "inertias PLACEHOLDER); the slope is the rover's pitch (terrain slope + chassis pitch from the wheel depths).",
    "Grousers: 24 x 7.5 mm, shear at the grouser tips (terra's shear radius r + h_g); sinkage reported to the "
    "grouser tips (rim depth + h_g). Smooth wheels are shown as the alternative.",
    "Multipass: the prediction puts every wheel on fresh soil; the rut variants put the middle and rear wheels in "
    "the ruts of the wheels ahead, each over the share of its width that lies in them (the lateral strips of "
    "rovers.wheel_steady_states, as the dynamic contact reads the cells across its width; Wong's reloading, k_0 "
    "2e7 Pa/m, A_u 5e8 Pa/m^2 PLACEHOLDER), with or without the "
    "shear the rut keeps (K_e = 0.1 K PLACEHOLDER). The fresh-soil variant is the headline because it is the one "
    "the dynamic model holds as a steady climb (with the shear history the dynamic climb in ruts is a stick-slip "
    "cycle, docs/rover_level.md); it is also the closest to the data, which the reader should weigh.",
    "Drive control: every wheel holds one commanded rim speed (PI loops, 170 N m limit PLACEHOLDER never reached), "
    "so the six wheels share one slip; slopes that no slip below 1 climbs count as slip 1 (embedded) in the RMS.",
    "No slip-sinkage law (n_1 = 0: no dune-sand value was found), no bulldozing in the quasi-static model.",
)


def rover_level_section(ctx: dict):
    """The section's HTML parts and its JSON data (``ctx["dynamic"]`` adds the reduced dynamic sweep).

    Examples
    --------
    The four quasi-static variants take about a minute, the dynamic sweep another (``rovermob validate --only
    rover_level`` runs it); the prediction is the first variant:

    >>> VARIANTS[0]
    ('grousers, fresh soil (prediction)', True, False, True)
    >>> parts, data = rover_level_section({"dynamic": False})          # doctest: +SKIP
    >>> round(data["variants"][VARIANTS[0][0]]["rms_slip_4_21"], 3)  # doctest: +SKIP
    0.11
    """
    from validation.rover_level_scarecrow import scarecrow_data, score_prediction

    say = ctx.get("progress") or (lambda m: None)
    _, sinkage = scarecrow_data()
    preds = _predictions(say)
    rows, data = [], {"variants": {}, "assumptions": list(ASSUMPTIONS)}
    for label, p, s in preds:
        rows.append([label, s.rms, s.not_climbed, s.highest, s.highest_bound, s.sinkage_rms])
        data["variants"][label] = {
            "rms_slip_4_21": s.rms, "not_climbed_4_21": s.not_climbed, "highest_slope_deg": s.highest,
            "highest_climbed_bound_deg": _json(s.highest_bound), "sinkage_rms_m": s.sinkage_rms,
            "sinkage_points": [{"slip": a, "measured_m": b, "predicted_m": c} for a, b, c in s.sinkage_points],
            "pitch_deg": [_json(v) for v in np.degrees(p.pitch)], "slip": [_json(v) for v in p.slip]}
    points = ()
    parts = [H.paragraph("JPL's Scarecrow (Curiosity-class, 340 kg at 1 g) climbing Dumont Dunes sand: rovermob's "
                         "quasi-static rover model (statics with load transfer, terra at every wheel, one common "
                         "slip) predicts the paper's slope test without any fit to it (Heverly et al. 2013, J. "
                         "Field Robotics 30(6), 835-846). Assumptions that move the result:"),
             H.paragraph(" ".join(ASSUMPTIONS))]
    if ctx.get("dynamic"):
        points, qs = _dynamic(ctx, preds[0][1], say)
        diff = [abs(p.travel_slip - q) for p, q in zip(points, qs) if math.isfinite(p.travel_slip + q)]
        dyn_score = score_prediction([p.pitch_deg for p in points],
                                     [p.travel_slip if p.climbed else math.nan for p in points])
        data["dynamic"] = {"slopes_deg": list(REPORT_SLOPES_DEG), "duration_s": DYNAMIC_DURATION,
                           "runs": [{"slope_deg": p.slope_deg, "pitch_deg": _json(p.pitch_deg),
                                     "travel_slip": _json(p.travel_slip), "wheel_slip": _json(p.wheel_slip),
                                     "sinkage_m": _json(p.sinkage_m), "status": p.status, "climbed": p.climbed,
                                     "quasi_static_slip": _json(q), "wall_time_s": _json(p.wall_time_s)}
                                    for p, q in zip(points, qs)],
                           "max_abs_difference": max(diff) if diff else None,
                           "within_tolerance": (max(diff) <= QS_TOLERANCE) if diff else None,
                           "rms_slip_4_21_on_its_slopes": dyn_score.rms}
    parts.append(_figure(preds, points, sinkage))
    parts.append(H.table(["quasi-static variant", "RMS slip error 4-21 deg [-]", "pitches not climbed (of 18)",
                          "highest slope climbed, slip 0.9 [deg]", "last pitch climbed below 0.9 [deg]",
                          "RMS sinkage error, Fig. 13 [m]"], rows,
                         "Prediction against the paper: RMS over the fit sampled every degree 4-21 deg (about 21 deg "
                         "measured as the highest slope: slip 0.9 there); sinkage at the measured slips the curve "
                         "covers (the others are not evaluated)."))
    parts += _dynamic_parts(data.get("dynamic"))
    loop_parts, data["loop"] = _loop(ctx, say)
    return parts + loop_parts, data


def _loop(ctx, say):
    """The rover loop on the Scarecrow file, and (with ``ctx["dynamic"]``) its dynamic check."""
    from validation.rover_level_loop import REPORT_BUDGET, dynamic_check, scarecrow_loop
    from validation.rover_indication import indication, no_indication_reason
    from validation.rover_loop import power_note
    from validation.rover_diagnosis import structured_pairs, unexplained_sentence
    from validation.rover_loop_report import (candidates_rows, candidates_table, diagnosis_tables, interval95,
                                              loop_curves, loop_figure, rms_all)

    say("validate: rover level, the rover loop on the Scarecrow file")
    r = scarecrow_loop(ctx.get("workers"), say)
    f = r.final_fit
    accepted = {e: {p.name: {"value": f.values[p.name], "interval95": interval95(f, p.name)}
                    for p in r.final.parameters if p.name not in ("phi", "K")} for e in r.effects_added}
    data = {"effects_added": list(r.effects_added), "accepted": accepted, "budget": dict(REPORT_BUDGET),
            "held_out_rms_slip": {"baseline": r.baseline_held_out.rms_slip, "final": r.final_held_out.rms_slip},
            "held_out_scheme": r.setup.description, "paired_test": r.setup.rule.paired_test,
            "power_note": power_note(int(r.setup.columns["slip"].size)),
            "indicated": None if (ind := indication(r)) is None else ind.as_dict(),
            "indicated_reason": no_indication_reason(r) if ind is None else None,
            "rms_slip_all": {"baseline": rms_all(r.baseline_fit, "slip", r.setup.scales),
                             "final": rms_all(f, "slip", r.setup.scales)},
            "final_values": dict(f.values), "final_interval95": {p.name: interval95(f, p.name)
                                                                 for p in r.final.parameters},
            "baseline_n_agree": r.baseline_fit.convergence.n_agree,
            "baseline_n_starts": r.baseline_fit.convergence.n_starts,
            "candidates": [dict(zip(("step", "candidate", "fitted", "held_out_gain", "paired_p", "lr_p",
                                     "delta_aic", "verdict"), row)) for row in candidates_rows(r)],
            "diagnosis": [t.as_dict() for t in r.baseline_diagnosis],
            "diagnosis_final": [t.as_dict() for t in r.final_diagnosis],
            "unexplained": structured_pairs(r.final_diagnosis),
            "runtime_s": r.runtime_s}
    added = ", ".join(r.effects_added) or "none"
    parts = [H.paragraph(
        f"The loop at rover level on the same file (rovermob loop; held out: {r.setup.description}; "
        f"baseline: smooth wheels on fresh {r.setup.soil_name}, phi and K fitted, phi = "
        f"{math.degrees(r.baseline_fit.values['phi']):.2f} deg, K = {1000 * r.baseline_fit.values['K']:.1f} mm, "
        f"{r.baseline_fit.convergence.n_agree} of {r.baseline_fit.convergence.n_starts} starts agree). Accepted: "
        f"{added}. RMS slip error on the held-out slopes {r.baseline_held_out.rms_slip:.4f} -> "
        f"{r.final_held_out.rms_slip:.4f}; fitted on all slopes {data['rms_slip_all']['baseline']:.4f} -> "
        f"{data['rms_slip_all']['final']:.4f} ({r.runtime_s:.0f} s). Indicated, not established: "
        + (f"none ({data['indicated_reason']})." if ind is None else f"{ind.finding()}.")
        + f" The diagnosis: {unexplained_sentence(r.final_diagnosis)}."
        + ("" if data["power_note"] is None else f" Note: {data['power_note']}.")),
             loop_figure(r, loop_curves(r)), candidates_table(r), *diagnosis_tables(r)]
    if not ctx.get("dynamic"):
        data["dynamic_check"] = None
        return parts + [H.notice("The dynamic check of the loop's verdict was left out (--no-dynamic).")], data
    say("validate: rover level, the dynamic model with the loop's final parameters")
    check = dynamic_check(r, DYNAMIC_DURATION, tolerance=QS_TOLERANCE, executor=ctx.get("executor"),
                          workers=ctx.get("workers"))
    data["dynamic_check"] = {"status": check.status, "reason": check.reason, "tolerance": check.tolerance,
                             "max_abs_difference": check.max_gap, "within_tolerance": check.within,
                             "runs": [{"slope_deg": p.slope_deg, "pitch_deg": _json(p.pitch_deg),
                                       "travel_slip": _json(p.travel_slip), "status": p.status,
                                       "climbed": p.climbed, "quasi_static_slip": _json(q)}
                                      for p, q in zip(check.points, check.quasi_static)]}
    verdict = (check.reason if check.max_gap is None else
               f"largest |dynamic - quasi-static| = {check.max_gap:.4f}, "
               f"{'within' if check.within else 'NOT within'} {check.tolerance} ({check.reason})")
    rows = [[p.slope_deg, p.pitch_deg, p.status, p.travel_slip, q] for p, q in zip(check.points, check.quasi_static)]
    parts.append(H.table(["slope [deg]", "pitch [deg]", "status", "travel slip (dynamic)",
                          "final quasi-static slip at that pitch"], rows,
                         f"The dynamic model with the loop's final parameters (wheel and soil of the final model, "
                         f"{DYNAMIC_DURATION:g} s runs, fresh soil): {verdict}."))
    return parts, data


def _dynamic_parts(dyn):
    if dyn is None:
        return [H.notice("The dynamic Scarecrow sweep was left out (`rovermob validate --no-dynamic`); the full "
                         "sweep's numbers are in docs/rover_level.md (benchmarks/bench_rover_level.py).")]
    rows = [[r["slope_deg"], r["pitch_deg"], r["status"], r["travel_slip"], r["wheel_slip"], r["quasi_static_slip"],
             None if r["sinkage_m"] is None else 1000 * r["sinkage_m"], r["wall_time_s"]] for r in dyn["runs"]]
    verdict = ("not evaluated (no run gave a window)" if dyn["within_tolerance"] is None else
               f"largest |dynamic - quasi-static| = {dyn['max_abs_difference']:.4f}, "
               f"{'within' if dyn['within_tolerance'] else 'NOT within'} {QS_TOLERANCE}")
    return [H.table(["slope [deg]", "pitch [deg]", "status", "travel slip (dynamic)", "mean wheel slip",
                     "quasi-static slip at that pitch", "rim sinkage [mm]", "wall time [s]"], rows,
                    f"Reduced dynamic sweep (the report's; {len(rows)} runs of {dyn['duration_s']:g} s, every wheel "
                    f"on fresh soil) against the fresh-soil quasi-static prediction: {verdict}. The full sweep "
                    "(0-22 deg every 2 deg) is in docs/rover_level.md.")]
