"""Benchmark: MER ``flat`` on dry sand with the rheological soil states, 20 s simulated (issues 5, 13, 16).

Prints the real-time factor (simulated time / wall time; CPU time as well, less sensitive to other jobs on a shared
machine), right-hand-side evaluations and their mean cost, finite-difference Jacobians, and, as baselines run in
the same process:

* the benchmark with the code at the baseline revision ``--baseline`` (default :data:`BASELINE_REV`, main before
  the speed-ups of issue 13; terra, mbs and rovers of that revision imported beside the present ones by
  ``benchmarks/baseline_packages.py``) and with every wheel of a batch evaluated
  (``RoverCoupling(distinct_wheels=False)``, the path before each distinct wheel input of a Jacobian's columns
  went to the contact model once), timed alternately with the benchmark, ``--repeats`` times each, best of each
  (the same numbers: the distance is printed for each);
* the same scenario with the steady-state soil (no soil states);
* the rheological run on the reference path (no Jacobian carried between chunks, contacts evaluated state by
  state, scipy's own Newton test: the solver path before the speed-ups, same results to the solver's tolerance);
* as a comparison, the rheological run with the BDF step limit of ``PREVIOUS_MAX_STEP`` (0.1 s, the scenario's
  before it became 0.25 s in issue 13: the same distance, slip and sinkage to 3-4 digits; 0.02 s before that).

``nfev`` counts the evaluations of the solver's steps, ``n_rhs`` every evaluation (steps, the finite-difference
Jacobian columns, which go through the contact model in one batched call per Jacobian, and the output samples),
``n_jac`` the finite-difference Jacobians computed. Then profiles a short rheological run and says where the time
goes (tottime summed by package of this checkout: terra, mbs generated code, mbs, rovers; scipy, numpy).

Usage: ``python benchmarks/bench_rover_flat.py [--duration 20] [--profile-duration 3] [--repeats 2]
[--baseline REV] [--rover NAME|FILE]`` (``--rover`` a shipped rover or a rover file: e.g. MER's description with a smooth wheel,
to compare with a version before the MER wheel carried its grousers).
"""
from __future__ import annotations

import argparse
import cProfile
import pstats
import sys
import time
import importlib
from collections import defaultdict
from dataclasses import dataclass, replace
from pathlib import Path

import baseline_packages
import rovers
import rovers.scenario

#: the scenario's BDF step limit before it became 0.25 s, run as a comparison (same summary figures to 3-4 digits)
PREVIOUS_MAX_STEP = 0.1  # s


#: main before the speed-ups of issue 13 (8f4ed87: the grousered MER, terra's issue-16 contact)
BASELINE_REV = "8f4ed87"

#: the root of this checkout (its packages terra, mbs, rovers are told apart in the profile by their path in it)
ROOT = Path(rovers.__file__).resolve().parent.parent


@dataclass(frozen=True)
class Scenarios:
    """What a run needs from a version of the rovers package (the present one, or a baseline revision's)."""

    ScenarioConfig: type
    load_rover: object
    scenario_for: object
    prepare: object
    run: object
    finish: object

    @classmethod
    def of(cls, package: str = "rovers") -> "Scenarios":
        module = {name: importlib.import_module(f"{package}.{name}")
                  for name in ("config", "rover_models", "scenario_setup", "simulation", "verdicts")}
        return cls(module["config"].ScenarioConfig, module["rover_models"].load_rover,
                   module["scenario_setup"].scenario_for, module["simulation"].prepare, module["simulation"].run,
                   module["verdicts"].finish)


PRESENT = Scenarios.of()


def timed_run(duration: float, rheology: bool, progress=None, reference=False, max_step=None, rover="mer",
              every_wheel=False, code: Scenarios = PRESENT):
    """One run; ``reference``: without the carried Jacobian and the batched loads (Integration.carry_jacobian,
    Integration.batched_loads False) and with scipy's Newton test (Integration.newton_tol None), the path before
    these speed-ups; ``max_step`` [s] replaces the scenario's;
    ``every_wheel``: the batched loads evaluate every wheel of every state (RoverCoupling.distinct_wheels False);
    ``code``: the version of the rovers package that runs it. Returns (RunOutput, RoverResult, wall time [s], CPU
    time [s])."""
    cfg = code.ScenarioConfig(rover=rover, scenario="flat", soil="dry_sand", gravity=3.71, duration=duration,
                              rheology=rheology)
    model = code.load_rover(rover, (0.0, 0.0, -3.71))
    scenario = code.scenario_for(cfg, model)
    options = scenario.integration
    if reference:
        options = replace(options, carry_jacobian=False, carry_step=False, batched_loads=False, newton_tol=None)
    if max_step is not None:
        options = replace(options, max_step=max_step)
    prepared = code.prepare(replace(scenario, integration=options), model)
    if every_wheel:
        prepared.coupling.distinct_wheels = False
    wall, cpu = time.perf_counter(), time.process_time()
    raw = code.run(prepared, progress=progress)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    result = code.finish(cfg, prepared, raw)
    return raw, result, wall, cpu


