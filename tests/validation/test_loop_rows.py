"""Rows the loop cannot model are counted and explained, never dropped silently (issue 15 section 4); degenerate
data and a fractional fold count are refused before any fit (section 5)."""
import dataclasses
import json

import numpy as np
import pytest

from validation.crossval import kfold_indices
from validation.diagnosis import StructureTest, diagnose
from validation.loop import _no_effect_note, run_loop
from validation.loop_report import json_ready
from validation.synthetic import synthetic_data

#: a load far above what dry sand carries under the MER wheel before it sinks to its axle (about 2 kN)
HEAVY = 2.0e4


def _with_heavy_rows(rows, n_points=12):
    data = synthetic_data(n_points=n_points, seed=5)
    load = data.columns["normal_load"].copy()
    load[list(rows)] = HEAVY
    return dataclasses.replace(data, columns=dict(data.columns, normal_load=load))


def test_rows_the_soil_cannot_carry_are_counted_and_the_data_never_follows_the_baseline():
    # k_eq stays the declared soil's (only phi fitted): the heavy rows stay beyond what it carries
    result = run_loop(_with_heavy_rows([2, 7]), folds=2, fitted=("phi",), max_effects=0, workers=1, n_starts=1)
    assert result.rows_not_modelled["baseline_fit"] == [2, 7]
    assert result.rows_not_modelled["baseline_held_out"] == [2, 7]
    counted = [n for n in result.notes if n.startswith("2 of 12 rows not modelled")]
    assert len(counted) == 4 and all("rows 2, 7" in n and "cannot carry" in n for n in counted)
    assert not any("follows the baseline" in n for n in result.notes)
    assert any("does not describe all the data" in n for n in result.notes)
    assert np.isfinite(result.baseline.rmse["sinkage"]) and result.baseline.n_failed == 2 * 3
    json.dumps(json_ready(result.to_json()), allow_nan=False)


def test_when_no_row_can_be_modelled_the_rmse_is_null_and_said_why():
    result = run_loop(_with_heavy_rows(range(12)), folds=2, fitted=("phi",), max_effects=0, workers=1, n_starts=1)
    doc = json_ready(result.to_json())
    assert doc["baseline"]["rmse"] == {"drawbar_pull": None, "torque": None, "sinkage": None}
    assert any(n.startswith("12 of 12 rows not modelled") for n in result.notes)
    assert not any("follows the baseline" in n for n in result.notes)


def test_baseline_data_that_the_model_carries_follows_the_baseline():
    result = run_loop(synthetic_data(n_points=10, seed=5), folds=2, fitted=("phi",), max_effects=0, workers=1,
                      n_starts=1)
    assert result.rows_not_modelled["baseline_fit"] == [] and result.baseline.n_failed == 0


def test_identical_rows_are_refused_before_any_fit():
    data = synthetic_data(n_points=20, seed=0)
    same = dataclasses.replace(data, columns={k: np.full(20, v[0]) for k, v in data.columns.items()})
    with pytest.raises(ValueError, match=r"the 20 rows hold only 1 distinct test condition.* needs at least 7"):
        run_loop(same, folds=5)


def test_constant_residuals_give_finite_statistics_and_no_structure():
    tests = diagnose({"sinkage": np.full(20, 1e-3)}, {"slip": np.linspace(0, 1, 20)})
    assert all(np.isfinite(t.statistic) and np.isfinite(t.p_value) for t in tests)
    assert not any(t.structured for t in tests)
    assert tests[0].test.startswith("not evaluable")


@pytest.mark.parametrize("folds", [2.5, "3", True, 1, 13])
def test_a_fold_count_that_is_not_a_whole_number_in_range_is_refused(folds):
    with pytest.raises(ValueError, match="folds"):
        run_loop(synthetic_data(n_points=12), folds=folds, fitted=("phi",), max_effects=0, workers=1)
    with pytest.raises(ValueError, match="folds"):
        kfold_indices(12, folds)


def test_no_effect_note_says_what_the_run_did():
    # max_effects = 0: the structure is found but no candidate is judged, so none "failed the rule"
    result = run_loop(synthetic_data("offset_drawbar_pull", n_points=16, seed=0), folds=2, fitted=("phi",),
                      max_effects=0, workers=1, n_starts=1)
    assert result.steps == [] and result.unexplained
    note = result.notes[-1]
    assert "no candidate was tried" in note and "passed" not in note and "drawbar_pull ~ constant" in note
    # baseline data: no structure, and the size of the residuals is not claimed to be the noise
    plain = run_loop(synthetic_data(None, n_points=16, seed=0), folds=2, fitted=("phi",), max_effects=1, workers=1,
                     n_starts=1)
    assert plain.effects_added == () and not plain.unexplained
    assert "show no structure" in plain.notes[-1] and "not judged" in plain.notes[-1]
    assert not any("follows the baseline" in n for n in plain.notes)


def test_no_effect_note_branches():
    rows = {"baseline_fit": [], "baseline_held_out": []}
    left = [{"channel": "torque", "covariate": "slip"}]
    assert _no_effect_note(left, rows, True, 2, [], 0.01).startswith("no effect added: no candidate passed")
    assert "matches no candidate effect" in _no_effect_note(left, rows, False, 2, [], 0.01)
    assert "max_effects = 0" in _no_effect_note(left, rows, False, 0, [], 0.01)
    tests = [StructureTest("torque", c, "F", 1.0, 0.5, 0.5, False) for c in ("constant", "slip", "slip*run_index")]
    note = _no_effect_note([], rows, False, 2, tests, 0.05)
    assert "trends in slip" in note and "interactions slip*run_index" in note and "p >= 0.05" in note
    assert "could not be modelled" in _no_effect_note(left, dict(rows, baseline_fit=[3]), True, 2, [], 0.01)
