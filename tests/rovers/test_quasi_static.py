"""Quasi-static climb: load transfer + terra at every wheel + one common slip.

Oracles: an independent solve of the same equations (a fixed point on the loads inside scipy's brentq on the
slip, built from terra.steady_state and the load-transfer matrices); Ding's exponent and Wong's reloading
composed by hand from terra's own laws. Identities and properties: sum N = m g cos(alpha), sum F_d =
m g sin(alpha) (hypothesis over alpha), the slip grows with the slope, grousers need less slip, the climb
threshold max_slip pinned on both sides, the level-ground loads of rovers.statics.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq

import terra
from terra.multipass import RepetitiveLoading, reloading_pressure, rut_depth
from rovers.quasi_static import QuasiStaticOptions, QuasiStaticRover, climb, rover_wheel
from rovers.wheel_steady_states import RutLayout, rut_layout, wheel_steady_states

G_MARS = 3.71
SAND = terra.soils.get("dry_sand")


@pytest.fixture(scope="module")
def mer():
    from rovers.rover_models import load_rover

    return load_rover("mer", (0.0, 0.0, -G_MARS))


@pytest.fixture(scope="module")
def smooth(mer):
    return QuasiStaticRover.of(mer, QuasiStaticOptions(grousers=False, multipass=False))


def _independent_slip(qs, alpha):
    """The same equations solved another way: brentq on s, a fixed point on N inside (no Newton, no grid)."""
    g = G_MARS * np.array([-math.sin(alpha), 0.0, -math.cos(alpha)])
    lt = qs.transfer

    def loads(s):
        N = lt.loads(g, np.zeros(6), np.zeros(6))
        for _ in range(200):
            st_ = terra.steady_state(qs.wheel, SAND, N, np.full(6, s))
            new = lt.loads(g, st_.drawbar_pull, st_.torque)
            if np.max(np.abs(new - N)) < 1e-11:
                return new, st_
            N = new
        raise AssertionError("fixed point did not converge")

    def excess(s):
        return loads(s)[1].drawbar_pull.sum() - qs.mass * G_MARS * math.sin(alpha)

    s = brentq(excess, 0.0, 0.999, xtol=1e-12)
    return s, loads(s)[0]


@pytest.mark.parametrize("deg", [0.0, 5.0, 8.5])
def test_slip_and_loads_match_an_independent_solve(smooth, deg):
    alpha = math.radians(deg)
    r = climb(smooth, SAND, G_MARS, [alpha])
    s, N = _independent_slip(smooth, alpha)
    assert r.status == ("climbing",)
    assert abs(r.slip[0] - s) < 1e-8
    assert np.allclose(r.loads[0], N, rtol=1e-8)


@settings(max_examples=8, deadline=None)
@given(st.floats(0.0, math.radians(9.0)))
def test_loads_carry_the_weight_and_pulls_hold_the_downhill_part(smooth, alpha):
    r = climb(smooth, SAND, G_MARS, [alpha])
    W = 174.0 * G_MARS
    assert r.status == ("climbing",)
    assert math.isclose(r.loads[0].sum(), W * math.cos(alpha), rel_tol=1e-9)
    assert math.isclose(r.drawbar_pull[0].sum(), W * math.sin(alpha), rel_tol=1e-7, abs_tol=1e-7 * W)


def test_slip_grows_with_the_slope_and_the_load_moves_to_the_rear(smooth):
    r = climb(smooth, SAND, G_MARS, np.radians(np.arange(0.0, 9.1, 1.0)))
    assert all(s == "climbing" for s in r.status)
    assert np.all(np.diff(r.slip) > 0)
    assert np.all(np.diff(r.loads[:, 4]) > 0) and np.all(np.diff(r.loads[:, 0]) < 0)


def test_level_ground_loads_are_the_static_loads_plus_the_drive_reactions(mer, smooth):
    from rovers.statics import static_wheel_loads, statics_model

    q, _ = mer.rest_state()
    N_rest = static_wheel_loads(statics_model(mer, q, np.zeros(mer.system.n_p)), G_MARS)
    r = climb(smooth, SAND, G_MARS, [0.0])
    moved = smooth.transfer.loads(np.zeros(3), r.drawbar_pull[0], r.torque[0])
    assert np.allclose(r.loads[0], N_rest + moved, rtol=1e-9)
    assert abs(r.drawbar_pull[0].sum()) < 1e-6                   # constant speed on the level: no net pull
    # the soil moments -M_i pitch the rover nose-up and the pulls below the bogie pivots shift the bogie's load:
    # on dry sand the rear wheels gain about 17 %, the front and middle wheels lose
    assert np.all(r.loads[0, 4:] > 1.1 * N_rest[4:]) and np.all(r.loads[0, :4] < N_rest[:4])


@pytest.mark.slow
def test_the_dynamic_model_on_fresh_soil_settles_on_the_quasi_static_climb(mer, smooth):
    """The coupled simulation (rovers.simulation) driving on the level, while every wheel is still on fresh
    soil (the middle wheels reach the front wheels' ruts only after 0.6 m), against the quasi-static solution."""
    from rovers.config import ScenarioConfig
    from rovers.simulation import simulate_scenario

    run = simulate_scenario(ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=G_MARS,
                                           duration=9.0))
    late = run.t >= 7.0
    assert run.status == "completed" and float(run.series["x"][-1] - run.series["x"][0]) < 0.55
    # the rover's own wheel (MER's description carries 31 grousers of 6 mm), as the dynamic run has it
    qs = climb(QuasiStaticRover.of(mer, QuasiStaticOptions(grousers=True, multipass=False)), SAND, G_MARS, [0.0])
    assert abs(float(np.mean(run.series["slip"][late])) - qs.slip[0]) < 0.005
    assert np.allclose(np.mean(run.series["normal_load"][late], axis=0), qs.loads[0], rtol=0.01)


