"""``rovermob simulate single-wheel``: the dynamic single-wheel testbed (the seed paper's Figs. 8-11) from the
command line, compared with the standalone TPM.

The testbed itself (equations, integration, the validity of the TPM comparison) is
:mod:`rovers.scenarios.single_wheel_bed`; its names are importable from here as well. ``--wheel`` takes a
shipped rover (its description's wheel: ``mer`` is MER's wheel with its 31 grousers of 6 mm), a wheel of
:mod:`terra.wheels`, a rover description file or a TYDEX file with WHEELRAD, WHEELWID (GROUSNUM, GROUSHGT);
``--soil`` a soil name, a TYDEX file or a soil file (:mod:`rovers.soil_file`). ``summary.json`` says in
``tpm_comparison`` whether the run may be compared with the TPM at all (not after a run shorter than its load
ramp, a wheel that never touched the soil, a runaway carriage) and why.
"""
from __future__ import annotations

import argparse
import csv
import os
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

import terra
from terra import tydex
from terra._checks import check_scalar
from terra.interface import RheologicalContact, SoftSoilContact
from terra.multipass import RepetitiveLoading
from terra.rheology_curves import quasi_static_pressure
from terra.rheology_fit import fit_to_bekker
from terra.terrain import DeformableTerrain, FlatSurface, Terrain
from terra.tydex_constants import measurement_file, wheel_from_constants

from rovers.rover_file import SHIPPED, load_description
from rovers.scenarios.single_wheel_bed import (COLUMNS, GRAVITY, MIN_RELAXATION_TIME, STEADY_WINDOW,  # noqa: F401
                                               SingleWheelBed, SingleWheelResult, Validity, comparison_validity,
                                               simulate, steady_block, tpm_block)
from rovers.soil_file import load_soil

from rovers import strict_json
from rovers.outdir import add_out_argument, open_output_dir

HELP = "dynamic single-wheel testbed (Figs. 8-11): wheel on a carriage, constant torque, vs the standalone TPM"

