"""Validation report, later sections: the dynamic single-wheel testbed against the standalone TPM (Figs. 8-11),
MER against RCL-E (flat soil, slope performance, driveaway, tip-over), and the derivation summary.

The quasi-static rover comparison uses the rovers' own static wheel loads and support polygons
(:mod:`rovers.statics`) and terra's steady state for each wheel; every wheel runs at one common slip s (the
rovers' wheels turn at one commanded speed). On the slope the loads come from the statics with load transfer
(:func:`rovers.quasi_static.climb`: the drawbar pulls and drive torques enter the rover's moment rows):

.. math::

    \\sum_i F_{d,i}(s, N_i) = m g \\sin\\alpha, \\qquad N = \\Gamma \\mathbf g(\\alpha) + \\Lambda_T F_d + \\Lambda_M M

solved for s and N at each slope alpha (the rovers' grousered wheels, fresh soil under every wheel:
_quasi_static_options). The slope at which s reaches S_MAX is the quasi-static gradeability, the
estimate of the driveaway limit.

Symbols
-------
=======  ===============  ===============================================  ======
symbol   Python name      meaning                                          unit
=======  ===============  ===============================================  ======
alpha    ``slope``        slope angle                                      rad
W_i      ``loads``        static load of wheel i on level ground           N
N_i      --               load of wheel i on the slope (load transfer)     N
F_d,i    ``drawbar_pull`` drawbar pull of wheel i (terra steady state)     N
s        ``slip``         common slip of the six wheels                    -
m, g     ``mass, g``      rover mass, gravity                              kg, m/s^2
=======  ===============  ===============================================  ======
"""
from __future__ import annotations

import argparse
import math
import tempfile

import numpy as np

from validation import html as H
from validation.report_terra import need_module
from validation.rover_level_report import rover_level_section  # noqa: F401  (the "Rover-level validation" section)

#: largest slip accepted as a steady operating point in the quasi-static comparison
S_MAX = 0.95
#: Mars gravity used for the rover comparison [m/s^2]
G_MARS = 3.71
SLOPES_DEG = np.arange(0.0, 40.1, 2.5)


def _quasi_static_options():
    """The quasi-static climb's assumptions here: the rovers' own grousered wheels (31 x 6 mm, as the dynamic
    model has them), fresh soil under every wheel (the dynamic runs' middle and rear wheels reach the front
    wheels' ruts only after 0.6 and 1.2 m)."""
    from rovers.quasi_static import QuasiStaticOptions

    return QuasiStaticOptions(grousers=True, multipass=False, max_slip=S_MAX)


def _comparison_table():
    """Which rover climbs further on which soil, and the wheel loads on the slope that say why."""
    from validation.rover_level_compare import compare_rovers

    rows, data, notes = [], [], []
    for c in compare_rovers(G_MARS):
        rows.append([c.soil, c.limit_deg["mer"], c.limit_deg["rcle"], c.further or "equal (< 0.05 deg)",
                     c.load_slope_deg] + [f"{a:.0f} / {b:.0f} / {d:.0f}" for a, b, d in
                                          (c.loads["mer"], c.loads["rcle"])] + [c.load_ratio["mer"],
                                                                                  c.load_ratio["rcle"]])
        data.append({"soil": c.soil, "limit_deg": c.limit_deg, "further": c.further, "load_slope_deg":
                     c.load_slope_deg, "pair_loads_N": c.loads, "max_over_min_load": c.load_ratio})
    why = ("Why: on the slope MER's load moves to its rear pair and stays fairly even (max/min load about 1.5-1.8), "
           "RCL-E's sits on its middle pair with light front wheels (max/min about 2.0-2.4); on fresh soil the pull "
           "per unit load falls as the load grows, so the more even MER gets slightly more pull from the same "
           "weight. Same mass, wheels and footprint: the difference stays within a few tenths of a degree.")
    return H.table(["soil", "MER limit [deg]", "RCL-E limit [deg]", "climbs further", "loads at [deg]",
                    "MER loads F / M / R [N]", "RCL-E loads F / M / R [N]", "MER max/min", "RCL-E max/min"], rows,
                   "Quasi-static climb limit (slip 0.8, load transfer, grousers, fresh soil, Mars gravity) of both "
                   "rovers on four library soils, and the pair-mean wheel loads at 0.9 of the lower limit. "
                   + why), data


