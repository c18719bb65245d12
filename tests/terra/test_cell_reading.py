"""Tests of terra.cell_reading: the C^1 quadratic B-spline reading of cell fields (against scipy's B-spline, linear
fields exactly, C^1 across cell boundaries and centres where bilinear interpolation has kinks, weights)."""
import numpy as np
from hypothesis import given, settings, strategies as st
from scipy.interpolate import BSpline, RegularGridInterpolator

from terra.cell_reading import cell_stencil, quadratic_bspline_weights, read_cells

H = 0.02                        # cell size, m
N = (12, 9)                     # cells along x, y
ORIGIN = (-0.1, 0.05)           # grid corner, m


def read(values, x, y, virgin=0.0):
    x, y = np.atleast_1d(np.asarray(x, dtype=float)), np.atleast_1d(np.asarray(y, dtype=float))
    return read_cells(values[None], cell_stencil(x, y, ORIGIN, H, N), np.array([virgin]))[0]


def oracle(values, x, y, virgin):
    """Direct sum of scipy's quadratic basis element over the grid padded with 8 rings of virgin cells (beyond the
    points' reach)."""
    B = BSpline.basis_element([-1.5, -0.5, 0.5, 1.5], extrapolate=False)
    padded = np.pad(values, 8, constant_values=virgin)
    i, j = np.arange(padded.shape[0]) - 8, np.arange(padded.shape[1]) - 8
    bx = np.nan_to_num(B((np.atleast_1d(x)[:, None] - ORIGIN[0]) / H - 0.5 - i[None]))
    by = np.nan_to_num(B((np.atleast_1d(y)[:, None] - ORIGIN[1]) / H - 0.5 - j[None]))
    return np.einsum("ni,ij,nj->n", bx, padded, by)


POINT_X = st.floats(ORIGIN[0] - 0.1, ORIGIN[0] + N[0] * H + 0.1)
POINT_Y = st.floats(ORIGIN[1] - 0.1, ORIGIN[1] + N[1] * H + 0.1)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31), x=POINT_X, y=POINT_Y, virgin=st.floats(-2.0, 2.0))
def test_reading_is_scipys_quadratic_bspline_of_the_cells_padded_with_virgin_cells(seed, x, y, virgin):
    values = np.random.default_rng(seed).normal(size=N)
    np.testing.assert_allclose(read(values, x, y, virgin), oracle(values, x, y, virgin), rtol=0, atol=1e-12)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(a=st.floats(-5.0, 5.0), b=st.floats(-5.0, 5.0), c=st.floats(-1.0, 1.0),
       x=st.floats(ORIGIN[0] + 1.5 * H, ORIGIN[0] + (N[0] - 1.5) * H),
       y=st.floats(ORIGIN[1] + 1.5 * H, ORIGIN[1] + (N[1] - 1.5) * H))
def test_a_linear_field_is_read_exactly(a, b, c, x, y):
    # flat and uniformly rutted (or sloping) cell fields read as the plane through the cell values
    X = ORIGIN[0] + (np.arange(N[0]) + 0.5) * H
    Y = ORIGIN[1] + (np.arange(N[1]) + 0.5) * H
    values = c + a * X[:, None] + b * Y[None, :]
    assert abs(float(read(values, x, y)[0]) - (c + a * x + b * y)) < 1e-12


@settings(max_examples=40, deadline=None, derandomize=True)
@given(u=st.floats(-0.5, 0.5))
def test_weights_are_non_negative_and_sum_to_one(u):
    w = quadratic_bspline_weights(np.array(u))
    assert np.all(w >= 0.0) and abs(float(w.sum()) - 1.0) < 1e-15 and float(w.max()) <= 0.75


def one_sided_slopes(reading, x, y, e=1e-9):
    """(left, right) derivatives along x at x (one-sided differences over e)."""
    at = reading(np.array([x]), np.array([y]))[0]
    return ((at - reading(np.array([x - e]), np.array([y]))[0]) / e,
            (reading(np.array([x + e]), np.array([y]))[0] - at) / e)


