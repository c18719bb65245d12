"""The rover loop on the shipped Scarecrow data, and the dynamic model re-run with the loop's final parameters.

Report section 5b (:mod:`validation.rover_level_report`) runs :func:`validation.rover_loop.run_rover_loop` on
``heverly2013_scarecrow_dumont_slip.csv`` with :data:`REPORT_BUDGET` and checks its verdict with the dynamic
model: the slope scenario (:func:`validation.rover_level_sweep.dynamic_sweep`, runs of
:data:`validation.rover_level_report.DYNAMIC_DURATION` s, every wheel on fresh soil) of a Scarecrow whose wheel
and soil are the final model's (a rover file with the final grousers, smooth without them; a soil file with the
fitted phi and K), at :data:`CHECK_SLOPES_DEG`; its travel slip against the final quasi-static curve at the same
pitch must lie within :data:`validation.rover_level_report.QS_TOLERANCE` (the issue's 0.02). Effects the dynamic
model cannot carry (slip-sinkage: terra's soil files have no n_1; multipass on 24 s fresh-soil runs; the slope
dependences) make the check "not evaluated", with that reason.

Symbol table
------------
=========  ===================  ============================================  ======
symbol     Python name          meaning                                       unit
=========  ===================  ============================================  ======
vartheta   ``pitch_deg``        rover pitch of a dynamic run                  deg
s_dyn      ``travel_slip``      its travel slip                               1
s_qs       ``quasi_static``     final quasi-static slip at that pitch         1
=========  ===================  ============================================  ======
"""
from __future__ import annotations

import dataclasses
import math
import os
import re
import tempfile
from importlib import resources

import numpy as np

from rovers.soil_file import SOIL_FORMAT
from validation.rover_level_sweep import dynamic_sweep
from validation.rover_loop import run_rover_loop

__all__ = ["REPORT_BUDGET", "CHECK_SLOPES_DEG", "DynamicCheck", "scarecrow_loop", "final_rover_files",
           "dynamic_check"]

#: the report's loop settings: every candidate, the baseline from the declared soil and 4 Sobol starts (the
#: declared start alone stops in a local minimum of the Scarecrow fit), one informed start per candidate
REPORT_BUDGET = {"baseline_sobol": 4, "candidate_sobol": 0, "max_effects": 2}
#: terrain slopes of the dynamic re-run [deg]
CHECK_SLOPES_DEG = (6.0, 10.0, 14.0)
_NOT_DYNAMIC = {"slip_sinkage": "terra's soil files carry no slip-sinkage n_1",
                "multipass": "the 24 s dynamic runs keep every wheel on fresh soil",
                "phi_slope": "the dynamic model has one soil for every slope",
                "K_slope": "the dynamic model has one soil for every slope"}


@dataclasses.dataclass(frozen=True)
class DynamicCheck:
    """The dynamic re-run against the final quasi-static curve.

    Attributes
    ----------
    status : str
        ``"evaluated"`` or ``"not evaluated"``.
    reason : str
    points : tuple of validation.rover_level_sweep.DynamicPoint
    quasi_static : tuple of float
        Final quasi-static slip at each run's pitch (NaN where the run gave no window).
    max_gap : float or None
        Largest |s_dyn - s_qs| over the runs with a window.
    tolerance : float

    Examples
    --------
    >>> DynamicCheck("not evaluated", "no run climbed").within, DynamicCheck("evaluated", "", max_gap=0.001).within
    (None, True)
    """

    status: str
    reason: str
    points: tuple = ()
    quasi_static: tuple = ()
    max_gap: float | None = None
    tolerance: float = 0.02

    @property
    def within(self):
        """max_gap <= tolerance, or None when not evaluated."""
        return None if self.max_gap is None else bool(self.max_gap <= self.tolerance)


def scarecrow_loop(workers=None, progress=None):
    """The rover loop on the shipped Scarecrow file with :data:`REPORT_BUDGET`.

    Examples
    --------
    Minutes of CPU (docs/rover_level.md has the measured numbers):

    >>> r = scarecrow_loop(workers=2)                                        # doctest: +SKIP
    >>> r.effects_added, round(r.baseline_held_out.rms_slip, 3)             # doctest: +SKIP
    ((), 0.273)
    """
    from validation.rover_level_scarecrow import scarecrow_data

    return run_rover_loop(scarecrow_data()[0], workers=workers, progress=progress, **REPORT_BUDGET)