def single_wheel_section(ctx: dict):
    """Figs. 8-11: the dynamic single-wheel testbed (rovers.scenarios.single_wheel) against terra.tpm.

    Parameters
    ----------
    ctx : dict
        Report context (not used by this section).

    Returns
    -------
    parts : list of str
        HTML fragments (paragraph, end-state table, one figure of four panels).
    data : dict
        ``status`` and ``message`` of the run, ``steady_state`` (end of run) and ``tpm`` (standalone TPM), each
        with ``sinkage_m``, ``slip``, ``drawbar_pull_N``, ``rolling_resistance_N``.

    Examples
    --------
    >>> parts, data = single_wheel_section({})
    >>> data["status"], sum(p.startswith("<figure>") for p in parts)
    (0, 1)
    >>> end, tpm = data["steady_state"], data["tpm"]  # the dynamic run settles on the standalone TPM's sinkage
    >>> abs(end["sinkage_m"] / tpm["sinkage_m"] - 1.0) < 0.02, abs(end["slip"] - tpm["slip"]) < 0.02
    (True, True)
    """
    sw = need_module("rovers.scenarios.single_wheel")
    parser = argparse.ArgumentParser()
    sw.add_arguments(parser)
    # the scenario's --out is required by its parser but unused here (nothing is written): a directory removed after
    with tempfile.TemporaryDirectory(prefix="rovermob_sw_") as tmp:
        args = parser.parse_args(["--out", tmp])
        bed, terrain, pressure = sw.build(args)
        tpm = sw.tpm_block(bed, pressure)
        t_eval = np.linspace(0.0, bed.duration, 501)
        res = sw.simulate(bed, terrain, t_eval)
    c = res.columns
    steady = sw.steady_block(c, float(res.t[-1])) if len(res.t) else {}
    fig, axes = H.figure(2, 2, 10.0, 6.4)
    panels = [(axes[0, 0], [("normal_force_N", "normal force F_z"), ("load_N", "applied load W")], "force [N]",
               "Fig. 8: wheel load", None),
              (axes[0, 1], [("sinkage_m", "sinkage z_w")], "sinkage [m]", "Fig. 9: load sinkage", "sinkage_m"),
              (axes[1, 0], [("grousers_in_contact", "grousers in contact")], "grousers in contact [-]",
               "Fig. 10: grousers in contact", None),
              (axes[1, 1], [("rolling_resistance_N", "rolling resistance R"), ("drawbar_pull_N", "drawbar pull DP")],
               "force [N]", "Fig. 11: powered wheel R and DP", "rolling_resistance_N")]
    for ax, series, ylabel, title, tpm_key in panels:
        for key, lab in series:
            ax.plot(c["t_s"], c[key], label=lab)
        if tpm_key:
            ax.axhline(tpm[tpm_key], color="k", ls="--", lw=1, label="standalone TPM")
        if title.startswith("Fig. 11"):
            ax.axhline(tpm["drawbar_pull_N"], color="0.4", ls=":", lw=1, label="TPM drawbar pull")
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    rows = [[k, steady.get(k), tpm[k], (steady[k] - tpm[k]) / abs(tpm[k]) if steady and tpm[k] else None]
            for k in ("sinkage_m", "slip", "drawbar_pull_N", "rolling_resistance_N")]
    parts = [H.paragraph(f"rovers.scenarios.single_wheel with its defaults: {args.wheel} wheel, {args.soil}, load "
                         f"{bed.load:g} N and drive torque {bed.torque:g} N m ramped in over {bed.ramp_time:g} s, "
                         f"{bed.duration:g} s simulated; solver: {res.message}"),
             H.table(["quantity", "dynamic testbed (end of run)", "standalone TPM (terra.tpm)", "relative difference"],
                     rows, "End state of the dynamic testbed against the standalone TPM for the same load and "
                           "torque."),
             H.figure_html(fig, "The seed paper's Figs. 8-11 reproduced with the dynamic testbed: wheel load, sinkage, "
                                "grousers in contact, and rolling resistance / drawbar pull against time; dashed "
                                "lines: the standalone TPM. What to see: after the ramp the dynamic values settle "
                                "on the TPM's (the paper reports agreement for sinkage and R, a difference for DP).")]
    return parts, {"status": res.status, "message": res.message, "steady_state": steady, "tpm": tpm}


