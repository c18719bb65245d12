"""Where the MER flat benchmark spends its time, chunk by chunk (issue 13): the run of bench_rover_flat.py (MER flat,
dry sand, rheological soil) with each 1 s chunk's CPU time, solver evaluations (nfev), every right-hand side
(n_rhs), finite-difference Jacobians, accepted and rejected BDF steps, the smallest accepted step, and which states
failed BDF's error test (the component of the largest scaled error in each rejected step).

It watches scipy's BDF from outside (its ``_step_impl`` and the ``norm`` its error test calls are wrapped for this
run only): a diagnostic, not a timing (the wrapping costs a little; bench_rover_flat.py times).

Usage: ``python benchmarks/bench_rover_flat_phases.py [--duration 20] [--rover NAME|FILE]``
"""
from __future__ import annotations

import argparse
import collections
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.integrate._ivp.bdf as bdf

import bench_rover_flat
import rovers.simulation


@dataclass
class Watch:
    """What the wrapped solver and chunks recorded."""

    steps: list = field(default_factory=list)        # (t_old, t_new, Jacobians, rejected components)
    chunks: list = field(default_factory=list)       # (t0, t1, CPU s, nfev, n_rhs, n_jac)
    rejected: list = field(default_factory=list)     # components of the present step's failed error tests


def watched(watch: Watch):
    """Wrap BDF's step, its error norm and rovers.simulation's chunk integration; returns the undo callable."""
    norm, step, simulate = bdf.norm, bdf.BDF._step_impl, rovers.simulation.simulate

    def error_norm(x):
        value = norm(x)
        if sys._getframe(1).f_code.co_name == "_step_impl" and value > 1.0:   # BDF's error test failed
            watch.rejected.append(int(np.argmax(np.abs(x))))
        return value

    def one_step(solver):
        watch.rejected = []
        t_old, n_jac = solver.t, solver.njev
        out = step(solver)
        watch.steps.append((t_old, solver.t, solver.njev - n_jac, watch.rejected))
        return out

    def chunk(system, span, *args, **kwargs):
        cpu = time.process_time()
        res = simulate(system, span, *args, **kwargs)
        watch.chunks.append((span[0], span[1], time.process_time() - cpu, res.nfev, res.n_rhs, res.njev))
        return res

    bdf.norm, bdf.BDF._step_impl, rovers.simulation.simulate = error_norm, one_step, chunk

    def undo():
        bdf.norm, bdf.BDF._step_impl, rovers.simulation.simulate = norm, step, simulate
    return undo


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--rover", default="mer")
    args = parser.parse_args(argv)
    watch = Watch()
    undo = watched(watch)
    try:
        raw, result, wall, cpu = bench_rover_flat.timed_run(args.duration, True, rover=args.rover)
    finally:
        undo()
    names = raw.state_names
    print(f"{args.rover} flat {args.duration:g} s: CPU {cpu:.2f} s, nfev {raw.nfev}, n_rhs {raw.n_rhs}, "
          f"n_jac {raw.n_jac}, distance {result.series['x'][-1]:.6f} m")
    print(f"{'chunk':>13s} {'CPU s':>6s} {'nfev':>5s} {'n_rhs':>5s} {'jac':>4s} {'steps':>5s} {'rej':>4s} "
          f"{'min h s':>8s}  states failing the error test")
    for t0, t1, chunk_cpu, nfev, n_rhs, _ in watch.chunks:
        inside = [s for s in watch.steps if t0 <= s[0] < t1]
        accepted = [s[1] - s[0] for s in inside if s[1] > s[0]]
        failing = collections.Counter(names[k] for s in inside for k in s[3])
        print(f"{t0:6.2f}-{t1:6.2f} {chunk_cpu:6.3f} {nfev:5d} {n_rhs:5d} {sum(s[2] for s in inside):4d} "
              f"{len(accepted):5d} {sum(len(s[3]) for s in inside):4d} {min(accepted, default=np.nan):8.1e}  "
              + ", ".join(f"{name} {n}" for name, n in failing.most_common(4)))


if __name__ == "__main__":
    main()
