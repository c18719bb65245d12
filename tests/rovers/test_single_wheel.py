"""Tests of the dynamic single-wheel testbed (rovers.scenarios.single_wheel): Figs. 8-11 of the seed paper."""
import argparse
import csv
import json
import math

import numpy as np
import pytest

import terra
import terra.tydex
from rovers.scenarios import single_wheel as sw
from terra.interface import RheologicalContact, SoftSoilContact
from terra.rheology import creep_time_constant
from terra.rheology_curves import quasi_static_pressure
from terra.rheology_fit import fit_to_bekker
from terra.terrain import FlatSurface, Terrain

WHEEL, SOIL = terra.wheels.MER, terra.soils.get("dry_sand")
FLAT = Terrain(FlatSurface(0.0), SOIL)


def run_bed(contact, duration, speed=0.05, torque=2.0, inertia=0.021, ramp=1.0, n=None):
    bed = sw.SingleWheelBed(WHEEL, SOIL, contact, 60.0, torque, duration, speed, ramp, 0.0, inertia)
    t_eval = np.linspace(0.0, duration, n or int(duration * 50) + 1)
    res = sw.simulate(bed, FLAT, t_eval)
    assert res.status == 0, res.message
    return bed, res


def test_steady_model_settles_on_the_standalone_tpm():
    contact = SoftSoilContact(WHEEL, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0)
    bed, res = run_bed(contact, 3.0)
    steady, tpm = sw.steady_block(res.columns, 3.0), sw.tpm_block(bed, None)
    assert math.isclose(steady["sinkage_m"], tpm["sinkage_m"], rel_tol=1e-3)
    assert math.isclose(steady["slip"], tpm["slip"], rel_tol=1e-3)
    assert math.isclose(steady["rolling_resistance_N"], tpm["rolling_resistance_N"], rel_tol=2e-3)


@pytest.mark.slow
def test_rheological_quasi_static_limit_matches_the_tpm_within_two_percent():
    # quasi-static limit: creep time eta/c_f = 1 ms, 2000 times shorter than the load ramp
    z_ref = terra.tpm(WHEEL, SOIL, 60.0, 2.0).sinkage
    fit = fit_to_bekker(SOIL, WHEEL.width, (0.25 * z_ref, 1.5 * z_ref), 2e8, 1e-3)
    contact = RheologicalContact(WHEEL, fit.soil, None, speed_floor=1e-3, exit_angle=0.0)
    bed, res = run_bed(contact, 4.0, ramp=2.0)
    steady = sw.steady_block(res.columns, 4.0)
    tpm = sw.tpm_block(bed, lambda z: quasi_static_pressure(z, fit.soil))
    assert abs(steady["sinkage_m"] / tpm["sinkage_m"] - 1) < 0.02
    assert abs(steady["slip"] / tpm["slip"] - 1) < 0.02


def _load_pressure_slope(rh, z, load):
    """P'(z) of the bottom pressure P(z) that carries the load at sinkage z: F_z(z, P) = W, with the rim carrying
    the quasi-static shape scaled to the bottom pressure (as RheologicalContact does); central differences."""
    from scipy.optimize import brentq

    def P(zz):
        theta_1 = math.acos(1 - zz / WHEEL.radius)
        shape_ref = float(quasi_static_pressure(zz, rh))

        def F_z(p_c):
            law = lambda x: p_c * quasi_static_pressure(x, rh) / shape_ref
            return terra.contact_forces(WHEEL, SOIL, theta_1, 0.0, pressure=law).normal_force - load
        return brentq(F_z, 1.0, 1e6, xtol=1e-10)
    h = 1e-6
    return (P(z + h) - P(z - h)) / (2 * h)


def test_viscous_sinkage_transient_settles_with_the_predicted_time_constant():
    # viscous term on: creep time eta / c_f = 0.2 s; the wheel at rest (spin held by a large inertia)
    fit = fit_to_bekker(SOIL, WHEEL.width, (0.004, 0.03), 5e6, 0.2)
    contact = RheologicalContact(WHEEL, fit.soil, None, speed_floor=1e-3, exit_angle=0.0)
    bed, res = run_bed(contact, 1.6, speed=0.0, torque=0.0, inertia=1e3, ramp=0.3, n=161)
    t, z, p = res.t, res.columns["sinkage_m"], res.columns["p_dyn_Pa"]
    tail = t >= 0.6
    yielding = p[-1] - p[np.argmax(tail)] > 1e-6 * abs(p[-1])
    # fit z = z_inf - A exp(-t / tau) on the tail: tau from the decay of the sinkage increments
    dz = np.diff(z[tail])
    slope = np.polyfit(t[tail][1:], np.log(np.abs(dz)), 1)[0]
    tau_fit = -1.0 / slope
    tau_model = creep_time_constant(fit.soil, _load_pressure_slope(fit.soil, z[-1], 60.0), bool(yielding))
    assert abs(tau_fit / tau_model - 1) < 0.05
    assert 0.15 < tau_fit < 0.25


