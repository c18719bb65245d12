"""A deformable terrain read across a wheel's width (DeformableTerrain.height_and_memory with lateral, width): the
mean of the mid-plane reading over the segment across the wheel, against scipy's quad, exact cases and the bound
of its midpoint rule; what it changes at a rut's edge (the slope the wheel feels as it moves sideways)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

import terra
from terra.contact_frame import contact_geometry
from terra.multipass import RepetitiveLoading
from terra.terrain import DeformableTerrain, FlatSurface, SlopeSurface, Terrain

SOIL = terra.soils.get("dry_sand")
CELL = 0.02


def grid(surface=FlatSurface(0.0)):
    return DeformableTerrain(surface, SOIL, (-0.4, 0.4), (-0.4, 0.4), CELL, RepetitiveLoading(2e7, 5e8), 0.3, 1600.0,
                             0.0)


def random_ruts(seed):
    """A grid with random rut depths (0-30 mm), loading states and shear in its middle cells."""
    g, rng = grid(), np.random.default_rng(seed)
    inner = (slice(8, 32), slice(8, 32))
    depth = rng.uniform(0.0, 0.03, (24, 24))
    g.thickness[inner] -= depth
    g.z_u[inner] = depth + rng.uniform(0.0, 0.005, (24, 24))
    g.p_u[inner] = rng.uniform(0.0, 4e4, (24, 24))
    g.k_u[inner] = rng.uniform(2e7, 4e7, (24, 24))
    g.shear_x[inner] = rng.uniform(-0.02, 0.02, (24, 24))
    g.shear_y[inner] = rng.uniform(-0.02, 0.02, (24, 24))
    return g


def fields(g, x, y, lateral=None, width=None):
    """(rut depth, z_u, p_u, k_u, h_x, h_y) read at the points (x, y) (arrays), across ``width`` if given."""
    h, m = g.height_and_memory(np.atleast_1d(x), np.atleast_1d(y), lateral, width)
    return np.array([-h, m.z_u, m.p_u, m.k_u, m.shear_x, m.shear_y])


@settings(max_examples=25, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), x=st.floats(-0.12, 0.12), y=st.floats(-0.12, 0.12),
       width=st.floats(0.03, 0.2))
def test_across_an_axis_the_reading_is_the_mean_of_the_mid_plane_readings_to_the_midpoint_bound(seed, x, y, width):
    g = random_ruts(seed)
    across = fields(g, x, y, np.array([[0.0, 1.0]]), width)[:, 0]
    m = max(2, math.ceil(width / CELL))
    # the exact mean, scipy's quad between the cell edges (where the B-spline reading is a quadratic in y)
    edges = g.y_0 + CELL * np.arange(g.n_y + 1)
    inside = edges[(edges > y - width / 2) & (edges < y + width / 2)]
    for k in range(6):
        exact = quad(lambda s: float(fields(g, x, s)[k, 0]), y - width / 2, y + width / 2, points=inside,
                     limit=400, epsabs=1e-14, epsrel=1e-12)[0] / width
        # the midpoint rule on m points: within (b / m)^2 max|f''| / 24, |f''| at most the largest second
        # difference of the cells along y over Delta^2
        cells = g._cell_fields()[k] if k else g.layer_thickness - g._cell_fields()[0]
        second = np.max(np.abs(np.diff(cells, n=2, axis=1)))
        assert abs(across[k] - exact) <= (width / m) ** 2 * second / CELL**2 / 24 + 1e-12 * max(1.0, abs(exact))


@settings(max_examples=25, deadline=None, derandomize=True)
@given(x=st.floats(-0.1, 0.1), y=st.floats(-0.1, 0.1), psi=st.floats(-math.pi, math.pi),
       width=st.floats(0.03, 0.2), a=st.floats(0.0, 0.02), c_x=st.floats(-0.05, 0.05), c_y=st.floats(-0.05, 0.05))
def test_a_rut_linear_in_the_plane_reads_across_any_direction_as_at_the_mid_plane(x, y, psi, width, a, c_x, c_y):
    # the B-spline reproduces a linear field and the midpoint rule integrates it exactly, in any direction
    g = grid()
    X, Y = g.cell_centres()
    g.thickness[...] = g.layer_thickness - (a + 0.02 + c_x * X + c_y * Y)
    lateral = np.array([[-math.sin(psi), math.cos(psi)]])
    np.testing.assert_allclose(fields(g, x, y, lateral, width)[0], fields(g, x, y)[0], rtol=1e-12, atol=1e-15)


def test_virgin_ground_reads_the_same_across_the_width_bit_for_bit():
    g = grid(SlopeSurface(0.1, 0.2, 0.0))
    x, y = np.array([0.0, 0.13, -0.3]), np.array([0.05, -0.2, 0.39])
    lateral = np.array([[0.0, 1.0], [0.6, 0.8], [1.0, 0.0]])
    point, wide = g.height_and_memory(x, y), g.height_and_memory(x, y, lateral, 0.16)
    assert np.array_equal(point[0], wide[0])
    for name in ("z_s", "z_u", "p_u", "k_u", "shear_x", "shear_y"):
        assert np.array_equal(getattr(point[1], name), getattr(wide[1], name))


def test_a_wheel_moving_sideways_over_a_rut_edge_feels_the_slope_of_its_width_not_of_a_cell():
    """A rut 20 mm deep on one side (y > 0): across a wheel 0.16 m wide the rut depth grows with the wheel's lateral
    position at most D / b (+ the midpoint rule's part), the exact mean's bound, where the mid-plane reading rises
    at up to D / Delta, eight times steeper."""
    g, D, b = grid(), 0.02, 0.16
    g.thickness[g.cell_centres()[1] > 0.0] -= D
    ys = np.linspace(-0.12, 0.12, 961)
    lateral = np.tile([0.0, 1.0], (len(ys), 1))
    wide = fields(g, np.zeros_like(ys), ys, lateral, b)[0]
    mid = fields(g, np.zeros_like(ys), ys)[0]
    slope_wide, slope_mid = np.diff(wide) / np.diff(ys), np.diff(mid) / np.diff(ys)
    assert np.all(slope_wide >= -1e-12) and np.all(slope_mid >= -1e-12)        # deeper into the rut, deeper
    assert slope_wide.max() <= 1.05 * D / b
    assert slope_mid.max() > 0.9 * D / CELL
    # the wheel straddling the edge symmetrically reads half the rut; wholly inside it (and one cell in), all
    assert math.isclose(float(fields(g, 0.0, 0.0, np.array([[0.0, 1.0]]), b)[0, 0]), D / 2, rel_tol=1e-12)
    assert math.isclose(float(fields(g, 0.0, b / 2 + 2 * CELL, np.array([[0.0, 1.0]]), b)[0, 0]), D, rel_tol=1e-12)


def test_a_contact_on_ground_without_memory_ignores_the_width():
    terrain = Terrain(SlopeSurface(0.2, 0.1, 0.0), SOIL)
    P = np.array([[0.1, 0.2, 0.12], [0.0, -0.3, 0.1]])
    R, v, w = np.repeat(np.eye(3)[None], 2, axis=0), np.array([[0.05, 0.01, 0.0]] * 2), np.array([[0.0, 0.4, 0.0]] * 2)
    a, b = contact_geometry(P, R, v, w, 0.13, terrain), contact_geometry(P, R, v, w, 0.13, terrain, 0.16)
    for name in ("point", "frame", "z", "v_x", "v_y", "v_n", "omega"):
        assert np.array_equal(getattr(a, name), getattr(b, name))


@pytest.mark.parametrize("width", [0.0, -0.1, math.inf, math.nan])
def test_a_width_outside_its_range_is_refused_with_its_value(width):
    with pytest.raises(ValueError, match="width .* m is outside the allowed range"):
        grid().height_and_memory(np.zeros(1), np.zeros(1), np.array([[0.0, 1.0]]), width)


def test_a_lateral_axis_of_the_wrong_shape_is_refused():
    with pytest.raises(ValueError, match=r"lateral must have shape \(2, 2\)"):
        grid().height_and_memory(np.zeros(2), np.zeros(2), np.array([0.0, 1.0]), 0.16)