#: spin inertia [kg m^2] of a wheel that does not come from a rover description: a 2.5 kg disc of radius 0.13 m
DEFAULT_INERTIA = 0.5 * 2.5 * 0.13**2  # PLACEHOLDER (MER's middle wheel with its drive)
#: timeseries column -> (TYDEX channel, unit) for timeseries.tdx
TYDEX_CHANNELS = {"t_s": ("TIME", "s"), "normal_force_N": ("FZW", "N"), "sinkage_m": ("SINKAGE", "m"),
                  "slip": ("LONGSLIP", "-"), "drawbar_pull_N": ("DBPULL", "N"), "rolling_resistance_N": ("ROLLRES", "N"),
                  "grousers_in_contact": ("GROUSCNT", "-"), "p_dyn_Pa": ("PDYN", "Pa"), "torque_Nm": ("WHTORQUE", "N m"),
                  "velocity_m_s": ("TRAJVELW", "m/s"), "pass_index": ("PASSINDX", "-")}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--soil", default="dry_sand", help="a soil of terra.soils, a TYDEX file (.tdx) with the terrain "
                                                      "constants or a soil file (.toml); default dry_sand")
    p.add_argument("--wheel", default="mer", help="a shipped rover's wheel (mer: 31 grousers of 6 mm; rcle, "
                                                  "scarecrow), a wheel of terra.wheels (pavlov_smooth), a rover file "
                                                  "or a TYDEX file with WHEELRAD, WHEELWID; default mer")
    p.add_argument("--load", type=float, default=60.0, help="wheel load W, N (default 60)")
    p.add_argument("--torque", type=float, default=2.0, help="drive torque T, N m (default 2)")
    p.add_argument("--duration", type=float, default=5.0, help="simulated time, s (default 5)")
    add_out_argument(p)
    p.add_argument("--speed", default="0.05",
                   help="prescribed carriage speed V, m/s, or 'free' for a free carriage pulled back by "
                        "--drawbar-load (default 0.05, the MER top speed)")
    p.add_argument("--drawbar-load", type=float, default=0.0,
                   help="force pulling a free carriage back, N (default 0; ramped in with the load)")
    p.add_argument("--model", choices=("steady", "rheological"), default="steady",
                   help="ground model: steady-state terra (default) or the rheological soil")
    p.add_argument("--relaxation-time", type=float, default=1e-3,
                   help=f"rheological creep time eta/c_f, s, >= {MIN_RELAXATION_TIME:g} (default 1e-3: close to "
                        "quasi-static)")
    p.add_argument("--elastic-stiffness", type=float, default=2e8,
                   help="rheological c_f, Pa/m (default 2e8, the elastic stiffness of Chrono's Mars SCM demo)")
    p.add_argument("--damping", type=float, default=300.0,
                   help="normal damping of the steady model, N s/m (default 300)")
    p.add_argument("--ramp-time", type=float, default=2.0, help="load and torque ramp t_r, s (default 2)")
    p.add_argument("--drop-height", type=float, default=0.0, help="start height above the surface, m (default 0)")
    p.add_argument("--passes", type=int, default=1,
                   help="number of passes in the same rut (> 1 needs --speed; default 1, fresh soil)")
    p.add_argument("--unloading-k0", type=float, default=2e7,
                   help="Wong's unloading slope k_0, Pa/m, for passes > 1 (default 2e7: PLACEHOLDER; rheological "
                        "model: c_f)")
    p.add_argument("--unloading-au", type=float, default=5e8,
                   help="Wong's unloading slope growth A_u, Pa/m^2, for passes > 1 (default 5e8: PLACEHOLDER; "
                        "rheological model: 0)")
    p.add_argument("--wheel-inertia", type=float, default=None,
                   help="spin inertia I_w, kg m^2 (default: the middle wheel's of a rover description, else 0.021: "
                        "PLACEHOLDER 2.5 kg disc of radius 0.13 m)")
    p.add_argument("--max-wall-time", dest="max_wall_time", type=float, default=None,
                   help="wall-clock budget in s; a stalled run stops with status -1 (default none)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def build(args):
    """SingleWheelBed, terrain and the TPM's pressure law from the CLI arguments (raises ValueError on bad input).

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> bed, terrain, pressure = build(parser.parse_args(["--out", "out_dir"]))
    >>> bed.load, bed.torque, bed.speed, type(bed.contact).__name__, type(terrain).__name__, pressure
    (60.0, 2.0, 0.05, 'SoftSoilContact', 'Terrain', None)
    >>> bed.wheel, round(bed.inertia, 6)         # MER's wheel from its description, its middle wheel's inertia
    (Wheel(radius=0.13, width=0.16, grouser_count=31, grouser_height=0.006), 0.021125)
    >>> build(parser.parse_args(["--out", "out_dir", "--wheel", "pavlov_smooth"]))[0].wheel.grouser_count
    0

    The rheological soil is fitted to Bekker's curve around the Bekker sinkage, so the quasi-static TPM with its
    pressure law finds nearly the same sinkage; several passes need a rut along x (a deformable terrain):

    >>> bed_r, _, pressure_r = build(parser.parse_args(["--out", "out_dir", "--model", "rheological"]))
    >>> z_rheological, z_bekker = tpm_block(bed_r, pressure_r)["sinkage_m"], tpm_block(bed, None)["sinkage_m"]
    >>> type(bed_r.contact).__name__, abs(z_rheological / z_bekker - 1.0) < 0.01
    ('RheologicalContact', True)
    >>> type(build(parser.parse_args(["--out", "out_dir", "--passes", "2"]))[1]).__name__
    'DeformableTerrain'
    >>> build(parser.parse_args(["--out", "out_dir", "--speed", "free"]))[0].speed is None
    True
    >>> build(parser.parse_args(["--out", "out_dir", "--speed", "fast"]))
    Traceback (most recent call last):
    ...
    ValueError: --speed = 'fast' is not a number (m/s) or 'free'
    >>> build(parser.parse_args(["--out", "out_dir", "--model", "rheological", "--relaxation-time", "1e-9"]))
    Traceback (most recent call last):
    ...
    ValueError: --relaxation-time = 1e-09 s is below 1e-05 s: ...
    """
    wheel, inertia = _wheel(args.wheel)
    inertia = inertia if args.wheel_inertia is None else args.wheel_inertia
    soil = load_soil(args.soil).soil
    if args.model == "rheological" and not args.relaxation_time >= MIN_RELAXATION_TIME:
        raise ValueError(f"--relaxation-time = {args.relaxation_time:g} s is below {MIN_RELAXATION_TIME:g} s: the "
                         "soil element is then so much stiffer than everything else that the integrator takes "
                         "hours; its quasi-static limit is reached already at 1e-3 s (the default), or use --model "
                         "steady")
    for name, value in (("--elastic-stiffness", args.elastic_stiffness), ("--relaxation-time", args.relaxation_time)):
        check_scalar(name, value, 0.0, lo_open=True)  # checked with either model: a bad value is never ignored
    if args.max_wall_time is not None and not args.max_wall_time > 0.0:
        raise ValueError(f"--max-wall-time = {args.max_wall_time:g} s must be > 0")
    pressure = None
    if args.model == "steady":
        contact = SoftSoilContact(wheel, None, damping=args.damping, speed_floor=1e-3, exit_angle=0.0)
    else:
        # fit the rheology to Bekker's curve around the sinkage the Bekker TPM predicts for this load and torque
        z_ref = float(terra.tpm(wheel, soil, args.load, args.torque).sinkage)
        fit = fit_to_bekker(soil, wheel.width, (0.25 * z_ref, 1.5 * z_ref), args.elastic_stiffness,
                            args.relaxation_time)
        contact = RheologicalContact(wheel, fit.soil, None, speed_floor=1e-3, exit_angle=0.0)
        pressure = (lambda z, rh=fit.soil: quasi_static_pressure(z, rh))
    bed = SingleWheelBed(wheel, soil, contact, args.load, args.torque, args.duration, _speed(args.speed),
                         args.ramp_time, args.drop_height, inertia, args.drawbar_load)
    return bed, _terrain(args, bed, soil), pressure


def _wheel(text):
    """(terra.Wheel, default spin inertia [kg m^2]) named by ``--wheel`` (module docstring)."""
    name = str(text)
    if name in SHIPPED or (os.path.isfile(name) and name.lower().endswith(".toml")):
        d = load_description(name)
        return d.wheel, d.body("wheel_middle").inertia[1][1]
    if name in terra.wheels.names():
        return terra.wheels.get(name), DEFAULT_INERTIA
    if os.path.isfile(name):
        try:
            return wheel_from_constants(tydex.read_tydex(name)), DEFAULT_INERTIA
        except KeyError:
            raise ValueError(f"--wheel {name}: the TYDEX CONSTANTS need WHEELRAD and WHEELWID for a wheel") from None
        except (tydex.TydexError, OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"--wheel {name}: not a readable TYDEX file ({exc})") from None
    raise ValueError(f"unknown wheel {name!r}: neither a shipped rover ({', '.join(SHIPPED)}), a wheel of terra.wheels "
                     f"({', '.join(terra.wheels.names())}), a rover file (.toml) nor a TYDEX file (.tdx)")


def _speed(text):
    """The --speed value: a number (m/s) or 'free' (None)."""
    if text is None or str(text).strip().lower() == "free":
        return None
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"--speed = {text!r} is not a number (m/s) or 'free'") from None


