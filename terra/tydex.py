r"""TYDEX release 1.3 files (tyre measurement data exchange format): the data model, read and write.

Layout (Unrau & Zamow 1997; project notes ``formats.md`` section 2): sections start with ``**``
(``**HEADER``, ``**COMMENTS``, ``**CONSTANTS``, ``**MEASURCHANNELS``, ``**MEASURDATA``, optional
``**MODEL...`` sections, last ``**END``); lines starting with ``!`` are comments. Entry lines of HEADER,
CONSTANTS, MEASURCHANNELS and MODELPARAMETERS are fixed-column (1-based): 1–10 key, 11–40 description,
41–50 unit, 51– value; a channel line has its conversion factor in 51–60, optionally a measurement offset in
61–70 and a physical offset in 71–80. The writer keeps strictly to the columns; the reader also accepts
whitespace-separated fields. MEASURDATA holds one sample per line, whitespace-separated, ``NOTAVAIL`` = missing.

Channel conversion implemented here (factor a, measurement offset o_m, physical offset o_p, both 0 if absent):

.. math:: x_{phys} = a\,(x_{raw} - o_m) + o_p

:class:`TydexFile` stores physical values (in the channel's unit); :meth:`TydexFile.channel_si` converts the
units that occur (%, deg, mm, kN, km/h, bar, ...) to SI. The project's own channels and constants for
wheel–soil data (documented in :data:`terra.tydex_constants.PROJECT_CHANNELS` and
:data:`terra.tydex_constants.SOIL_KEYS`) are said so in **COMMENTS by :func:`terra.tydex_constants.measurement_file`;
that module maps the CONSTANTS onto terra's Wheel, Soil and RheologicalSoil.

Symbol table
------------
========  ==================  =================================================  ======
symbol    Python              meaning                                            unit
========  ==================  =================================================  ======
a         ``factor``          channel conversion factor                          --
o_m       ``measurement_offset``  offset subtracted from the raw value           raw
o_p       ``physical_offset`` offset added to the physical value                 unit
========  ==================  =================================================  ======

References
----------
.. [1] H.-J. Unrau, J. Zamow, *TYDEX-Format, Description and Reference Manual, Release 1.3*, TYDEX working
       group, 1997.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SECTIONS = ("HEADER", "COMMENTS", "CONSTANTS", "MEASURCHANNELS", "MEASURDATA", "MODELDEFINITION",
            "MODELPARAMETERS", "MODELCOEFFICIENTS", "MODELCHANNELS", "MODELOUTPUTS", "MODELEND", "END")
_ENTRY_SECTIONS = ("HEADER", "CONSTANTS", "MODELPARAMETERS")
_MODEL_SECTIONS = ("MODELDEFINITION", "MODELCOEFFICIENTS", "MODELCHANNELS", "MODELOUTPUTS", "MODELEND")
NOTAVAIL = "NOTAVAIL"

#: unit -> (SI unit, factor) for :meth:`TydexFile.channel_si`
SI_UNITS = {"%": ("-", 0.01), "deg": ("rad", math.pi / 180), "rad": ("rad", 1.0), "mm": ("m", 1e-3),
            "m": ("m", 1.0), "cm": ("m", 1e-2), "kN": ("N", 1e3), "N": ("N", 1.0), "Nm": ("N m", 1.0),
            "N m": ("N m", 1.0), "kNm": ("N m", 1e3), "km/h": ("m/s", 1 / 3.6), "m/s": ("m/s", 1.0),
            "bar": ("Pa", 1e5), "kPa": ("Pa", 1e3), "Pa": ("Pa", 1.0), "-": ("-", 1.0), "": ("-", 1.0),
            "1/s": ("1/s", 1.0), "rad/s": ("rad/s", 1.0), "s": ("s", 1.0), "inch": ("m", 0.0254)}


class TydexError(ValueError):
    r"""A malformed TYDEX file; the message starts with ``source:line:``.

    Examples
    --------
    >>> parse_tydex("**HEADER\nno section start\n**BOGUS\n**END\n", "bad.tdx")
    Traceback (most recent call last):
    ...
    terra.tydex.TydexError: bad.tdx:...
    """


@dataclass(frozen=True)
class TydexEntry:
    """One fixed-column entry line: key (<= 10 chars), description (<= 30), unit (<= 10), value (text).

    Examples
    --------
    >>> e = TydexEntry("WHEELRAD", "Wheel radius", "m", "0.13")
    >>> float(e.value), parse_tydex(format_tydex(TydexFile(constants=(e,)))).constant("WHEELRAD") == e
    (0.13, True)
    """

    key: str
    description: str
    unit: str
    value: str


@dataclass(frozen=True)
class TydexChannel:
    r"""One measurement channel: name, description, unit and the conversion x_phys = a (x_raw - o_m) + o_p.

    Parameters
    ----------
    name : str
        Channel name (<= 8 characters, e.g. ``FZW``).
    description, unit : str
    factor : float
        a, finite and nonzero.
    measurement_offset, physical_offset : float
        o_m and o_p.

    Examples
    --------
    >>> c = TydexChannel("FZW", "Normal force", "kN", factor=0.5, measurement_offset=2.0)
    >>> t = parse_tydex("**MEASURCHANNELS\n" + format_tydex(TydexFile(channels=(c,), data=[[1.0]])).split(
    ...     "**MEASURCHANNELS\n")[1])
    >>> float(t.channel("FZW")[0]), float(t.channel_si("FZW")[0])     # physical kN, then SI newtons
    (1.0, 1000.0)
    >>> TydexChannel("FZW", "Normal force", "N", factor=0.0)
    Traceback (most recent call last):
    ...
    ValueError: TYDEX channel FZW factor = 0.0 is outside the allowed range (finite, nonzero)
    """

    name: str
    description: str
    unit: str
    factor: float = 1.0
    measurement_offset: float = 0.0
    physical_offset: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.factor) and self.factor != 0.0):
            raise ValueError(f"TYDEX channel {self.name} factor = {self.factor!r} is outside the allowed range "
                             "(finite, nonzero)")


@dataclass(frozen=True)
class TydexFile:
    """Contents of a TYDEX file.

    Attributes
    ----------
    header, constants, model_parameters : tuple of TydexEntry
    comments : tuple of str
        Lines of the **COMMENTS section.
    channels : tuple of TydexChannel
    data : ndarray, shape (n_samples, n_channels)
        Physical values in each channel's unit (NaN = NOTAVAIL).
    model_sections : tuple of (name, tuple of str)
        Other MODEL... sections, kept verbatim.

    Examples
    --------
    >>> t = TydexFile(channels=(TydexChannel("LONGSLIP", "Longitudinal slip", "%"),), data=[[10.0], [25.0]])
    >>> t
    TydexFile(header=0 entries, constants=0, channels=['LONGSLIP'], data shape=(2, 1))
    >>> t.channel_si("LONGSLIP").tolist()                               # percent -> fraction
    [0.1, 0.25]
    """

    header: tuple = ()
    comments: tuple = ()
    constants: tuple = ()
    channels: tuple = ()
    data: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    model_parameters: tuple = ()
    model_sections: tuple = ()

    def __post_init__(self) -> None:
        data = np.asarray(self.data, dtype=float).reshape(-1, len(self.channels)) if np.size(self.data) else \
            np.zeros((0, len(self.channels)))
        object.__setattr__(self, "data", data)

    def __repr__(self) -> str:
        return (f"TydexFile(header={len(self.header)} entries, constants={len(self.constants)}, "
                f"channels={[c.name for c in self.channels]}, data shape={self.data.shape})")

    def channel_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.channels)

    def channel(self, name: str) -> np.ndarray:
        """Physical values of channel ``name`` in its own unit, shape (n_samples,)."""
        names = self.channel_names()
        if name not in names:
            raise KeyError(f"TYDEX channel {name!r} not in file; channels: {', '.join(names)}")
        return self.data[:, names.index(name)]

    def channel_si(self, name: str) -> np.ndarray:
        """Channel ``name`` converted to SI (percent -> fraction, deg -> rad, mm -> m, kN -> N, ...)."""
        unit = self.channels[self.channel_names().index(name)].unit if name in self.channel_names() else ""
        if unit not in SI_UNITS:
            raise ValueError(f"TYDEX channel {name} unit {unit!r} has no SI conversion; known: {sorted(SI_UNITS)}")
        return self.channel(name) * SI_UNITS[unit][1]

    def constant(self, key: str, section: str = "CONSTANTS") -> TydexEntry:
        """The entry ``key`` of CONSTANTS (or HEADER / MODELPARAMETERS)."""
        entries = {"CONSTANTS": self.constants, "HEADER": self.header, "MODELPARAMETERS": self.model_parameters}
        for e in entries[section]:
            if e.key == key:
                return e
        raise KeyError(f"TYDEX {section} has no entry {key!r}")


# ------------------------------------------------------------------------------------------------ reading
def _split_entry(line: str) -> tuple[str, str, str, str] | None:
    """Fixed columns when the line respects them, else None."""
    cuts = (10, 40, 50)
    if len(line) <= 50 or any(line[k - 1] != " " and line[k] != " " for k in cuts if k < len(line)):
        return None
    return line[:10].strip(), line[10:40].strip(), line[40:50].strip(), line[50:].strip()


def _parse_entry(line: str, where: str) -> TydexEntry:
    fixed = _split_entry(line)
    if fixed is not None and fixed[0] and " " not in fixed[0]:
        return TydexEntry(*fixed)
    tokens = line.split()
    if len(tokens) < 2:
        raise TydexError(f"{where}: an entry needs at least a key and a value, got {line.strip()!r}")
    unit = tokens[-2] if len(tokens) >= 3 else ""
    return TydexEntry(tokens[0], " ".join(tokens[1:-2]), unit, tokens[-1])


def _number(text: str, what: str, where: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise TydexError(f"{where}: {what} {text!r} is not a number") from None


def _parse_channel(line: str, where: str) -> TydexChannel:
    fixed = _split_entry(line)
    if fixed is not None and fixed[0] and " " not in fixed[0]:
        name, desc, unit = fixed[:3]
        nums = [line[50:60].strip(), line[60:70].strip(), line[70:80].strip()]
        if len(line) > 80 and line[80:].strip():
            raise TydexError(f"{where}: text after column 80 in channel line: {line[80:].strip()!r}")
    else:
        tokens = line.split()
        k = len(tokens)
        while k > 1 and len(tokens) - k < 3 and _is_number(tokens[k - 1]):
            k -= 1
        if k == len(tokens) or k < 2:
            raise TydexError(f"{where}: a channel line needs name, unit and a conversion factor, got "
                             f"{line.strip()!r}")
        name, unit, desc = tokens[0], tokens[k - 1] if k >= 3 else "", " ".join(tokens[1:k - 1])
        nums = tokens[k:] + ["", ""]
    factor = _number(nums[0], "conversion factor", where) if nums[0] else 1.0
    offsets = [(_number(v, "offset", where) if v else 0.0) for v in nums[1:3]]
    try:
        return TydexChannel(name, desc, unit, factor, *offsets)
    except ValueError as exc:
        raise TydexError(f"{where}: {exc}") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def parse_tydex(text: str, source: str = "<string>") -> TydexFile:
    """Parse the text of a TYDEX file; raises :class:`TydexError` naming ``source:line`` on malformed input.

    Parameters
    ----------
    text : str
        The file's text.
    source : str
        Name used in error messages (the file path).

    Returns
    -------
    TydexFile

    Raises
    ------
    TydexError
        On a malformed section, entry, channel or data row.

    Examples
    --------
    >>> t = parse_tydex('''**HEADER
    ... RELEASE   Release of TYDEX-Format                 1.3
    ... **MEASURCHANNELS
    ... LONGSLIP  longitudinal slip             %         1
    ... FZW       normal load                   kN        0.001
    ... **MEASURDATA
    ... 20 60000
    ... NOTAVAIL 58000
    ... **END''')
    >>> t.channel_si("LONGSLIP").tolist()[0], t.channel("FZW").tolist()
    (0.2, [60.0, 58.0])
    >>> parse_tydex("**HEADER\\n**MEASURDATA\\n1 2\\n**END", "bad.tdx")
    Traceback (most recent call last):
    ...
    terra.tydex.TydexError: bad.tdx:3: MEASURDATA row has 2 values but 0 channels are defined
    """
    parts = {"HEADER": [], "COMMENTS": [], "CONSTANTS": [], "MODELPARAMETERS": [], "MEASURCHANNELS": []}
    rows, model, section, ended = [], [], None, False
    lines = text.splitlines()
    for no, raw in enumerate(lines, start=1):
        where = f"{source}:{no}"
        line = raw.rstrip("\r\n")
        if ended and line.strip():
            raise TydexError(f"{where}: text after **END: {line.strip()!r}")
        if line.startswith("!") or (not line.strip() and section != "COMMENTS"):
            continue
        if line.startswith("**"):
            section = line[2:].strip().upper()
            if section not in SECTIONS:
                raise TydexError(f"{where}: unknown section '**{section}'; known: {', '.join(SECTIONS)}")
            ended = section == "END"
            if section in _MODEL_SECTIONS:
                model.append((section, []))
            continue
        if section is None:
            raise TydexError(f"{where}: text before the first section (expected '**HEADER'): {line.strip()!r}")
        if section == "COMMENTS":
            parts["COMMENTS"].append(line)
        elif section in _ENTRY_SECTIONS:
            parts[section].append(_parse_entry(line, where))
        elif section == "MEASURCHANNELS":
            if rows:
                raise TydexError(f"{where}: MEASURCHANNELS after MEASURDATA")
            channel = _parse_channel(line, where)
            if channel.name in (c.name for c in parts[section]):  # which column would the name mean?
                raise TydexError(f"{where}: channel {channel.name} is defined twice in MEASURCHANNELS")
            parts[section].append(channel)
        elif section == "MEASURDATA":
            rows.append(_parse_row(line, len(parts["MEASURCHANNELS"]), where))
        else:
            model[-1][1].append(line)
    if not ended:
        raise TydexError(f"{source}:{len(lines)}: missing '**END' (the last section of a TYDEX file)")
    return TydexFile(header=tuple(parts["HEADER"]), comments=tuple(_trim(parts["COMMENTS"])),
                     constants=tuple(parts["CONSTANTS"]), channels=tuple(parts["MEASURCHANNELS"]),
                     data=_physical(rows, parts["MEASURCHANNELS"]), model_parameters=tuple(parts["MODELPARAMETERS"]),
                     model_sections=tuple((n, tuple(v)) for n, v in model))


def _trim(lines: list[str]) -> list[str]:
    while lines and not lines[-1].strip():
        lines.pop()
    return lines


def _parse_row(line: str, n_channels: int, where: str) -> list[float]:
    tokens = line.split()
    if len(tokens) != n_channels:
        raise TydexError(f"{where}: MEASURDATA row has {len(tokens)} values but {n_channels} channels are defined")
    return [math.nan if tok.upper() == NOTAVAIL else _number(tok, "value", where) for tok in tokens]


def _physical(rows, channels) -> np.ndarray:
    raw = np.array(rows, dtype=float).reshape(len(rows), len(channels))
    a = np.array([c.factor for c in channels])
    o_m = np.array([c.measurement_offset for c in channels])
    o_p = np.array([c.physical_offset for c in channels])
    # channel conversion: x_phys = a (x_raw - o_m) + o_p
    return a * (raw - o_m) + o_p


def read_tydex(path) -> TydexFile:
    """Read a ``.tdx`` file (see :func:`parse_tydex`).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    TydexFile

    Examples
    --------
    >>> import tempfile, os
    >>> t = TydexFile(header=(TydexEntry("RELEASE", "Release of TYDEX-Format", "", "1.3"),),
    ...               channels=(TydexChannel("SINKAGE", "wheel sinkage", "mm", 1.0),), data=[[12.5], [np.nan]])
    >>> path = os.path.join(tempfile.mkdtemp(), "run.tdx")
    >>> write_tydex(path, t)
    >>> read_tydex(path).channel_si("SINKAGE").tolist()
    [0.0125, nan]
    """
    p = Path(path)
    return parse_tydex(p.read_text(encoding="latin-1"), str(p))


# ------------------------------------------------------------------------------------------------ writing
def _fit(text: str, width: int, what: str) -> str:
    # one blank column is kept before the next field so that a reader can always tell the fields apart
    if len(text) > width - 1 or "\n" in text:
        raise ValueError(f"TYDEX {what} {text!r} is {len(text)} characters, outside the allowed range "
                         f"[0, {width - 1}]")
    return text.ljust(width)


def _entry_line(e: TydexEntry) -> str:
    return (_fit(e.key, 10, "key") + _fit(e.description, 30, "description") + _fit(e.unit, 10, "unit")
            + str(e.value)).rstrip()


def _num10(x: float, what: str) -> str:
    for digits in range(17, 0, -1):
        s = f"{x:.{digits}g}"
        if len(s) <= 9 and float(s) == x:
            return s.ljust(10)
    raise ValueError(f"TYDEX {what} = {x!r} does not fit its 10 columns exactly (use a shorter number)")


def _channel_line(c: TydexChannel) -> str:
    line = _fit(c.name, 10, "channel name") + _fit(c.description, 30, "description") + _fit(c.unit, 10, "unit")
    line += _num10(c.factor, f"{c.name} factor")
    if c.measurement_offset or c.physical_offset:
        line += _num10(c.measurement_offset, f"{c.name} measurement offset")
        line += _num10(c.physical_offset, f"{c.name} physical offset")
    return line.rstrip()


def format_tydex(tdx: TydexFile) -> str:
    r"""The text of a TYDEX file, strictly in columns; raw = (physical - o_p) / a + o_m, 17 significant digits.

    Parameters
    ----------
    tdx : TydexFile

    Returns
    -------
    str
        Sections **HEADER, [**COMMENTS, **CONSTANTS, **MEASURCHANNELS, **MEASURDATA, **MODELPARAMETERS, ...],
        **END; NaN is written as NOTAVAIL.

    Examples
    --------
    >>> c = TydexChannel("FXW", "Longitudinal force", "N", factor=2.0, physical_offset=1.0)
    >>> text = format_tydex(TydexFile(channels=(c,), data=[[5.0], [float("nan")]]))
    >>> text.split("**MEASURDATA\n")[1].splitlines()[:2]        # raw = (5 - 1) / 2
    ['2.0', 'NOTAVAIL']
    >>> parse_tydex(text).channel("FXW").tolist()                 # read back: (2 - 0) * 2 + 1
    [5.0, nan]
    """
    out = ["**HEADER"] + [_entry_line(e) for e in tdx.header]
    if tdx.comments:
        out += ["**COMMENTS"] + list(tdx.comments)
    if tdx.constants:
        out += ["**CONSTANTS"] + [_entry_line(e) for e in tdx.constants]
    if tdx.channels:
        out += ["**MEASURCHANNELS", "!" + "-" * 79] + [_channel_line(c) for c in tdx.channels]
        out.append("**MEASURDATA")
        a = np.array([c.factor for c in tdx.channels])
        o_m = np.array([c.measurement_offset for c in tdx.channels])
        o_p = np.array([c.physical_offset for c in tdx.channels])
        raw = (tdx.data - o_p) / a + o_m
        for row in raw:
            out.append(" ".join(NOTAVAIL if math.isnan(v) else repr(float(v)) for v in row))
    if tdx.model_parameters:
        out += ["**MODELPARAMETERS"] + [_entry_line(e) for e in tdx.model_parameters]
    for name, lines in tdx.model_sections:
        out += [f"**{name}"] + list(lines)
    out.append("**END")
    return "\n".join(out) + "\n"


def write_tydex(path, tdx: TydexFile) -> None:
    """Write ``tdx`` to ``path`` (see :func:`format_tydex`; Latin-1, as TYDEX files are).

    Parameters
    ----------
    path : str or os.PathLike
    tdx : TydexFile

    Examples
    --------
    >>> import os, tempfile, terra
    >>> from terra.tydex_constants import measurement_file, wheel_from_constants
    >>> t = measurement_file({"FZW": ("N", [60.0, 61.5])}, terra.wheels.MER, terra.soils.get("dry_sand"))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_tydex(os.path.join(d, "run.tdx"), t)
    ...     back = read_tydex(os.path.join(d, "run.tdx"))
    >>> back.channel("FZW").tolist(), wheel_from_constants(back) == terra.wheels.MER
    ([60.0, 61.5], True)
    """
    Path(path).write_text(format_tydex(tdx), encoding="latin-1")
