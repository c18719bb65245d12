"""record_passes, the six ruts of a rover in one call, against record_pass wheel by wheel (to 1e-12)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.interface import RheologicalContact, SoftSoilContact, WheelState
from terra.multipass import RepetitiveLoading
from terra.rheology_fit import fit_to_bekker
from terra.rut_footprint import rut_footprints, wheels_share_cells
from terra.terrain import DeformableTerrain, FlatSurface, SlopeSurface

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
FIT = fit_to_bekker(SOIL, WHEEL.width, (0.002, 0.05), 2e8, 1e-2).soil
FIELDS = ("thickness", "rho", "z_u", "p_u", "k_u", "shear_x", "shear_y")
MODELS = {"soft, transient shear": SoftSoilContact(WHEEL, None, 300.0, 1e-3, 0.0, transient_shear=True),
          "soft, steady shear": SoftSoilContact(WHEEL, None, 300.0, 1e-3, 0.0, transient_shear=False),
          "rheological": RheologicalContact(WHEEL, FIT, None, speed_floor=1e-3, exit_angle=0.0,
                                            transient_shear=True)}


def terrain(surface):
    return DeformableTerrain(surface, SOIL, (-1.5, 1.5), (-1.0, 1.0), 0.02, RepetitiveLoading(2e7, 5e8), 0.3,
                             1600.0, 0.3)


def six_wheels(rng):
    """A rocker-bogie's six wheels (two lines of three) at random sinkage, heading and spin, one in the air."""
    x = np.repeat([0.55, 0.0, -0.55], 2) + rng.uniform(-0.05, 0.05, 6)
    y = np.tile([0.5, -0.5], 3) + rng.uniform(-0.02, 0.02, 6)
    z = WHEEL.radius - rng.uniform(0.002, 0.03, 6)
    z[rng.integers(6)] = WHEEL.radius + 0.01                      # airborne: no rut
    yaw = rng.uniform(-0.3, 0.3, 6)
    R = np.array([[[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]] for a in yaw])
    v = R[:, :, 0] * rng.uniform(0.0, 0.06, 6)[:, None] + R[:, :, 1] * rng.uniform(-0.01, 0.01, 6)[:, None]
    w = R[:, :, 1] * rng.uniform(0.0, 0.6, 6)[:, None]
    return np.column_stack([x, y, z]), R, v, w, rng.uniform(0.0, 0.2, 6)


@pytest.mark.parametrize("name", sorted(MODELS))
@settings(max_examples=6, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), sloped=st.booleans())
def test_record_passes_lays_the_ruts_of_record_pass_wheel_by_wheel(name, seed, sloped):
    model = MODELS[name]
    surface = SlopeSurface(0.1, 0.3, 0.0) if sloped else FlatSurface(0.0)
    P, R, v, w, lengths = six_wheels(np.random.default_rng(seed))
    if sloped:
        P[:, 2] += surface.height(P[:, 0], P[:, 1])
    one_by_one, batched = terrain(surface), terrain(surface)
    for _ in range(2):                                           # a second pass: wheels over their own ruts
        n_each = sum(model.record_pass(WheelState(P[k], R[k], v[k], w[k]), one_by_one, float(lengths[k]))
                     for k in range(6))
        n_all = model.record_passes(P, R, v, w, batched, lengths)
        assert n_all == n_each
        P = P + 0.3 * v
    assert n_each >= 0 and np.any(one_by_one.z_u > 0.0)
    for field in FIELDS:
        np.testing.assert_allclose(getattr(batched, field), getattr(one_by_one, field), rtol=1e-12, atol=1e-15,
                                   err_msg=field)


def _terrains_equal(a, b):
    return all(np.array_equal(getattr(a, field), getattr(b, field)) for field in FIELDS)