def _terrain(args, bed: SingleWheelBed, soil):
    """Flat fresh soil, or for several passes a deformable terrain along the carriage's path."""
    if int(args.passes) != args.passes or args.passes < 1:
        raise ValueError(f"--passes = {args.passes} is outside the allowed range [1, inf) (a whole number)")
    # Wong's unloading line is checked for one pass too: a bad value is never ignored
    unloading = RepetitiveLoading(args.unloading_k0, args.unloading_au)
    if args.passes == 1:
        return Terrain(FlatSurface(0.0), soil)
    if bed.speed is None or bed.speed <= 0.0:
        raise ValueError(f"--speed = {bed.speed} must be given and > 0 m/s for --passes > 1 (the rut lies along x)")
    rh = getattr(bed.contact, "rheology", None)
    # the rheological soil unloads along its elastic stiffness c_f
    law = RepetitiveLoading(rh.c_f, 0.0) if rh is not None else unloading
    return DeformableTerrain(FlatSurface(0.0), soil, (-0.3, bed.speed * bed.duration + 0.4), (-0.3, 0.3), 0.005, law,
                             layer_thickness=0.5, density=1600.0,   # PLACEHOLDER density: mass bookkeeping only
                             berm_fraction=0.0)


def _plots(columns: dict, out_dir) -> list[str]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = columns["t_s"]
    figures = [("fig08_wheel_load.png", "Wheel load (Fig. 8)", [("normal_force_N", "normal force F_z"),
                                                                 ("load_N", "applied load W")], "force, N"),
               ("fig09_sinkage.png", "Load sinkage (Fig. 9)", [("sinkage_m", "sinkage z_w")], "sinkage, m"),
               ("fig10_grousers.png", "Grousers in contact (Fig. 10)", [("grousers_in_contact", "grousers")],
                "grousers in contact"),
               ("fig11_resistance.png", "Powered wheel: R and DP (Fig. 11)",
                [("rolling_resistance_N", "rolling resistance R"), ("drawbar_pull_N", "drawbar pull DP")],
                "force, N"),
               ("slip.png", "Slip", [("slip", "slip i")], "slip, -")]
    names = []
    passes = sorted(set(columns["pass_index"].astype(int)))
    for name, title, series, ylabel in figures:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for key, label in series:
            for k in passes:
                sel = columns["pass_index"] == k
                ax.plot(t[sel], columns[key][sel], label=label + (f", pass {k}" if len(passes) > 1 else ""))
        ax.set_xlabel("time, s")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(out_dir / name, dpi=100)
        plt.close(fig)
        names.append(name)
    return names


