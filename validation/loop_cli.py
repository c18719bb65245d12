"""``rovermob loop DATA --out DIR [--soil NAME] [--folds K] [--plates FILE] [--workers N]``: close the loop on
measured data.

Reads DATA (testbed CSV, or TYDEX ``.tdx``), optionally fits Bekker's moduli to plate tests first, runs
:func:`validation.loop.run_loop` and writes ``DIR/loop.json`` and ``DIR/report.html``. Progress goes to stderr.
"""
from __future__ import annotations

import argparse

from rovers.outdir import add_out_argument, open_output_dir

HELP = "fit the wheel model to measured data, trace the misfit to missing effects, write loop.json + report.html"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``rovermob loop``."""
    parser.add_argument("data", metavar="DATA", help="measured single-wheel data (testbed CSV or TYDEX .tdx) or "
                        "rover-level slope data (CSV with '# rover:' or a slope_deg column: the rover loop)")
    add_out_argument(parser)
    parser.add_argument("--soil", metavar="NAME", default=None,
                        help="start soil from the soil library (default: the file's 'soil' key, else dry_sand)")
    parser.add_argument("--folds", metavar="K", type=int, default=None,
                        help="K of K-fold cross-validation (default 5; rover-level data: K-fold over the slopes)")
    parser.add_argument("--held-out", metavar="SCHEME", default=None, choices=("kfold", "upper_half"),
                        help="rover-level data only: kfold (default; K-fold over the interior slopes) or "
                             "upper_half (the lower half fitted, the upper half predicted)")
    parser.add_argument("--plates", metavar="FILE", default=None,
                        help="plate pressure-sinkage CSV to fit k_c, k_phi, n first ('pavlov' = the embedded "
                             "Pavlov plates); then only c, phi, K are fitted to the wheel")
    parser.add_argument("--fit", metavar="PARAMS", default=None,
                        help="comma-separated baseline parameters to fit (k_eq, n, c, phi, K, a_0, a_1; default "
                             "c,phi,K with --plates, else k_eq,n,c,phi,K)")
    parser.add_argument("--alpha", type=float, default=0.01, help="significance level (default 0.01)")
    parser.add_argument("--max-effects", type=int, default=None,
                        help="stop after this many effects (default 4; rover-level data: 2)")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="worker processes for the independent fits (default: min(2, cores); 1 = in-line)")


def _rover_level(path) -> bool:
    """Whether ``path`` is rover-level data; a file the header check cannot read goes to the single-wheel reader,
    whose error names the line."""
    from validation.rover_measured import is_rover_level_csv

    try:
        return is_rover_level_csv(path)
    except (UnicodeDecodeError, OSError):
        return False


def run(args: argparse.Namespace) -> int:
    """Run the loop and write its outputs; returns 0."""
    import os

    from validation.loop import run_loop, stderr_progress
    from validation.loop_report import write_loop_report
    from validation.measured import read_measured

    if os.path.isfile(args.data) and args.data.lower().endswith(".csv") and _rover_level(args.data):
        from validation.rover_loop_cli import run_rover_level

        return run_rover_level(args, stderr_progress)
    if args.held_out is not None:
        raise ValueError(f"--held-out {args.held_out} applies to rover-level data only; {args.data} is single-wheel "
                         "data (its held-out scheme is K-fold over the points: --folds)")
    if args.folds is None:
        args.folds = 5
    if args.folds < 2:
        raise ValueError(f"--folds = {args.folds} must be >= 2")
    if not 0.0 < args.alpha < 1.0:
        raise ValueError(f"--alpha = {args.alpha} must be in (0, 1)")
    if args.max_effects is None:
        args.max_effects = 4
    if args.max_effects < 0:
        raise ValueError(f"--max-effects = {args.max_effects} must be >= 0")
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers = {args.workers} must be >= 1")
    for flag, value in (("--fit", args.fit), ("--plates", args.plates), ("--soil", args.soil)):
        if value is not None and not value.strip(" ,"):
            raise ValueError(f"{flag} {value!r} names nothing; give a value or leave {flag} out")
    if args.soil is not None:
        import terra

        terra.soils.get(args.soil)  # an unknown name is refused here, before the data is read
    fitted = None
    if args.fit:
        from validation.wheel_model import BASELINE_PARAMETERS

        fitted = tuple(x.strip() for x in args.fit.split(",") if x.strip())
        unknown = [x for x in fitted if x not in BASELINE_PARAMETERS]
        if unknown or not fitted:
            raise ValueError(f"--fit {args.fit!r}: unknown parameter(s) {unknown}; known: "
                             f"{', '.join(BASELINE_PARAMETERS)}")
    data = read_measured(args.data)
    if args.folds > data.n_points:
        raise ValueError(f"--folds = {args.folds} exceeds the {data.n_points} points of {args.data}")
    plates = None
    if args.plates:
        from validation.data import pavlov_plates_path
        from validation.plate_fit import fit_bekker_plates, read_pressure_sinkage_csv

        path = pavlov_plates_path() if args.plates == "pavlov" else args.plates
        if not os.path.exists(path):
            raise ValueError(f"--plates file {path!r} does not exist")
        plates = fit_bekker_plates(read_pressure_sinkage_csv(path))
        stderr_progress(f"loop: plates fitted: {plates!r}")
    if plates is not None and fitted and {"k_eq", "n"} & set(fitted):
        raise ValueError("--fit: k_eq and n come from --plates; fit them only without plates")
    # the output path is checked before the loop runs; loop.json and report.html appear together at the end
    with open_output_dir(args.out, replace=args.replace, command="loop") as out:
        result = run_loop(data, soil=args.soil, plates=plates, folds=args.folds, alpha=args.alpha,
                          max_effects=args.max_effects, fitted=fitted, progress=stderr_progress,
                          workers=args.workers)
        paths = write_loop_report(result, out.path, plates=plates)
    paths = {name: os.path.join(args.out, name) for name in paths}
    stderr_progress(f"loop: effects added {list(result.effects_added) or 'none'}; wrote {paths['loop.json']} and "
                    f"{paths['report.html']} ({result.runtime_s:.1f} s)")
    return 0
