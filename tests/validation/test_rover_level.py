"""Rover-level validation blocks: the paper's slip measure on a dynamic run, the rover pitch, the model interface.

Oracles: a rigid tilt of the rover (its wheel depths from the tilt by hand give back the tilt); a dynamic slope
run of the coupled model (rovers.simulation, ruts on) against the quasi-static climb with multipass.
"""
import math

import numpy as np
import pytest

import terra
from rovers.config import ScenarioConfig
from rovers.quasi_static import QuasiStaticOptions, QuasiStaticRover, climb
from rovers.result import RoverResult
from validation.rover_level import chassis_pitch, dumont_dunes_soil, predict_rover_slip
from validation.rover_level_slip import travel_slip

G_MARS = 3.71
SAND = terra.soils.get("dry_sand")


@pytest.fixture(scope="module")
def mer():
    from rovers.rover_models import load_rover

    return load_rover("mer", (0.0, 0.0, -G_MARS))


def test_chassis_pitch_of_a_rigid_tilt_is_the_tilt(mer):
    q, _ = mer.rest_state()
    qp = np.zeros(mer.system.n_p)
    x = mer.system.point_state(q, np.zeros(mer.system.n_u), qp, qp).position[mer.wheel_point][:, 0]
    r = mer.radius
    for deg in (-1.0, 0.5, 2.0):
        d = math.radians(deg)
        # wheels of the rest pose tilted rigidly nose-up by delta and lowered 20 mm: rim depth below the ground
        depth = 0.02 + r * (1.0 - math.cos(d)) - x * math.sin(d)
        assert abs(chassis_pitch(mer, [depth])[0] - d) < 1e-9
    assert np.isnan(chassis_pitch(mer, [[np.nan] * 6])[0])


def _run(t, x, pitch, slope_deg=10.0, climb_time=16.0, scenario="slope"):
    cfg = ScenarioConfig(rover="mer", scenario=scenario, soil="dry_sand", gravity=G_MARS, duration=float(t[-1]),
                         slope=math.radians(slope_deg))
    series = {"x": x, "pitch": pitch, "slip": np.full((t.size, 6), 0.25)}
    return RoverResult(cfg, t, series, "completed", "", 1.0, 174.0, np.full(6, 107.6), {"climb_time_s": climb_time})


def test_travel_slip_is_one_minus_travelled_over_commanded():
    t = np.linspace(0.0, 20.0, 401)
    x = np.where(t > 4.0, 0.02 * (t - 4.0) + 0.001 * np.sin(t), 0.0)      # 0.02 m/s of 0.05 commanded: 0.6
    r = _run(t, x, np.full(t.size, math.radians(-0.3)))
    m = travel_slip(r, window=(8.0, 18.0))
    expected = 1.0 - (x[360] - x[160]) / (0.05 * 10.0)
    assert abs(m.slip - expected) < 1e-12 and (m.t_start, m.t_end) == (8.0, 18.0)
    assert abs(m.pitch - math.radians(10.3)) < 1e-12 and m.wheel_slip == 0.25
    assert abs(m.commanded - 0.5) < 1e-12


def test_travel_slip_needs_a_slope_run_and_a_sane_window():
    t = np.linspace(0.0, 10.0, 11)
    flat = _run(t, 0.01 * t, np.zeros(t.size), scenario="flat")
    with pytest.raises(ValueError, match="needs a slope or driveaway run"):
        travel_slip(flat)
    run = _run(t, 0.01 * t, np.zeros(t.size), climb_time=6.0)
    with pytest.raises(ValueError, match="skip_travel must be finite and >= 0 m"):
        travel_slip(run, skip_travel=-1.0)
    with pytest.raises(ValueError, match="t_start < t_end"):
        travel_slip(run, window=(5.0, 5.0))
    assert travel_slip(run, window=(9.5, 10.0)) is None            # two samples: too few


def test_prediction_is_the_quasi_static_climb_and_keeps_its_assumptions(mer):
    opts = QuasiStaticOptions(grousers=True, multipass=False)
    a = np.radians([1.0, 5.0, 30.0])
    p = predict_rover_slip(mer, SAND, G_MARS, 0.05, a, opts)
    c = climb(QuasiStaticRover.of(mer, opts), SAND, G_MARS, a)
    assert np.allclose(p.slip[:2], c.slip[:2], rtol=1e-12) and p.status == c.status and math.isnan(p.slip[2])
    assert np.allclose(p.grouser_sinkage[:2], p.sinkage[:2] + 0.006) and p.options == opts and p.speed == 0.05
    assert p.limit == c.limit


