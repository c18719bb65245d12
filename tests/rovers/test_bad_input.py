"""Bad input gets a clear error before any work: unknown rover, soil or scenario, negative duration, slope >= 90 deg."""
import math

import pytest

from rovers.cli import main
from rovers.config import ScenarioConfig, parse_gravity


@pytest.mark.parametrize("argv, message", [
    (["simulate", "flat", "--rover", "curiosity"], "unknown rover 'curiosity'"),
    (["simulate", "flat", "--soil", "cheese"], "unknown soil 'cheese'"),
    (["simulate", "flat", "--duration", "-1"], "duration"),
    (["simulate", "slope", "--slope", "95"], "slope must lie in [0, 90) deg, got 95.0"),
    (["simulate", "driveaway", "--slope", "90"], "slope must lie in [0, 90) deg"),
    (["simulate", "flat", "--gravity", "jupiterish"], "gravity must be 'mars', 'earth' or a number"),
    (["simulate", "tilt", "--direction", "diagonal"], "tilt direction"),
    (["sweep", "slope", "--angles", "0:100:10"], "[0, 90) deg"),
    (["sweep", "slope", "--rover", "rcl-c"], "unknown rover"),
])
def test_cli_refuses_bad_input_with_exit_code_2(argv, message, tmp_path, capsys):
    code = main(argv + ["--out", str(tmp_path / "out")])
    assert code == 2
    err = capsys.readouterr().err
    assert message in err
    assert not (tmp_path / "out").exists()  # refused before any work


def test_unknown_scenario_is_refused(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "moonwalk", "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "invalid choice: 'moonwalk'" in capsys.readouterr().err


def test_config_validation_names_quantity_and_value():
    base = dict(rover="mer", scenario="slope", soil="dry_sand", gravity=3.71, duration=1.0)
    with pytest.raises(ValueError, match=r"slope must lie in \[0, 90\) deg, got 100"):
        ScenarioConfig(**base | {"slope": math.radians(100)})
    with pytest.raises(ValueError, match="unknown scenario 'swim'"):
        ScenarioConfig(**base | {"scenario": "swim"})
    with pytest.raises(ValueError, match=r"speed \[m/s\] must lie in \[0.0, 0.5\], got -0.1"):
        ScenarioConfig(**base | {"speed": -0.1})
    assert parse_gravity("EARTH") == 9.81
    with pytest.raises(ValueError, match="gravity"):
        parse_gravity("-3")


@pytest.mark.parametrize("depths", [[0.01] * 5, [0.01] * 5 + [-0.001], [0.01] * 5 + [0.2], [0.01] * 5 + [float("nan")]])
def test_pressed_in_state_refuses_bad_wheel_depths(depths):
    from rovers.rover_models import load_rover

    with pytest.raises(ValueError, match=r"wheel depths must be 6 values in \[0, 0.13\) m"):
        load_rover("mer", (0.0, 0.0, -3.71)).pressed_in_state(depths)