def test_no_traction_beyond_what_full_slip_pulls_and_the_limit_threshold(smooth):
    r = climb(smooth, SAND, G_MARS, np.radians([8.0, 20.0]))
    assert r.status == ("climbing", "no_traction") and math.isnan(r.slip[1])
    at = climb(smooth, SAND, G_MARS, [r.limit])
    assert abs(at.slip[0] - smooth.options.max_slip) < 1e-7       # the limit is where the slip reaches max_slip
    below, above = climb(smooth, SAND, G_MARS, [r.limit - 1e-4, r.limit + 1e-4]).climbed
    assert below and not above


def test_a_wheel_whose_load_would_go_negative_is_reported_lifted(smooth):
    from dataclasses import replace

    from rovers.load_transfer import LoadTransfer

    lt = smooth.transfer
    gravity = lt.gravity.copy()
    gravity[:2, 0] += 300.0  # a rover whose front wheels unload fast with the downhill pull (g_x < 0)
    tippy = replace(smooth, transfer=LoadTransfer(gravity, lt.traction, lt.torque))
    r = climb(tippy, SAND, G_MARS, np.radians([0.0, 8.0]))
    assert r.status == ("climbing", "wheel_lifted") and math.isnan(r.slip[1]) and not r.climbed[1]


def test_grousers_need_less_slip_and_climb_further(mer, smooth):
    grousered = QuasiStaticRover.of(mer, QuasiStaticOptions(grousers=True, multipass=False))
    assert grousered.wheel.grouser_count == 31 and smooth.wheel.grouser_count == 0
    a = np.radians([2.0, 6.0])
    assert np.all(climb(grousered, SAND, G_MARS, a).slip < climb(smooth, SAND, G_MARS, a).slip)
    assert climb(grousered, SAND, G_MARS, [0.0]).limit > climb(smooth, SAND, G_MARS, [0.0]).limit


