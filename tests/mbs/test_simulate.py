"""simulate: result fields, events, failures that keep the data, extra states, prescribed motion, inputs."""
from __future__ import annotations

import numpy as np
import pytest

import mbs
from .conftest_helpers import system_of


def test_result_fields_and_shapes():
    system = system_of("double_pendulum")
    r = mbs.simulate(system, (0.0, 1.0), [0.5, 0.0], [0.0, 0.0], t_eval=np.linspace(0, 1, 11))
    assert r.status == 0 and r.success and r.message == "reached the end of t_span"
    assert r.t.shape == (11,) and r.y.shape == (4, 11)
    assert r.state_names == ("q_shoulder", "q_elbow", "u_shoulder", "u_elbow")
    assert r.nfev > 0 and r.outputs["tip_x"].shape == (11,)
    np.testing.assert_array_equal(r.state("q_elbow"), r.y[1])
    assert "status=0" in repr(r)
    with pytest.raises(Exception):
        r.status = 1  # frozen


def test_terminal_event_stops_at_the_crossing():
    system = system_of("pendulum")
    ev = mbs.Event("vertical", lambda t, y: y[0], terminal=True, direction=-1.0)
    r = mbs.simulate(system, (0.0, 5.0), [0.3], [0.0], events=[ev], rtol=1e-10, atol=1e-12)
    assert r.status == 1 and "vertical" in r.message
    # quarter period of the (nearly linear) pendulum, T/4 = pi/2 sqrt(l/g), amplitude correction < 0.6 %
    assert r.t[-1] == pytest.approx(np.pi / 2 * np.sqrt(1 / 9.81), rel=6e-3)
    assert abs(r.y[0, -1]) < 1e-9


def test_tip_over_event_on_a_tumbling_body():
    system = system_of("floating_box_no_gravity")
    q0 = np.r_[0, 0, 0, 1.0, 0, 0, 0]
    r = mbs.simulate(system, (0.0, 5.0), q0, np.r_[0, 0, 0, 1.0, 0, 0],
                     events=[mbs.tip_over(system, np.radians(30))], rtol=1e-10, atol=1e-12)
    assert r.status == 1 and "tip_over" in r.message
    assert r.outputs["tilt"][-1] == pytest.approx(np.radians(30), abs=1e-6)


def test_failing_loads_stop_with_status_and_keep_the_steps():
    system = system_of("pendulum")

    def loads(t, state):
        if t > 0.5:
            raise ValueError("wheel left the terrain")
        return mbs.Loads()

    r = mbs.simulate(system, (0.0, 2.0), [0.3], [0.0], loads=loads)
    assert r.status == -1 and not r.success
    assert "wheel left the terrain" in r.message
    assert 0.3 < r.t[-1] <= 0.5 and r.t.size > 3


def test_loads_failing_at_the_very_first_evaluation_stop_with_status_and_the_initial_state():
    # the solver evaluates the right-hand side when it is built: that failure is a stop too, not an exception
    system = system_of("pendulum")

    def loads(t, state):
        raise FloatingPointError("wall-time budget exceeded")

    r = mbs.simulate(system, (0.0, 1.0), [0.3], [0.0], loads=loads, method="BDF")
    assert r.status == -1 and "wall-time budget exceeded" in r.message and "t = 0 s" in r.message
    assert r.t.tolist() == [0.0] and r.y[:, 0].tolist() == [0.3, 0.0] and r.nfev == 0


def test_non_finite_forces_stop_the_run():
    system = system_of("floating_box")
    F = np.full((1, 3), np.nan)
    r = mbs.simulate(system, (0.0, 1.0), np.r_[0, 0, 0, 1.0, 0, 0, 0], np.zeros(6),
                     loads=lambda t, s: mbs.Loads(point_force=F if t > 0.2 else None))
    assert r.status == -1 and "non-finite" in r.message
    assert np.all(np.isfinite(r.y))


def test_extra_states_are_integrated_with_the_loads():
    system = system_of("pendulum")

    def loads(t, state):
        # z0' = 1 (a clock), z1' = theta (integral of the angle), and an output
        return mbs.Loads(extra_rate=np.array([1.0, state.q[0]]), outputs={"theta_deg": np.degrees(state.q[0])})

    r = mbs.simulate(system, (0.0, 1.0), [0.2], [0.0], loads=loads, z0=[0.0, 0.0], extra_names=("clock", "int_q"), t_eval=np.linspace(0, 1, 2001),
                     rtol=1e-10, atol=1e-12)
    assert r.state_names[-2:] == ("clock", "int_q")
    np.testing.assert_allclose(r.state("clock"), r.t, atol=1e-10)
    np.testing.assert_allclose(np.trapezoid(r.y[0], r.t), r.state("int_q")[-1], rtol=1e-6)
    np.testing.assert_allclose(r.outputs["theta_deg"], np.degrees(r.y[0]))