def _commit_both(wheels, surface=FlatSurface(0.0), passes=2):
    """The same wheels (point, normal, heading, length, shear) committed by k record_pass calls and by one
    record_passes call, ``passes`` times (the second over the first's ruts)."""
    one_by_one, batched = terrain(surface), terrain(surface)
    virgin = terra.contact.bekker_law(WHEEL, SOIL)
    P, N, psi, lengths, shears = (np.array([wh[k] for wh in wheels], dtype=float) for k in range(5))
    counts = []
    for step in range(passes):
        P_step = P + step * 0.03 * np.column_stack([np.cos(psi), np.sin(psi), 0.0 * psi])
        n_each = sum(one_by_one.record_pass(P_step[k], N[k], psi[k], WHEEL.width, lengths[k], virgin, None, shears[k])
                     for k in range(len(P)))
        n_all = batched.record_passes(P_step, N, psi, WHEEL.width, lengths, [virgin] * len(P), None, shears)
        counts.append((n_each, n_all))
    return one_by_one, batched, counts


def _wheel(x, y, z, heading=0.0, length=0.2, tilt=0.0):
    normal = np.array([np.sin(tilt), 0.0, np.cos(tilt)])
    return [x, y, z], normal, heading, length, [0.01 * x, -0.005]


def test_six_separate_ruts_at_once_are_the_six_record_pass_calls_bit_for_bit():
    rng = np.random.default_rng(7)
    wheels = [_wheel(x, y, -rng.uniform(0.005, 0.03), rng.uniform(-0.3, 0.3), rng.uniform(0.05, 0.2),
                     rng.uniform(-0.1, 0.1))
              for x, y in zip(np.repeat([0.55, 0.0, -0.55], 2), np.tile([0.5, -0.5], 3))]
    one_by_one, batched, counts = _commit_both(wheels)
    fp = rut_footprints((batched.x_0, batched.y_0), batched.cell_size, (batched.n_x, batched.n_y),
                        np.array([w[0] for w in wheels]), np.array([w[2] for w in wheels]), WHEEL.width,
                        np.array([w[3] for w in wheels]))
    assert not wheels_share_cells(fp.wheel, fp.i, fp.j)          # the batched path, not the wheel-by-wheel one
    assert all(n_each == n_all > 0 for n_each, n_all in counts[:1]) and counts[1][0] == counts[1][1]
    assert _terrains_equal(one_by_one, batched) and np.any(batched.z_u > 0.0)


def test_two_wheels_on_the_same_cells_are_committed_in_their_order():
    # the second wheel, deeper, runs in the first one's rut; then the first again over the second's
    wheels = [_wheel(0.3, 0.0, -0.01), _wheel(0.35, 0.01, -0.02, length=0.3), _wheel(0.3, 0.0, -0.015)]
    one_by_one, batched, counts = _commit_both(wheels)
    assert all(n_each == n_all for n_each, n_all in counts) and counts[0][0] > 0
    assert _terrains_equal(one_by_one, batched)


def test_a_berm_cell_under_the_next_wheel_keeps_the_wheel_order():
    # side by side: the berm of the first wheel falls under the second one (0.18 m apart, width 0.16 m)
    wheels = [_wheel(0.3, 0.0, -0.02), _wheel(0.3, 0.18, -0.01)]
    one_by_one, batched, counts = _commit_both(wheels)
    assert counts[0][0] == counts[0][1] > 0 and _terrains_equal(one_by_one, batched)
    assert np.any(batched.thickness > batched.layer_thickness)         # a berm was raised


def test_a_wheel_out_of_the_soil_and_one_off_the_grid_leave_no_rut():
    wheels = [_wheel(0.0, 0.0, -0.02), _wheel(0.6, 0.5, 0.05), _wheel(5.0, 0.0, -0.02)]   # in, above, off the grid
    one_by_one, batched, counts = _commit_both(wheels, passes=1)
    alone, _, _ = _commit_both(wheels[:1], passes=1)
    assert counts[0][0] == counts[0][1] > 0 and _terrains_equal(one_by_one, batched)
    # the other two deepened nothing (the wheel above the soil still leaves its exit shear in the cells)
    assert all(np.array_equal(getattr(alone, f), getattr(batched, f)) for f in FIELDS[:5])


