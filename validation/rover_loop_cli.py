"""``rovermob loop DATA --out DIR`` on rover-level data (:func:`validation.rover_measured.is_rover_level_csv`):
the rover loop (:mod:`validation.rover_loop`), its ``loop.json`` and ``report.html``.

``--folds K`` is the K of the K-fold over the slopes, ``--held-out upper_half`` the other scheme
(:mod:`validation.rover_loop`). Options of the single-wheel loop that mean nothing here (``--plates``, ``--fit``:
the rover loop fits phi and K, and k_phi with sinkage data) are refused, as are a wrong rover name and too few
slopes to split, before any work.
"""
from __future__ import annotations

import os

from rovers.outdir import open_output_dir
from validation.rover_diagnosis import unexplained_sentence
from validation.rover_indication import indication
from validation.rover_loop import FOLDS, rover_loop_setup, run_rover_loop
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
    ...     code = main(["loop", heverly_slip_path(), "--out", "unused_out", "--plates", "pavlov"])
    >>> code, "--plates 'pavlov' does not apply to rover-level data" in err.getvalue()
    (2, True)
    """
    for flag, value in (("--plates", args.plates), ("--fit", args.fit)):
        if value is not None:
            raise ValueError(f"{flag} {value!r} does not apply to rover-level data ({args.data}): the rover loop "
                             "fits phi and K (and k_phi when the file has sinkage); leave it out")
    scheme = args.held_out or "kfold"
    folds = FOLDS if args.folds is None else args.folds
    max_effects = DEFAULT_MAX_EFFECTS if args.max_effects is None else args.max_effects
    resolve_workers(args.workers)
    data = read_rover_level_csv(args.data)
    # the options and the data checked before the output path and before any fit
    rover_loop_setup(data, args.soil, args.alpha, max_effects=max_effects, held_out=scheme, folds=folds)
    with open_output_dir(args.out, replace=args.replace, command="loop") as out:
        result = run_rover_loop(data, args.soil, alpha=args.alpha, max_effects=max_effects,
                                workers=args.workers, progress=say, held_out=scheme, folds=folds)
        paths = write_rover_loop_report(result, out.path)
    paths = {name: os.path.join(args.out, name) for name in paths}
    ind = indication(result)
    if ind is not None:
        say(f"loop (rover level): {ind.sentence()}")
    say(f"loop (rover level): {unexplained_sentence(result.final_diagnosis)}")
    say(f"loop (rover level): effects added {list(result.effects_added) or 'none'}; held-out RMS slip "
        f"{result.baseline_held_out.rms_slip:.4f} -> {result.final_held_out.rms_slip:.4f}; wrote "
        f"{paths['loop.json']} and {paths['report.html']} ({result.runtime_s:.1f} s)")
    return 0
