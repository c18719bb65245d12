"""Benchmark: what the speeds' absolute tolerance (``Integration.rate_time``, issue 13) costs and changes.

For each case (rover, scenario, soil) three runs of :func:`rovers.simulation.run`:

* ``default``: the scenario's integration as shipped (``rate_time`` 1 s: every state held to atol = 1e-5);
* ``speeds``: the same with ``rate_time`` ``--rate-time`` (default 0.01 s: the speeds held to atol / rate_time);
* ``reference``: rtol 1e-6, atol 1e-8, ``rate_time`` 1 s (every state held 1000 times tighter than ``default``).

It prints CPU time, right-hand sides, Jacobians, and the error of ``default`` and ``speeds`` against ``reference``:
final chassis x, y, z [mm], the mean slip of the last 20 samples, the largest difference of any wheel's normal
load over the run relative to the largest load, the largest sinkage [mm].

Usage: ``python benchmarks/bench_rover_tolerances.py [--duration 20] [--rate-time 0.01]
[--cases mer:flat,rcle:flat,...]``
"""
from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

from rovers.config import ScenarioConfig
from rovers.result import WHEELS
from rovers.rover_models import load_rover
from rovers.scenario_setup import scenario_for
from rovers.simulation import prepare, run
from rovers.verdicts import finish

#: (rover, scenario, rheological soil, slope [deg], gravity [m/s^2] or None for the rover's default)
CASES = {
    "mer:flat": ("mer", "flat", True, 0.0, 3.71),
    "rcle:flat": ("rcle", "flat", True, 0.0, 3.71),
    "scarecrow:flat": ("scarecrow", "flat", True, 0.0, None),
    "mer:slope": ("mer", "slope", True, 15.0, 3.71),
    "scarecrow:slope": ("scarecrow", "slope", False, 12.0, None),
    "mer:driveaway": ("mer", "driveaway", False, 20.0, 3.71),
    "mer:obstacle": ("mer", "obstacle", False, 0.0, 3.71),
    "mer:hard-ground": ("mer", "hard-ground", False, 0.0, 3.71),
}


def one_run(key: str, duration: float, **integration):
    """(RunOutput, RoverResult, CPU s) of case ``key`` with the Integration fields ``integration`` replaced."""
    rover, scenario, rheology, slope, gravity = CASES[key]
    cfg = ScenarioConfig(rover=rover, scenario=scenario, soil="dry_sand", gravity=gravity, duration=duration,
                         rheology=rheology, slope=math.radians(slope))
    model = load_rover(rover, (0.0, 0.0, -cfg.gravity))
    spec = scenario_for(cfg, model)
    spec = replace(spec, integration=replace(spec.integration, **integration))
    prepared = prepare(spec, model)
    cpu = time.process_time()
    raw = run(prepared)
    cpu = time.process_time() - cpu
    return raw, finish(cfg, prepared, raw), cpu


def errors(raw, result, ref_raw, ref_result) -> str:
    """The differences of one run from the reference run, as a printed row."""
    names = raw.state_names
    xyz = [1e3 * abs(raw.y[names.index(k), -1] - ref_raw.y[names.index(k), -1]) for k in ("x", "y", "z")]
    slip = abs(np.mean(result.series["slip"][-20:]) - np.mean(ref_result.series["slip"][-20:]))
    n = min(raw.t.size, ref_raw.t.size)
    load = max(np.max(np.abs(raw.outputs[f"normal_load_{w}"][:n] - ref_raw.outputs[f"normal_load_{w}"][:n]))
               for w in WHEELS)
    top = max(np.max(np.abs(ref_raw.outputs[f"normal_load_{w}"][:n])) for w in WHEELS)
    sink = 1e3 * abs(np.max(result.series["sinkage"]) - np.max(ref_result.series["sinkage"]))
    return (f"dx {xyz[0]:7.3f} dy {xyz[1]:7.3f} dz {xyz[2]:7.3f} mm  slip {slip:.1e}  load {load / top:.1e}  "
            f"sinkage {sink:.3f} mm")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--rate-time", type=float, default=0.01, help="Integration.rate_time of the 'speeds' runs [s]")
    parser.add_argument("--cases", default=",".join(CASES), help=f"comma-separated, of {', '.join(CASES)}")
    args = parser.parse_args(argv)
    one_run("mer:flat", 0.1)  # warm-up: load (or derive) the cached equations
    totals = {"default": [0.0, 0], "speeds": [0.0, 0]}
    for key in args.cases.split(","):
        ref = one_run(key, args.duration, rtol=1e-6, atol=1e-8, rate_time=1.0)
        runs = {"default": one_run(key, args.duration), "speeds": one_run(key, args.duration, rate_time=args.rate_time)}
        print(f"{key:16s} reference: status {ref[1].status}, CPU {ref[2]:6.2f} s, n_rhs {ref[0].n_rhs}")
        for name, (raw, result, cpu) in runs.items():
            totals[name][0] += cpu
            totals[name][1] += raw.n_rhs
            print(f"  {name:7s} status {result.status:9s} CPU {cpu:6.2f} s  n_rhs {raw.n_rhs:5d}  "
                  f"n_jac {raw.n_jac:3d}  " + errors(raw, result, ref[0], ref[1]), flush=True)
    (cpu_d, rhs_d), (cpu_s, rhs_s) = totals["default"], totals["speeds"]
    print(f"all cases: CPU default / speeds {cpu_d / cpu_s:.2f} ({cpu_d:.2f} s vs {cpu_s:.2f} s), n_rhs {rhs_d} vs "
          f"{rhs_s} (rate_time {args.rate_time:g} s)")


if __name__ == "__main__":
    main()
