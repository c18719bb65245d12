"""Benchmark: issue 13's speed target against the code its figure was measured on, in one process.

Issue 13 asks for 30x real time on MER flat (dry sand, rheological soil, 20 s) and quotes "12-14x measured today".
That figure was measured at :data:`ISSUE_REV` (2026-12-13: docs/rovers.md, 12.2-13.9x), whose API is older than
the scenarios-as-data of issue 13 (``rovers.config.ScenarioConfig``, ``rovers.scenario_setup.setup`` and
``finish``, ``rovers.simulation.run(spec)``) and whose model is lighter (a smooth MER wheel, no transient shear
states, a 0.1 s step limit). This script imports that revision's packages beside the present ones
(``benchmarks/baseline_packages.py``), runs both alternately ``--repeats`` times and prints each one's best CPU
time, real-time factor, solver counts and distance, and the ratio. The ratio carries the issue's figure to this
machine: the present code would run at about (12.2 to 13.9) x ratio on the machine that measured it.

Usage: ``python benchmarks/bench_issue13_figure.py [--duration 20] [--repeats 2] [--baseline REV]``.
"""
from __future__ import annotations

import argparse
import importlib
import time

import baseline_packages
from bench_rover_flat import line, timed_run

#: main when issue 13 quoted "12-14x measured today" (cd29d10, 2026-12-13: the 0.1 s BDF step limit)
ISSUE_REV = "cd29d10"
#: the real-time factors docs/rovers.md gives for that revision (the issue's "12-14x")
ISSUE_FIGURE = (12.2, 13.9)


def issue_run(rovers_old, duration: float):
    """MER flat, dry sand, rheological soil on the old API. Returns (RunOutput, result, wall [s], CPU [s])."""
    config = importlib.import_module(f"{rovers_old.__name__}.config")
    setup = importlib.import_module(f"{rovers_old.__name__}.scenario_setup")
    simulation = importlib.import_module(f"{rovers_old.__name__}.simulation")
    cfg = config.ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71, duration=duration,
                                rheology=True)
    spec, context = setup.setup(cfg)
    wall, cpu = time.perf_counter(), time.process_time()
    raw = simulation.run(spec)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return raw, setup.finish(cfg, spec, context, raw), wall, cpu


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--baseline", default=ISSUE_REV, help=f"a revision with the old API (default {ISSUE_REV})")
    args = parser.parse_args(argv)
    if not args.duration > 0.0:
        parser.error(f"--duration must be > 0 s, got {args.duration}")
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    _, _, rovers_old = baseline_packages.load(args.baseline)
    issue_run(rovers_old, 0.1)                                   # derive and generate both models first
    timed_run(0.1, True)
    best = {"present": None, "issue": None}
    for _ in range(args.repeats):
        for key, run in (("present", lambda: timed_run(args.duration, True)),
                         ("issue", lambda: issue_run(rovers_old, args.duration))):
            out = run()
            if best[key] is None or out[3] < best[key][3]:
                best[key] = out
    print(line("present", *best["present"]))
    print(line(f"at {args.baseline} (the issue's figure)", *best["issue"]))
    ratio = best["issue"][3] / best["present"][3]
    low, high = ISSUE_FIGURE
    print(f"ratio {args.baseline} / present: CPU {ratio:.2f}, wall {best['issue'][2] / best['present'][2]:.2f} "
          f"(best of {args.repeats} alternations each)")
    if args.baseline == ISSUE_REV:
        print(f"the issue's {low:g}-{high:g}x for {ISSUE_REV}, carried by that ratio: the present code at about "
              f"{low * ratio:.1f}-{high * ratio:.1f}x real time on the machine that measured it (target 30x)")


if __name__ == "__main__":
    main()