def test_multipass_puts_middle_and_rear_wheels_in_ruts(mer, smooth):
    ruts = QuasiStaticRover.of(mer, QuasiStaticOptions(grousers=False, multipass=True))
    r, fresh = climb(ruts, SAND, G_MARS, [math.radians(4.0)]), climb(smooth, SAND, G_MARS, [math.radians(4.0)])
    assert ruts.layout.ahead[4] == (0, 2)
    assert np.allclose(r.sinkage[0, :2], fresh.sinkage[0, :2], rtol=0.05)     # front wheels: fresh soil both
    assert np.all(r.sinkage[0, 4:] > r.sinkage[0, :2])                          # the rear wheels go deepest
    assert r.slip[0] != fresh.slip[0]


def test_rover_wheel_needs_grouser_data():
    class Unknown:
        name, radius, width = "zoe", 0.3, 0.2
    assert rover_wheel(Unknown(), False) == terra.Wheel(0.3, 0.2)
    with pytest.raises(ValueError, match="no grouser data for rover 'zoe'"):
        rover_wheel(Unknown(), True)


@pytest.mark.parametrize("kwargs, match", [
    ({"soil": "dry_sand"}, "soil must be a terra.Soil"),
    ({"gravity": -1.0}, "gravity must lie in"),
    ({"slopes": [0.1, 1.6]}, "slopes must be"),
    ({"slopes": []}, "slopes must be"),
])
def test_bad_input_is_rejected_before_work(smooth, kwargs, match):
    args = {"soil": SAND, "gravity": G_MARS, "slopes": [0.1]} | kwargs
    with pytest.raises((ValueError, TypeError), match=match):
        climb(smooth, args["soil"], args["gravity"], args["slopes"])


def test_bad_options_are_rejected():
    with pytest.raises(ValueError, match="grousers must be True or False"):
        QuasiStaticOptions(grousers=1, multipass=False)
    with pytest.raises(ValueError, match=r"slip_sinkage \(n_1\) must lie in \[0, 2\]"):
        QuasiStaticOptions(grousers=True, multipass=False, slip_sinkage=-0.1)
    with pytest.raises(ValueError, match=r"max_slip must lie in \(0, 1\]"):
        QuasiStaticOptions(grousers=True, multipass=False, max_slip=0.0)


# --- the wheels: Ding's exponent, Wong's reloading, the rut layout ------------------------------------------------

def test_slip_sinkage_exponent_is_bekker_with_n_plus_n1_s():
    s, n_1 = 0.4, 0.5
    w = wheel_steady_states(terra.wheels.MER, SAND, np.full(6, 90.0), np.full(6, s), slip_sinkage=n_1)
    oracle = terra.steady_state(terra.wheels.MER, SAND.replace(n=SAND.n + n_1 * s), 90.0, s)
    assert np.allclose(w.sinkage, oracle.sinkage, rtol=1e-9)
    assert np.allclose(w.drawbar_pull, oracle.drawbar_pull, rtol=1e-9)


