"""Benchmark of the rover loop on synthetic data from the rover model itself (plain script, an hour or more):

    python benchmarks/bench_rover_loop.py [--seeds 4] [--first-seed 0] [--hidden none,slip_sinkage,multipass]
                                          [--max-wall S] [--log FILE] [--from-log FILE] [--scarecrow]

Every case draws its own design from its seed (:func:`design`): the true soil (phi 0.50-0.60 rad, K 12-30 mm),
11-17 slopes from 1-4 deg up to the slope at which the true model's slip reaches 0.40-0.65, a regular or a
random grid, slip noise 0.003-0.01, and the mean wheel sinkage with 1 or 2 mm of noise or no sinkage column at
all. Hidden effects: none (baseline data), slip-sinkage n_1 drawn in [0.3, 0.6], multipass (the ruts of the
wheels ahead followed); Scarecrow at 1 g. The loop runs with its default held-out scheme (5-fold over the
interior slopes) and a cheap budget (declared start only, no Sobol starts for the candidates, by default at most one
effect) over the candidates grousers, slip_sinkage, multipass (the slope dependences cost one quasi-static solve
per slope: they are run on the Scarecrow file, --scarecrow).

Visibility: the noise-free version of the same data is fitted with the baseline, and the likelihood ratio that
its residual alone would give against the noise, sum_c n_c ln(1 + r_c^2 / sigma_c^2) (r_c the noise-free
baseline's RMS residual of channel c), is recorded; a case whose expected ratio is below the chi2_1 critical value
at the rule's alpha (6.63 at 0.01) is one no rule can see (the effect is absorbed by phi, K and k_phi within the
noise). Detection rates are given over all cases and over the visible ones.

Recorded per case: the effect named (detection: the hidden one; baseline data: none), a spurious effect (any
other), held-out RMS slip (and sinkage) before/after, runtime. Each finished case is appended to ``--log``
(JSON lines).
"""
from __future__ import annotations

import argparse
import json
import math
import re
import statistics
import time

import numpy as np
from scipy import stats

import terra
from validation.acceptance import sign_flip_p, wilcoxon_p
from validation.multistart import FitJob, fit_many, starts_for
from validation.rover_indication import indication
from validation.rover_level_scarecrow import scarecrow_data
from validation.rover_loop import BUDGET, rover_loop_setup, run_rover_loop
from validation.rover_loop_model import RoverSlipModel
from validation.rover_synthetic import synthetic_rover_data

CANDIDATES = ("grousers", "slip_sinkage", "multipass")
HIDDEN = ("none", "slip_sinkage", "multipass")
ALPHA = 0.01
#: chi2_1 critical value at ALPHA: an expected likelihood ratio below it is invisible to any rule
VISIBLE = float(stats.chi2.isf(ALPHA, 1))


def design(seed: int, hidden: str, slopes: int | None = None) -> dict:
    """The seeded design of one case (module docstring); ``slopes`` replaces the drawn number of slopes (the
    rest of the design unchanged: the same seed's case with more or fewer slopes)."""
    rng = np.random.default_rng(7000 + seed)
    soil = terra.soils.get("dry_sand").replace(phi=float(rng.uniform(0.50, 0.60)), K=float(rng.uniform(0.012, 0.03)))
    effects = {"none": {}, "slip_sinkage": {"slip_sinkage": round(float(rng.uniform(0.3, 0.6)), 3)},
               "multipass": {"multipass": 1.0}}[hidden]
    n = int(rng.choice([11, 13, 15, 17]))
    n = n if slopes is None else int(slopes)
    lo, target = float(rng.uniform(1.0, 4.0)), float(rng.uniform(0.40, 0.65))
    noise = float(rng.choice([0.003, 0.005, 0.01]))
    sinkage_noise = [None, 0.001, 0.002][int(rng.integers(3))]
    regular = bool(rng.integers(2))
    # the slope at which the true model's slip reaches the target, on a 0.25 deg grid
    truth = RoverSlipModel("scarecrow", soil, 9.81, tuple(effects))
    values = dict(truth.start_values(), **({"n_1": effects["slip_sinkage"]} if "slip_sinkage" in effects else {}))
    fine = np.arange(lo + 3.0, 30.0, 0.25)
    slip = truth.predict(values, {"slope": np.radians(fine)})["slip"]
    hi = float(fine[max(int(np.searchsorted(slip, target)) - 1, 0)])
    grid = np.linspace(lo, hi, n)
    while not regular and (grid.size < n or np.min(np.diff(grid)) < 0.2 or np.allclose(grid, np.linspace(lo, hi, n))):
        # random interior slopes between the ends, at least 0.2 deg apart (redrawn until they are)
        grid = np.r_[lo, np.sort(rng.uniform(lo, hi, n - 2)), hi]
    return {"soil": soil, "effects": effects, "slopes_deg": grid, "noise": noise, "sinkage_noise": sinkage_noise,
            "regular": regular, "seed": seed}


