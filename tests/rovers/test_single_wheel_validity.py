"""The single-wheel testbed says when its TPM comparison is not valid, refuses an ill-posed soil element, keeps a
wall-time budget, and runs MER's wheel with the grousers of its description (the paper's Fig. 10)."""
import argparse
import csv
import json
import math
import time

import pytest

import terra
from rovers.scenarios import single_wheel as sw


def _run(tmp_path, *argv):
    parser = argparse.ArgumentParser()
    sw.add_arguments(parser)
    code = sw.run(parser.parse_args(list(argv) + ["--out", str(tmp_path), "--quiet"]))
    return code, json.loads((tmp_path / "summary.json").read_text())


@pytest.mark.parametrize("argv, reason", [
    (["--duration", "1"], "ends within the load ramp (2 s)"),
    (["--drop-height", "1e6", "--duration", "3.5"], "the wheel never touched the soil"),
    (["--speed", "free", "--drawbar-load", "1e6", "--duration", "3.5"], "the carriage runs away"),
])
def test_an_invalid_comparison_with_the_tpm_is_said_so(tmp_path, argv, reason):
    """issue 15: each of these "reported success"; the steady block is still written, the comparison is not."""
    code, s = _run(tmp_path, *argv)
    assert code == 0 and s["tpm_comparison"]["valid"] is False
    assert any(reason in r for r in s["tpm_comparison"]["reasons"]), s["tpm_comparison"]
    assert s["relative_difference"] == {"sinkage_m": None, "slip": None}


def test_a_long_enough_run_on_the_soil_is_a_valid_comparison(tmp_path):
    code, s = _run(tmp_path, "--duration", "3.2", "--ramp-time", "1.0")
    assert code == 0 and s["tpm_comparison"] == {"valid": True, "reasons": []}
    assert abs(s["relative_difference"]["sinkage_m"]) < 0.02


def test_a_relaxation_time_the_integrator_cannot_follow_is_refused_before_any_work(tmp_path):
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"--relaxation-time = 1e-09 s is below 1e-05 s"):
        _run(tmp_path / "x", "--model", "rheological", "--relaxation-time", "1e-9")
    assert time.perf_counter() - start < 5.0 and not (tmp_path / "x").exists()


def test_the_wall_time_budget_stops_the_run_and_keeps_what_it_computed(tmp_path):
    code, s = _run(tmp_path, "--max-wall-time", "0.3", "--duration", "30")
    assert code == 1 and s["status"] == -1 and "wall-time budget of 0.3 s exceeded" in s["message"]
    assert s["tpm_comparison"]["valid"] is False


def test_a_run_that_kept_no_samples_says_so_and_not_that_the_wheel_never_touched(tmp_path):
    """A budget spent inside the first 0.5 s segment keeps nothing: whether the wheel touched the soil is unknown."""
    code, s = _run(tmp_path, "--max-wall-time", "1e-6", "--duration", "30")
    reasons = s["tpm_comparison"]["reasons"]
    assert code == 1 and "the run kept no samples" in reasons
    assert not any("never touched" in r for r in reasons), reasons


def test_mers_wheel_has_its_grousers_in_contact(tmp_path):
    """Fig. 10 of the paper: grousers in contact N_g (theta_1 + theta_2) / (2 pi), theta_1 = acos(1 - z / r),
    with the 31 grousers of MER's description (Zhou et al. 2014) and theta_2 = 0."""
    code, s = _run(tmp_path, "--duration", "3")
    assert code == 0
    with open(tmp_path / "timeseries.csv") as fh:
        rows = list(csv.DictReader(fh))
    for row in rows[::50]:
        z = float(row["sinkage_m"])
        expected = 31 * math.acos(1.0 - z / 0.13) / (2 * math.pi) if z > 0 else 0.0
        assert float(row["grousers_in_contact"]) == pytest.approx(expected, rel=1e-6, abs=1e-9)
    assert float(rows[-1]["grousers_in_contact"]) > 2.0


@pytest.mark.parametrize("wheel, grousers", [("pavlov_smooth", 0), ("scarecrow", 24)])
def test_the_wheel_comes_from_terra_or_from_a_rover_description(wheel, grousers, tmp_path):
    parser = argparse.ArgumentParser()
    sw.add_arguments(parser)
    bed, _, _ = sw.build(parser.parse_args(["--wheel", wheel, "--out", str(tmp_path)]))
    assert bed.wheel.grouser_count == grousers


def test_a_tydex_wheel_and_a_tydex_soil(tmp_path):
    from terra import tydex, tydex_constants

    w = terra.Wheel(radius=0.1, width=0.08, grouser_count=12, grouser_height=0.005)
    soil = terra.soils.get("lunar_nominal")
    tydex.write_tydex(tmp_path / "wheel.tdx", tydex.TydexFile(constants=tydex_constants.wheel_constants(w)))
    tydex.write_tydex(tmp_path / "soil.tdx", tydex.TydexFile(constants=tydex_constants.soil_constants(soil)))
    parser = argparse.ArgumentParser()
    sw.add_arguments(parser)
    bed, _, _ = sw.build(parser.parse_args(["--wheel", str(tmp_path / "wheel.tdx"), "--soil",
                                            str(tmp_path / "soil.tdx"), "--out", str(tmp_path / "o")]))
    assert bed.wheel == w and bed.soil.k_phi == soil.k_phi and math.isclose(bed.soil.phi, soil.phi, rel_tol=1e-12)
    with pytest.raises(ValueError, match="need WHEELRAD and WHEELWID"):
        sw.build(parser.parse_args(["--wheel", str(tmp_path / "soil.tdx"), "--out", str(tmp_path / "o")]))
