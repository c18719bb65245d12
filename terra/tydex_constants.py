r"""The project's TYDEX CONSTANTS and channels: terra's Wheel, Soil and RheologicalSoil in and out of a TYDEX file.

A :class:`terra.tydex.TydexFile` carries the wheel, the Bekker/Janosi soil and the rheological soil of a
testbed run in its **CONSTANTS section under the project's own keys (tables below); :func:`measurement_file`
assembles a whole file of testbed data and says in **COMMENTS which channels and constants are the project's.
The file format itself (entries, channels, parse, read, format, write) is :mod:`terra.tydex`.

Units are SI in the file, except FRICANGL, which is in degrees (as TYDEX angles are) and converted once, here.

Symbol table
------------
========  ==================  ===============================================  ==========
key       Python              meaning                                          unit
========  ==================  ===============================================  ==========
WHEELRAD  ``radius``          wheel radius (:class:`terra.Wheel`)              m
WHEELWID  ``width``           wheel width                                      m
GROUSNUM  ``grouser_count``   number of grousers                               --
GROUSHGT  ``grouser_height``  grouser height                                   m
KC        ``k_c``             Bekker cohesive modulus (:class:`terra.Soil`)    N/m^(n+1)
KPHI      ``k_phi``           Bekker friction modulus                          N/m^(n+2)
SINKEXP   ``n``               Bekker sinkage exponent                          --
COHESION  ``c``               cohesion                                         Pa
FRICANGL  ``phi``             internal friction angle (deg in the file)        rad
SHEARMOD  ``K``               Janosi shear modulus                             m
WRA0      ``a_0``             Wong-Reece coefficient a_0                       --
WRA1      ``a_1``             Wong-Reece coefficient a_1                       --
RHCF      ``c_f``             rheology stiffness (:class:`RheologicalSoil`)    Pa/m
RHETA     ``eta``             rheology viscosity                               Pa s/m
RHMUV     ``mu_v``            rheology compression constant                    Pa/m
RHMUP     ``mu_p``            rheology yield constant                          Pa
========  ==================  ===============================================  ==========

References
----------
.. [1] H.-J. Unrau, J. Zamow, *TYDEX-Format, Description and Reference Manual, Release 1.3*, TYDEX working
       group, 1997.
"""
from __future__ import annotations

import math

import numpy as np

from terra.parameters import Soil, Wheel
from terra.rheology import RheologicalSoil
from terra.tydex import TydexChannel, TydexEntry, TydexFile, format_tydex, parse_tydex  # noqa: F401 (doctests)

#: the project's own 8-character channels for wheel–soil testbed data: name -> (description, unit)
PROJECT_CHANNELS = {"TIME": ("time", "s"), "SINKAGE": ("wheel sinkage", "m"), "DBPULL": ("drawbar pull", "N"),
                    "WHTORQUE": ("wheel driving torque", "N m"), "RUNINDEX": ("order of the test run", "-"),
                    "PASSINDX": ("pass in same rut, 1 = fresh", "-"), "PDYN": ("dynamic soil pressure", "Pa"),
                    "ROLLRES": ("rolling resistance", "N"), "GROUSCNT": ("grousers in contact", "-")}

#: standard TYDEX channels seen in wheel data: name -> description
STANDARD_CHANNELS = {"LONGSLIP": "longitudinal slip", "SLIPANGL": "slip angle", "INCLANGL": "inclination angle",
                     "FXW": "longitudinal force, W axes", "FYW": "lateral force, W axes", "FZW": "normal force, W axes",
                     "FXH": "longitudinal force, H axes", "FYH": "lateral force, H axes", "FZH": "normal force, H axes",
                     "MZH": "aligning moment, H axes", "TRAJVELW": "travel velocity"}

#: CONSTANTS keys of the project: key -> (description, unit, attribute of terra.Soil / Wheel / RheologicalSoil)
WHEEL_KEYS = {"WHEELRAD": ("wheel radius", "m", "radius"), "WHEELWID": ("wheel width", "m", "width"),
              "GROUSNUM": ("number of grousers", "-", "grouser_count"),
              "GROUSHGT": ("grouser height", "m", "grouser_height")}