def test_cli_writes_timeseries_plots_and_summary(tmp_path):
    p = argparse.ArgumentParser()
    sw.add_arguments(p)
    args = p.parse_args(["--soil", "dry_sand", "--load", "60", "--torque", "2", "--duration", "1.5",
                         "--speed", "0.05", "--out", str(tmp_path)])
    assert sw.run(args) == 0
    with open(tmp_path / "timeseries.csv") as fh:
        rows = list(csv.DictReader(fh))
    for column in ("t_s", "normal_force_N", "sinkage_m", "slip", "drawbar_pull_N", "rolling_resistance_N",
                   "grousers_in_contact", "p_dyn_Pa"):
        assert column in rows[0]
    assert math.isclose(float(rows[-1]["t_s"]), 1.5)
    summary = json.loads((tmp_path / "summary.json").read_text())
    for block in ("steady_state", "tpm"):
        assert set(summary[block]) == {"sinkage_m", "slip", "drawbar_pull_N", "rolling_resistance_N"}
    for name in ("fig08_wheel_load.png", "fig09_sinkage.png", "fig10_grousers.png", "fig11_resistance.png"):
        assert (tmp_path / name).stat().st_size > 1000
    back = terra.tydex.read_tydex(tmp_path / "timeseries.tdx")
    np.testing.assert_allclose(back.channel("SINKAGE"), [float(r["sinkage_m"]) for r in rows], rtol=1e-8)


def test_bad_input_is_rejected_before_any_work(tmp_path):
    p = argparse.ArgumentParser()
    sw.add_arguments(p)
    args = p.parse_args(["--load", "-5", "--out", str(tmp_path / "x")])
    with pytest.raises(ValueError, match="load"):
        sw.run(args)
    assert not (tmp_path / "x").exists()


def test_a_wheel_the_soil_cannot_carry_stops_with_a_status_and_keeps_its_history():
    contact = SoftSoilContact(WHEEL, None, damping=300.0, speed_floor=1e-3, exit_angle=0.0)
    bed = sw.SingleWheelBed(WHEEL, SOIL, contact, 4000.0, 2.0, 2.0, 0.05, 0.5, 0.0, 0.021)
    res = sw.simulate(bed, FLAT, np.linspace(0.0, 2.0, 101))
    assert res.status == 1 and "axle" in res.message
    assert 0.1 < res.t[-1] < 2.0 and len(res.t) == len(res.columns["sinkage_m"])
    assert res.columns["sinkage_m"][-1] > 0.5 * WHEEL.radius


def test_cli_passes_in_the_same_rut_sink_less(tmp_path):
    p = argparse.ArgumentParser()
    sw.add_arguments(p)
    args = p.parse_args(["--duration", "2.5", "--ramp-time", "1.0", "--speed", "0.05", "--passes", "2",
                         "--out", str(tmp_path)])
    assert sw.run(args) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    first, second = summary["passes"]
    assert first["rut_depth_m"] == 0.0 and second["rut_depth_m"] > 0.5 * first["sinkage_m"]
    assert second["sinkage_m"] < first["sinkage_m"]
    assert second["rolling_resistance_N"] < first["rolling_resistance_N"]
    with open(tmp_path / "timeseries.csv") as fh:
        passes = {row["pass_index"] for row in csv.DictReader(fh)}
    assert passes == {"1", "2"}


def test_passes_need_a_prescribed_speed(tmp_path):
    p = argparse.ArgumentParser()
    sw.add_arguments(p)
    with pytest.raises(ValueError, match="--speed"):
        sw.run(p.parse_args(["--passes", "2", "--speed", "free", "--out", str(tmp_path)]))


def test_free_carriage_pulling_the_tpm_drawbar_load_settles_on_the_tpm(tmp_path):
    # a free carriage has a steady state only when a drawbar load balances the drawbar pull; the CLI's default
    # wheel is MER's from its description (with its grousers)
    from rovers.rover_file import load_description

    dp = terra.tpm(load_description("mer").wheel, SOIL, 60.0, 2.0).drawbar_pull
    p = argparse.ArgumentParser()
    sw.add_arguments(p)
    args = p.parse_args(["--speed", "free", "--drawbar-load", repr(dp), "--duration", "4", "--out", str(tmp_path)])
    assert sw.run(args) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert abs(summary["relative_difference"]["slip"]) < 1e-3
    assert abs(summary["relative_difference"]["sinkage_m"]) < 1e-3
    with pytest.raises(ValueError, match="free carriage"):
        sw.run(p.parse_args(["--speed", "0.05", "--drawbar-load", "2", "--out", str(tmp_path / "y")]))
