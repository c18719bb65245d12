"""The speeds' absolute tolerance of a rover run (``Integration.rate_time``): atol / rate_time for u, atol for q, z."""
import numpy as np
import pytest
from dataclasses import replace

import rovers.simulation
from rovers.config import ScenarioConfig
from rovers.rover_models import load_rover
from rovers.scenario import Integration
from rovers.scenario_setup import scenario_for


def test_state_atol_divides_the_speeds_only():
    tolerance = Integration(rate_time=0.02).state_atol(1e-5, 3, 2, 4)
    assert tolerance[:3].tolist() == [1e-5] * 3 and tolerance[5:].tolist() == [1e-5] * 4
    assert tolerance[3:5] == pytest.approx([5e-4, 5e-4], rel=1e-15)
    # the default holds every state to atol (the runs before this option, bit for bit)
    assert Integration().state_atol(1e-5, 3, 2, 4).tolist() == [1e-5] * 9


@pytest.mark.parametrize("bad", [0.0, -0.01, float("nan"), float("inf")])
def test_a_bad_rate_time_is_refused(bad):
    with pytest.raises(ValueError, match="rate_time must be a finite time > 0 s"):
        Integration(rate_time=bad)


def test_the_run_hands_each_integrator_the_per_state_tolerance(monkeypatch):
    """Every chunk's solver gets atol / rate_time on u and atol on q and z: the fallback (LSODA, here in a
    landing phase of 0.1 s) with its own atol, the method (BDF) with the scenario's."""
    cfg = ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71, duration=0.2, rheology=True)
    model = load_rover("mer", (0.0, 0.0, -3.71))
    spec = scenario_for(cfg, model)
    spec = replace(spec, integration=replace(spec.integration, rate_time=0.05, chunk=0.1,
                                                               landing=0.1))
    prepared = rovers.simulation.prepare(spec, model)
    seen, real = [], rovers.simulation.simulate

    def spy(system, span, *args, atol, extra_names, method, **kwargs):
        seen.append((method, np.asarray(atol), system.n_q, system.n_u, len(extra_names)))
        return real(system, span, *args, atol=atol, extra_names=extra_names, method=method, **kwargs)

    monkeypatch.setattr(rovers.simulation, "simulate", spy)
    assert rovers.simulation.run(prepared).status == "completed"
    assert [method for method, *_ in seen] == ["LSODA", "BDF"]
    for method, atol, n_q, n_u, n_z in seen:
        base = spec.integration.atol if method == spec.integration.method else spec.integration.fallback[0][2]
        assert atol.shape == (n_q + n_u + n_z,)
        assert np.all(atol[:n_q] == base) and np.all(atol[n_q + n_u:] == base)
        assert np.allclose(atol[n_q:n_q + n_u], base / 0.05, rtol=1e-15)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.1, float("nan")])
def test_a_bad_newton_tolerance_is_refused(bad):
    with pytest.raises(ValueError, match=r"newton_tol must be in \(0, 1\)"):
        Integration(newton_tol=bad)


def test_the_run_hands_bdf_the_newton_tolerance(monkeypatch):
    """Every chunk's solver gets Integration.newton_tol (0.1 by default; None: scipy's own), and it changes the run."""
    cfg = ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71, duration=2.0, rheology=True)
    model = load_rover("mer", (0.0, 0.0, -3.71))
    assert Integration().newton_tol == 0.1 and Integration(newton_tol=None).newton_tol is None
    seen, real = [], rovers.simulation.simulate

    def spy(*args, newton_tol, **kwargs):
        seen.append(newton_tol)
        return real(*args, newton_tol=newton_tol, **kwargs)

    monkeypatch.setattr(rovers.simulation, "simulate", spy)
    runs = {}
    for tol in (0.1, None):
        spec = scenario_for(cfg, model)
        spec = replace(spec, integration=replace(spec.integration, newton_tol=tol))
        runs[tol] = rovers.simulation.run(rovers.simulation.prepare(spec, model))
        assert set(seen) == {tol}
        seen.clear()
    assert runs[0.1].nfev != runs[None].nfev
    # the same motion to the solver's tolerance (rtol 1e-3): chassis travel within 1e-4 m
    assert abs(runs[0.1].y[0, -1] - runs[None].y[0, -1]) < 1e-4
