"""TYDEX (``.tdx``) measurements into :class:`validation.measured.MeasuredData`.

The file is parsed by :mod:`terra.tydex` (issue 3); this module only maps its channels onto the testbed names
(SI, see :data:`CHANNEL_MAP`). Unknown channels are kept under their TYDEX name (lower case) when their unit is
known; metadata comes from the HEADER and CONSTANTS sections (wheel radius from ``OVALLDIA``/2 [mm] or the
project's own ``WHEELRAD`` [m], width from ``NOMWIDTH`` [mm] or ``WHEELWID`` [m]; a missing one stays unknown).

Symbols
-------
========  ===================  ==========================================  ======
TYDEX     SI name              meaning                                     unit
========  ===================  ==========================================  ======
LONGSLIP  ``slip``             longitudinal slip (percent -> fraction)     -
FZW/FZH   ``normal_load``      normal load                                 N
DBPULL    ``drawbar_pull``     drawbar pull (project channel)              N
FXH/FXW   ``drawbar_pull``     longitudinal force, if no DBPULL            N
WHTORQUE  ``torque``           wheel torque (project channel)              N m
SINKAGE   ``sinkage``          sinkage (project channel)                   m
SLIPANGL  ``slip_angle``       slip angle (deg -> rad)                     rad
FYH/FYW   ``lateral_force``    lateral force                               N
TRAJVELW  ``velocity``         travel velocity                             m/s
========  ===================  ==========================================  ======
"""
from __future__ import annotations

from terra.tydex_constants import soil_from_constants

#: TYDEX channel -> SI name, in order of preference (first present wins)
CHANNEL_MAP = {
    "slip": ("LONGSLIP",), "normal_load": ("FZW", "FZH"), "drawbar_pull": ("DBPULL", "FXH", "FXW"),
    "torque": ("WHTORQUE", "MYW", "MYH"), "sinkage": ("SINKAGE",), "slip_angle": ("SLIPANGL",),
    "lateral_force": ("FYH", "FYW"), "velocity": ("TRAJVELW",), "run_index": ("RUNINDEX",),
    "pass_index": ("PASSINDX",),
}


def read_tydex_measured(path):
    """Read a TYDEX file with :mod:`terra.tydex` and map it onto :class:`MeasuredData` (SI).

    Raises
    ------
    ValueError
        Naming the file (and line): terra.tydex missing in this version, a malformed file (terra's
        ``TydexError``), no slip or normal-load channel, no measured output channel, a negative load or a slip
        outside [-1, 1] (with the MEASURDATA line), a channel unit without an SI conversion.

    Examples
    --------
    >>> import os, tempfile, terra
    >>> from terra import tydex, tydex_constants
    >>> t = tydex_constants.measurement_file({"LONGSLIP": ("%", [10.0, 30.0]), "FZW": ("N", [60.0, 60.0]),
    ...                                       "SINKAGE": ("m", [0.01, 0.012])}, terra.wheels.MER, terra.soils.get("dry_sand"))
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = os.path.join(tmp, "t.tdx")
    ...     tydex.write_tydex(path, t)
    ...     d = read_tydex_measured(path)
    >>> d.columns["slip"].tolist(), d.metadata["wheel_radius_m"], d.channels
    ([0.1, 0.3], 0.13, ('sinkage',))
    """
    try:
        from terra import tydex
    except ImportError:
        raise ValueError(f"{path}: reading TYDEX needs terra.tydex (issue 3), which is not available in this "
                         "version; convert the file to a testbed CSV (formats.md section 1)") from None
    return _from_tydex(str(path), tydex)


def _data_lines(path: str) -> list:
    """File line numbers of the MEASURDATA rows (same skipping rule as the parser: '!' comments, blanks)."""
    out, inside = [], False
    with open(path, encoding="latin-1") as fh:
        for no, line in enumerate(fh, start=1):
            if line.startswith("**"):
                inside = line[2:].strip().upper() == "MEASURDATA"
            elif inside and line.strip() and not line.startswith("!"):
                out.append(no)
    return out