SOIL_KEYS = {"KC": ("Bekker cohesive modulus k_c", "N/m^(n+1)", "k_c"),
             "KPHI": ("Bekker friction modulus k_phi", "N/m^(n+2)", "k_phi"),
             "SINKEXP": ("Bekker sinkage exponent n", "-", "n"), "COHESION": ("cohesion c", "Pa", "c"),
             "FRICANGL": ("internal friction angle phi", "deg", "phi"),
             "SHEARMOD": ("Janosi shear modulus K", "m", "K"), "WRA0": ("Wong-Reece a_0", "-", "a_0"),
             "WRA1": ("Wong-Reece a_1", "-", "a_1")}
RHEOLOGY_KEYS = {"RHCF": ("rheology stiffness c_f", "Pa/m", "c_f"), "RHETA": ("rheology viscosity eta", "Pa s/m", "eta"),
                 "RHMUV": ("rheology compression mu_v", "Pa/m", "mu_v"),
                 "RHMUP": ("rheology yield constant mu_p", "Pa", "mu_p")}


# ------------------------------------------------------------------------------- wheel and soil constants
def _entries(obj, keys: dict, deg: tuple = ()) -> tuple[TydexEntry, ...]:
    out = []
    for key, (desc, unit, attr) in keys.items():
        v = getattr(obj, attr)
        # degrees only at this file edge
        v = math.degrees(v) if attr in deg else v
        out.append(TydexEntry(key, desc, unit, repr(float(v)) if not isinstance(v, int) else str(v)))
    return tuple(out)


def wheel_constants(wheel) -> tuple[TydexEntry, ...]:
    """CONSTANTS entries for a :class:`terra.Wheel` (WHEELRAD, WHEELWID [m], GROUSNUM, GROUSHGT [m]).

    Parameters
    ----------
    wheel : terra.Wheel

    Returns
    -------
    tuple of TydexEntry

    Examples
    --------
    >>> import terra
    >>> [(e.key, e.unit, e.value) for e in wheel_constants(terra.wheels.MER)][:2]
    [('WHEELRAD', 'm', '0.13'), ('WHEELWID', 'm', '0.16')]
    """
    return _entries(wheel, WHEEL_KEYS)


def soil_constants(soil) -> tuple[TydexEntry, ...]:
    """CONSTANTS entries for a :class:`terra.Soil` (FRICANGL in degrees at the file edge).

    Parameters
    ----------
    soil : terra.Soil

    Returns
    -------
    tuple of TydexEntry

    Examples
    --------
    >>> import math, terra
    >>> soil = terra.soils.get("dry_sand")
    >>> e = {e.key: e for e in soil_constants(soil)}["FRICANGL"]
    >>> e.unit, math.isclose(float(e.value), math.degrees(soil.phi), rel_tol=1e-15)
    ('deg', True)
    """
    return _entries(soil, SOIL_KEYS, deg=("phi",))


def rheology_constants(rheology) -> tuple[TydexEntry, ...]:
    """CONSTANTS entries for a :class:`terra.rheology.RheologicalSoil` (RHCF, RHETA, RHMUV, RHMUP, SI units).

    Parameters
    ----------
    rheology : terra.rheology.RheologicalSoil

    Returns
    -------
    tuple of TydexEntry

    Examples
    --------
    >>> from terra.rheology import RheologicalSoil
    >>> [(e.key, float(e.value)) for e in rheology_constants(RheologicalSoil(2e8, 3e4, 1.2e6, 2e3))][:2]
    [('RHCF', 200000000.0), ('RHETA', 30000.0)]
    """
    return _entries(rheology, RHEOLOGY_KEYS)


def _values(tdx: TydexFile, keys: dict, deg: tuple = ()) -> dict:
    out = {}
    for key, (meaning, _, attr) in keys.items():
        try:
            e = tdx.constant(key)
        except KeyError:
            continue
        v = float(e.value)
        if attr in deg and not (math.isfinite(v) and 0.0 <= v < 90.0):
            # checked in the file's unit (the Soil would name it in rad after the conversion)
            raise ValueError(f"{key} ({meaning}) = {e.value} deg must lie in [0, 90) deg")
        out[attr] = math.radians(v) if attr in deg else v
    return out


