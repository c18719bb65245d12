"""Tests of terra.tydex: TYDEX 1.3 round trip, channel conversion, constants, malformed files."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import terra
from terra.rheology import RheologicalSoil
from terra.tydex import (TydexChannel, TydexEntry, TydexError, TydexFile, format_tydex, parse_tydex, read_tydex,
                         write_tydex)
from terra.tydex_constants import (measurement_file, rheology_from_constants, soil_constants, soil_from_constants,
                                   wheel_from_constants)

NAMES = ["LONGSLIP", "FZW", "FXW", "SINKAGE", "DBPULL", "WHTORQUE", "SLIPANGL", "TRAJVELW"]
UNITS = ["-", "%", "N", "kN", "m", "mm", "deg", "N m"]
channel = st.builds(TydexChannel, st.sampled_from(NAMES), st.text("abcdef xyz-", max_size=29).map(str.strip),
                    st.sampled_from(UNITS), st.sampled_from([1.0, 0.001, 0.01, 2.5, 1000.0, -1.0]),
                    st.sampled_from([0.0, 5.0, -0.25]), st.sampled_from([0.0, 2.0, 1e-3]))
value = st.one_of(st.floats(-1e6, 1e6, allow_nan=False), st.just(math.nan))


@settings(max_examples=40)
@given(st.lists(channel, min_size=1, max_size=5, unique_by=lambda c: c.name), st.integers(0, 6), st.data())
def test_round_trip(channels, n_rows, data):
    rows = [[data.draw(value) for _ in channels] for _ in range(n_rows)]
    t = TydexFile(header=(TydexEntry("RELEASE", "Release of TYDEX-Format", "", "1.3"),),
                  comments=("a comment line", "  indented"),
                  constants=(TydexEntry("WHEELRAD", "wheel radius", "m", "0.13"),), channels=tuple(channels),
                  data=np.array(rows, dtype=float).reshape(n_rows, len(channels)))
    back = parse_tydex(format_tydex(t))
    assert back.header == t.header and back.constants == t.constants and back.channels == t.channels
    assert back.comments == t.comments
    assert back.data.shape == t.data.shape
    np.testing.assert_array_equal(np.isnan(back.data), np.isnan(t.data))
    np.testing.assert_allclose(back.data, t.data, rtol=1e-12, atol=1e-9)


def test_channel_conversion_formula():
    # x_phys = a (x_raw - o_m) + o_p  with a = 0.001, o_m = 5, o_p = 2: raw 105 -> 2.1
    text = """**HEADER
RELEASE   Release of TYDEX-Format                 1.3
**MEASURCHANNELS
FZW       normal force                  kN        0.001     5         2
SLIPANGL  slip angle                    deg       1
**MEASURDATA
105 NOTAVAIL
**END
"""
    t = parse_tydex(text)
    assert math.isclose(t.channel("FZW")[0], 2.1, rel_tol=1e-12)
    assert math.isclose(t.channel_si("FZW")[0], 2100.0, rel_tol=1e-12)
    assert math.isnan(t.channel_si("SLIPANGL")[0])


def test_whitespace_separated_fields_are_accepted():
    text = "**HEADER\nRELEASE 1.3\n**CONSTANTS\nWHEELRAD wheel radius m 0.13\n**MEASURCHANNELS\n" \
           "LONGSLIP longitudinal slip % 1\nFZW normal force N 1 0 0\n**MEASURDATA\n10 60\n**END\n"
    t = parse_tydex(text)
    assert t.constant("WHEELRAD") == TydexEntry("WHEELRAD", "wheel radius", "m", "0.13")
    assert t.channels[0] == TydexChannel("LONGSLIP", "longitudinal slip", "%", 1.0)
    assert t.channel_si("LONGSLIP").tolist() == [0.1]


def test_wheel_soil_and_rheology_constants_round_trip(tmp_path):
    soil, wheel = terra.soils.get("lete_sand"), terra.Wheel(0.13, 0.16, grouser_count=12, grouser_height=0.005)
    rh = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.1e6, mu_p=-800.0)
    t = measurement_file({"LONGSLIP": ("-", [0.1, 0.2]), "FZW": ("N", [60.0, 61.0]), "SINKAGE": ("m", [0.01, 0.02])},
                         wheel, soil, rh, comments=("testbed run 3",))
    path = tmp_path / "run.tdx"
    write_tydex(path, t)
    back = read_tydex(path)
    assert wheel_from_constants(back) == wheel
    s = soil_from_constants(back)
    assert all(math.isclose(getattr(s, k), getattr(soil, k), rel_tol=1e-12) for k in ("k_c", "k_phi", "n", "c",
                                                                                        "phi", "K", "a_0", "a_1"))
    assert rheology_from_constants(back) == rh
    assert back.constant("FRICANGL").unit == "deg"
    assert "testbed run 3" in back.comments and any("SINKAGE" in c for c in back.comments)
    # fixed columns on disk: the value of every entry line starts in column 51
    for line in path.read_text().splitlines():
        if line.startswith("KPHI"):
            assert line[50:].strip() == repr(soil.k_phi) and line[49] == " "


@pytest.mark.parametrize("text, line, what", [
    ("**HEADER\n**MEASURCHANNELS\nFZW normal force N 1\n**MEASURDATA\n60\n6O\n**END\n", 6, "not a number"),
    ("**HEADER\n**MEASURCHANNELS\nFZW normal force N 1\n**MEASURDATA\n60 1\n**END\n", 5, "has 2 values"),
    ("**HEADER\n**BOGUS\n**END\n", 2, "unknown section"),
    ("RELEASE 1.3\n**HEADER\n**END\n", 1, "before the first section"),
    ("**HEADER\nRELEASE 1.3\n", 2, "missing '\\*\\*END'"),
    ("**HEADER\n**MEASURCHANNELS\nFZW normal force N abc\n**END\n", 3, "conversion factor"),
    ("**HEADER\n**END\nmore\n", 3, "after \\*\\*END"),
])
def test_malformed_file_error_names_the_line(text, line, what):
    with pytest.raises(TydexError, match=rf"^bad\.tdx:{line}: .*{what}"):
        parse_tydex(text, "bad.tdx")


def test_writer_refuses_what_does_not_fit_the_columns():
    t = TydexFile(header=(TydexEntry("RELEASE", "x" * 31, "", "1.3"),))
    with pytest.raises(ValueError, match="description"):
        format_tydex(t)
    with pytest.raises(ValueError, match="factor"):
        TydexChannel("FZW", "", "N", 0.0)


@pytest.mark.parametrize("angle, ok", [(89.9, True), (90.0, False), (-0.1, False), (95.0, False)])
def test_friction_angle_is_checked_in_the_files_degrees(angle, ok):
    # FRICANGL is stored in degrees: an angle outside [0, 90) deg is named in degrees, before the conversion
    soil = terra.soils.get("lete_sand")
    entries = [e if e.key != "FRICANGL" else TydexEntry(e.key, e.description, e.unit, f"{angle!r}")
               for e in soil_constants(soil)]
    tdx = parse_tydex(format_tydex(TydexFile(constants=entries)))
    if ok:
        assert math.isclose(soil_from_constants(tdx).phi, math.radians(angle), rel_tol=1e-12)
    else:
        with pytest.raises(ValueError, match=r"FRICANGL \(internal friction angle phi\) = .* deg must lie in "
                                             r"\[0, 90\) deg"):
            soil_from_constants(tdx)
