"""BDF's Newton convergence tolerance (mbs.simulate.simulate(newton_tol=...), mbs.stepping._BDF): scipy's own by
default, a given one reaches the step, bad values are refused before any work, and the solution stays at the
solver's tolerance (oracle: a tight Radau solution of Robertson's stiff kinetics)."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mbs.examples as ex
from mbs.simulate import Loads, simulate
from mbs.stepping import _BDF


def robertson(t, y):
    """Robertson's chemical kinetics (a classic stiff test problem; rates 0.04, 3e7, 1e4)."""
    y1, y2, y3 = y
    return np.array([-0.04 * y1 + 1e4 * y2 * y3, 0.04 * y1 - 1e4 * y2 * y3 - 3e7 * y2 * y2, 3e7 * y2 * y2])


Y0, T_END, RTOL, ATOL = np.array([1.0, 0.0, 0.0]), 40.0, 1e-4, 1e-8


def _bdf_run(newton_tol):
    solver = _BDF(robertson, 0.0, Y0, T_END, rtol=RTOL, atol=ATOL, newton_tol=newton_tol)
    while solver.status == "running":
        solver.step()
    assert solver.status == "finished"
    return solver


def test_default_is_scipys_own_test():
    solver = _BDF(robertson, 0.0, Y0, T_END, rtol=RTOL, atol=ATOL)
    assert solver.newton_tol == max(10 * np.finfo(float).eps / RTOL, min(0.03, RTOL ** 0.5))
    # and the run is scipy's BDF to the bit
    ref = solve_ivp(robertson, (0.0, T_END), Y0, method="BDF", rtol=RTOL, atol=ATOL)
    mine = _bdf_run(None)
    assert np.array_equal(mine.y, ref.y[:, -1]) and mine.nfev == ref.nfev


def test_a_looser_newton_test_reaches_the_step_and_keeps_the_tolerance():
    exact = solve_ivp(robertson, (0.0, T_END), Y0, method="Radau", rtol=1e-11, atol=1e-14).y[:, -1]
    default, loose = _bdf_run(None), _bdf_run(0.1)
    assert loose.newton_tol == 0.1
    # the tolerance reaches the Newton iteration: the runs differ (here with more evaluations, 205 against 183:
    # a looser Newton solve is no gain everywhere; the rover runs take fewer, docs/rovers.md)
    assert not np.array_equal(loose.y, default.y) and loose.nfev != default.nfev
    for solver in (default, loose):
        # global error within a few times the tolerance the steps are held to
        assert np.all(np.abs(solver.y - exact) <= 20 * (ATOL + RTOL * np.abs(exact)))


@pytest.mark.parametrize("value", [0.0, 1.0, -0.1, math.nan, math.inf, "0.1"])
def test_bad_newton_tolerances_are_refused(value):
    with pytest.raises(ValueError, match=r"newton_tol must be a number in \(0, 1\)"):
        simulate(ex.pendulum_system(), (0.0, 1.0), [0.1], [0.0], method="BDF", newton_tol=value)


@pytest.mark.parametrize("value", [1e-12, 0.999])
def test_newton_tolerances_just_inside_the_range_are_taken(value):
    r = simulate(ex.pendulum_system(), (0.0, 0.5), [0.1], [0.0], method="BDF", rtol=1e-6, atol=1e-9, newton_tol=value)
    assert r.status == 0 and abs(r.y[0, -1] - simulate(ex.pendulum_system(), (0.0, 0.5), [0.1], [0.0]).y[0, -1]) < 1e-4


def test_other_methods_ignore_it():
    a = simulate(ex.pendulum_system(), (0.0, 0.5), [0.1], [0.0], method="LSODA", newton_tol=0.1)
    b = simulate(ex.pendulum_system(), (0.0, 0.5), [0.1], [0.0], method="LSODA")
    assert np.array_equal(a.y, b.y)


def test_simulate_hands_it_to_bdf():
    """A stiff pendulum (a fast first-order lag in its hinge torque) through simulate: the option changes the run."""
    def loads(t, state):
        tau = float(state.z[0])
        return Loads(joint_torque={"hinge": tau}, extra_rate=np.array([(-20.0 * state.q[0] - tau) / 1e-3]))

    runs = [simulate(ex.pendulum_system(), (0.0, 2.0), [0.3], [0.0], loads=loads, z0=[0.0], extra_names=("tau",),
                     method="BDF", rtol=1e-4, atol=1e-7, newton_tol=tol) for tol in (None, 0.1)]
    assert all(r.status == 0 for r in runs) and runs[0].nfev != runs[1].nfev
    assert abs(runs[0].y[0, -1] - runs[1].y[0, -1]) < 1e-3
