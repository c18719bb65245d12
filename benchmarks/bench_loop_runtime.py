"""Runtime of the single-wheel loop per data set (plain script, minutes: ``python benchmarks/bench_loop_runtime.py``)

    python benchmarks/bench_loop_runtime.py [--cases none:0,grouser:0,...] [--more] [--workers 1]

Runs :func:`validation.loop.run_loop` as the acceptance-rule benchmark does (``benchmarks/bench_loop_rule.py``:
synthetic data of ``validation.synthetic`` with the seed's design, 5 folds, at most 2 effects, its default starts,
in-line fits) on seed 0 of the baseline and of eight hidden effects, and with ``--more`` on four other designs
(36, 48 and 60 points, noise 2x). For each case it prints the wall and CPU time, the effects found, and the
runtime in units of one model evaluation of the baseline on the same data measured in the same process (a
figure that does not move with the machine's load); and, against the same process, the batched model call of a
per-row soil (what every Jacobian of the loop makes) against one terra call per distinct soil (the path every
Jacobian silently took before the loop's per-row phi reached terra's batched contact integral).

``BEFORE`` holds the CPU seconds of the same cases at commit 539f958 (before the speed-up), measured on the same
machine in the same session, one loop process beside one of the new code; the script prints the ratio.
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from bench_loop_rule import design
from validation.fitting import residual_vector
from validation.loop import run_loop
from validation.loop_setup import prepare
from validation.synthetic import synthetic_data
from validation.wheel_prediction import _predict_by_soil, _predict_group

#: seed 0 of the baseline and of the hidden effects timed in issue 12 (24 points, skid points, noise 0.5x)
CASES = ("none:0", "grouser:0", "slip_sinkage:0", "rear_contact:0", "multipass:0", "rate_dependence:0",
         "lateral_bulldozing:0", "offset_drawbar_pull:0", "slip_shear_modulus:0")
#: other designs: 36 points on slip levels; 48 points noise 1x; 48 points noise 2x; 60 points
MORE = ("none:2", "grouser:3", "offset_drawbar_pull:8", "slip_sinkage:4")
#: CPU seconds per case at 539f958 (before the speed-up), measured 2026-12-17 on the shared 2-core machine (load
#: 3-6) beside a run of the new code (docs/validation.md, "Runtime per data set")
BEFORE = {"none:0": 6.0, "grouser:0": 26.3, "slip_sinkage:0": 65.9, "rear_contact:0": 51.9, "multipass:0": 54.3,
          "rate_dependence:0": 43.2, "lateral_bulldozing:0": 9.1, "offset_drawbar_pull:0": 25.0,
          "slip_shear_modulus:0": 89.8, "none:2": 5.9, "grouser:3": 33.1, "offset_drawbar_pull:8": 492.0,
          "slip_sinkage:4": 102.4}


def _unit_cost(data, seed: int) -> float:
    """Seconds of one baseline model evaluation (all rows, all channels) on the case's data, best of 5."""
    setup = prepare(data, None, None, None, 5, seed)
    values = setup.model.start_values()
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        residual_vector(setup.model, values, setup.columns, setup.channels, setup.scales)
        best = min(best, time.perf_counter() - t)
    return best


def batched_vs_per_soil(n_points: int = 24, blocks: int = 5) -> tuple:
    """(batched s, per-soil s) of one model call on a tiled batch with a per-row phi and K, as in a Jacobian."""
    data = synthetic_data(None, seed=1000, design=design(0))
    setup = prepare(data, None, None, None, 5, 0)
    cols = {k: np.tile(np.asarray(v)[:n_points], blocks) for k, v in setup.columns.items()}
    v = setup.model.start_values()
    phi = np.repeat(v["phi"] * (1.0 + 1e-6 * np.arange(blocks)), n_points)
    K = np.repeat(v["K"] * (1.0 + 1e-6 * np.arange(blocks)[::-1]), n_points)
    per_row = {"phi": phi, "K": K}
    timings = []
    for fn in (lambda: _predict_group(setup.model, dict(v, phi=phi, K=K), cols, per_row),
               lambda: _predict_by_soil(setup.model, v, cols, per_row, len(phi))):
        best = float("inf")
        for _ in range(5):
            t = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t)
        timings.append(best)
    return tuple(timings)


def run_case(case: str) -> dict:
    """One loop run of ``hidden:seed``; its timings and verdict."""
    hidden, seed = case.split(":")
    seed = int(seed)
    data = synthetic_data(None if hidden == "none" else hidden, seed=1000 + seed, design=design(seed))
    unit = _unit_cost(data, seed)
    t0, c0 = time.perf_counter(), time.process_time()
    r = run_loop(data, folds=5, max_effects=2, workers=1, seed=seed)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"case": case, "n_points": data.n_points, "wall_s": wall, "cpu_s": cpu, "evaluations": cpu / unit,
            "found": list(r.effects_added)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--more", action="store_true", help="also the 36-, 48- and 60-point designs")
    args = ap.parse_args()
    cases = [c for c in args.cases.split(",") if c] + (list(MORE) if args.more else [])
    fast, slow = batched_vs_per_soil()
    print(f"one model call, 5 x 24 rows with per-row phi and K: batched {1e3 * fast:.1f} ms, one terra call per "
          f"soil {1e3 * slow:.1f} ms ({slow / fast:.1f}x)")
    print(f"\n{'case':26s} {'points':>6s} {'wall s':>7s} {'CPU s':>7s} {'evals':>7s} {'before CPU s':>12s} "
          f"{'speed-up':>8s}  found")
    for case in cases:
        rec = run_case(case)
        before = BEFORE.get(case)
        ratio = f"{before / rec['cpu_s']:7.1f}x" if before else "       -"
        print(f"{case:26s} {rec['n_points']:6d} {rec['wall_s']:7.1f} {rec['cpu_s']:7.1f} {rec['evaluations']:7.0f} "
              f"{before if before else '-':>12} {ratio}  {rec['found']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