def _rover_statics(name: str):
    from rovers.rover_models import load_rover
    from rovers.statics import centre_of_mass, static_wheel_loads, statics_model, tip_over_angle

    rover = load_rover(name, (0.0, 0.0, -G_MARS))
    q, _ = rover.rest_state()
    sm = statics_model(rover, q)
    loads = static_wheel_loads(sm, G_MARS)
    com = centre_of_mass(sm.masses, sm.coms)
    tips = {}
    for label, dirs in (("lateral", ((0.0, 1.0), (0.0, -1.0))), ("longitudinal", ((1.0, 0.0), (-1.0, 0.0)))):
        tips[label] = min(tip_over_angle(sm.contacts, com, d) for d in dirs)
    return rover, loads, tips


def _common_slip(wheel, soil, loads, target):
    """Common slip s with sum_i F_d,i(s) = target (bisection), or None when s would exceed S_MAX."""
    import terra

    def total(s):
        return float(np.sum(terra.steady_state(wheel, soil, loads, np.full(loads.shape, s)).drawbar_pull))

    lo, hi = -0.5, S_MAX
    if total(hi) < target:
        return None
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if total(mid) < target else (lo, mid)
    return 0.5 * (lo + hi)


def rovers_section(ctx: dict):
    """MER vs RCL-E: static loads, flat-soil operating point, slip vs slope, gradeability, tip-over angles.

    Parameters
    ----------
    ctx : dict
        Report context; ``ctx["dynamic"]`` adds the coupled simulations (a slope sweep and the tilt
        table of both rovers, about a minute; off unless set, ``rovermob validate`` sets it by default).

    Returns
    -------
    parts : list of str
        HTML fragments (tables, one figure, the dynamic runs' tables or a notice).
    data : dict
        Per rover (``mer``, ``rcle``): mass, static loads, flat-soil slip, sinkage and torque, ``slip_vs_slope``
        (slope in degrees -> slip, None beyond the gradeability), ``gradeability_deg``, tip-over angles.

    Examples
    --------
    >>> parts, data = rovers_section({})
    >>> sorted(data), parts[-1].startswith('<p class="notice">')  # no dynamic runs by default
    (['climb_limits_by_soil', 'mer', 'rcle'], True)
    >>> mer = data["mer"]
    >>> abs(sum(mer["static_loads_N"]) - mer["mass_kg"] * G_MARS) < 1e-9 * mer["mass_kg"] * G_MARS  # W_i carry m g
    True
    >>> slips = [s for s in mer["slip_vs_slope"].values() if s is not None]
    >>> all(a < b for a, b in zip(slips, slips[1:])), float(max(slips)) < S_MAX  # a steeper slope needs more slip
    (True, True)
    """
    import terra

    need_module("rovers.statics")
    need_module("rovers.rover_models")
    quasi_static = need_module("rovers.quasi_static")
    from rovers.result import description_notes

    soil = terra.soils.get("dry_sand")
    out, rows_load, rows_tip, rows_flat, curves = {}, [], [], [], {}
    for name in ("mer", "rcle"):
        rover, loads, tips = _rover_statics(name)
        wheel = rover.wheel  # the wheel of the rover's description (the dynamic runs use the same)
        mass = rover.total_mass
        s_flat = _common_slip(wheel, soil, loads, 0.0)
        r_flat = terra.steady_state(wheel, soil, loads, np.full(6, s_flat))
        # the climb with load transfer (rovers.quasi_static); beyond S_MAX no steady climb is counted
        qs = quasi_static.climb(quasi_static.QuasiStaticRover.of(rover, _quasi_static_options()), soil, G_MARS,
                                np.radians(SLOPES_DEG))
        slips = np.where(qs.slip <= S_MAX, qs.slip, np.nan)
        grade = 0.0 if qs.limit is None else math.degrees(qs.limit)
        curves[name] = slips
        rows_load.append([name, mass] + [float(v) for v in loads])
        rows_tip.append([name, math.degrees(tips["lateral"]), math.degrees(tips["longitudinal"])])
        rows_flat.append([name, s_flat, float(np.max(r_flat.sinkage)), float(np.sum(r_flat.torque)), grade])
        out[name] = {"mass_kg": mass, "static_loads_N": [float(v) for v in loads], "flat_slip": s_flat,
                     "flat_max_sinkage_m": float(np.max(r_flat.sinkage)), "flat_total_torque_Nm":
                     float(np.sum(r_flat.torque)), "slip_vs_slope": {f"{a:g}": (None if not np.isfinite(s) else s)
                                                                      for a, s in zip(SLOPES_DEG, slips)},
                     "gradeability_deg": grade, "tip_over_lateral_deg": math.degrees(tips["lateral"]),
                     "tip_over_longitudinal_deg": math.degrees(tips["longitudinal"]),
                     "placeholders": description_notes(rover.description)["placeholders"]}
    comparison, out["climb_limits_by_soil"] = _comparison_table()
    dynamic = _dynamic_runs(ctx, out) if ctx.get("dynamic") else None
    fig, axes = H.figure(1, 1, 6.4, 3.8)
    for name, col, style in (("mer", "tab:red", "o-"), ("rcle", "tab:blue", "s--")):
        axes[0, 0].plot(SLOPES_DEG, curves[name], style, color=col, ms=4, mfc="none", label=name.upper())
        if dynamic is not None:
            slope_runs = out["dynamic"]["slope"][name]
            x = [r["slope_deg"] for r in slope_runs if r["climbed"]]
            y = [r["climb_mean_slip"] for r in slope_runs if r["climbed"]]
            axes[0, 0].plot(x, y, "x" if name == "mer" else "+", color=col, ms=9, mew=2,
                            label=f"{name.upper()} dynamic climb")
    axes[0, 0].set_xlabel("slope alpha [deg]")
    axes[0, 0].set_ylabel("steady slip s [-]")
    axes[0, 0].grid(alpha=0.3)
    axes[0, 0].legend()
    parts = [H.paragraph(f"Quasi-static comparison on {'dry_sand'} under Mars gravity ({G_MARS} m/s^2): static "
                         "wheel loads from each rover's suspension moment balance (rovers.statics), terra's steady "
                         "state for every wheel, one common slip for the six wheels. On the slope the loads follow "
                         "from the statics with load transfer (rovers.quasi_static: the drawbar pulls and drive "
                         "torques enter the rovers' moment rows); the rovers' own grousered wheels (31 x 6 mm, as "
                         "the dynamic runs have them), fresh soil under every wheel."),
             H.table(["rover", "mass [kg]", "W_FL [N]", "W_FR [N]", "W_ML [N]", "W_MR [N]", "W_RL [N]", "W_RR [N]"],
                     rows_load, "Static wheel loads on level ground."),
             H.table(["rover", "slip on flat soil [-]", "largest sinkage [m]", "total drive torque [N m]",
                      f"gradeability (slip < {S_MAX}) [deg]"], rows_flat,
                     "Flat soil at constant speed (sum of drawbar pulls = 0) and the quasi-static gradeability, "
                     "the estimate of the driveaway limit."),
             H.figure_html(fig, "Slope performance: the common steady slip each rover needs to hold its speed "
                                "on a slope, against the slope angle; the curve ends where no slip below "
                                f"{S_MAX} suffices. What to see: which rover climbs further on the same soil."),
             H.table(["rover", "tip-over, lateral [deg]", "tip-over, longitudinal [deg]"], rows_tip,
                     "Quasi-static tip-over angles (support polygon and centre of mass of the rest pose)."),
             comparison,
             _stance_limits(out),
             H.table(["rover", "section of the file", "unverified keys", "basis given in the file"],
                     placeholder_rows({n.upper(): out[n]["placeholders"] for n in ("mer", "rcle")}),
                     "Unverified numbers: the PLACEHOLDER notes of the rover description files "
                     "(rovers/data/*.toml), grouped by the section of the file they belong to.")]
    if dynamic is not None:
        parts += dynamic
    else:
        parts.append(H.notice("Dynamic rover runs (the slope sweep and the tilt tables of both rovers, about "
                              "a minute) were left out (`rovermob validate --no-dynamic`)."))
    return parts, out