def _from_tydex(path: str, tydex):
    import numpy as np

    from validation.measured import OUTPUT_CHANNELS, SI_UNITS, MeasuredData

    tdx = tydex.read_tydex(path)
    names = tdx.channel_names()
    columns, file_columns, notes = {}, {}, {}
    for si_name, candidates in CHANNEL_MAP.items():
        present = [c for c in candidates if c in names]
        if present:
            try:
                columns[si_name] = np.asarray(tdx.channel_si(present[0]), dtype=float)
            except ValueError as exc:
                raise ValueError(f"{path}: channel {present[0]}: {exc}") from None
            file_columns[si_name] = present[0]
            if len(present) > 1:
                notes[f"channel_{si_name}"] = f"{present[0]} used; {', '.join(present[1:])} kept as covariates"
    for req in ("slip", "normal_load"):
        if req not in columns:
            raise ValueError(f"{path}: required channel for {req} missing (one of {CHANNEL_MAP[req]}); "
                             f"channels: {', '.join(names)}")
    if not any(c in columns for c in OUTPUT_CHANNELS):
        raise ValueError(f"{path}: no measured output channel (DBPULL/FXH, WHTORQUE, SINKAGE, FYH); "
                         f"channels: {', '.join(names)}")
    lines = _data_lines(path)
    for si_name, lo, hi, what, allowed in (("normal_load", 0.0, np.inf, "normal load", "[0, inf), finite"),
                                           ("slip", -1.0, 1.0, "slip", "[-1, 1]")):
        # finite and in range, as the testbed CSV requires (an inf load is refused, not dropped later)
        bad = np.flatnonzero(~((columns[si_name] >= lo) & (columns[si_name] <= hi) & np.isfinite(columns[si_name])))
        if bad.size:
            k = int(bad[0])
            line = lines[k] if k < len(lines) else "?"
            raise ValueError(f"{path}, line {line}, channel {file_columns[si_name]}: {what} "
                             f"{float(columns[si_name][k])!r} is outside the allowed range {allowed}")
    used = set(file_columns.values())
    units = {k: SI_UNITS[k] for k in columns}
    for c in tdx.channels:
        if c.name in used:
            continue
        key = c.name.lower()
        try:
            columns[key] = np.asarray(tdx.channel_si(c.name), dtype=float)
            units[key] = tydex.SI_UNITS[c.unit][0]
        except ValueError:
            columns[key] = np.asarray(tdx.channel(c.name), dtype=float)
            units[key] = c.unit
            notes[f"channel_{key}"] = f"unit {c.unit!r} has no SI conversion: values kept in {c.unit}"
        file_columns[key] = c.name
    return MeasuredData(source=path, metadata=_metadata(tdx, tydex), columns=columns, units=units,
                        file_columns=file_columns, notes=dict(notes, **_header_notes(tdx)))


def _metadata(tdx, tydex) -> dict:
    """Wheel geometry (WHEELRAD/WHEELWID [m], else OVALLDIA/2 and NOMWIDTH [mm]) and the soil constants."""
    md = {}
    consts = {e.key: e for e in tdx.constants}

    def number(key, factor=1.0):
        try:
            return float(consts[key].value) * factor
        except (KeyError, ValueError):
            return None

    radius = number("WHEELRAD") or (number("OVALLDIA", 0.5e-3))
    width = number("WHEELWID") or number("NOMWIDTH", 1e-3)
    for key, value in (("wheel_radius_m", radius), ("wheel_width_m", width), ("grouser_height_m", number("GROUSHGT"))):
        if value is not None:
            md[key] = value
    if number("GROUSNUM") is not None:
        md["grouser_count"] = int(round(number("GROUSNUM")))
    try:
        md["soil_parameters"] = soil_from_constants(tdx)
    except (KeyError, TypeError, ValueError):
        pass
    return md


def _header_notes(tdx) -> dict:
    out = {f"tydex_{e.key.lower()}": e.value for e in tdx.header}
    if tdx.comments:
        out["tydex_comments"] = " / ".join(line.strip() for line in tdx.comments if line.strip())
    return out