def test_a_following_wheel_reloads_the_rut_by_wongs_line():
    wheel, law = terra.wheels.MER, RepetitiveLoading(2e7, 5e8)
    loads, slip = np.array([110.0, 110.0, 95.0, 95.0, 120.0, 120.0]), np.full(6, 0.35)
    line = RutLayout(((), (), (0,), (1,), (0, 2), (1, 3)), ((0, 1), (2, 3), (4, 5)))
    w = wheel_steady_states(wheel, SAND, loads, slip, layout=line, repetitive=law)
    # by hand: the front wheel on fresh soil leaves (z_u, p_u); the middle wheel reloads it
    front = terra.steady_state(wheel, SAND, 110.0, 0.35)
    z_u = front.sinkage
    p_u = (SAND.k_c / wheel.width + SAND.k_phi) * z_u ** SAND.n
    k_u = 2e7 + 5e8 * z_u
    z_s = rut_depth(z_u, p_u, k_u)
    virgin = lambda z: (SAND.k_c / wheel.width + SAND.k_phi) * np.maximum(z, 0.0) ** SAND.n
    reload = lambda zp: reloading_pressure(z_s + zp, z_u, p_u, k_u, virgin)
    # ... and the shear the front wheel left at its exit (Eq. 12 at theta = 0, smooth rim), K_e = 0.1 K
    h = wheel.radius * (front.entry_angle - 0.65 * math.sin(front.entry_angle))
    K_e = 0.1 * SAND.K
    middle = terra.steady_state(wheel, SAND, 95.0, 0.35, pressure=reload, shear_history=(h, 0.0, K_e))
    assert math.isclose(w.sinkage[2], z_s + middle.sinkage, rel_tol=1e-9)
    assert math.isclose(w.drawbar_pull[2], middle.drawbar_pull, rel_tol=1e-9)
    assert math.isclose(w.rut_depth[2], z_s, rel_tol=1e-12) and w.rut_depth[0] == 0.0
    # the rear wheel meets the deeper of the front and middle passes, and the shear the middle wheel left:
    # its own exit displacement plus the front wheel's, recovered over K_e (terra.repetitive_shear)
    assert w.rut_depth[4] > w.rut_depth[2]
    j_mid = wheel.radius * (middle.entry_angle - 0.65 * math.sin(middle.entry_angle))
    h_rear = j_mid + h * -math.expm1(-j_mid / K_e)
    z_u4 = max(z_u, w.sinkage[2])
    p_u4 = (SAND.k_c / wheel.width + SAND.k_phi) * z_u4 ** SAND.n
    k_u4 = 2e7 + 5e8 * z_u4
    z_s4 = rut_depth(z_u4, p_u4, k_u4)
    rear = terra.steady_state(wheel, SAND, 120.0, 0.35, shear_history=(h_rear, 0.0, K_e),
                              pressure=lambda zp: reloading_pressure(z_s4 + zp, z_u4, p_u4, k_u4, virgin))
    assert math.isclose(w.drawbar_pull[4], rear.drawbar_pull, rel_tol=1e-9)
    # without the history (a reloading displacement never recovered) the middle wheel is Wong's line alone
    plain = wheel_steady_states(wheel, SAND, loads, slip, layout=line,
                                repetitive=RepetitiveLoading(2e7, 5e8, shear_reload=1e9))
    alone = terra.steady_state(wheel, SAND, 95.0, 0.35, pressure=reload)
    assert math.isclose(plain.drawbar_pull[2], alone.drawbar_pull, rel_tol=1e-7)


def test_following_wheels_in_the_ruts_gain_traction_from_the_shear_the_rut_keeps():
    # Holm (1969): following wheels gain net traction; the rut's shear history outweighs the compaction loss
    line = RutLayout(((), (), (0,), (1,), (0, 2), (1, 3)), ((0, 1), (2, 3), (4, 5)))
    loads, slip = np.full(6, 100.0), np.full(6, 0.2)
    kept = wheel_steady_states(terra.wheels.MER, SAND, loads, slip, layout=line, repetitive=RepetitiveLoading(2e7, 5e8))
    lost = wheel_steady_states(terra.wheels.MER, SAND, loads, slip, layout=line,
                               repetitive=RepetitiveLoading(2e7, 5e8, shear_reload=1e9))
    assert kept.drawbar_pull[0] == lost.drawbar_pull[0]                       # the front wheels: fresh soil
    assert np.all(kept.drawbar_pull[2:] > kept.drawbar_pull[0])
    assert np.all(lost.drawbar_pull[2:] < lost.drawbar_pull[0])


