"""Benchmark: one call of terra's six-wheel contact (``evaluate_many``) replayed on recorded wheel states (issue 13).

Runs the scenario of ``bench_rover_flat.py`` (MER ``flat``, dry sand, rheological soil; ``--duration`` s) once with
the present code and records every call of the contact model: its inputs (time, point states, soil states) and
the terrain's cell fields at the time (a copy after each chunk's ruts). Then replays the calls on the present
contact model and on the one of the baseline revision ``--baseline`` (terra, mbs, rovers of that revision imported
beside the present ones by ``benchmarks/baseline_packages.py``), alternately, ``--repeats`` times, best of each,
and prints the microseconds per call (each call's best) in four groups:

* ``virgin``: six wheels, all travelling forwards, no rut under any wheel;
* ``ruts``: six wheels, all travelling forwards, a rut under at least one;
* ``mirrored``: six wheels, at least one slower than v_floor or travelling backwards (the blended branch);
* ``jacobian``: a batch of more than six wheels (a finite-difference Jacobian's distinct wheel inputs).

It also checks that both versions return the same numbers for every recorded call (forces, torques, state rates
and every output; ``identical`` bit for bit, else the largest relative difference).

Usage: ``python benchmarks/bench_contact_call.py [--duration 20] [--repeats 3] [--baseline REV]``.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass

import numpy as np

import baseline_packages
from bench_rover_flat import PRESENT, Scenarios

#: the groups of calls, in the order printed
GROUPS = ("virgin", "ruts", "mirrored", "jacobian")


@dataclass(frozen=True)
class Call:
    """One recorded contact call: its arguments and the index of the terrain cells it saw."""

    t: float
    arrays: tuple          # positions, rotations, velocities, angular velocities, states
    cells: int
    group: str


def prepared_run(duration: float, code: Scenarios):
    """The benchmark's scenario prepared (not integrated) with a version of the rovers package."""
    cfg = code.ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71, duration=duration,
                              rheology=True)
    model = code.load_rover("mer", (0.0, 0.0, -3.71))
    return cfg, code.prepare(code.scenario_for(cfg, model), model)


def record(duration: float):
    """Every contact call of one run of the present code, and the terrain cells after each chunk's ruts."""
    _, prepared = prepared_run(duration, PRESENT)
    ground = prepared.ground
    contact, terrain = ground.contact, ground.terrain
    calls, snapshots = [], [terrain._cell_fields().copy()]
    evaluate_many, commit = contact.evaluate_many, ground.commit

    def recording(t, positions, rotations, velocities, angular_velocities, states, terrain_, *, frame):
        arrays = tuple(np.array(a, dtype=float) for a in (positions, rotations, velocities, angular_velocities,
                                                           states))
        out = evaluate_many(t, positions, rotations, velocities, angular_velocities, states, terrain_, frame=frame)
        geo_vx = out[3].contact_frame[:, :, 0]
        forwards = bool(np.all(np.add.reduce(arrays[2] * geo_vx, axis=1) >= contact.speed_floor))
        group = ("jacobian" if len(positions) > 6 else "mirrored" if not forwards
                 else "ruts" if np.any(out[3].rut_depth > 0.0) else "virgin")
        calls.append(Call(float(t), arrays, len(snapshots) - 1, group))
        return out

    def committing(res, rover):
        cells = commit(res, rover)
        snapshots.append(terrain._cell_fields().copy())
        return cells

    contact.evaluate_many, ground.commit = recording, committing
    PRESENT.run(prepared)
    return calls, snapshots


def replay(contact, terrain, calls, snapshots):
    """Replay ``calls`` on ``contact`` over ``terrain`` (its cells set to each call's); returns the seconds of each
    call and every call's results."""
    spent = np.zeros(len(calls))
    results = []
    cells = terrain._cell_fields()
    current = -1
    for n, call in enumerate(calls):
        if call.cells != current:
            np.copyto(cells, snapshots[call.cells])
            current = call.cells
        start = time.perf_counter()
        out = contact.evaluate_many(call.t, *call.arrays, terrain, frame="world")
        spent[n] = time.perf_counter() - start
        results.append(out)
    return spent, results


def flat(out) -> list:
    """The numbers of one call's results (force, torque, rates, then every output field) as arrays."""
    force, torque, rates, outputs = out
    return [force, torque, rates] + [np.asarray(v, dtype=float) for v in vars(outputs).values()]


def largest_difference(results_a, results_b) -> float:
    """Largest relative difference between two replays' results (0.0: identical bit for bit)."""
    worst = 0.0
    for a, b in zip(results_a, results_b):
        for x, y in zip(flat(a), flat(b)):
            if not np.array_equal(x, y):
                worst = max(worst, float(np.max(np.abs(x - y) / np.maximum(np.abs(y), 1e-300))))
    return worst


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline", default="f1a38de", help="git revision of the code before")
    args = parser.parse_args(argv)
    _, _, rovers_old = baseline_packages.load(args.baseline)
    calls, snapshots = record(args.duration)
    counts = {g: sum(c.group == g for c in calls) for g in GROUPS}
    versions = {"now": PRESENT, "before": Scenarios.of(rovers_old.__name__)}
    grounds = {name: prepared_run(args.duration, code)[1].ground for name, code in versions.items()}
    best, results = {}, {}
    for _ in range(args.repeats):
        for name, ground in grounds.items():
            spent, results[name] = replay(ground.contact, ground.terrain, calls, snapshots)
            best[name] = np.minimum(best.get(name, spent), spent)
    groups = np.array([c.group for c in calls])
    print(f"{len(calls)} contact calls of a {args.duration:g} s MER flat run, replayed (each call's best of "
          f"{args.repeats}):")
    for g in GROUPS:
        if counts[g]:
            now, before = (1e6 * best[n][groups == g].mean() for n in ("now", "before"))
            print(f"  {g:9s} {counts[g]:5d} calls  now {now:7.1f} us  {args.baseline} {before:7.1f} us  "
                  f"ratio {before / now:5.2f}")
    total_now, total_before = (best[n].sum() for n in ("now", "before"))
    print(f"  all       {len(calls):5d} calls  now {total_now:.3f} s  {args.baseline} {total_before:.3f} s  "
          f"ratio {total_before / total_now:5.2f}")
    worst = largest_difference(results["now"], results["before"])
    print("outputs now vs before: " + ("identical bit for bit" if worst == 0.0 else
                                       f"largest relative difference {worst:.3g}"), flush=True)


if __name__ == "__main__":
    sys.exit(main())
