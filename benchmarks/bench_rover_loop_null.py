"""The null law of a candidate's likelihood ratio in the rover loop (plain script, some 30 s a draw):

    python benchmarks/bench_rover_loop_null.py [--seed 30] [--draws 20] [--first-draw 0] [--candidate slip_sinkage]

Takes the baseline design of one seed of ``bench_rover_loop.py`` (its soil, slopes, noise and sinkage column;
hidden effect none), draws the data afresh ``--draws`` times (noise seeds 5000 + k), runs the rover loop with that
one candidate and the benchmark's cheap budget, and records the candidate's likelihood ratio Lambda on the
full-data fits (criterion (d) of the rule). A parameter with its null on the edge of its box (n_1 >= 0 for
slip_sinkage) has, asymptotically, the law 1/2 chi2_0 + 1/2 chi2_1 under the null; the script prints the draws
against it: how many are 0, how many reach the rule's critical value chi2_1(0.99) = 6.63, and the largest.

Each draw is printed as a JSON line as it finishes.
"""
from __future__ import annotations

import argparse
import sys
import time

from scipy import stats

from bench_rover_loop import ALPHA, CANDIDATES, _data, design
from rovers import strict_json
from validation.rover_loop import run_rover_loop


def draw(d: dict, candidate: str, k: int) -> float:
    """The candidate's likelihood ratio on draw k of design d."""
    r = run_rover_loop(_data(d, noise_seed=5000 + k), alpha=ALPHA, max_effects=1, candidates=(candidate,),
                       baseline_sobol=0, candidate_sobol=0)
    return float(r.steps[0].trials[0].lr.statistic)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=30)
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--first-draw", type=int, default=0)
    ap.add_argument("--candidate", default="slip_sinkage", choices=CANDIDATES)
    args = ap.parse_args(argv)
    checks = (("--seed", args.seed, 0), ("--draws", args.draws, 1), ("--first-draw", args.first_draw, 0))
    for name, value, low in checks:
        if value < low:
            ap.error(f"{name} must be >= {low}, got {value}")
    d = design(args.seed, "none")
    lrs = []
    for k in range(args.first_draw, args.first_draw + args.draws):
        t0 = time.perf_counter()
        lrs.append(draw(d, args.candidate, k))
        record = {"seed": args.seed, "draw": k, "lr": lrs[-1], "s": round(time.perf_counter() - t0, 1)}
        print(strict_json.dumps(record), flush=True)
    critical = float(stats.chi2.isf(ALPHA, 1))
    # the null law of a parameter on the edge of its box: P(Lambda >= x) = chi2_1.sf(x) / 2 for x > 0
    expected = len(lrs) * 0.5 * stats.chi2.sf(critical, 1)
    largest = max(lrs)
    tail = 0.5 * stats.chi2.sf(largest, 1) if largest > 1e-6 else 1.0
    print(f"{args.candidate} on seed {args.seed}'s baseline design, {len(lrs)} draws: {sum(x < 1e-6 for x in lrs)} "
          f"at 0 (the law: half), {sum(x >= critical for x in lrs)} at >= {critical:.2f} (the law: {expected:.2f}), "
          f"largest {largest:.3g} (P(Lambda >= it) = {tail:.2g} under the law)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
