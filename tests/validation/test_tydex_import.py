"""TYDEX measurements into the same tidy structure as the testbed CSV (through terra.tydex)."""
import dataclasses

import numpy as np
import pytest
import terra

tydex = pytest.importorskip("terra.tydex")
tydex_constants = pytest.importorskip("terra.tydex_constants")

from validation.measured import read_measured  # noqa: E402
from validation.synthetic import synthetic_data  # noqa: E402


def _write(tmp_path, columns, name="m.tdx"):
    t = tydex_constants.measurement_file(columns, terra.wheels.MER, terra.soils.get("dry_sand"))
    # descriptions cut to the 29 characters the fixed-column writer accepts (PASSINDX's is longer in terra.tydex)
    t = dataclasses.replace(t, channels=tuple(dataclasses.replace(ch, description=ch.description[:29])
                                              for ch in t.channels))
    path = str(tmp_path / name)
    tydex.write_tydex(path, t)
    return path


def test_tydex_and_csv_give_the_same_data(tmp_path):
    d = synthetic_data("multipass", n_points=10, seed=7)
    c = d.columns
    path = _write(tmp_path, {"LONGSLIP": ("%", 100 * c["slip"]), "FZW": ("kN", c["normal_load"] / 1e3),
                             "DBPULL": ("N", c["drawbar_pull"]), "WHTORQUE": ("N m", c["torque"]),
                             "SINKAGE": ("mm", 1e3 * c["sinkage"]), "RUNINDEX": ("-", c["run_index"]),
                             "PASSINDX": ("-", c["pass_index"])})
    e = read_measured(path)
    for k in ("slip", "normal_load", "drawbar_pull", "torque", "sinkage", "run_index", "pass_index"):
        np.testing.assert_allclose(e.columns[k], c[k], rtol=1e-6, atol=1e-9)
    assert e.metadata["wheel_radius_m"] == terra.wheels.MER.radius
    assert e.metadata["soil_parameters"] == terra.soils.get("dry_sand")
    assert set(e.channels) == {"drawbar_pull", "torque", "sinkage"}


def test_tydex_negative_load_names_file_line_and_channel(tmp_path):
    path = _write(tmp_path, {"LONGSLIP": ("-", [0.1, 0.2]), "FZW": ("N", [60.0, -5.0]), "SINKAGE": ("m", [0.01, 0.02])},
                  "neg.tdx")
    lines = open(path, encoding="latin-1").read().splitlines()
    expected = next(i for i, line in enumerate(lines, start=1) if line.split()[:2] == ["0.2", "-5.0"]
                    or (len(line.split()) == 3 and line.split()[1].startswith("-5")))
    with pytest.raises(ValueError) as exc:
        read_measured(path)
    assert "neg.tdx" in str(exc.value) and f"line {expected}" in str(exc.value) and "FZW" in str(exc.value)


def test_tydex_without_slip_channel_is_rejected(tmp_path):
    path = _write(tmp_path, {"FZW": ("N", [60.0]), "SINKAGE": ("m", [0.01])}, "noslip.tdx")
    with pytest.raises(ValueError, match="noslip.tdx: required channel for slip missing"):
        read_measured(path)
