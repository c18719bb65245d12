"""Tests of terra.interface: the STI-style wheel-ground protocol, contact frame and ground models."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.contact_frame import SLIP_CORNER
from terra.interface import RheologicalContact, RigidGroundContact, SoftSoilContact, WheelState, regularised_slip
from terra.lateral import LateralSoil
from terra.rheology_curves import quasi_static_law, quasi_static_pressure
from terra.rheology_fit import fit_to_bekker
from terra.rigid_ground import SURFACES, friction_coefficient
from terra.slip import longitudinal_slip
from terra.terrain import FlatSurface, SlopeSurface, Terrain

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
FLAT = Terrain(FlatSurface(0.0), SOIL)
LAT = LateralSoil(K_y=0.01, unit_weight=1600 * 9.81)


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def soft(lateral=None, transient_shear=False):
    """The steady soft-soil contact (transient shear off: the steady laws at every instant), unless asked."""
    return SoftSoilContact(WHEEL, lateral, damping=0.0, speed_floor=1e-3, exit_angle=0.0,
                           transient_shear=transient_shear)


def state(z=0.012, slip=0.25, v=0.05, R=np.eye(3), v_y=0.0):
    omega = v / (WHEEL.radius * (1 - slip))
    return WheelState(R @ [0.0, 0.0, WHEEL.radius - z], R, R @ [v, v_y, 0.0], R @ [0.0, omega, 0.0])


def test_soft_soil_on_flat_ground_is_terra_contact_forces():
    force, torque, sd, out = soft().evaluate(0.0, state(), [], FLAT)
    ref = terra.contact_forces(WHEEL, SOIL, math.acos(1 - 0.012 / WHEEL.radius), 0.25)
    assert sd.shape == (0,)
    assert math.isclose(force[2], ref.normal_force, rel_tol=1e-9)
    assert math.isclose(force[0], ref.drawbar_pull, rel_tol=1e-9)
    assert math.isclose(-torque[1], ref.torque, rel_tol=1e-9)
    assert math.isclose(out.slip, 0.25, rel_tol=1e-12) and math.isclose(out.sinkage, 0.012, rel_tol=1e-9)
    assert out.in_contact and out.rut_depth == 0.0 and math.isclose(out.rolling_resistance, ref.rolling_resistance)
    np.testing.assert_allclose(out.contact_point, [0, 0, 0], atol=1e-12)


@settings(max_examples=10)
@given(st.floats(-math.pi, math.pi))
def test_carrier_frame_forces_do_not_depend_on_heading(yaw):
    ref = soft(LAT).evaluate(0.0, state(v_y=0.004), [], FLAT)
    f, m, _, out = soft(LAT).evaluate(0.0, state(R=rot_z(yaw), v_y=0.004), [], FLAT)
    np.testing.assert_allclose(f, ref[0], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(m, ref[1], rtol=1e-9, atol=1e-9)


def test_contact_frame_lies_on_the_road_tangential_plane_of_a_slope():
    # the wheel climbing a 20 deg slope, carrier pitched with it: same carrier-frame forces as on flat ground
    angle = math.radians(20)
    slope = Terrain(SlopeSurface(angle, 0.0, 0.0), SOIL)
    R = rot_y(-angle)                                   # nose up
    ws = state(R=R)
    f, m, _, out = soft().evaluate(0.0, ws, [], slope)
    ref = soft().evaluate(0.0, state(), [], FLAT)
    np.testing.assert_allclose(f, ref[0], rtol=1e-9, atol=1e-9)
    assert math.isclose(out.sinkage, 0.012, rel_tol=1e-9)
    np.testing.assert_allclose(out.contact_frame[:, 2], [-math.sin(angle), 0, math.cos(angle)], atol=1e-12)
    # in the world, the normal force pushes along the slope normal
    f_world = R @ f
    assert f_world[0] < 0 and f_world[2] > 0


def test_lateral_force_opposes_side_slip_and_makes_an_overturning_moment():
    f, m, _, out = soft(LAT).evaluate(0.0, state(v_y=0.01), [], FLAT)
    assert out.slip_angle > 0 and out.lateral_force < 0 and math.isclose(f[1], out.lateral_force)
    # F_y acts at the contact point, a radius below the centre minus the sinkage: moment about x
    assert math.isclose(m[0], (WHEEL.radius - 0.012) * out.lateral_force, rel_tol=1e-9)


def test_evaluate_many_equals_evaluate_per_wheel():
    model = soft(LAT)
    states = [state(z=0.01 + 0.002 * k, slip=0.1 * k, R=rot_z(0.3 * k), v_y=0.002 * k) for k in range(4)]
    f, m, sd, out = model.evaluate_many(0.0, np.array([s.position for s in states]),
                                        np.array([s.rotation for s in states]),
                                        np.array([s.velocity for s in states]),
                                        np.array([s.angular_velocity for s in states]), np.zeros((4, 0)), FLAT)
    for k, s in enumerate(states):
        fk, mk, _, ok = model.evaluate(0.0, s, [], FLAT)
        np.testing.assert_allclose(f[k], fk, rtol=1e-12)
        np.testing.assert_allclose(m[k], mk, rtol=1e-12)
        assert math.isclose(out.slip[k], ok.slip)


def test_no_contact_gives_no_force():
    f, m, _, out = soft(LAT).evaluate(0.0, state(z=-0.01), [], FLAT)
    assert not out.in_contact and np.all(f == 0) and np.all(m == 0)


@settings(max_examples=40)
@given(st.floats(0.01, 2.0), st.floats(0.1, 20.0))
def test_regularised_slip_is_terra_slip_away_from_rest(v, omega):
    s, w = regularised_slip(np.array([v]), np.array([omega]), 0.13, 1e-3)
    expected = float(np.clip(longitudinal_slip(v, omega, 0.13), -1, 1))
    assert float(w[0]) == 1.0                      # both move forwards: the forward branch alone
    if abs(expected) <= 1 - SLIP_CORNER:
        assert math.isclose(float(s[0]), expected, rel_tol=1e-12, abs_tol=1e-15)
    else:                                          # inside the C^1 corner: below |i|, by at most delta/4
        assert abs(expected) - SLIP_CORNER / 4 - 1e-12 <= abs(float(s[0])) <= abs(expected) + 1e-12


@settings(max_examples=60)
@given(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2))
def test_regularised_slip_and_weight_are_continuous_everywhere(v, rim):
    """Lipschitz bound on a small step in any direction (no jump at v = 0, r omega = 0, v + r omega = 0)."""
    floor, h = 1e-3, 1e-9
    base = regularised_slip(np.array([v]), np.array([rim / 0.13]), 0.13, floor)
    for dv, dr in ((h, 0.0), (0.0, h), (-h, h), (h, -h)):
        moved = regularised_slip(np.array([v + dv]), np.array([(rim + dr) / 0.13]), 0.13, floor)
        for a, b in zip(base, moved):
            assert abs(float(a[0] - b[0])) <= 4 * h / floor + 1e-12


@settings(max_examples=30)
@given(st.floats(0.002, 0.1), st.floats(0.0, 1.0), st.floats(-0.03, 0.03))
def test_soft_soil_force_is_continuous_where_the_centre_reverses(rim, frac, v_y):
    """A wheel spinning forwards while its centre stops and slides back (a rover stalling on a slope): the
    forces change by O(dv) across v_x = 0 and across v_x = -r omega (the two branches meet without a jump)."""
    model = soft(LAT)
    omega = rim / WHEEL.radius

    def forces(v):
        ws = WheelState([0.0, 0.0, WHEEL.radius - 0.012], np.eye(3), [v, v_y * frac, 0.0], [0.0, omega, 0.0])
        f, m, _, _ = model.evaluate(0.0, ws, [], FLAT)
        return np.concatenate([f, m])

    for v0 in (0.0, -rim):
        jump = np.abs(forces(v0 + 1e-9) - forces(v0 - 1e-9)).max()
        assert jump < 1e-3


def test_wheel_at_rest_has_no_rolling_resistance_and_resists_slip_both_ways():
    model = soft()

    def longitudinal(v, rim):
        ws = WheelState([0.0, 0.0, WHEEL.radius - 0.012], np.eye(3), [v, 0.0, 0.0], [0.0, rim / WHEEL.radius, 0.0])
        return model.evaluate(0.0, ws, [], FLAT)[3].longitudinal_force

    assert longitudinal(0.0, 0.0) == 0.0
    # a slowly creeping wheel (slip velocity below v_floor): the force opposes the creep, odd in its direction
    back, fwd = longitudinal(-2e-4, 0.0), longitudinal(2e-4, 0.0)
    assert back > 0 > fwd and math.isclose(back, -fwd, rel_tol=1e-12)
    # and it is the terra drawbar pull once the wheel rolls forwards faster than v_floor
    s = 0.3
    rolling = longitudinal(0.05 * (1 - s), 0.05)
    ref = terra.contact_forces(WHEEL, SOIL, math.acos(1 - 0.012 / WHEEL.radius), s).drawbar_pull
    assert math.isclose(rolling, ref, rel_tol=1e-9)


def test_rigid_ground_penalty_and_mu_slip_curve():
    k, d = 1e6, 0.0
    model = RigidGroundContact(WHEEL.radius, WHEEL.width, k, d, SURFACES["dry_cobblestone"], 1e-3)
    f, m, _, out = model.evaluate(0.0, state(z=1e-4, slip=0.1, v=0.1), [], Terrain(FlatSurface(0.0), None))
    assert math.isclose(f[2], k * 1e-4, rel_tol=1e-9)
    assert math.isclose(f[0], friction_coefficient(0.1) * f[2], rel_tol=1e-9)
    # the traction acts at the contact point: moment -(r - z) F_x about the axle
    assert math.isclose(m[1], -(WHEEL.radius - 1e-4) * f[0], rel_tol=1e-9)


def test_rheological_contact_at_its_quasi_static_state_is_terra_with_p_qs():
    fit = fit_to_bekker(SOIL, WHEEL.width, (0.005, 0.03), 2e8, 1e-3)
    model = RheologicalContact(WHEEL, fit.soil, None, speed_floor=1e-3, exit_angle=0.0, transient_shear=False)
    z = 0.012
    p_dyn = float(quasi_static_pressure(z, fit.soil))
    ws = WheelState([0, 0, WHEEL.radius - z], np.eye(3), [0.0, 0, 0], [0, 0.0, 0])
    f, m, sd, out = model.evaluate(0.0, ws, [p_dyn], FLAT)
    # at rest (no rim travel, no slip) the rim is not sheared: terra with p_qs at zero slip velocities
    ref = terra.contact.contact_forces_at_velocities(WHEEL, SOIL, math.acos(1 - z / WHEEL.radius), 0.0, 0.0, 0.0,
                                                     speed_floor=1e-3, pressure=quasi_static_law(fit.soil))
    assert math.isclose(f[2], ref.normal_force, rel_tol=1e-6)
    assert abs(sd[0]) < 1e-6 * p_dyn / fit.soil.tau           # at rest on the quasi-static curve: steady
    assert model.initial_state()[0] == fit.soil.mu_p
    # with the transient shear the same element is state p_dyn, followed by the deflection (zero at rest)
    full = RheologicalContact(WHEEL, fit.soil, None, speed_floor=1e-3, exit_angle=0.0)
    assert full.state_layout.names == ("p_dyn", "shear_x", "shear_y")
    np.testing.assert_allclose(full.evaluate(0.0, ws, [p_dyn, 0.0, 0.0], FLAT)[0], f, rtol=1e-12)


def test_record_pass_through_the_interface_leaves_a_rut():
    from terra.multipass import RepetitiveLoading
    from terra.terrain import DeformableTerrain
    t = DeformableTerrain(FlatSurface(0.0), SOIL, (-0.5, 0.5), (-0.3, 0.3), 0.01, RepetitiveLoading(2e7, 5e8),
                          0.3, 1600.0, 0.0)
    n = soft().record_pass(state(), t, 0.1)
    assert n > 0 and 0 < t.rut_depth(-0.05, 0.0) < 0.012 and t.rut_depth(0.05, 0.0) == 0.0


def test_bad_batch_shapes_are_rejected():
    with pytest.raises(ValueError, match="states has shape"):
        soft().evaluate_many(0.0, np.zeros((2, 3)), np.tile(np.eye(3), (2, 1, 1)), np.zeros((2, 3)), np.zeros((2, 3)),
                             np.zeros((3, 0)), FLAT)


def test_bad_wheel_state_is_rejected():
    with pytest.raises(ValueError, match="rotation"):
        WheelState([0, 0, 0], np.eye(2), [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="speed_floor"):
        SoftSoilContact(WHEEL, None, damping=0.0, speed_floor=0.0, exit_angle=0.0)


def test_wheel_sliding_down_a_side_slope_is_pushed_uphill():
    # slope rising towards +y; the wheel heads along x and slides downhill (-y) while rolling
    angle = math.radians(15)
    side = Terrain(SlopeSurface(angle, math.pi / 2, 0.0), SOIL)
    c, s = math.cos(angle), math.sin(angle)
    R = np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])     # carrier rolled with the slope
    f, m, _, out = soft(LAT).evaluate(0.0, state(R=R, v_y=-0.01), [], side)
    np.testing.assert_allclose(out.contact_frame[:, 2], [0, -s, c], atol=1e-12)
    assert out.slip_angle < 0 and out.lateral_force > 0
    assert math.isclose(f[1], out.lateral_force, rel_tol=1e-12) and math.isclose(out.sinkage, 0.012, rel_tol=1e-9)


def test_contact_frame_follows_a_cosine_bump():
    from terra.terrain import CosineBump
    bump = Terrain(CosineBump(FlatSurface(0.0), x_0=-0.2, length=0.4, amplitude=0.05), SOIL)
    ws = WheelState([-0.1, 0.0, 0.148], np.eye(3), [0.05, 0, 0], [0, 0.5, 0])
    _, _, _, out = soft().evaluate(0.0, ws, [], bump)
    assert out.in_contact and 0 < out.sinkage < 0.03
    # the normal is the bump's at the lowest rim point q = P - z n (one fixed-point step from below the centre)
    q_x = out.contact_point[0] - out.sinkage * out.contact_frame[0, 2]
    slope = math.atan(0.5 * 0.05 * 2 * math.pi / 0.4 * math.sin(2 * math.pi * (q_x + 0.2) / 0.4))
    assert math.isclose(math.atan2(-out.contact_frame[0, 2], out.contact_frame[2, 2]), slope, rel_tol=1e-6)
    assert math.isclose(out.contact_point[2], float(bump.height(out.contact_point[0], 0.0)), abs_tol=1e-4)


@pytest.mark.parametrize("kind", ["soft", "rheological"])
def test_evaluate_many_with_soil_varying_by_location(kind):
    loose = terra.soils.get("lunar_nominal")
    ground = Terrain(FlatSurface(0.0), lambda x, y: SOIL if y >= 0 else loose)
    if kind == "soft":
        model = soft(LAT)
    else:
        model = RheologicalContact(WHEEL, fit_to_bekker(SOIL, WHEEL.width, (0.005, 0.03), 2e8, 1e-3).soil, LAT,
                                   speed_floor=1e-3, exit_angle=0.0)
    states = [WheelState([0.0, y, WHEEL.radius - 0.01], np.eye(3), [0.05, 0.003, 0.0], [0.0, 0.5, 0.0])
              for y in (0.5, -0.5, 0.6)]
    st = np.array([model.initial_state() + 5e3 for _ in states]).reshape(3, model.n_states)
    f, m, sd, out = model.evaluate_many(0.0, np.array([s.position for s in states]), np.array([s.rotation for s in states]),
                                        np.array([s.velocity for s in states]),
                                        np.array([s.angular_velocity for s in states]), st, ground)
    for k, s in enumerate(states):
        fk, mk, sdk, _ = model.evaluate(0.0, s, st[k], ground)
        np.testing.assert_allclose(f[k], fk, rtol=1e-12)
        np.testing.assert_allclose(m[k], mk, rtol=1e-12)
        np.testing.assert_allclose(sd[k], sdk, rtol=1e-12)
    assert not np.allclose(f[0], f[1])          # the two soils really differ
    np.testing.assert_allclose(f[0], f[2], rtol=1e-12)


@settings(max_examples=10)
@given(st.floats(-math.pi, math.pi))
def test_a_spinning_wheel_frame_gives_the_same_world_forces(spin_angle):
    ws = state(R=rot_z(0.4), v_y=0.003)
    R_spin = ws.rotation @ rot_y(spin_angle)           # the wheel body frame: same axle, rotated about it
    f_c, m_c, _, _ = soft(LAT).evaluate(0.0, ws, [], FLAT)
    f_s, m_s, _, _ = soft(LAT).evaluate(0.0, WheelState(ws.position, R_spin, ws.velocity, ws.angular_velocity), [],
                                        FLAT)
    np.testing.assert_allclose(R_spin @ f_s, ws.rotation @ f_c, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(R_spin @ m_s, ws.rotation @ m_c, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("model", [soft(LAT), soft(LAT, transient_shear=True),
                                   RigidGroundContact(WHEEL.radius, WHEEL.width, 1e6, 1e3, SURFACES["dry_cobblestone"],
                                                      1e-3)])
def test_world_frame_keyword_hands_over_r_times_the_carrier_frame_forces(model):
    # frame="world": the forces in world axes, so that a multibody code need not rotate them back (R @ f)
    R = rot_z(0.7) @ rot_y(0.2)
    ws = state(z=1e-4 if isinstance(model, RigidGroundContact) else 0.012, R=R, v_y=0.003)
    ground = Terrain(SlopeSurface(0.2, 0.7, 0.0), SOIL)
    S = model.initial_state() + 1e-3 * np.arange(model.n_states)
    f_c, m_c, sd_c, _ = model.evaluate(0.0, ws, S, ground)
    f_w, m_w, sd_w, _ = model.evaluate(0.0, ws, S, ground, frame="world")
    np.testing.assert_allclose(f_w, R @ f_c, rtol=1e-12, atol=1e-12 * np.abs(f_c).max())
    np.testing.assert_allclose(m_w, R @ m_c, rtol=1e-12, atol=1e-12 * np.abs(m_c).max())
    np.testing.assert_array_equal(sd_w, sd_c)
    with pytest.raises(ValueError, match="frame"):
        model.evaluate(0.0, ws, S, ground, frame="wheel")


def test_the_protocol_is_importable_from_its_own_module_and_from_the_interface():
    import terra.interface as interface
    import terra.protocol as protocol
    for name in ("GroundContact", "WheelState", "ContactOutputs", "StateLayout"):
        assert getattr(interface, name) is getattr(protocol, name)
    assert issubclass(interface.RigidGroundContact, protocol.GroundContact)