def placeholder_rows(placeholders: dict) -> list:
    """Rows (rover, section, keys, notes) of the PLACEHOLDER notes ``{rover: [{"key", "note"}, ...]}``, one row per
    rover and top-level section of its description file (``bodies.rocker.mass`` -> section ``bodies.rocker``).

    Examples
    --------
    >>> placeholder_rows({"MER": [{"key": "drive.k_p", "note": "tuning"}, {"key": "drive.k_i", "note": "tuning"},
    ...                           {"key": "wheel.width", "note": "not verified"}]})
    [('MER', 'drive', 'k_p, k_i', 'tuning'), ('MER', 'wheel', 'width', 'not verified')]
    """
    rows = []
    for rover, notes in placeholders.items():
        groups = {}
        for n in notes:
            head, _, leaf = n["key"].rpartition(".")
            keys, texts = groups.setdefault(head or leaf, ([], []))
            keys.append(leaf if head else n["key"])
            if n["note"] not in texts:
                texts.append(n["note"])
        rows += [(rover, section, ", ".join(keys), "; ".join(texts)) for section, (keys, texts) in groups.items()]
    return rows


#: table friction coefficients of the stance-limit figure
STANCE_MU = (0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.5, 5.0, 7.5, 10.0)


def _stance_limits(out: dict) -> str:
    """Figure: the friction stance bound of both rovers (rest pose, braked wheels) against the table friction, with
    the contact-polygon angle, the exact first-lift angle and the simulated tilt tables (if ``out["dynamic"]``).
    Adds ``out[rover]["friction_stance_deg"]`` (direction -> list over :data:`STANCE_MU`)."""
    from rovers.drive import MER_BRAKE
    from rovers.rover_models import load_rover
    from rovers.stance import friction_stance_angle, stance_matrices
    from rovers.tilt_table import DIRECTIONS, quasi_static_estimates

    tilt = (out.get("dynamic") or {}).get("tilt", {})
    fig, axes = H.figure(1, 2, 10.0, 3.8)
    for col, direction in enumerate(("lateral", "longitudinal")):
        ax = axes[0, col]
        for name, color, style in (("mer", "tab:red", "o-"), ("rcle", "tab:blue", "s--")):
            rover = load_rover(name, (0.0, 0.0, -G_MARS))
            q, _ = rover.rest_state()
            est = quasi_static_estimates(rover, q, direction, G_MARS, 2.5, MER_BRAKE.max_torque)
            m = stance_matrices(rover, q)
            bound = [math.degrees(friction_stance_angle(m, G_MARS, DIRECTIONS[direction], mu, MER_BRAKE.max_torque))
                     for mu in STANCE_MU]
            out[name].setdefault("friction_stance_deg", {})[direction] = bound
            ax.plot(STANCE_MU, bound, style, color=color, ms=4, mfc="none", label=f"{name.upper()} friction stance")
            ax.axhline(math.degrees(est.polygon), color=color, ls=":", lw=1, label=f"{name.upper()} contact polygon")
            if est.first_lift_exact:
                ax.axhline(math.degrees(est.first_lift), color=color, ls="-.", lw=1,
                           label=f"{name.upper()} first wheel lift (exact)")
            run = tilt.get(f"{name}/{direction}")
            if run and run.get("stance_lost_angle_deg") is not None:
                ax.plot([2.5], [run["stance_lost_angle_deg"]], "x" if name == "mer" else "+", color=color, ms=10,
                        mew=2, label=f"{name.upper()} simulated ({run.get('status')})")
        ax.set_xscale("log")
        ax.set_xlabel("table friction mu [-]")
        ax.set_ylabel("table angle [deg]")
        ax.set_title(f"{direction} tilt")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return H.figure_html(fig, "How steep a braked rover can stand (rest pose, brakes 100 N m PLACEHOLDER): the "
                              "friction stance bound of rovers.stance (beyond it no contact forces inside the "
                              "friction cone hold the rover) against the table friction, below the contact-polygon "
                              "angle it meets at high friction; the first wheel lift where its statics are exact "
                              "(MER lateral: the differential folds there). Crosses: the simulated tilt tables at "
                              "mu 2.5. What to see: MER facing uphill is friction-limited at any realistic mu.")