@pytest.mark.parametrize("name", sorted(MODELS))
def test_the_rover_commit_is_record_pass_wheel_by_wheel_bit_for_bit(name):
    model = MODELS[name]
    P, R, v, w, lengths = six_wheels(np.random.default_rng(3))     # one wheel airborne
    one_by_one, batched = terrain(FlatSurface(0.0)), terrain(FlatSurface(0.0))
    for _ in range(2):
        n_each = sum(model.record_pass(WheelState(P[k], R[k], v[k], w[k]), one_by_one, float(lengths[k]))
                     for k in range(6))
        assert model.record_passes(P, R, v, w, batched, lengths) == n_each
        P = P + 0.3 * v
    assert n_each >= 0 and _terrains_equal(one_by_one, batched)


def test_bad_input_to_the_batched_commit_is_named_before_any_cell_changes():
    t = terrain(FlatSurface(0.0))
    virgin = terra.contact.bekker_law(WHEEL, SOIL)
    before = t.thickness.copy(), t.z_u.copy()
    good = np.array([[0.0, 0.0, -0.02], [0.6, 0.0, -0.02]])
    with pytest.raises(ValueError, match="length_behind"):
        t.record_passes(good, [[0, 0, 1]] * 2, [0.0, 0.0], WHEEL.width, [0.2, -0.1], [virgin] * 2)
    with pytest.raises(ValueError, match="n_z"):
        t.record_passes(good, [[0, 0, 1], [1, 0, 0]], [0.0, 0.0], WHEEL.width, [0.2, 0.2], [virgin] * 2)
    with pytest.raises(ValueError, match="2 points, 2 normals, 2 headings, 1 lengths_behind"):
        t.record_passes(good, [[0, 0, 1]] * 2, [0.0, 0.0], WHEEL.width, [0.2], [virgin] * 2)
    assert np.array_equal(t.thickness, before[0]) and np.array_equal(t.z_u, before[1])


@settings(max_examples=200, deadline=None, derandomize=True)
@given(cell=st.floats(0.005, 0.05), width=st.floats(0.1, 0.5), heading=st.floats(-np.pi, np.pi),
       x=st.floats(-0.5, 0.5), y=st.floats(-0.5, 0.5), length=st.floats(0.2, 0.6))
def test_a_berm_cell_never_lies_under_its_own_wheel(cell, width, heading, x, y, length):
    """The rut commit moves the berm share of every rut cell to the cell (1 - 1/sqrt 2) Delta or more beyond the
    wheel's side edge (terra.terrain's conservation rule), so never into the wheel's own footprint (the cells whose
    centre is within b/2 of the mid-plane): record_passes needs no test for it."""
    ground = DeformableTerrain(FlatSurface(0.0), SOIL, (-1.5, 1.5), (-1.5, 1.5), cell, RepetitiveLoading(2e7, 5e8),
                               0.3, 1600.0, 0.3)
    fp = rut_footprints((ground.x_0, ground.y_0), cell, (ground.n_x, ground.n_y), np.array([[x, y]]),
                        np.array([heading]), width, np.array([length]))
    bi, bj, on_grid = ground._berm_cells(fp.i, fp.j, fp.d_lat, fp.e_x[fp.wheel], fp.e_y[fp.wheel], width)
    assert len(fp.i) and on_grid.any()
    assert not np.any(fp.contains(fp.wheel, bi, bj) & on_grid)
    # the berm cells' centres: beyond b/2 by at least (1 - 1/sqrt 2) Delta, on the side of their rut cell
    bx, by = ground.x_0 + (bi + 0.5) * cell, ground.y_0 + (bj + 0.5) * cell
    d_lat = -(bx - x) * fp.e_y[0] + (by - y) * fp.e_x[0]
    margin = (np.abs(d_lat) - 0.5 * width)[on_grid]
    assert margin.min() >= (1.0 - 2 ** -0.5) * cell - 1e-12
    assert np.all(np.sign(d_lat[on_grid]) == np.where(fp.d_lat[on_grid] >= 0.0, 1.0, -1.0))
