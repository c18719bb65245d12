"""Benchmark of the rover loop on synthetic data from the rover model itself (plain script, tens of minutes):

    python benchmarks/bench_rover_loop.py [--seeds 3] [--noise 0.005,0.01] [--max-wall S] [--log FILE]
                                          [--from-log FILE] [--scarecrow]

Cases: hidden effect (none, slip-sinkage n_1 = 0.4, multipass, grousers h_g = 20 mm) x noise (standard deviation
of the slip) x seed; each seed its own slope grid (14-16 slopes between 2 and 17 deg) and noise draw; Scarecrow
at 1 g on dry sand with phi 0.55 rad, K 20 mm. The loop runs with the tests' cheap budget (declared start only,
no Sobol starts for the candidates, at most one effect) over the candidates grousers, slip_sinkage, multipass
(the slope dependences cost one quasi-static solve per slope: they are run on the Scarecrow file, --scarecrow).
Recorded per case: the effect named (detection: the hidden one; baseline data: none), a spurious effect (any
other), held-out RMS slip before/after, runtime. Each finished case is appended to ``--log`` (JSON lines).
``--scarecrow`` also runs the full loop (every candidate, the default budget) on the shipped Scarecrow file and
prints its runtime against the cheap-budget loop on the same file (the ratio is what counts on a shared machine).
"""
from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

import terra
from validation.rover_level_scarecrow import scarecrow_data
from validation.rover_loop import run_rover_loop
from validation.rover_synthetic import synthetic_rover_data

HIDDEN = {"none": {}, "slip_sinkage": {"slip_sinkage": 0.4}, "multipass": {"multipass": 1.0},
          "grousers": {"grousers": 0.02}}
CANDIDATES = ("grousers", "slip_sinkage", "multipass")
GRIDS = (np.arange(2.0, 16.0), np.arange(3.0, 17.0), np.linspace(2.0, 17.0, 16))
SOIL = terra.soils.get("dry_sand").replace(phi=0.55, K=0.02)


def run_case(hidden: str, noise: float, seed: int) -> dict:
    """One loop on one synthetic data set; its record."""
    d = synthetic_rover_data("scarecrow", SOIL, 9.81, GRIDS[seed % len(GRIDS)], HIDDEN[hidden], noise=noise,
                             seed=100 + seed)
    t0 = time.perf_counter()
    r = run_rover_loop(d, max_effects=1, candidates=CANDIDATES, baseline_sobol=0, candidate_sobol=0)
    named = list(r.effects_added)
    want = [] if hidden == "none" else [hidden]
    return {"hidden": hidden, "noise": noise, "seed": seed, "named": named, "detected": named == want,
            "spurious": any(e not in want for e in named), "rms_before": r.baseline_held_out.rms_slip,
            "rms_after": r.final_held_out.rms_slip, "runtime_s": time.perf_counter() - t0,
            "verdicts": {t.effect: t.reason for t in r.steps[0].trials} if r.steps else {}}


def table(records) -> str:
    """Markdown table: per hidden effect and noise, detection and spurious rates, RMS, runtime."""
    rows = ["| hidden effect | noise | cases | named right | spurious | held-out RMS slip before -> after (median) "
            "| runtime [s] (median) |", "|---|---|---|---|---|---|---|"]
    for h in HIDDEN:
        for noise in sorted({r["noise"] for r in records}):
            rs = [r for r in records if r["hidden"] == h and r["noise"] == noise]
            if not rs:
                continue
            rows.append(f"| {h} | {noise:g} | {len(rs)} | {sum(r['detected'] for r in rs)} / {len(rs)} | "
                        f"{sum(r['spurious'] for r in rs)} / {len(rs)} | "
                        f"{statistics.median(r['rms_before'] for r in rs):.4f} -> "
                        f"{statistics.median(r['rms_after'] for r in rs):.4f} | "
                        f"{statistics.median(r['runtime_s'] for r in rs):.0f} |")
    return "\n".join(rows)


def scarecrow_timing() -> None:
    """The full loop on the Scarecrow file against the cheap-budget loop on the same file."""
    data = scarecrow_data()[0]
    t0 = time.perf_counter()
    cheap = run_rover_loop(data, max_effects=1, candidates=CANDIDATES, baseline_sobol=0, candidate_sobol=0)
    t_cheap = time.perf_counter() - t0
    t0 = time.perf_counter()
    full = run_rover_loop(data)
    t_full = time.perf_counter() - t0
    print(f"Scarecrow: cheap budget {t_cheap:.0f} s ({cheap.evaluations} iterations, effects "
          f"{list(cheap.effects_added)}); full loop {t_full:.0f} s ({full.evaluations} iterations, effects "
          f"{list(full.effects_added)}, held-out RMS {full.baseline_held_out.rms_slip:.4f} -> "
          f"{full.final_held_out.rms_slip:.4f}); ratio {t_full / t_cheap:.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--noise", default="0.005,0.01")
    ap.add_argument("--max-wall", type=float, default=None, help="stop starting cases after this many seconds")
    ap.add_argument("--log", default=None, help="append each finished case (JSON lines)")
    ap.add_argument("--from-log", default=None, help="print the table of a log, run nothing")
    ap.add_argument("--scarecrow", action="store_true", help="also time the full loop on the Scarecrow file")
    args = ap.parse_args()
    if args.from_log:
        with open(args.from_log, encoding="utf-8") as fh:
            print(table([json.loads(line) for line in fh if line.strip()]))
        return
    noises = [float(x) for x in args.noise.split(",")]
    t0, records = time.perf_counter(), []
    for seed in range(args.seeds):
        for noise in noises:
            for h in HIDDEN:
                if args.max_wall is not None and time.perf_counter() - t0 > args.max_wall:
                    break
                rec = run_case(h, noise, seed)
                records.append(rec)
                print(json.dumps(rec), flush=True)
                if args.log:
                    with open(args.log, "a", encoding="utf-8") as fh:
                        fh.write(json.dumps(rec) + "\n")
    print(table(records))
    if args.scarecrow:
        scarecrow_timing()


if __name__ == "__main__":
    main()