def run(args: argparse.Namespace) -> int:
    """Validate, simulate every pass, write timeseries.csv/.tdx, the plots and summary.json (with the validity of
    the TPM comparison); exit code 0 unless a run failed."""
    bed, terrain, pressure = build(args)
    tpm = tpm_block(bed, pressure)             # raises (exit 2) if the soil cannot resist the torque
    # the output path is checked before the simulation; the files appear together at the end
    with open_output_dir(args.out, replace=args.replace, command="simulate single-wheel") as out:
        return _simulate_and_write(args, bed, terrain, pressure, tpm, Path(out.path))


def _simulate_and_write(args, bed, terrain, pressure, tpm, out_dir) -> int:
    """Simulate every pass and write its outputs into ``out_dir`` (the staging directory of ``args.out``)."""
    beds = [bed]
    if args.passes > 1:
        # pass k runs on by 2 cm + (passes - k) 5 cm beyond duration: the rut is committed 1.5 cells behind the wheel
        # and the wheel samples the surface below its centre, and a pass that has left the previous rut at its end
        # (and sinks into fresh soil there) must not spoil the next pass's path up to t = duration; the steady
        # blocks are averaged over the second before t = duration
        beds = [replace(bed, duration=bed.duration + (0.02 + 0.05 * (args.passes - k)) / bed.speed)
                for k in range(1, args.passes + 1)]
    evals = [np.linspace(0.0, b.duration, int(round(b.duration * 200)) + 1) for b in beds]
    progress = None if args.quiet else sys.stderr
    runs = [simulate(b, terrain, te, pass_index=k + 1, max_wall_time=args.max_wall_time, progress=progress)
            for k, (b, te) in enumerate(zip(beds, evals))]
    res = runs[0]
    columns = {c: np.concatenate([r.columns[c] for r in runs]) for c in COLUMNS}
    with open(out_dir / "timeseries.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for k in range(len(columns["t_s"])):
            w.writerow([f"{columns[c][k]:.9g}" for c in COLUMNS])
    tdx = measurement_file({ch: (unit, columns[col]) for col, (ch, unit) in TYDEX_CHANNELS.items()},
                           bed.wheel, bed.soil, getattr(bed.contact, "rheology", None),
                           measid=f"single-wheel {args.soil} {bed.load:g} N {bed.torque:g} N m",
                           comments=(f"rovermob simulate single-wheel, model {args.model}: {res.message}",))
    tydex.write_tydex(out_dir / "timeseries.tdx", tdx)
    plots = _plots(columns, out_dir) if len(columns["t_s"]) else []
    t_end = float(args.duration) if res.status == 0 else (float(res.t[-1]) if len(res.t) else 0.0)
    steady = steady_block(res.columns, t_end) if len(res.t) else None
    validity = comparison_validity(bed, res, t_end)
    summary = {"scenario": "single-wheel", "status": res.status, "message": res.message,
               "inputs": {"soil": args.soil, "wheel": args.wheel, "model": args.model, "load_N": bed.load,
                          "torque_Nm": bed.torque, "duration_s": float(args.duration), "speed_m_s": bed.speed,
                          "drawbar_load_N": bed.drawbar_load,
                          "ramp_time_s": bed.ramp_time, "drop_height_m": bed.drop_height, "passes": args.passes},
               "steady_state": steady, "tpm": tpm, "plots": plots,
               "tpm_comparison": {"valid": validity.valid, "reasons": list(validity.reasons)}}
    if args.passes > 1:
        window = (lambda r: (r.t >= args.duration - 1.0) & (r.t <= args.duration))
        summary["passes"] = [dict(steady_block(r.columns, args.duration), pass_index=k + 1, status=r.status,
                                  rut_depth_m=float(np.mean(r.columns["rut_depth_m"][window(r)])))
                             if len(r.t) else {"pass_index": k + 1, "status": r.status} for k, r in enumerate(runs)]
    # the relative differences only where the comparison is valid (else null: nothing to compare)
    summary["relative_difference"] = {k: (steady[k] - tpm[k]) / abs(tpm[k]) if validity.valid and tpm[k] else None
                                      for k in ("sinkage_m", "slip")}
    strict_json.write_json(out_dir / "summary.json", summary, indent=2)
    if steady is not None:
        print(f"single-wheel: {res.message}; end of run sinkage {steady['sinkage_m']:.6g} m, slip "
              f"{steady['slip']:.4g}; TPM sinkage {tpm['sinkage_m']:.6g} m, slip {tpm['slip']:.4g}; TPM comparison "
              f"{validity.text()}; writing {args.out}")
    else:
        print(f"single-wheel: {res.message}; TPM comparison {validity.text()}; writing {args.out}")
    return 0 if all(r.status >= 0 for r in runs) else 1

