"""Tests of terra.terrain and terra.multipass: shapes, ruts, Wong's repetitive loading, soil conservation."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

import terra
from terra.interface import SoftSoilContact, WheelState
from terra.multipass import RepetitiveLoading, reloading_pressure, rut_depth
from terra.terrain import CosineBump, DeformableTerrain, FlatSurface, SlopeSurface, Terrain, surface_normal

SOIL = terra.soils.get("dry_sand")
WHEEL = terra.wheels.MER
LAW = RepetitiveLoading(k_0=2e7, A_u=5e8)      # PLACEHOLDER unloading stiffness of a dry sand


def deformable(berm_fraction=0.0):
    return DeformableTerrain(FlatSurface(0.0), SOIL, (0.0, 1.0), (-0.3, 0.3), 0.01, LAW, layer_thickness=0.3,
                             density=1600.0, berm_fraction=berm_fraction)


def wheel_state(x, z, slip=0.3, v=0.05):
    omega = v / (WHEEL.radius * (1 - slip))
    return WheelState([x, 0.0, WHEEL.radius - z], np.eye(3), [v, 0.0, 0.0], [0.0, omega, 0.0])


def equilibrium(model, terrain, x, load=60.0):
    """Sinkage at which the wheel at x carries the load, and the outputs there."""
    S = model.initial_state()
    z = brentq(lambda z: model.evaluate(0, wheel_state(x, z), S, terrain)[3].normal_force - load, 1e-7, 0.1,
               xtol=1e-12)
    return model.evaluate(0, wheel_state(x, z), S, terrain)[3]


def drive_through(model, terrain, xs):
    for x in xs:
        out = equilibrium(model, terrain, x)
        model.record_pass(wheel_state(x, out.sinkage + out.rut_depth), terrain, 0.05)   # in contact, in its rut


def test_second_and_third_pass_sink_less_and_pull_more_at_the_same_slip():
    # following wheels gain net traction (Holm 1969): less compaction resistance in the stiff rut, and the shear
    # the rut keeps (terra.repetitive_shear) mobilises the soil's strength sooner. Before the rut kept its shear,
    # the second pass at slip 0.3 pulled less than the first (the short arc of the rut mobilised little shear)
    terrain = deformable()
    model = SoftSoilContact(WHEEL, None, damping=0.0, speed_floor=1e-3, exit_angle=0.0, transient_shear=False)
    b, cell = WHEEL.width, terrain.cell_size
    edges = np.arange(-0.3, 0.3 + cell / 2, cell)

    def width_mean():
        # the mean of the mid-plane readings over y in [-b/2, b/2] (scipy's quad between the cell edges, where the
        # B-spline reading is a quadratic)
        return quad(lambda y: float(terrain.rut_depth(0.5, y)), -b / 2, b / 2, points=edges[np.abs(edges) < b / 2],
                    limit=200, epsabs=1e-13)[0] / b

    results, mid_plane, means = [], [], []
    for _ in range(3):
        results.append(equilibrium(model, terrain, 0.5))
        mid_plane.append(float(terrain.rut_depth(0.5, 0.0)))
        means.append(width_mean())
        drive_through(model, terrain, np.arange(0.1, 0.95, 0.02))
    first, second, third = results
    assert second.sinkage < first.sinkage and third.sinkage < first.sinkage
    assert first.longitudinal_force < second.longitudinal_force < third.longitudinal_force
    assert second.rolling_resistance < first.rolling_resistance
    # the rut the first wheel left is its sinkage minus Wong's elastic rebound p_u / k_u (under its mid-plane) ...
    p_u = terra.pressure_sinkage.bekker_pressure(first.sinkage, SOIL.k_c, SOIL.k_phi, SOIL.n, WHEEL.width)
    wong = first.sinkage - p_u / LAW.unloading_stiffness(first.sinkage)
    assert mid_plane[0] == 0.0 and np.isclose(mid_plane[1], wong, rtol=1e-6)
    # ... and the second wheel reads it across its width, to the bound of the midpoint rule on m = ceil(b / Delta)
    # points, h^2 max|f''| / 24 with h = b / m and |f''| <= 2 z_s / Delta^2 (the reading's second difference at a
    # rut edge between two cells); the rut's edges, blurred by the reading, take a little of the mean
    h = b / math.ceil(b / cell)
    assert abs(second.rut_depth - means[1]) <= h**2 * (2 * wong / cell**2) / 24
    assert 0.9 * wong < second.rut_depth < wong


def test_rut_depth_stays_constant_where_no_wheel_passed():
    terrain = deformable(berm_fraction=0.0)
    before = terrain.thickness.copy()
    model = SoftSoilContact(WHEEL, None, damping=0.0, speed_floor=1e-3, exit_angle=0.0, transient_shear=False)
    drive_through(model, terrain, np.arange(0.1, 0.6, 0.02))
    X, Y = terrain.cell_centres()
    untouched = (np.abs(Y) > WHEEL.width / 2 + 1e-9) | (X > 0.6)
    assert np.array_equal(terrain.thickness[untouched], before[untouched])
    assert np.all(terrain.rut_depth(np.array([0.8, 0.3]), np.array([0.0, 0.2])) == 0.0)
    assert terrain.rut_depth(0.3, 0.0) > 0.0


@settings(max_examples=20)
@given(st.floats(0.0, 1.0), st.floats(0.002, 0.03), st.floats(-1.0, 1.0))
def test_soil_mass_is_conserved(berm_fraction, depth, heading):
    terrain = deformable(berm_fraction)
    m_0 = terrain.total_mass()
    virgin = terra.contact.bekker_law(WHEEL, SOIL)
    n = terrain.record_pass([0.6, 0.0, -depth], [0.0, 0.0, 1.0], heading, WHEEL.width, 0.3, virgin)
    assert n > 0
    assert math.isclose(terrain.total_mass(), m_0, rel_tol=1e-12)
    # no cell deeper than the depth the wheel reached
    assert np.max(terrain.layer_thickness - terrain.thickness) <= depth + 1e-12
    if berm_fraction > 1e-6:
        assert np.max(terrain.thickness) > terrain.layer_thickness        # berms rise beside the rut
    elif berm_fraction == 0.0:
        assert np.max(terrain.thickness) <= terrain.layer_thickness + 1e-15


def test_compaction_raises_density_by_the_thickness_ratio():
    terrain = deformable(0.0)
    terrain.record_pass([0.6, 0.0, -0.02], [0.0, 0.0, 1.0], 0.0, WHEEL.width, 0.3,
                        terra.contact.bekker_law(WHEEL, SOIL))
    rutted = terrain.thickness < terrain.layer_thickness
    np.testing.assert_allclose(terrain.rho[rutted] * terrain.thickness[rutted], 1600.0 * 0.3, rtol=1e-13)


def test_committing_the_same_position_twice_changes_nothing():
    terrain = deformable(0.3)
    virgin = terra.contact.bekker_law(WHEEL, SOIL)
    terrain.record_pass([0.6, 0.0, -0.02], [0.0, 0.0, 1.0], 0.0, WHEEL.width, 0.2, virgin)
    state = terrain.thickness.copy()
    assert terrain.record_pass([0.6, 0.0, -0.02], [0.0, 0.0, 1.0], 0.0, WHEEL.width, 0.2, virgin) == 0
    assert np.array_equal(terrain.thickness, state)


def test_wong_reloading_line():
    virgin = lambda z: 1e6 * np.maximum(z, 0.0) ** 1.1
    z_u = 0.02
    p_u, k_u = float(virgin(z_u)), float(LAW.unloading_stiffness(z_u))
    z_s = float(rut_depth(z_u, p_u, k_u))
    # the line passes through (z_u, p_u) and (z_s, 0) and has slope k_u; beyond z_u the virgin curve
    assert np.isclose(reloading_pressure(z_u, z_u, p_u, k_u, virgin), p_u)
    assert reloading_pressure(z_s, z_u, p_u, k_u, virgin) == 0.0
    assert np.isclose(reloading_pressure(z_s + 1e-4, z_u, p_u, k_u, virgin), k_u * 1e-4)
    assert np.isclose(reloading_pressure(0.03, z_u, p_u, k_u, virgin), virgin(0.03))
    assert np.isclose(z_s, z_u - p_u / (2e7 + 5e8 * z_u))


def test_cosine_bump_gradient_matches_finite_differences_and_normal_is_unit():
    bump = CosineBump(SlopeSurface(math.radians(10), 0.0, 0.0), x_0=1.0, length=0.5, amplitude=0.1)
    x = np.linspace(0.913, 1.613, 15)          # off the two ends, where the curvature jumps
    h = 1e-6
    fd = (bump.height(x + h, 0.0) - bump.height(x - h, 0.0)) / (2 * h)
    np.testing.assert_allclose(bump.gradient(x, 0.0)[0], fd, atol=1e-6)
    n = surface_normal(bump, x, 0.0 * x)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)


def test_slope_normal_is_tilted_by_the_slope_angle():
    slope = SlopeSurface(math.radians(25), math.pi / 2, 0.0)
    t = Terrain(slope, SOIL)
    sample = t(0.3, 0.7)
    assert np.isclose(math.degrees(math.acos(sample.normal[2])), 25.0)
    assert sample.normal[1] < 0 and sample.soil is SOIL          # rising to +y: the normal leans to -y


def test_bad_terrain_input_names_the_quantity():
    with pytest.raises(ValueError, match="berm_fraction"):
        deformable(1.5)
    with pytest.raises(ValueError, match="slope angle"):
        SlopeSurface(2.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="k_0"):
        RepetitiveLoading(k_0=0.0, A_u=1.0)
    terrain = DeformableTerrain(FlatSurface(0.0), SOIL, (0.0, 1.0), (-0.3, 0.3), 0.01, LAW, layer_thickness=0.01,
                                density=1600.0, berm_fraction=0.0)
    with pytest.raises(ValueError, match="layer thickness"):
        terrain.record_pass([0.6, 0.0, -0.05], [0, 0, 1], 0.0, 0.16, 0.2, terra.contact.bekker_law(WHEEL, SOIL))


def test_rheological_wheel_in_a_rut_sinks_less():
    from terra.interface import RheologicalContact
    from terra.rheology_curves import quasi_static_pressure
    from terra.rheology_fit import fit_to_bekker
    rh = fit_to_bekker(SOIL, WHEEL.width, (0.005, 0.03), 2e8, 1e-3).soil
    terrain = DeformableTerrain(FlatSurface(0.0), SOIL, (0.0, 1.0), (-0.3, 0.3), 0.01,
                                RepetitiveLoading(k_0=rh.c_f, A_u=0.0), 0.3, 1600.0, 0.0)
    model = RheologicalContact(WHEEL, rh, None, speed_floor=1e-3, exit_angle=0.0, transient_shear=False)

    def quasi_static_sinkage():
        # the quasi-static state: p_dyn on the loading curve of the depth below the original surface
        z_s, _, p_u, _ = (float(a) for a in terrain.loading_state(0.5, 0.0))

        def excess(z):           # z: sinkage below the (rutted) surface
            p = max(float(quasi_static_pressure(z_s + z, rh)), p_u)
            return model.evaluate(0, wheel_state(0.5, z_s + z), [p], terrain)[3].normal_force - 60.0
        return brentq(excess, 1e-6, 0.1, xtol=1e-12)

    z_first = quasi_static_sinkage()
    for x in np.arange(0.1, 0.95, 0.02):
        model.record_pass(wheel_state(x, z_first), terrain, 0.05)
    z_second = quasi_static_sinkage()
    assert terrain.rut_depth(0.5, 0.0) > 0.9 * z_first
    assert z_second < 0.2 * z_first


def _bspline_oracle(values, virgin, x, y, x_0, y_0, h):
    """The quadratic B-spline reading by a direct sum of scipy's basis element over the grid padded with two rings
    of virgin cells (independent of terra.cell_reading)."""
    from scipy.interpolate import BSpline

    B = BSpline.basis_element([-1.5, -0.5, 0.5, 1.5], extrapolate=False)
    padded = np.pad(values, 2, constant_values=virgin)
    i = np.arange(padded.shape[0]) - 2
    j = np.arange(padded.shape[1]) - 2
    bx = np.nan_to_num(B((x[:, None] - x_0) / h - 0.5 - i[None]))
    by = np.nan_to_num(B((y[:, None] - y_0) / h - 0.5 - j[None]))
    return np.einsum("ni,ij,nj->n", bx, padded, by)


def test_rut_depth_is_the_quadratic_bspline_of_the_cells_with_virgin_cells_beyond_the_grid():
    ground = DeformableTerrain(FlatSurface(0.0), terra.soils.get("dry_sand"), (0.0, 1.0), (0.0, 0.5), 0.01,
                               RepetitiveLoading(2e7, 5e8), 0.3, 1600.0, 0.0)
    rng = np.random.default_rng(0)
    ground.thickness[:] = 0.3 - rng.uniform(0.0, 0.02, ground.thickness.shape)
    # inside, across the edge (virgin cells beyond it: continuous) and well outside (no rut)
    x, y = rng.uniform(-0.02, 1.02, 500), rng.uniform(-0.02, 0.52, 500)
    got = ground.rut_depth(x, y)
    np.testing.assert_allclose(got, _bspline_oracle(0.3 - ground.thickness, 0.0, x, y, 0.0, 0.0, 0.01),
                               rtol=0, atol=1e-15)
    assert np.all(ground.rut_depth(np.array([-0.016, 1.016, 0.5]), np.array([0.2, 0.2, 0.516])) == 0.0)
    # scalar in, scalar out; 2-d grids keep their shape
    assert np.ndim(ground.rut_depth(0.5, 0.25)) == 0 and float(ground.height(x[0], y[0])) == -got[0]
    assert ground.rut_depth(x.reshape(20, 25), y.reshape(20, 25)).shape == (20, 25)


def test_loading_state_is_the_same_reading_so_a_wheel_sliding_back_into_its_rut_sees_no_jump():
    ground = DeformableTerrain(FlatSurface(0.0), terra.soils.get("dry_sand"), (0.0, 1.0), (0.0, 0.5), 0.01,
                               RepetitiveLoading(2e7, 5e8), 0.3, 1600.0, 0.0)
    rng = np.random.default_rng(1)
    ground.z_u[:] = rng.uniform(0.0, 0.03, ground.z_u.shape)
    ground.p_u[:] = rng.uniform(0.0, 5e4, ground.p_u.shape)
    ground.thickness[:] = 0.3 - 0.5 * ground.z_u
    # each cell keeps the slope of the line it was unloaded along (record_pass sets it): Wong's k_0 + A_u z_u
    ground.k_u[:] = ground.repetitive_loading.unloading_stiffness(ground.z_u)
    x, y = rng.uniform(0.02, 0.98, 300), rng.uniform(0.02, 0.48, 300)
    z_s, z_u, p_u, k_u = ground.loading_state(x, y)
    for got, grid in ((z_s, 0.3 - ground.thickness), (z_u, ground.z_u), (p_u, ground.p_u)):
        np.testing.assert_allclose(got, _bspline_oracle(grid, 0.0, x, y, 0.0, 0.0, 0.01), rtol=1e-12, atol=1e-15)
    # k_u affine in z_u cell by cell: the reading keeps it so (the weights sum to 1)
    np.testing.assert_allclose(k_u, 2e7 + 5e8 * z_u, rtol=1e-12)
    # across a cell boundary the state moves by O(dx), not by the jump between the cells
    a, b = ground.loading_state(np.array([0.3 - 1e-9]), np.array([0.2])), ground.loading_state(0.3 + 1e-9, 0.2)
    assert all(abs(float(u[0]) - float(v)) < 1e-3 * (1 + abs(float(v))) * 1e-3 for u, v in zip(a[:3], b[:3]))
