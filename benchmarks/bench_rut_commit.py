"""Benchmark: the commit of six ruts at the end of a chunk, DeformableTerrain.record_passes (the six at once) against
six record_pass calls (the path before), the same inputs, in the same process.

A rover's six wheels (two lines of three, MER's spacing) on the grid of ``rovers.wheel_ground.deformable_terrain``
(0.02 m cells), 0.05 m of rut each (a 1 s chunk at 5 cm/s), committed at 20 successive positions (one 20 s run of
``bench_rover_flat.py``). Prints the CPU time of the 20 commits, best of ``--repeats`` alternations, the ratio, and
checks that the two give the same terrain bit for bit.

Usage: ``python benchmarks/bench_rut_commit.py [--repeats 3]``
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import terra
from rovers.wheel_ground import deformable_terrain
from terra.terrain import FlatSurface

FIELDS = ("thickness", "rho", "z_u", "p_u", "k_u", "shear_x", "shear_y")
WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")


def wheels(step: int):
    """Lowest rim points, normals, headings, rut lengths, exit shears of six wheels after ``step`` chunks."""
    x = np.repeat([0.55, 0.0, -0.55], 2) + 0.05 * step
    y = np.tile([0.5, -0.5], 3)
    points = np.column_stack([x, y, np.full(6, -0.012)])
    normals = np.tile([0.0, 0.0, 1.0], (6, 1))
    return points, normals, np.zeros(6), np.full(6, 0.05 + 2 * 0.02), np.tile([0.004, 0.0], (6, 1))


def commit(batched: bool):
    """A fresh terrain, 20 commits of six ruts; returns (terrain, CPU time of the commits [s])."""
    ground = deformable_terrain(FlatSurface(0.0), SOIL, (-1.0, 2.0), (-1.0, 1.0))
    virgin = terra.contact.bekker_law(WHEEL, SOIL)
    inputs = [wheels(step) for step in range(20)]
    cpu = time.process_time()
    for P, N, psi, lengths, shears in inputs:
        if batched:
            ground.record_passes(P, N, psi, WHEEL.width, lengths, [virgin] * 6, None, shears)
        else:
            for k in range(6):
                ground.record_pass(P[k], N[k], float(psi[k]), WHEEL.width, float(lengths[k]), virgin, None, shears[k])
    return ground, time.process_time() - cpu


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    commit(True), commit(False)                                       # warm-up
    best = {True: np.inf, False: np.inf}
    for _ in range(args.repeats):
        for batched in (True, False):
            best[batched] = min(best[batched], commit(batched)[1])
    same = all(np.array_equal(getattr(commit(True)[0], f), getattr(commit(False)[0], f)) for f in FIELDS)
    print(f"20 commits of six ruts: record_passes {1e3 * best[True]:.2f} ms CPU, six record_pass calls "
          f"{1e3 * best[False]:.2f} ms CPU (best of {args.repeats}); ratio before / now "
          f"{best[False] / best[True]:.2f}; same terrain bit for bit: {same}")


if __name__ == "__main__":
    main()