def test_prediction_at_pitch_solves_for_the_terrain_slope(mer):
    opts = QuasiStaticOptions(grousers=False, multipass=True)
    wanted = np.radians([3.0, 7.0])
    p = predict_rover_slip(mer, SAND, G_MARS, 0.05, wanted, opts, slope_is_pitch=True)
    assert np.allclose(p.pitch, wanted, atol=2e-7)
    # MER's rear wheels run deepest, in the ruts of the front and (57.5 % of their width) the middle wheels: the
    # chassis noses up, by the pitch of the pose at those depths (0.3 deg when the ruts were read at the wheels'
    # mid-planes: the middle wheels then met nearly the whole front rut)
    d = p.wheel_sinkage
    assert np.all(d[:, 4:] > d[:, :2]) and np.all(d[:, 4:] > d[:, 2:4])
    assert np.allclose(p.pitch - p.slope, chassis_pitch(mer, d), rtol=1e-9)
    assert np.all((np.degrees(p.pitch - p.slope) > 0.0) & (np.degrees(p.pitch - p.slope) < 0.5))


def test_prediction_rejects_bad_speed_and_a_foreign_model(mer):
    opts = QuasiStaticOptions(grousers=False, multipass=False)
    with pytest.raises(ValueError, match=r"speed must lie in \(0, 5\] m/s"):
        predict_rover_slip(mer, SAND, G_MARS, 0.0, [0.1], opts)
    other = QuasiStaticRover.of(mer, QuasiStaticOptions(grousers=True, multipass=False))
    with pytest.raises(ValueError, match="other options"):
        predict_rover_slip(mer, SAND, G_MARS, 0.05, [0.1], opts, model=other)


def test_the_dumont_soil_is_a_stated_library_stand_in():
    choice = dumont_dunes_soil()
    assert choice.soil == terra.soils.get("dry_sand") and "STAND-IN" in choice.basis
    assert "not fitted to the slope data" in choice.basis


@pytest.mark.slow
def test_a_dynamic_climb_in_its_own_ruts_matches_the_quasi_static_multipass_climb(mer, monkeypatch):
    """rovermob's slope scenario (ruts recorded) long enough for the rear wheels to run in ruts made during the
    climb, its travel slip measured past one wheelbase + 0.2 m of travel, against the quasi-static climb with the
    same wheel (MER's description: 31 grousers of 6 mm) and the same rut law (Wong's reloading line).

    Both sides with the rut's shear history never recovered (K_e = 1e9 K: terra.repetitive_shear gives virgin
    shear to 1e-9): with the history recovered over K_e = 0.1 K the dynamic climb in the ruts does not settle (a
    stick-slip cycle with the 15 s period of a wheel spacing at the climbing speed, wheel slip std 0.27-0.32 at
    5 deg; docs/rover_level.md), so there is no steady climb to compare with; the quasi-static side of that physics
    is checked in tests/rovers/test_quasi_static.py."""
    import dataclasses

    import rovers.simulation as simulation
    from rovers.simulation import simulate_scenario
    from rovers.wheel_ground import REPETITIVE
    from terra.multipass import RepetitiveLoading

    never = RepetitiveLoading(*REPETITIVE, shear_reload=1e9)
    made = simulation.deformable_terrain
    monkeypatch.setattr(simulation, "deformable_terrain",
                        lambda *a, **k: dataclasses.replace(made(*a, **k), repetitive_loading=never))
    slope = math.radians(5.0)
    run = simulate_scenario(ScenarioConfig(rover="mer", scenario="slope", soil="dry_sand", gravity=G_MARS,
                                           duration=100.0, slope=slope))
    m = travel_slip(run, skip_travel=1.174 + 0.2)
    p = predict_rover_slip(mer, SAND, G_MARS, 0.05, [slope],
                           QuasiStaticOptions(grousers=True, multipass=True, repetitive=never))
    assert run.status == "completed" and m is not None and m.t_end - m.t_start > 10.0
    assert abs(m.slip - p.slip[0]) < 0.005 and abs(m.wheel_slip - m.slip) < 0.002
    assert abs(m.pitch - p.pitch[0]) < math.radians(0.05)