#: slopes of the report's dynamic slope sweep, deg (dry sand: the quasi-static limit lies below 10 deg)
DYNAMIC_SLOPES_DEG = (0.0, 2.5, 5.0, 7.5, 10.0)
#: tilt-table runs per (rover, direction): start angle [deg] (a few degrees below the expected stance loss) and
#: simulated time [s]
DYNAMIC_TILT = {("mer", "lateral"): (34.0, 8.0), ("rcle", "lateral"): (46.0, 6.0),
                ("mer", "longitudinal"): (44.0, 7.0), ("rcle", "longitudinal"): (46.0, 8.0)}


def _dynamic_runs(ctx: dict, out: dict):
    """The coupled simulations behind the quasi-static comparison: a slope sweep (rovers.sweep.slope_sweep) and the
    tilt tables (lateral and longitudinal) for both rovers. ``ctx``: ``dynamic_duration`` (s per slope run,
    default 10), ``executor`` and ``runner`` (passed to slope_sweep; default a process pool of ``workers``
    processes)."""
    from rovers.config import ScenarioConfig
    from rovers.result import summary
    from rovers.simulation import simulate_scenario
    from rovers.sweep import slope_sweep

    say = ctx.get("progress") or (lambda m: None)
    duration = float(ctx.get("dynamic_duration", 10.0))
    dyn = {"slope": {}, "tilt": {}}
    rows_slope, rows_limit, rows_tilt = [], [], []
    for rover in ("mer", "rcle"):
        say(f"validate: dynamic slope sweep {rover} ({len(DYNAMIC_SLOPES_DEG)} runs of {duration:g} s)")
        base = ScenarioConfig(rover=rover, scenario="slope", soil="dry_sand", gravity=G_MARS, duration=duration)
        sweep = slope_sweep(base, np.radians(DYNAMIC_SLOPES_DEG), executor=ctx.get("executor"),
                            workers=ctx.get("workers"), runner=ctx.get("runner"))
        runs = []
        for a, ok, s in zip(DYNAMIC_SLOPES_DEG, sweep.climbed, sweep.summaries):
            slip = s.get("climb_mean_slip")
            qs = out[rover]["slip_vs_slope"].get(f"{a:g}")
            runs.append({"slope_deg": a, "status": s.get("status"), "climbed": bool(ok), "climb_mean_slip": slip,
                         "quasi_static_slip": qs, "uphill_distance_m": s.get("uphill_distance_m"),
                         "wall_time_s": s.get("wall_time_s")})
            rows_slope.append([rover, a, s.get("status"), bool(ok), slip, qs, s.get("uphill_distance_m"),
                               s.get("wall_time_s")])
        high = None if sweep.highest_climbed is None else math.degrees(sweep.highest_climbed)
        dyn["slope"][rover] = runs
        dyn[f"highest_slope_climbed_deg/{rover}"] = high
        rows_limit.append([rover, high, out[rover]["gradeability_deg"]])
        for direction in ("lateral", "longitudinal"):
            start, t_tilt = DYNAMIC_TILT[(rover, direction)]
            say(f"validate: dynamic {direction} tilt table {rover} ({t_tilt:g} s)")
            cfg = ScenarioConfig(rover=rover, scenario="tilt", soil="none", gravity=G_MARS, duration=t_tilt,
                                 slope=math.radians(start), direction=direction, tilt_rate=math.radians(2.0),
                                 friction=2.5)
            s = summary(simulate_scenario(cfg))
            dyn["tilt"][f"{rover}/{direction}"] = s
            rows_tilt.append([rover, direction, s.get("status"), s.get("stance_lost_angle_deg"),
                              s.get("stability_estimate_deg"), s.get("stability_estimate_mode"),
                              s.get("friction_stance_deg"), s.get("tip_over_polygon_deg"),
                              out[rover].get(f"tip_over_{direction}_deg")])
    out["dynamic"] = dyn
    return [H.paragraph("The coupled simulations (rovers.simulation: the 15-DOF mbs model, a terra contact with "
                        "ruts under each wheel, PI drives): each slope run settles on level ground, ramps to "
                        "0.05 m/s, tilts the ground to the slope in 2 s and climbs; 'climbed' means it completed "
                        "and advanced uphill by at least a fifth of the commanded travel (rovers.sweep). Their "
                        "climbing slips are the crosses in the figure above."),
            H.table(["rover", "slope [deg]", "status", "climbed", "climb slip (dynamic) [-]",
                     "quasi-static slip [-]", "uphill distance [m]", "wall time [s]"], rows_slope,
                    f"Dynamic slope sweep on dry_sand, {duration:g} s per run."),
            H.table(["rover", "highest slope climbed, dynamic [deg]", "quasi-static gradeability [deg]"],
                    rows_limit, "The dynamic limit on the sweep's grid against the quasi-static estimate."),
            H.table(["rover", "direction", "status", "stance lost, simulated [deg]", "estimate [deg]",
                     "estimate from", "friction stance bound [deg]", "contact polygon, deformed pose [deg]",
                     "contact polygon, rest pose [deg]"], rows_tilt,
                    "Tilt table (rigid, mu 2.5, braked wheels, 2 deg/s): the table angle at which the rover "
                    "starts to move (kinetic energy of 5 mm/s) or the run stops tipped over or slid, whichever "
                    "is first, against the quasi-static estimate in the pose settled 1 s "
                    "into the run: the smallest of the contact-polygon angle, the first wheel lift of the "
                    "suspension statics where those are exact (MER lateral), and the friction stance bound "
                    "(rovers.stance: beyond it no contact forces within the friction cone hold the rover).")]