def wheel_from_constants(tdx: TydexFile):
    """The :class:`terra.Wheel` of the CONSTANTS (WHEELRAD/WHEELWID required).

    Parameters
    ----------
    tdx : TydexFile

    Returns
    -------
    terra.Wheel

    Raises
    ------
    KeyError
        Without WHEELRAD or WHEELWID.

    Examples
    --------
    >>> import terra
    >>> w = terra.Wheel(radius=0.1, width=0.08, grouser_count=12, grouser_height=0.005)
    >>> wheel_from_constants(parse_tydex(format_tydex(TydexFile(constants=wheel_constants(w))))) == w
    True
    """
    v = _values(tdx, WHEEL_KEYS)
    if "radius" not in v or "width" not in v:
        raise KeyError("TYDEX CONSTANTS need WHEELRAD and WHEELWID for a wheel")
    if "grouser_count" in v:
        v["grouser_count"] = int(round(v["grouser_count"]))
    return Wheel(**v)


def soil_from_constants(tdx: TydexFile):
    """The :class:`terra.Soil` of the CONSTANTS (KC, KPHI, SINKEXP, COHESION, FRICANGL, SHEARMOD required).

    FRICANGL is read in degrees and converted to radians once, here.

    Parameters
    ----------
    tdx : TydexFile

    Returns
    -------
    terra.Soil

    Examples
    --------
    >>> import math, terra
    >>> soil = terra.soils.get("lunar_nominal")
    >>> back = soil_from_constants(parse_tydex(format_tydex(TydexFile(constants=soil_constants(soil)))))
    >>> back.k_phi == soil.k_phi, math.isclose(back.phi, soil.phi, rel_tol=1e-15)
    (True, True)
    """
    return Soil(**_values(tdx, SOIL_KEYS, deg=("phi",)))


def rheology_from_constants(tdx: TydexFile):
    """The :class:`terra.rheology.RheologicalSoil` of the CONSTANTS (RHCF, RHETA, RHMUV, RHMUP).

    Parameters
    ----------
    tdx : TydexFile

    Returns
    -------
    terra.rheology.RheologicalSoil

    Examples
    --------
    >>> from terra.rheology import RheologicalSoil
    >>> rh = RheologicalSoil(c_f=2e8, eta=3e4, mu_v=1.2e6, mu_p=-2e3)
    >>> rheology_from_constants(parse_tydex(format_tydex(TydexFile(constants=rheology_constants(rh))))) == rh
    True
    """
    return RheologicalSoil(**_values(tdx, RHEOLOGY_KEYS))


def measurement_file(columns: dict, wheel, soil, rheology=None, measid: str = "rovermob", comments=()) -> TydexFile:
    """A TYDEX file of testbed data: ``columns`` maps channel name -> (unit, values) in that unit.

    Wheel, soil (and rheology) go to CONSTANTS; the COMMENTS say which channels and constants are the
    project's own.

    Parameters
    ----------
    columns : dict
        Channel name -> (unit, values); values of equal length.
    wheel : terra.Wheel
    soil : terra.Soil
    rheology : terra.rheology.RheologicalSoil, optional
    measid : str
        MEASID of the HEADER.
    comments : sequence of str
        Extra COMMENTS lines.

    Returns
    -------
    TydexFile

    Examples
    --------
    >>> import terra
    >>> t = measurement_file({"LONGSLIP": ("-", [0.1, 0.2]), "FZW": ("N", [60.0, 60.0])}, terra.wheels.MER,
    ...                  terra.soils.get("dry_sand"))
    >>> round(soil_from_constants(parse_tydex(format_tydex(t))).phi, 12) == round(terra.soils.get("dry_sand").phi, 12)
    True
    """
    names = list(columns)
    described = {**STANDARD_CHANNELS, **{k: v[0] for k, v in PROJECT_CHANNELS.items()}}
    chans = tuple(TydexChannel(n, described.get(n, n.lower()), columns[n][0]) for n in names)
    data = np.column_stack([np.asarray(columns[n][1], dtype=float) for n in names]) if names else np.zeros((0, 0))
    header = (TydexEntry("RELEASE", "Release of TYDEX-Format", "", "1.3"),
              TydexEntry("MEASID", "Measurement ID", "", measid),
              TydexEntry("SUPPLIER", "Data supplier", "", "rovermob"))
    notes = ("rovermob wheel-soil data. Project channels: " + ", ".join(sorted(PROJECT_CHANNELS)) + ".",
             "Project CONSTANTS: " + ", ".join(list(WHEEL_KEYS) + list(SOIL_KEYS) + list(RHEOLOGY_KEYS)) + ".")
    consts = wheel_constants(wheel) + soil_constants(soil) + (rheology_constants(rheology) if rheology else ())
    return TydexFile(header=header, comments=notes + tuple(comments), constants=consts, channels=chans, data=data)