def final_rover_files(result, folder) -> tuple:
    """(rover file, soil file) in ``folder`` for the final model: Scarecrow's description with the final wheel
    (grousers of the fitted height, else smooth) and the start soil with the fitted phi and K.

    Examples
    --------
    >>> import types, terra
    >>> from rovers.soil_file import load_soil
    >>> r = types.SimpleNamespace(final=types.SimpleNamespace(effects=()), setup=types.SimpleNamespace(
    ...     rover="scarecrow", soil=terra.soils.get("dry_sand")), final_fit=types.SimpleNamespace(values={
    ...     "phi": 0.6, "K": 0.03}))
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     rover, soil = final_rover_files(r, tmp)
    ...     s = load_soil(soil).soil
    ...     text = open(rover, encoding="utf-8").read()
    >>> round(s.phi, 9), round(s.K, 9), 'grouser_count = { value = 0' in text
    (0.6, 0.03, True)
    """
    v, soil = result.final_fit.values, result.setup.soil
    h_g = v.get("h_g", 0.0) if "grousers" in result.final.effects else 0.0
    source = resources.files("rovers") / "data" / f"{result.setup.rover}.toml"
    text = source.read_text(encoding="utf-8")
    count = re.search(r"grouser_count = \{ value = (\d+)", text)
    n_g = int(count.group(1)) if count and int(count.group(1)) > 0 else 24
    text = re.sub(r"grouser_count = \{ value = \d+", f"grouser_count = {{ value = {n_g if h_g > 0 else 0}", text)
    text = re.sub(r'grouser_height = \{ value = "[^"]*"', f'grouser_height = {{ value = "{h_g:.6g} m"', text)
    rover_path = os.path.join(folder, f"{result.setup.rover}_final.toml")
    with open(rover_path, "w", encoding="utf-8") as fh:
        fh.write(text)
    soil_path = os.path.join(folder, "loop_final_soil.toml")
    with open(soil_path, "w", encoding="utf-8") as fh:
        fh.write("\n".join([f'format = "{SOIL_FORMAT}"', "version = 1", 'name = "rover_loop_final"',
                            f'k_c = "{soil.k_c!r} N/m^(n+1)"', f'k_phi = "{soil.k_phi!r} N/m^(n+2)"',
                            f"n = {soil.n!r}", f'c = "{soil.c!r} Pa"', f'phi = "{v["phi"]!r} rad"',
                            f'K = "{v["K"]!r} m"', f"a_0 = {soil.a_0!r}", f"a_1 = {soil.a_1!r}"]) + "\n")
    return rover_path, soil_path


def dynamic_check(result, duration: float, slopes_deg=CHECK_SLOPES_DEG, tolerance: float = 0.02, executor=None,
                  workers=None) -> DynamicCheck:
    """Re-run the dynamic slope scenario with the final parameters and compare (module docstring).

    Examples
    --------
    Three dynamic runs (about 10 s of wall time each); on the Scarecrow loop's result ``r``:

    >>> c = dynamic_check(r, 24.0)                                           # doctest: +SKIP
    >>> c.status, c.within                                                    # doctest: +SKIP
    ('evaluated', True)
    """
    blocked = [f"{e}: {_NOT_DYNAMIC[e]}" for e in result.final.effects if e in _NOT_DYNAMIC]
    if blocked:
        return DynamicCheck("not evaluated", "the final model has effects the dynamic model cannot take (" +
                            "; ".join(blocked) + ")", tolerance=tolerance)
    with tempfile.TemporaryDirectory() as tmp:
        rover, soil = final_rover_files(result, tmp)
        points = dynamic_sweep(rover, soil, result.setup.gravity, slopes_deg, duration, executor=executor,
                               workers=workers)
    pitches = np.array([p.pitch_deg for p in points])
    ok = np.isfinite(pitches)
    qs = np.full(pitches.size, np.nan)
    if ok.any():
        qs[ok] = result.final.predict(result.final_fit.values, {"slope": np.radians(pitches[ok])})["slip"]
    gaps = [abs(p.travel_slip - q) for p, q in zip(points, qs) if p.climbed and math.isfinite(p.travel_slip + q)]
    if not gaps:
        return DynamicCheck("not evaluated", "no dynamic run climbed with a measuring window", tuple(points),
                            tuple(qs), None, tolerance)
    return DynamicCheck("evaluated", f"{len(gaps)} of {len(points)} runs climbed", tuple(points), tuple(qs),
                        float(max(gaps)), tolerance)