def test_rut_layout_threshold_is_the_wheel_width_and_the_share_is_the_overlap():
    def centres(dy):
        return [[1, 0.5, 0], [1, -0.5, 0], [0, 0.5 + dy, 0], [0, -0.5 - dy, 0], [-1, 0.5, 0], [-1, -0.5, 0]]
    # any overlap of the widths puts a wheel in the rut ahead; widths side by side do not
    assert rut_layout(centres(0.1599), 0.16).ahead[2] == (0,)
    assert rut_layout(centres(0.1601), 0.16).ahead[2] == ()
    # the share of the middle wheel's width over the front rut: 1 - |dy| / b; the rear wheel meets both ruts
    for dy in (0.0, 0.03, 0.068, 0.12):
        layout = rut_layout(centres(dy), 0.16)
        assert np.allclose(layout.cover.sum(axis=1), 1.0, rtol=0, atol=1e-12)
        assert math.isclose(float(layout.cover[2] @ (layout.cover[0] > 0)), 1 - dy / 0.16, abs_tol=1e-12)
        assert math.isclose(float(layout.cover[3] @ (layout.cover[1] > 0)), 1 - dy / 0.16, abs_tol=1e-12)
        assert layout.ahead[4] == ((0, 2) if dy < 0.16 else (0,))
    with pytest.raises(ValueError, match="wheel width must be finite and > 0 m"):
        rut_layout(centres(0.0), 0.0)
    line = (((), (), (0,), (1,), (0, 2), (1, 3)), ((0, 1), (2, 3), (4, 5)))
    with pytest.raises(ValueError, match=r"rows sum to 1 .* got shape \(6, 2\)"):
        RutLayout(*line, np.full((6, 2), 0.4))


def test_a_wheel_partly_over_the_rut_ahead_meets_the_share_of_it_over_its_width():
    """The middle wheel with a fraction f of its width in the front wheel's rut (the rest on fresh soil) reloads the
    mean of the two: f z_s, f z_u, f p_u, f k_u + (1 - f) k_0 and f h, by hand with terra.steady_state."""
    wheel, law, dy = terra.wheels.MER, RepetitiveLoading(2e7, 5e8), 0.05
    f = 1 - dy / wheel.width
    centres = [[1, 0.5, 0], [1, -0.5, 0], [0, 0.5 + dy, 0], [0, -0.5 - dy, 0], [-1, 3.0, 0], [-1, -3.0, 0]]
    loads, slip = np.array([110.0, 110.0, 95.0, 95.0, 100.0, 100.0]), np.full(6, 0.35)
    w = wheel_steady_states(wheel, SAND, loads, slip, layout=rut_layout(centres, wheel.width), repetitive=law)
    front = terra.steady_state(wheel, SAND, 110.0, 0.35)
    bekker = SAND.k_c / wheel.width + SAND.k_phi
    z_u, p_u = front.sinkage, bekker * front.sinkage ** SAND.n
    k_u = 2e7 + 5e8 * z_u
    z_s = rut_depth(z_u, p_u, k_u)
    virgin = lambda z: bekker * np.maximum(z, 0.0) ** SAND.n
    reload = lambda zp: reloading_pressure(f * z_s + zp, f * z_u, f * p_u, f * k_u + (1 - f) * 2e7, virgin)
    h = wheel.radius * (front.entry_angle - 0.65 * math.sin(front.entry_angle))
    middle = terra.steady_state(wheel, SAND, 95.0, 0.35, pressure=reload, shear_history=(f * h, 0.0, 0.1 * SAND.K))
    assert math.isclose(w.rut_depth[2], f * z_s, rel_tol=1e-12)
    assert math.isclose(w.sinkage[2], f * z_s + middle.sinkage, rel_tol=1e-9)
    assert math.isclose(w.drawbar_pull[2], middle.drawbar_pull, rel_tol=1e-9)
    # the rear wheels far outboard: fresh soil, as the front ones
    assert w.rut_depth[4] == 0.0 and math.isclose(w.drawbar_pull[4], terra.steady_state(wheel, SAND, 100.0,
                                                                                            0.35).drawbar_pull,
                                                  rel_tol=1e-9)


def test_rut_wheels_need_the_repetitive_law():
    line = RutLayout(((), (), (0,), (1,), (), ()), ((0, 1, 4, 5), (2, 3)))
    with pytest.raises(ValueError, match="repetitive-loading law"):
        wheel_steady_states(terra.wheels.MER, SAND, np.full(6, 90.0), np.full(6, 0.3), layout=line)
