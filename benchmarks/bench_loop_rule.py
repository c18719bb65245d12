"""Benchmark of the loop's acceptance rule on data it has never seen (plain script, hours of CPU):

    python benchmarks/bench_loop_rule.py [--workers 2] [--seeds-baseline 20] [--seeds-effect 10] [--first-seed 0]
                                         [--out FILE] [--log FILE] [--from-log FILE] [--max-wall S]

Synthetic data (validation.synthetic) with 20 seeds of baseline-only data and 10 seeds of each hidden effect,
every seed a different generator variant (validation.synthetic.Design): point count 24-60, slip grid random or
a few levels repeated, with or without skidding points, three load sets, noise 0.5x-2x. For each case the loop
runs as a user would run it (5 folds, at most 2 effects, its default starts) and the script records whether the
right effect was named (baseline data and declared physics: nothing added), whether any other effect was
added (spurious), the held-out RMSE of the affected channel after / before, and the loop's runtime.

Prints the table (detection rate of the right effect, rate of any spurious extra effect) and writes it, with
the commit and date, to validation/data/loop_rule_benchmark.json (the report's stored self-test table). The
loops run in ``--workers`` processes (one loop per process, in-line fits): the machine is shared. The cases run
seed by seed across the hidden effects (seed 0 of every effect, then seed 1, ...), so a run stopped early
(``--max-wall``, Ctrl-C) still covers every effect; each finished case is appended to ``--log`` (JSON lines)
at once, and ``--from-log`` makes the table from such a log without running anything.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import datetime
import json
import os
import statistics
import subprocess
import sys
import time

from rovers import strict_json

from validation.data import loop_benchmark_path
from validation.loop import run_loop
from validation.loop_report import json_ready
from validation.loop_selftest import SELFTEST_CHANNELS, expected
from validation.synthetic import DECLARED, NOISE, TRUE_EFFECTS, Design, signal_to_noise, synthetic_data

#: generator variants, taken in turn by the seeds (every hidden effect sees each)
POINTS = (24, 30, 36, 48, 60)
LOADS = ((40.0, 60.0, 80.0), (20.0, 40.0), (60.0, 90.0, 120.0))
NOISE_LEVELS = (0.5, 1.0, 2.0)
#: a hidden effect counts as visible when the baseline's held-out RMSE exceeds the noise by this factor in some channel
VISIBLE = 1.5


def design(seed: int) -> Design:
    """The generator variant of a seed: point count, grid, skid points, loads, noise all cycle."""
    return Design(n_points=POINTS[seed % len(POINTS)], skid=seed % 2 == 0,
                  grid="levels" if (seed // 2) % 2 else "random", loads=LOADS[seed % len(LOADS)],
                  noise=NOISE_LEVELS[(seed // 3) % len(NOISE_LEVELS)])


def run_case(case):
    """One loop run: (hidden, seed) -> a JSON-ready record."""
    hidden, seed = case
    d = design(seed)
    data = synthetic_data(hidden, seed=1000 + seed, design=d)
    t0 = time.perf_counter()
    r = run_loop(data, folds=5, max_effects=2, workers=1, seed=seed)
    runtime = time.perf_counter() - t0
    want = expected(hidden)
    ch = SELFTEST_CHANNELS[hidden]
    snr = (signal_to_noise(hidden, seed=1000 + seed, design=d) if hidden is not None and hidden not in DECLARED
           else {})
    b, f = r.baseline.rmse.get(ch), r.final.rmse.get(ch)
    # how far the baseline's held-out error stands above the noise: near 1, the baseline absorbed the effect and
    # no rule could find it in these data
    excess = max((r.baseline.rmse[c] / (d.noise * NOISE[c]) for c in r.channels
                  if r.baseline.rmse.get(c) is not None and r.baseline.rmse[c] == r.baseline.rmse[c]), default=None)
    return {"hidden": hidden or "none", "seed": seed, "design": json_ready(d.__dict__), "found": list(r.effects_added),
            "right": (not r.effects_added) if not want else any(e in want for e in r.effects_added),
            "spurious": any(e not in want for e in r.effects_added), "channel": ch, "rmse_before": b,
            "rmse_after": f, "ratio": (f / b) if b else None, "runtime_s": runtime,
            "baseline_agree": r.baseline.fit.convergence.n_agree,
            "baseline_starts": r.baseline.fit.convergence.n_starts,
            "signal_to_noise": max(snr.values()) if snr else None, "baseline_excess": excess}


def _cases(args) -> list:
    """(hidden, seed) pairs, seed by seed across the hidden effects (a run stopped early covers them all)."""
    effects = [e for e in args.effects.split(",") if e]
    cases = []
    for s in range(max(args.seeds_baseline, args.seeds_effect)):
        cases += [(None, args.first_seed + s)] if s < args.seeds_baseline else []
        cases += [(e, args.first_seed + s) for e in effects if s < args.seeds_effect]
    return cases


def _run_cases(cases, args, t0) -> list:
    """Run the cases in ``args.workers`` processes; each finished record is printed and appended to the log."""
    records = []
    with concurrent.futures.ProcessPoolExecutor(max_workers=args.workers) as pool:
        pending, queue = set(), list(cases)
        while queue or pending:
            while queue and len(pending) < args.workers and (args.max_wall is None or
                                                             time.perf_counter() - t0 < args.max_wall):
                pending.add(pool.submit(run_case, queue.pop(0)))
            if not pending:
                break
            done, pending = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for fut in done:
                rec = fut.result()
                records.append(rec)
                print(f"[{len(records)}/{len(cases)}] {rec['hidden']:24s} seed {rec['seed']:2d} found {rec['found']} "
                      f"right {rec['right']} spurious {rec['spurious']} ({rec['runtime_s']:.0f} s)", flush=True)
                if args.log:
                    with open(args.log, "a", encoding="utf-8") as fh:
                        fh.write(strict_json.dumps(json_ready(rec)) + "\n")
    return records


def summarise(records) -> list:
    """One row per hidden effect: cases, right, spurious, median ratio, median runtime."""
    rows = []
    for hidden in ["none"] + list(TRUE_EFFECTS):
        mine = [r for r in records if r["hidden"] == hidden]
        if not mine:
            continue
        ratios = [r["ratio"] for r in mine if r["ratio"] is not None]
        visible = [r for r in mine if r["baseline_excess"] is not None and r["baseline_excess"] > VISIBLE]
        rows.append({"hidden": hidden, "cases": len(mine), "right": sum(r["right"] for r in mine),
                     "visible": len(visible), "right_visible": sum(r["right"] for r in visible),
                     "spurious": sum(r["spurious"] for r in mine),
                     "median_ratio": round(statistics.median(ratios), 3) if ratios else None,
                     "median_runtime_s": round(statistics.median(r["runtime_s"] for r in mine), 1),
                     "max_runtime_s": round(max(r["runtime_s"] for r in mine), 1)})
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds-baseline", type=int, default=20)
    ap.add_argument("--seeds-effect", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=0,
                    help="seeds first-seed, first-seed + 1, ... (the stored table: 0; fresh data: e.g. 100)")
    ap.add_argument("--effects", default=",".join(TRUE_EFFECTS), help="comma-separated hidden effects")
    ap.add_argument("--out", default=loop_benchmark_path())
    ap.add_argument("--log", default=None, help="append each finished case to this JSON-lines file")
    ap.add_argument("--from-log", default=None, help="make the table from this JSON-lines log; run nothing")
    ap.add_argument("--max-wall", type=float, default=None, help="start no new case after this many seconds")
    args = ap.parse_args()
    for name, value, low in (("--workers", args.workers, 1), ("--seeds-baseline", args.seeds_baseline, 0),
                             ("--seeds-effect", args.seeds_effect, 0), ("--first-seed", args.first_seed, 0)):
        if value < low:
            ap.error(f"{name} must be >= {low}, got {value}")
    unknown = [e for e in args.effects.split(",") if e and e not in TRUE_EFFECTS]
    if unknown:
        ap.error(f"--effects: unknown hidden effect(s) {unknown}; known: {', '.join(TRUE_EFFECTS)}")
    for name, path in (("--out", args.out), ("--log", args.log)):
        folder = os.path.dirname(os.path.abspath(path)) if path else None
        if folder and not os.path.isdir(folder):
            ap.error(f"{name} {path}: the folder {folder} does not exist")
    t0 = time.perf_counter()
    if args.from_log:
        with open(args.from_log, encoding="utf-8") as fh:
            records = [json.loads(line) for line in fh if line.strip()]
    else:
        records = _run_cases(_cases(args), args, t0)
    rows = summarise(records)
    print(f"\n{'hidden effect':26s} {'cases':>5s} {'detection':>9s} {'visible':>7s} {'det. vis.':>9s} "
          f"{'spurious':>9s} {'RMSE ratio':>10s} {'runtime s':>9s}")
    for r in rows:
        vis = f"{100 * r['right_visible'] / r['visible']:8.0f}%" if r["visible"] else "       -"
        print(f"{r['hidden']:26s} {r['cases']:5d} {100 * r['right'] / r['cases']:8.0f}% {r['visible']:7d} {vis} "
              f"{100 * r['spurious'] / r['cases']:8.0f}% {str(r['median_ratio']):>10s} {r['median_runtime_s']:9.1f}")
    effect_rows = [r for r in rows if r["hidden"] != "none"]
    detection = sum(r["right"] for r in effect_rows) / max(sum(r["cases"] for r in effect_rows), 1)
    spurious = sum(r["spurious"] for r in rows) / max(sum(r["cases"] for r in rows), 1)
    detection_visible = (sum(r["right_visible"] for r in effect_rows) / max(sum(r["visible"] for r in effect_rows), 1))
    n_base = sum(r["cases"] for r in rows if r["hidden"] == "none")
    n_eff = min((r["cases"] for r in effect_rows), default=0)
    print(f"\n{n_base} baseline-only cases, {len(effect_rows)} hidden effects with at least {n_eff} seeds each")
    print(f"all hidden effects: detection {100 * detection:.1f} % ({100 * detection_visible:.1f} % of the cases "
          f"whose baseline error exceeds {VISIBLE}x the noise); all cases: spurious {100 * spurious:.1f} % "
          f"(targets >= 90 %, <= 5 %); " + (f"from the log {args.from_log}" if args.from_log else
                                            f"wall {time.perf_counter() - t0:.0f} s on {args.workers} processes"))
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                            cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip() or "unknown"
    n_planned = args.seeds_baseline + args.seeds_effect * len([e for e in args.effects.split(",") if e])
    doc = {"commit": commit, "date": datetime.date.today().isoformat(),
           "settings": (f"{len(records)} of {n_planned} cases run (seeds from {args.first_seed}); "
                        f"{n_base} baseline seeds run (of {args.seeds_baseline} asked), >= {n_eff} seeds per "
                        f"hidden effect run (of {args.seeds_effect} asked); "
                        f"points {POINTS}, loads {LOADS}, noise x{NOISE_LEVELS}, slip grids random/levels with and "
                        "without skid points; 5 folds, at most 2 effects"),
           "detection": detection, "detection_visible": detection_visible, "spurious": spurious, "rows": rows,
           "cases": records}
    strict_json.write_json(args.out, json_ready(doc), indent=1)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