def test_c1_across_a_cell_boundary_and_through_a_centre_where_bilinear_has_kinks():
    values = np.random.default_rng(3).normal(size=N)
    y = ORIGIN[1] + 4.3 * H
    X = ORIGIN[0] + (np.arange(N[0]) + 0.5) * H
    Y = ORIGIN[1] + (np.arange(N[1]) + 0.5) * H
    bilinear = RegularGridInterpolator((X, Y), values)

    def reading_bilinear(x, y):
        return bilinear(np.column_stack([x, y]))

    for x in (X[5], X[5] + 0.5 * H):                 # a cell centre, a cell boundary
        left, right = one_sided_slopes(lambda a, b: read(values, a, b), x, y)
        assert abs(left - right) < 1e-4 * (1.0 + abs(left))
    # the bilinear reading's slope jumps at the cell centre (the kink a stiff wheel stalls on): the check above
    # fails for it
    left, right = one_sided_slopes(reading_bilinear, X[5], y)
    assert abs(left - right) > 1.0


def test_continuous_across_the_grid_edge_and_virgin_beyond():
    values = np.full(N, 3.0)
    edge = ORIGIN[0]
    inside, outside = read(values, edge + 1e-9, ORIGIN[1] + 4 * H, 1.0), read(values, edge - 1e-9, ORIGIN[1] + 4 * H, 1.0)
    # at the edge half the weight is on the virgin cells (value 1) beyond it
    assert abs(float(inside[0]) - 2.0) < 1e-6 and abs(float(inside[0] - outside[0])) < 1e-6
    # 1.5 cells beyond the edge no cell of the grid counts: the virgin value exactly
    assert float(read(values, edge - 1.5 * H - 1e-12, ORIGIN[1] + 4 * H, 1.0)[0]) == 1.0
    assert float(read(values, edge - 1.0, ORIGIN[1] + 4 * H, 1.0)[0]) == 1.0


def test_a_one_cell_step_becomes_a_c1_ramp_over_two_cells():
    # a rut that begins with a step between two cells: 0 up to half a cell before the last centre of the old level,
    # the full depth from half a cell after the first centre of the new one, the middle value half way
    values = np.zeros(N)
    values[6:] = 0.02
    x_old = ORIGIN[0] + 5.5 * H                       # the last centre at the old level
    y = np.full(3, ORIGIN[1] + 4.5 * H)
    got = read(values, np.array([x_old - 0.5 * H, x_old + 0.5 * H, x_old + 1.5 * H]), y)
    np.testing.assert_allclose(got, [0.0, 0.01, 0.02], rtol=0, atol=1e-15)


def test_each_grid_reads_with_its_own_cell_counts():
    """cell_stencil keeps each grid's cell counts (a cache per (n_x, n_y)): the same point beyond the far edge of a
    5 x 5 grid, inside a 12 x 9 grid, and again for the 5 x 5 grid reads with each grid's edge and row length."""
    x, y = np.array([0.85]), np.array([0.25])          # 0.35 m beyond the 5 x 5 grid of 0.1 m cells
    small = cell_stencil(x, y, (0.0, 0.0), 0.1, (5, 5))
    large = cell_stencil(x, y, (0.0, 0.0), 0.1, (12, 9))
    again = cell_stencil(x, y, (0.0, 0.0), 0.1, (5, 5))
    assert small.outside[0] == 1.0 and large.outside[0] == 0.0       # all virgin beyond the small grid's edge
    # the nearest cell in the large grid, (i, j) = (8, 2), at the flat index i n_y + j
    assert large.cells[4, 0] == 8 * 9 + 2 and np.isclose(large.weights[:, 0].sum(), 1.0)
    assert np.array_equal(again.cells, small.cells) and np.array_equal(again.weights, small.weights)
