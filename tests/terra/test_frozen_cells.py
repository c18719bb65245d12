"""Readings inside DeformableTerrain.frozen_cells(): the readings that take untouched cells only are the virgin
values without the stencil (terra.cell_reading.TouchedCells). Held to the readings outside the context bit for bit,
the table's box to the cells cell_stencil itself takes (the rover run with the contexts:
tests/rovers/test_frozen_run.py)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.cell_reading import TouchedCells, cell_stencil
from terra.multipass import RepetitiveLoading
from terra.terrain import DeformableTerrain, FlatSurface, SlopeSurface

SOIL = terra.soils.get("dry_sand")
CELL = 0.02


def grid(surface=FlatSurface(0.0)):
    return DeformableTerrain(surface, SOIL, (-0.4, 0.4), (-0.3, 0.3), CELL, RepetitiveLoading(2e7, 5e8), 0.3, 1600.0,
                             0.0)


def patches(seed, n):
    """A grid with ``n`` random rectangles of rutted cells (depth, loading state, shear; a berm in some)."""
    g, rng = grid(SlopeSurface(0.05, -0.1, 0.0)), np.random.default_rng(seed)
    for _ in range(n):
        i, j = rng.integers(0, g.n_x - 1), rng.integers(0, g.n_y - 1)
        box = (slice(i, i + rng.integers(1, 6)), slice(j, j + rng.integers(1, 6)))
        kind = rng.integers(0, 4)
        if kind == 0:                     # a rut with its loading state
            depth = rng.uniform(0.001, 0.03)
            g.thickness[box] -= depth
            g.z_u[box], g.p_u[box], g.k_u[box] = depth + 0.002, rng.uniform(1e3, 4e4), rng.uniform(2e7, 4e7)
        elif kind == 1:                   # a berm
            g.thickness[box] += rng.uniform(0.001, 0.01)
        elif kind == 2:                   # shear left behind alone
            g.shear_x[box], g.shear_y[box] = rng.uniform(-0.02, 0.02, 2)
        else:                             # loaded, no rut left (elastic)
            g.z_u[box], g.p_u[box] = rng.uniform(0.001, 0.02), rng.uniform(1e3, 4e4)
    return g


def readings(g, x, y, lateral, width):
    """Everything a contact or a user reads from the cells at (x, y), as one list of arrays."""
    h, m = g.height_and_memory(x, y, lateral, width)
    out = [h, m.z_s, m.z_u, m.p_u, m.k_u, m.shear_x, m.shear_y, g.soil_memory(x, y, lateral, width).z_u]
    out += [g.rut_depth(x, y), g.height(x, y), *g.loading_state(x, y), *g.shear_history(x, y)]
    return out


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(0, 6), k=st.integers(1, 12),
       width=st.one_of(st.none(), st.floats(0.01, 0.5)), reach=st.floats(0.1, 0.6))
def test_readings_inside_the_context_are_those_outside_bit_for_bit(seed, n, k, width, reach):
    g, rng = patches(seed, n), np.random.default_rng(seed + 1)
    # points on the grid, near its edge and beyond it; any lateral direction
    x, y = rng.uniform(-reach, reach, k), rng.uniform(-reach, reach, k)
    psi = rng.uniform(-math.pi, math.pi, k)
    lateral = np.column_stack([-np.sin(psi), np.cos(psi)])
    outside = readings(g, x, y, lateral, width)
    with g.frozen_cells():
        inside = readings(g, x, y, lateral, width)
    for a, b in zip(inside, outside):
        assert np.array_equal(a, b)


def test_the_table_clears_a_point_exactly_when_its_stencil_takes_no_touched_cell():
    # one touched cell (12, 9); a point moving along x and y in steps of a fiftieth of a cell: the table's answer is
    # the stencil's own (cell_stencil's nine cells with a nonzero weight), never wider, never narrower
    g = grid()
    g.z_u[12, 9] = 0.01
    table = TouchedCells.of(g.touched_cells(), (g.x_0, g.y_0), g.cell_size)
    s = np.linspace(-4.0, 4.0, 401) * CELL
    cx, cy = g.x_0 + 12.5 * CELL, g.y_0 + 9.5 * CELL
    for x, y in ((cx + s, np.full_like(s, cy)), (np.full_like(s, cx), cy + s), (cx + s, cy + 0.7 * s)):
        stencil = cell_stencil(x, y, (g.x_0, g.y_0), CELL, (g.n_x, g.n_y))
        takes = ((stencil.cells == 12 * g.n_y + 9) & (stencil.weights > 0.0)).any(axis=0)
        near = ((stencil.cells == 12 * g.n_y + 9)).any(axis=0)   # taken with the weight 0 at the stencil's ends
        clean = table.untouched(x, y)
        assert not np.any(clean & takes)          # sound: never clears a reading that takes the cell
        assert np.array_equal(clean, ~near)       # sharp: clears every point whose nine cells leave it out
        assert clean.sum() > 100 and (~clean).sum() > 50


def test_a_box_is_cleared_only_when_every_point_in_it_is():
    g = grid()
    g.thickness[20, 15] -= 0.01
    table = TouchedCells.of(g.touched_cells(), (g.x_0, g.y_0), g.cell_size)
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-0.4, 0.4, 400), rng.uniform(-0.3, 0.3, 400)
    hx, hy = rng.uniform(0.0, 0.1, 400), rng.uniform(0.0, 0.1, 400)
    boxes = table.untouched(x, y, hx, hy)
    # the points of each box on a 9 x 9 lattice, corners included
    u = np.linspace(-1.0, 1.0, 9)
    px = (x[:, None, None] + hx[:, None, None] * u[None, :, None]) + 0.0 * u[None, None, :]
    py = (y[:, None, None] + 0.0 * u[None, :, None]) + hy[:, None, None] * u[None, None, :]
    points = table.untouched(px, py).reshape(400, -1).all(axis=1)
    assert np.array_equal(boxes, points)
    assert 50 < boxes.sum() < 390


def test_cells_beyond_the_grid_count_as_untouched_and_a_position_that_is_not_finite_is_not_cleared():
    g = grid()
    g.thickness[:] -= 0.001                          # every cell touched
    table = TouchedCells.of(g.touched_cells(), (g.x_0, g.y_0), g.cell_size)
    far = np.array([-0.5, 0.5, 0.0, 1e300, -1e300])
    ys = np.array([0.0, 0.0, 0.4, 0.0, 0.0])
    assert table.untouched(far, ys).tolist() == [True, True, True, True, True]
    assert table.untouched(np.array([0.0, math.nan]), np.array([0.0, 0.0])).tolist() == [False, False]
    with g.frozen_cells(), np.errstate(invalid="ignore"):      # (the stencil's cast of a NaN index)
        assert np.isnan(g.height(np.array([math.nan]), np.array([0.0]))).all()


def test_the_context_refuses_a_commit_and_restores_what_was_before_it():
    g = grid()
    point, normal = np.array([0.0, 0.0, -0.01]), np.array([0.0, 0.0, 1.0])
    with g.frozen_cells():
        with pytest.raises(RuntimeError, match="frozen"):
            g.record_pass(point, normal, 0.0, 0.16, 0.2, lambda z: 1e5 * z)
        with g.frozen_cells():
            assert g._touched is not None
        assert g._touched is not None
    assert g._touched is None
    assert g.record_pass(point, normal, 0.0, 0.16, 0.2, lambda z: 1e5 * z) > 0


@settings(max_examples=30, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), k=st.integers(2, 9))
def test_a_reading_at_a_point_does_not_depend_on_the_points_read_with_it(seed, k):
    # (what the context relies on when it reads the remaining points alone) every cell rutted at random, points
    # inside the grid and across its edge
    g, rng = grid(), np.random.default_rng(seed)
    g.thickness -= rng.uniform(0.0, 0.03, g.thickness.shape)
    g.z_u[...], g.p_u[...] = rng.uniform(0.03, 0.04, g.z_u.shape), rng.uniform(1e3, 4e4, g.z_u.shape)
    g.k_u[...], g.shear_x[...] = rng.uniform(2e7, 4e7, g.z_u.shape), rng.uniform(-0.02, 0.02, g.z_u.shape)
    x, y = rng.uniform(-0.45, 0.45, k), rng.uniform(-0.35, 0.35, k)
    together = readings(g, x, y, None, None)
    for i in range(k):
        alone = readings(g, x[i:i + 1], y[i:i + 1], None, None)
        assert all(np.array_equal(a[i:i + 1], b) for a, b in zip(together, alone))


@pytest.mark.parametrize("shape", [(), (3,), (2, 3)])
def test_any_shape_of_query_reads_inside_the_context_as_outside(shape):
    # scalars, rows and grids of points, across a lateral axis of the same leading shape
    g, rng = patches(11, 6), np.random.default_rng(5)
    x, y = rng.uniform(-0.45, 0.45, shape), rng.uniform(-0.35, 0.35, shape)
    psi = rng.uniform(-math.pi, math.pi, shape)
    lateral = np.stack([-np.sin(psi), np.cos(psi)], axis=-1)
    for width in (None, 0.16):
        outside = readings(g, x, y, lateral, width)
        with g.frozen_cells():
            inside = readings(g, x, y, lateral, width)
        assert all(np.shape(a) == np.shape(b) == shape and np.array_equal(a, b) for a, b in zip(inside, outside))