def package_of(filename: str) -> str:
    """The profile label of a source file: a package of this checkout by its path in it, else scipy, numpy."""
    if "mbs-generated" in filename:
        return "mbs generated code"
    path = Path(filename)
    if path.is_absolute() and path.resolve().is_relative_to(ROOT):
        relative = path.resolve().relative_to(ROOT)
        package = relative.parts[0]
        if package == "terra":
            return "terra (" + relative.name + ")"
        if package == "mbs":
            return "mbs (numeric system, simulate)"
        if package == "rovers":
            return "rovers (coupling, drives, outputs)"
        return "other (" + package + ")"
    if "/scipy/" in filename:
        return "scipy (integrator, LU)"
    if "/numpy/" in filename or filename.startswith("~") or filename.startswith("{"):
        return "numpy / builtins"
    return "other"


def where_time_goes(duration: float, rover="mer"):
    prof = cProfile.Profile()
    prof.enable()
    timed_run(duration, rheology=True, rover=rover)
    prof.disable()
    stats = pstats.Stats(prof)
    by_pkg = defaultdict(float)
    total = 0.0
    for (filename, _, func), (_, _, tottime, _, _) in stats.stats.items():
        total += tottime
        by_pkg[package_of(filename)] += tottime
    return total, sorted(by_pkg.items(), key=lambda kv: -kv[1])


def line(label, raw, result, wall, cpu):
    """One printed row of figures (``n_jac`` "-" for a version of RunOutput without it)."""
    return (f"{label:34s} status {result.status:9s} sim {result.sim_time:5.2f} s  wall {wall:6.2f} s  CPU {cpu:6.2f} s"
            f"  real time x{result.sim_time / wall:6.2f} (CPU x{result.sim_time / cpu:6.2f})  nfev {raw.nfev:5d}  "
            f"n_rhs {raw.n_rhs:5d}  n_jac {getattr(raw, 'n_jac', '-'):>3}  {1e3 * cpu / max(raw.n_rhs, 1):.3f} ms CPU per RHS (all in)"
            f"  distance {result.series['x'][-1]:.12f} m")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--profile-duration", type=float, default=3.0)
    parser.add_argument("--repeats", type=int, default=2, help="alternations of the benchmark and its baselines")
    parser.add_argument("--baseline", default=BASELINE_REV, help="git revision of the code before (default: main "
                                                                 "before issue 13's speed-ups)")
    parser.add_argument("--rover", default="mer", help="a shipped rover or a rover file (default mer)")
    args = parser.parse_args(argv)
    _, _, rovers_old = baseline_packages.load(args.baseline)
    before = Scenarios.of(rovers_old.__name__)
    variants = {"now": {}, "before": {"code": before}, "every wheel": {"every_wheel": True}}
    for options in variants.values():  # warm-up: load (or derive) the cached equations, compile
        timed_run(0.1, rheology=True, rover=args.rover, **options)
    best = {}
    for _ in range(args.repeats):
        for name, options in variants.items():
            out = timed_run(args.duration, True, progress=sys.stderr, rover=args.rover, **options)
            if name not in best or out[3] < best[name][3]:
                best[name] = out
    raw, res, wall, cpu = best["now"]
    print(line("rheological soil (benchmark)", raw, res, wall, cpu))
    print(line(f"rheological at {args.baseline} (before)", *best["before"]))
    print(line("rheological, every wheel of a batch", *best["every wheel"]))
    for name in ("before", "every wheel"):
        raw_b, res_b, wall_b, cpu_b = best[name]
        print(f"ratio {name} / benchmark: CPU {cpu_b / cpu:.2f}, wall {wall_b / wall:.2f}, n_rhs {raw_b.n_rhs} vs "
              f"{raw.n_rhs} (best of {args.repeats} alternations each; distance {res_b.series['x'][-1]:.9f} vs "
              f"{res.series['x'][-1]:.9f} m)", flush=True)
    rows = []
    for label, rheology, reference, max_step in (("steady-state soil (baseline)", False, False, None),
                                                 ("rheological, reference path", True, True, None),
                                                 (f"rheological, max_step {PREVIOUS_MAX_STEP:g} s", True, False,
                                                  PREVIOUS_MAX_STEP)):
        out = timed_run(args.duration, rheology, progress=sys.stderr, reference=reference, max_step=max_step,
                        rover=args.rover)
        rows.append(out)
        print(line(label, *out), flush=True)
    (_, _, _, cpu_ss), (raw_ref, res_ref, _, cpu_ref), (_, res_ms, _, cpu_ms) = rows
    print(f"ratio CPU(rheological) / CPU(steady-state) = {cpu / cpu_ss:.2f}")
    print(f"ratio CPU(reference path) / CPU(rheological) = {cpu_ref / cpu:.2f} (reference: a fresh FD Jacobian "
          f"at every chunk start, contacts state by state; n_rhs {raw_ref.n_rhs} vs {raw.n_rhs}; distance "
          f"{res_ref.series['x'][-1]:.4f} vs {res.series['x'][-1]:.4f} m)")
    print(f"ratio CPU(max_step {PREVIOUS_MAX_STEP:g} s) / CPU(rheological) = {cpu_ms / cpu:.2f} (the scenario's "
          f"max_step is {rovers.scenario.Integration().max_step:g} s; distance {res_ms.series['x'][-1]:.4f} vs {res.series['x'][-1]:.4f} m, mean slip "
          f"{res_ms.series['slip'][-5:].mean():.4f} vs {res.series['slip'][-5:].mean():.4f})")
    total, parts = where_time_goes(args.profile_duration, args.rover)
    print(f"\nprofile of a {args.profile_duration:g} s rheological run: {total:.1f} s of tottime")
    for key, value in parts[:14]:
        print(f"  {100 * value / total:5.1f} %  {value:7.2f} s  {key}")


if __name__ == "__main__":
    main()
