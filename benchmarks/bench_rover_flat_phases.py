"""Where the MER flat benchmark spends its time, chunk by chunk (issue 13): the run of bench_rover_flat.py (MER flat,
dry sand, rheological soil) with each 1 s chunk's CPU time, solver evaluations (nfev), every right-hand side
(n_rhs), finite-difference Jacobians, accepted BDF steps, the smallest accepted step, and the two ways a step is
cut: the error test failed (``rej``; the state of the largest scaled error in each rejected step), or the Newton
iteration did not converge with a current Jacobian, so BDF halved the step (``newt``; the state of the largest
scaled Newton update of its last iteration).

It watches scipy's BDF from outside (its ``_step_impl``, its ``solve_bdf_system`` and the ``norm`` both call are
wrapped for this run only): a diagnostic, not a timing (the wrapping costs a little; bench_rover_flat.py times).

Usage: ``python benchmarks/bench_rover_flat_phases.py [--duration 20] [--rover NAME|FILE]``
"""
from __future__ import annotations

import argparse
import collections
import inspect
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import scipy
import scipy.integrate._ivp.bdf as bdf

import bench_rover_flat
import rovers.simulation


@dataclass
class Watch:
    """What the wrapped solver and chunks recorded."""

    steps: list = field(default_factory=list)        # (t_old, t_new, Jacobians, rejected, Newton failures)
    chunks: list = field(default_factory=list)       # (t0, t1, CPU s, nfev, n_rhs, n_jac)
    rejected: list = field(default_factory=list)     # components of the present step's failed error tests
    newton: list = field(default_factory=list)       # components of the present step's failed Newton solves
    update: int = -1                                 # component of the largest scaled Newton update, last iteration


def _error_test_line() -> int:
    """The line of scipy's BDF ``_step_impl`` that computes the error test's norm (not the order selection's)."""
    lines, first = inspect.getsourcelines(bdf.BDF._step_impl)
    found = [first + i for i, line in enumerate(lines) if "error_norm = norm(error / scale)" in line]
    if len(found) != 1:
        raise RuntimeError(f"scipy {scipy.__version__}: BDF's error test not found in _step_impl ({len(found)} lines)")
    return found[0]


def watched(watch: Watch):
    """Wrap BDF's step, its error norm and rovers.simulation's chunk integration; returns the undo callable."""
    norm, step, simulate = bdf.norm, bdf.BDF._step_impl, rovers.simulation.simulate
    newton = bdf.solve_bdf_system
    test_line = _error_test_line()

    def error_norm(x):
        value = norm(x)
        frame = sys._getframe(1)
        caller = frame.f_code.co_name
        if caller == "_step_impl" and frame.f_lineno == test_line and value > 1.0:   # BDF's error test failed
            watch.rejected.append(int(np.argmax(np.abs(x))))
        elif caller == "solve_bdf_system":          # a Newton update dy / scale
            watch.update = int(np.argmax(np.abs(x)))
        return value

    def newton_solve(*args):
        watch.update = -1                           # (a non-finite derivative stops it before any update)
        out = newton(*args)
        if not out[0]:                              # not converged: a new Jacobian, or (with a current one) h / 2
            watch.newton.append(watch.update)
        return out

    def one_step(solver):
        watch.rejected, watch.newton = [], []
        t_old, n_jac = solver.t, solver.njev
        out = step(solver)
        # a failure followed by a Jacobian refresh is not a cut: count only the failures BDF answered with h / 2
        cuts = watch.newton[solver.njev - n_jac:] if solver.njev > n_jac else watch.newton
        watch.steps.append((t_old, solver.t, solver.njev - n_jac, watch.rejected, cuts))
        return out

    def chunk(system, span, *args, **kwargs):
        cpu = time.process_time()
        res = simulate(system, span, *args, **kwargs)
        watch.chunks.append((span[0], span[1], time.process_time() - cpu, res.nfev, res.n_rhs, res.njev))
        return res

    bdf.norm, bdf.BDF._step_impl, rovers.simulation.simulate = error_norm, one_step, chunk
    bdf.solve_bdf_system = newton_solve

    def undo():
        bdf.norm, bdf.BDF._step_impl, rovers.simulation.simulate = norm, step, simulate
        bdf.solve_bdf_system = newton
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
          f"{'newt':>4s} {'min h s':>8s}  states failing the error test; the Newton iteration")
    for t0, t1, chunk_cpu, nfev, n_rhs, _ in watch.chunks:
        inside = [s for s in watch.steps if t0 <= s[0] < t1]
        accepted = [s[1] - s[0] for s in inside if s[1] > s[0]]
        failing = collections.Counter(names[k] for s in inside for k in s[3])
        diverging = collections.Counter(names[k] for s in inside for k in s[4] if k >= 0)
        print(f"{t0:6.2f}-{t1:6.2f} {chunk_cpu:6.3f} {nfev:5d} {n_rhs:5d} {sum(s[2] for s in inside):4d} "
              f"{len(accepted):5d} {sum(len(s[3]) for s in inside):4d} {sum(len(s[4]) for s in inside):4d} "
              f"{min(accepted, default=np.nan):8.1e}  "
              + ", ".join(f"{name} {n}" for name, n in failing.most_common(3)) + "; "
              + ", ".join(f"{name} {n}" for name, n in diverging.most_common(3)))


if __name__ == "__main__":
    main()
