"""A soil by name, from a TYDEX file, or from a small soil file: what ``--soil`` accepts.

* a name of terra's soil library (:func:`terra.soils.names`, e.g. ``dry_sand``);
* a TYDEX file (``.tdx``, ``.tyd``) whose CONSTANTS give the terrain parameters, as the seed paper's user tyre
  routine reads them (KC, KPHI, SINKEXP, COHESION, FRICANGL [deg], SHEARMOD, optionally WRA0, WRA1;
  :func:`terra.tydex_constants.soil_from_constants`);
* a soil file (TOML, ``format = "rovermob soil"``, version 1; docs/rovers.md "Soil files"): every number with
  its unit, e.g. ``k_phi = "1528430 N/m^(n+2)"``, ``phi = "28 deg"``, ``c = "1.04 kPa"``, ``K = "20 mm"``;
  ``n``, ``a_0``, ``a_1`` plain numbers (``a_0``, ``a_1`` optional: terra's Wong & Reece values for sands).

Symbol table
------------
=======  ==========  ==============================================  ===========
symbol   Python      meaning                                         SI unit
=======  ==========  ==============================================  ===========
k_c      ``k_c``     cohesive modulus of deformation (Bekker)        N/m^(n+1)
k_phi    ``k_phi``   frictional modulus of deformation (Bekker)      N/m^(n+2)
n        ``n``       sinkage exponent                                --
c        ``c``       cohesion                                        Pa
phi      ``phi``     angle of internal shearing resistance           rad
K        ``K``       shear deformation modulus (Janosi-Hanamoto)     m
=======  ==========  ==============================================  ===========
"""
from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass

from terra import soils
from terra.parameters import Soil
from terra.tydex import TydexError, read_tydex
from terra.tydex_constants import soil_from_constants

from rovers.description import DescriptionError
from rovers.units import example, parse_quantity

__all__ = ["SoilChoice", "load_soil", "read_soil_text", "SOIL_FORMAT"]

SOIL_FORMAT = "rovermob soil"
_KEYS = {"k_c": "k_c", "k_phi": "k_phi", "n": "number", "c": "pressure", "phi": "angle", "K": "length",
         "a_0": "number", "a_1": "number"}
_OPTIONAL = ("a_0", "a_1")
_TOP = ("format", "version", "name", "title", "references") + tuple(_KEYS)


@dataclass(frozen=True)
class SoilChoice:
    """A soil and where it came from: ``label`` is the library name or the file path, ``kind`` one of
    ``"library"``, ``"tydex"``, ``"soil file"``.

    Examples
    --------
    >>> load_soil("dry_sand")
    SoilChoice(label='dry_sand', kind='library', soil=Soil(k_c=990.0, k_phi=1528430.0, n=1.1, c=1040.0, ...))
    """

    label: str
    kind: str
    soil: Soil


def load_soil(text) -> SoilChoice:
    """The soil ``text`` names: a library name, a TYDEX file or a soil file (module docstring).

    Raises ValueError naming the file and the problem (before any simulation).

    Examples
    --------
    >>> load_soil("moon_dust")
    Traceback (most recent call last):
        ...
    ValueError: unknown soil 'moon_dust': neither a soil of terra's library (dry_sand, ...) nor a soil file ...
    """
    name = str(text)
    if name in soils.names():
        return SoilChoice(name, "library", soils.get(name))
    if not os.path.isfile(name):
        raise ValueError(f"unknown soil {name!r}: neither a soil of terra's library ({', '.join(soils.names())}) "
                         "nor a soil file (.toml) or TYDEX file (.tdx)")
    if name.lower().endswith((".tdx", ".tyd", ".tydex")):
        try:
            soil = soil_from_constants(read_tydex(name))
        except KeyError as exc:
            raise ValueError(f"{name}: the TYDEX CONSTANTS lack a soil parameter ({exc.args[0]}); a soil needs "
                             "KC, KPHI, SINKEXP, COHESION, FRICANGL [deg] and SHEARMOD") from None
        except (TydexError, OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"{name}: not a readable TYDEX file ({exc})") from None
        except ValueError as exc:
            raise ValueError(f"{name}: TYDEX soil constants out of range: {exc}") from None
        return SoilChoice(name, "tydex", soil)
    with open(name, "rb") as fh:
        return SoilChoice(name, "soil file", read_soil_text(fh.read(), name))


def read_soil_text(data, source: str = "<string>") -> Soil:
    """The :class:`terra.Soil` of a soil file's TOML text; errors name the file and the key.

    Examples
    --------
    >>> text = '''format = "rovermob soil"
    ... version = 1
    ... name = "my_sand"
    ... k_c = "0.99 kN/m^(n+1)"
    ... k_phi = { value = "1528.43 kN/m^(n+2)", source = "Wong (2008), dry sand" }
    ... n = 1.1
    ... c = "1.04 kPa"
    ... phi = "28 deg"
    ... K = "20 mm"
    ... '''
    >>> soil = read_soil_text(text, "my_sand.toml")
    >>> soil.k_c, soil.k_phi, soil.c, round(soil.phi_deg, 12), soil.K, soil.a_0
    (990.0, 1528430.0, 1040.0, 28.0, 0.02, 0.4)
    >>> read_soil_text(text.replace('"28 deg"', '"28"'), "my_sand.toml")
    Traceback (most recent call last):
        ...
    rovers.description.DescriptionError: my_sand.toml: phi: '28': an angle needs its unit; write it with one of: ...
    """
    raw = data if isinstance(data, bytes) else str(data).encode("utf-8")
    try:
        doc = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DescriptionError(source, "(file)", f"not valid TOML ({exc})", "a soil file (docs/rovers.md)") from None
    unknown = [k for k in doc if k not in _TOP]
    if unknown:
        raise DescriptionError(source, unknown[0], "unknown key", f"one of {', '.join(_TOP)}")
    if doc.get("format") != SOIL_FORMAT or doc.get("version") != 1:
        raise DescriptionError(source, "format", f"format = {doc.get('format')!r}, version = {doc.get('version')!r}",
                               f"format = {SOIL_FORMAT!r} and version = 1")
    values = {}
    for key, kind in _KEYS.items():
        if key not in doc:
            if key in _OPTIONAL:
                continue
            raise DescriptionError(source, key, "missing", f"{_article(kind)} such as {example(kind)!r}")
        value = doc[key]
        if isinstance(value, dict):
            extra = [k for k in value if k not in ("value", "source", "placeholder")]
            if extra or "value" not in value:
                raise DescriptionError(source, key, f"table keys {sorted(value)}",
                                       "{ value = ..., source = ... } or { value = ..., placeholder = ... }")
            value = value["value"]
        try:
            values[key] = parse_quantity(value, kind)
        except ValueError as exc:
            raise DescriptionError(source, key, f"{value!r}: {exc}", f"{_article(kind)} such as {example(kind)!r}") \
                from None
    try:
        return Soil(**values)
    except ValueError as exc:
        raise DescriptionError(source, "(soil)", str(exc), "soil parameters in terra's ranges") from None


def _article(kind: str) -> str:
    words = {"k_c": "a cohesive modulus k_c", "k_phi": "a frictional modulus k_phi", "number": "a number",
             "pressure": "a pressure", "angle": "an angle", "length": "a length"}
    return words[kind]