def test_prescribed_steering_angle_is_followed():
    system = system_of("mer_no_gravity")
    q0, u0 = np.r_[0, 0, 0, 1.0, 0, 0, 0, np.zeros(system.n_qj)], np.zeros(system.n_u)
    steer = {n: mbs.constant(0.0) for n in system.prescribed_names}
    steer["steer_front_left"] = lambda t: (0.5 * t * t, t, 1.0)
    r = mbs.simulate(system, (0.0, 1.0), q0, u0, prescribed=steer, t_eval=[0.0, 1.0], rtol=1e-10, atol=1e-12)
    qp = np.zeros(system.n_p)
    qp[system.prescribed_names.index("steer_front_left")] = 0.5
    R = system.point_state(r.y[:system.n_q, -1], r.y[system.n_q:, -1], qp).rotation
    i = system.point_names.index("centre_front_left")
    Rc = mbs.rotation_matrix(r.y[3:7, -1])
    # the spin axis turned by the steering angle about the chassis z axis (up to the small rocker swing)
    axle = Rc.T @ R[i][:, 1]
    assert np.arctan2(-axle[0], axle[1]) == pytest.approx(0.5, abs=1e-6)


@pytest.mark.parametrize("kwargs, match", [
    ({"t_span": (1.0, 0.0)}, "t_span"),
    ({"q0": [0.0, 1.0]}, "q0 must be 1 finite numbers"),
    ({"u0": [np.nan]}, "u0 must be 1 finite"),
    ({"method": "Euler"}, "method must be one of"),
    ({"rtol": 0.0}, "rtol and atol"),
    ({"atol": [1e-9, 1e-9, 1e-9]}, "one per state: 2"),
    ({"atol": [1e-9, -1e-9]}, "rtol and atol must be > 0"),
    ({"atol": [1e-9, np.inf]}, "rtol and atol must be > 0"),
    ({"z0": [1.0]}, "z0 must be 0"),
])
def test_bad_simulate_input(kwargs, match):
    args = {"t_span": (0.0, 1.0), "q0": [0.1], "u0": [0.0], **kwargs}
    with pytest.raises(ValueError, match=match):
        mbs.simulate(system_of("pendulum"), args.pop("t_span"), args.pop("q0"), args.pop("u0"), **args)


def test_missing_prescribed_motion_and_bad_quaternion():
    system = system_of("mer_no_gravity")
    q0, u0 = np.r_[0, 0, 0, 1.0, 0, 0, 0, np.zeros(system.n_qj)], np.zeros(system.n_u)
    with pytest.raises(ValueError, match="missing \\['steer_front_left'"):
        mbs.simulate(system, (0.0, 1.0), q0, u0)
    q_bad = q0.copy()
    q_bad[3] = 2.0
    with pytest.raises(ValueError, match="unit norm"):
        mbs.simulate(system, (0.0, 1.0), q_bad, u0, prescribed={n: mbs.constant(0) for n in system.prescribed_names})


def test_max_steps_stops_a_stalled_run_and_keeps_the_steps():
    r = mbs.simulate(system_of("pendulum"), (0.0, 10.0), [0.3], [0.0], max_steps=5)
    assert r.status == -1 and "stopped after 5 steps" in r.message
    assert r.t.size == 6 and r.t[-1] < 10.0
    with pytest.raises(ValueError, match="max_steps must be a positive integer"):
        mbs.simulate(system_of("pendulum"), (0.0, 1.0), [0.3], [0.0], max_steps=0)


def test_a_per_state_atol_is_the_solver_s():
    """atol as one value per state: equal values give the scalar's run bit for bit; a looser speed tolerance
    alone lets the solver take fewer steps (it reaches the error test)."""
    system = system_of("pendulum")
    runs = [mbs.simulate(system, (0.0, 2.0), [0.3], [0.0], method="BDF", rtol=1e-4, atol=atol)
            for atol in (1e-8, [1e-8, 1e-8], [1e-8, 1e-2])]
    assert np.array_equal(runs[0].y, runs[1].y) and runs[0].nfev == runs[1].nfev
    assert runs[2].nfev < runs[0].nfev
