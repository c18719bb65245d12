"""``rovermob loop DATA --out DIR`` on rover-level data (:func:`validation.rover_measured.is_rover_level_csv`):
the rover loop (:mod:`validation.rover_loop`), its ``loop.json`` and ``report.html``.

Options of the single-wheel loop that mean nothing here (``--folds``: the held-out scheme is the upper half of
the slopes; ``--plates``, ``--fit``: the rover loop fits phi and K) are refused, as are a wrong rover name and
too few slopes to split, before any work.
"""
from __future__ import annotations

import os

from rovers.outdir import open_output_dir
from validation.rover_loop import rover_loop_setup, run_rover_loop
from validation.rover_loop_report import write_rover_loop_report
from validation.parallel import resolve_workers
from validation.rover_measured import read_rover_level_csv

__all__ = ["run_rover_level", "DEFAULT_MAX_EFFECTS"]

#: effects the rover loop adds at most unless ``--max-effects`` says otherwise
DEFAULT_MAX_EFFECTS = 2


def run_rover_level(args, say) -> int:
    """Run the rover loop for parsed ``rovermob loop`` options ``args``; ``say`` prints progress. Returns 0.

    Examples
    --------
    Through the command line (minutes on the Scarecrow file); a single-wheel option is refused at once:

    >>> import contextlib, io
    >>> from rovers.cli import main
    >>> from validation.data import heverly_slip_path
    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     code = main(["loop", heverly_slip_path(), "--out", "unused_out", "--folds", "3"])
    >>> code, "--folds 3 does not apply to rover-level data" in err.getvalue()
    (2, True)
    """
    for flag, value in (("--folds", args.folds), ("--plates", args.plates), ("--fit", args.fit)):
        if value is not None:
            raise ValueError(f"{flag} {value!r} does not apply to rover-level data ({args.data}): the rover loop "
                             "fits phi and K and holds out the upper half of the slopes; leave it out")
    max_effects = DEFAULT_MAX_EFFECTS if args.max_effects is None else args.max_effects
    resolve_workers(args.workers)
    data = read_rover_level_csv(args.data)
    # the options and the data checked before the output path and before any fit
    rover_loop_setup(data, args.soil, args.alpha, max_effects=max_effects)
    with open_output_dir(args.out, replace=args.replace, command="loop") as out:
        result = run_rover_loop(data, args.soil, alpha=args.alpha, max_effects=max_effects,
                                workers=args.workers, progress=say)
        paths = write_rover_loop_report(result, out.path)
    paths = {name: os.path.join(args.out, name) for name in paths}
    say(f"loop (rover level): effects added {list(result.effects_added) or 'none'}; held-out RMS slip "
        f"{result.baseline_held_out.rms_slip:.4f} -> {result.final_held_out.rms_slip:.4f}; wrote "
        f"{paths['loop.json']} and {paths['report.html']} ({result.runtime_s:.1f} s)")
    return 0
