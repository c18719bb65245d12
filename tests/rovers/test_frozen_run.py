"""rovers.simulation.run integrates each chunk inside the terrain's frozen_cells() (SixWheelGround.frozen): the
run reads through it, and gives what the same run without the contexts gives, bit for bit."""
import contextlib

import numpy as np

from rovers.config import ScenarioConfig
from rovers.rover_models import load_rover
from rovers.scenario_setup import scenario_for
from rovers.simulation import prepare, run
from rovers.wheel_ground import SixWheelGround
from terra.cell_reading import TouchedCells


def test_a_rover_run_inside_the_contexts_is_the_run_without_them(monkeypatch):
    # MER flat with ruts and grousers; the run reads the terrain through the contexts (counted), and its states,
    # outputs and counters equal those of the same run without them
    def once():
        rover = load_rover("mer", (0.0, 0.0, -3.71))
        config = ScenarioConfig(rover="mer", scenario="flat", soil="dry_sand", gravity=3.71, duration=3.0)
        return run(prepare(scenario_for(config, rover), rover))

    calls = []
    untouched = TouchedCells.untouched
    monkeypatch.setattr(TouchedCells, "untouched", lambda self, *a: calls.append(1) or untouched(self, *a))
    fast = once()
    assert len(calls) > 100
    monkeypatch.setattr(SixWheelGround, "frozen", lambda self: contextlib.nullcontext())
    calls.clear()
    slow = once()
    assert not calls
    assert fast.status == slow.status == "completed"
    assert np.array_equal(fast.t, slow.t) and np.array_equal(fast.y, slow.y)
    assert (fast.nfev, fast.n_rhs) == (slow.nfev, slow.n_rhs)
    for key in slow.outputs:
        assert np.array_equal(fast.outputs[key], slow.outputs[key], equal_nan=True)