def _data(d, noise=True, noise_seed=None):
    """The synthetic data of design ``d`` (noise seed 100 + its seed unless ``noise_seed``; ``noise`` False: none)."""
    return synthetic_rover_data("scarecrow", d["soil"], 9.81, d["slopes_deg"], d["effects"],
                                noise=d["noise"] if noise else 0.0,
                                seed=100 + d["seed"] if noise_seed is None else noise_seed,
                                sinkage_noise=None if d["sinkage_noise"] is None else
                                (d["sinkage_noise"] if noise else 0.0))


def expected_lr(d) -> float:
    """sum_c n_c ln(1 + r_c^2 / sigma_c^2) of the noise-free data's baseline fit (module docstring)."""
    if not d["effects"]:
        return 0.0
    setup = rover_loop_setup(_data(d, noise=False), alpha=ALPHA, max_effects=0)
    base = RoverSlipModel("scarecrow", setup.soil, 9.81, fit_k_phi="sinkage" in setup.channels)
    fit = fit_many([FitJob(base, setup.columns, setup.channels, setup.scales,
                           starts_for(base, n_space=0, declared=True), BUDGET)])[0]
    sigma = {"slip": d["noise"], "sinkage": d["sinkage_noise"]}
    lam = 0.0
    for c in setup.channels:
        n_c = fit.channel_rows[c]
        r2 = setup.scales[c] ** 2 * fit.channel_cost[c] / n_c
        # n_c ln(1 + r_c^2 / sigma_c^2)
        lam += n_c * math.log(1.0 + r2 / sigma[c] ** 2)
    return lam


def paired_ps(trial, channels) -> dict | None:
    """Both paired tests' p of a held-out trial (None when not held out), whichever the rule used."""
    if trial.held_out is None:
        return None
    return {"sign_flip": sign_flip_p(trial.reference_held_out, trial.held_out, channels),
            "wilcoxon": wilcoxon_p(trial.reference_held_out, trial.held_out, channels),
            # the per-slope losses themselves, for other paired tests run on the log
            "reference_losses": {c: trial.reference_held_out.losses[c].tolist() for c in channels},
            "losses": {c: trial.held_out.losses[c].tolist() for c in channels}}


def run_case(hidden: str, seed: int, paired_test: str = "sign_flip", slopes: int | None = None,
             max_effects: int = 1) -> dict:
    """One loop on one synthetic data set; its record (``max_effects`` greedy steps at most)."""
    d = design(seed, hidden, slopes)
    t0 = time.perf_counter()
    lam = expected_lr(d)
    r = run_rover_loop(_data(d), alpha=ALPHA, max_effects=max_effects, candidates=CANDIDATES, baseline_sobol=0,
                       candidate_sobol=0, paired_test=paired_test)
    named = list(r.effects_added)
    ind = indication(r)
    want = [] if hidden == "none" else [hidden]
    return {"hidden": hidden, "seed": seed, "effects": d["effects"], "n": int(d["slopes_deg"].size),
            "slopes_deg": [round(float(d["slopes_deg"][0]), 2), round(float(d["slopes_deg"][-1]), 2)],
            "noise": d["noise"], "sinkage_noise": d["sinkage_noise"], "regular": d["regular"],
            "phi": d["soil"].phi, "K": d["soil"].K, "expected_lr": lam,
            "visible": hidden == "none" or lam >= VISIBLE, "named": named, "detected": named == want,
            "spurious": any(e not in want for e in named), "rms_before": r.baseline_held_out.rms_slip,
            "rms_after": r.final_held_out.rms_slip, "sinkage_rms_before": r.baseline_held_out.rms_sinkage,
            "sinkage_rms_after": r.final_held_out.rms_sinkage, "runtime_s": time.perf_counter() - t0,
            "paired_test": paired_test,
            "verdicts": {t.effect: t.reason for t in r.steps[0].trials} if r.steps else {},
            "paired_p": {t.effect: paired_ps(t, list(r.setup.channels)) for t in r.steps[0].trials} if r.steps else {},
            "max_effects": max_effects,
            # the effect the last step indicates (fails (b) alone, the largest gain; validation.rover_indication)
            "indicated": None if ind is None else ind.effect,
            # the diagnosis of the held-out residuals (validation.rover_diagnosis): the structured pairs
            "structured_baseline": [f"{t.channel}~{t.covariate}" for t in r.baseline_diagnosis if t.structured],
            "structured_final": [f"{t.channel}~{t.covariate}" for t in r.final_diagnosis if t.structured],
            # every greedy step's verdicts (the first is "verdicts" above)
            "step_verdicts": [{t.effect: t.reason for t in step.trials} for step in r.steps]}


def indicated_of(rec):
    """The indicated effect of a record (:func:`validation.rover_indication.indication`); for a log written
    before the record had it, read from the first step's verdicts of a case that named nothing (the one failing
    (b) alone with the largest held-out gain)."""
    if "indicated" in rec:
        return rec["indicated"]
    if rec["named"]:
        return None
    alone = [(float(re.search(r"\((-?[0-9.]+) %\)", v).group(1)), e) for e, v in rec["verdicts"].items()
             if v.startswith("rejected: (b)") and not re.search(r"\((a|c|d)\)", v)]
    return min(alone)[1] if alone else None


def table(records) -> str:
    """Markdown table: per hidden effect, detection (all, visible), indication and spurious counts, RMS,
    runtime."""
    rows = ["| hidden effect | cases | named right | named right, visible cases | not named, indicated right "
            "(indicated wrong) | spurious | held-out RMS slip before -> after (median) | runtime [s] (median) |",
            "|---|---|---|---|---|---|---|---|"]
    for h in HIDDEN:
        rs = [r for r in records if r["hidden"] == h]
        if not rs:
            continue
        vis = [r for r in rs if r["visible"]]
        ind = [indicated_of(r) for r in rs]
        right = sum(i is not None and i == h for i in ind)
        wrong = sum(i is not None and i != h for i in ind)
        rows.append(f"| {h} | {len(rs)} | {sum(r['detected'] for r in rs)} / {len(rs)} | "
                    f"{sum(r['detected'] for r in vis)} / {len(vis)} | {right} ({wrong}) | "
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
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--hidden", default=",".join(HIDDEN))
    ap.add_argument("--max-wall", type=float, default=None, help="stop starting cases after this many seconds")
    ap.add_argument("--log", default=None, help="append each finished case (JSON lines)")
    ap.add_argument("--from-log", default=None, help="print the table of a log, run nothing")
    ap.add_argument("--scarecrow", action="store_true", help="also time the full loop on the Scarecrow file")
    ap.add_argument("--slopes", type=int, default=None,
                    help="every case with this many slopes instead of its drawn 11-17 (the rest of its design kept)")
    ap.add_argument("--max-effects", type=int, default=1,
                    help="greedy steps at most (default 1, the cheap budget; the CLI's default is 2)")
    ap.add_argument("--seed-list", default=None, help="comma-separated seeds instead of --first-seed/--seeds")
    ap.add_argument("--paired-test", default="sign_flip", choices=("sign_flip", "wilcoxon"),
                    help="criterion (b)'s test (default the rover loop's, sign_flip; both p are logged)")
    args = ap.parse_args()
    if args.from_log:
        with open(args.from_log, encoding="utf-8") as fh:
            print(table([json.loads(line) for line in fh if line.strip()]))
        return
    t0, records = time.perf_counter(), []
    seeds = ([int(x) for x in args.seed_list.split(",")] if args.seed_list
             else range(args.first_seed, args.first_seed + args.seeds))
    for seed in seeds:
        for h in args.hidden.split(","):
            if args.max_wall is not None and time.perf_counter() - t0 > args.max_wall:
                break
            rec = run_case(h, seed, args.paired_test, args.slopes, args.max_effects)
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
