"""``rovermob validate --out DIR``: the validation report, one self-contained HTML page and ``report.json``.

Sections, top to bottom: soil parameters and provenance; terra checked against its equations; the measured
single-wheel data against the model and the loop's findings; the dynamic single-wheel testbed against the
standalone TPM (Figs. 8-11); MER against RCL-E (flat soil, slope performance, driveaway, tip-over); the
derivation summary. A section whose capability has not landed (module missing, NotImplementedError) says so;
a section that fails is reported with its error and the exit code is 1, the rest of the report is still written.
Progress goes to stderr. Everything runs on embedded data and defaults.
"""
from __future__ import annotations

import argparse

from rovers.outdir import add_out_argument, open_output_dir

HELP = "write the validation report (report.html with inline plots, report.json) to --out"

#: (key, title, "module:function") in report order
SECTIONS = (
    ("soil", "1. Soil parameters and provenance", "validation.report_terra:soil_section"),
    ("terra", "2. terra checked against the equations", "validation.report_terra_laws:terra_section"),
    ("measured", "3. Measured single-wheel data vs model, and the loop", "validation.report_terra:measured_section"),
    ("selftest", "3b. The loop on synthetic data with hidden effects", "validation.loop_selftest:selftest_section"),
    ("single_wheel", "4. Dynamic single-wheel testbed vs standalone TPM (Figs. 8-11)",
     "validation.report_rovers:single_wheel_section"),
    ("rovers", "5. MER vs RCL-E: flat soil, slope performance, driveaway, tip-over",
     "validation.report_rovers:rovers_section"),
    ("rover_level", "5b. Rover-level validation: Scarecrow on Dumont Dunes",
     "validation.report_rovers:rover_level_section"),
    ("derivation", "6. Derivation summary (mbs)", "validation.report_derivation:derivation_section"),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``rovermob validate``."""
    add_out_argument(parser)
    parser.add_argument("--folds", type=int, default=5, metavar="K", help="K-fold CV of the loop (default 5)")
    parser.add_argument("--dynamic", action=argparse.BooleanOptionalAction, default=True,
                        help="run the coupled rover simulations of section 5 (slope sweep and tilt tables "
                             "of both rovers, about a minute; default on, --no-dynamic leaves them out)")
    parser.add_argument("--dynamic-duration", type=float, default=10.0, metavar="S",
                        help="simulated time of each dynamic slope run, s (default 10)")
    parser.add_argument("--only", metavar="KEYS", default=None,
                        help=f"comma-separated subset of sections ({', '.join(k for k, _, _ in SECTIONS)})")


def selected_sections(only: str | None) -> list[str]:
    """The section keys chosen by ``--only`` (None: every section); raises ValueError for an empty or unknown key.

    Examples
    --------
    >>> selected_sections("terra, soil")
    ['terra', 'soil']
    >>> selected_sections("")
    Traceback (most recent call last):
    ...
    ValueError: --only '' names no section; give one or more of soil, terra, measured, selftest, single_wheel,
    rovers, rover_level, derivation (or leave --only out for all)
    """
    keys = [k for k, _, _ in SECTIONS]
    if only is None:
        return keys
    chosen = [k.strip() for k in only.split(",")]
    if not any(chosen) or "" in chosen:
        raise ValueError(f"--only {only!r} names no section; give one or more of {', '.join(keys)} "
                         "(or leave --only out for all)")
    for k in chosen:
        if k not in keys:
            raise ValueError(f"--only: unknown section {k!r}; known: {', '.join(keys)}")
    return chosen


def _run_section(spec: str, ctx: dict):
    import importlib

    from validation.report_terra import NotLanded

    mod_name, fn_name = spec.split(":")
    try:
        fn = getattr(importlib.import_module(mod_name), fn_name)
        parts, data = fn(ctx)
        return "ok", parts, data, None
    except (NotLanded, NotImplementedError, ModuleNotFoundError) as exc:
        return "not_available", None, None, f"{type(exc).__name__}: {exc}"


def build_report(args, say) -> tuple[dict, str]:
    """Run every section; returns (report.json content, HTML text).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of :func:`add_arguments` (``--only`` selects sections).
    say : callable(str)
        Progress messages.

    Returns
    -------
    doc : dict
        report.json content: ``sections`` (status, seconds, data of each), ``runtime_s``, ``generated``, ``python``.
    text : str
        The HTML page.

    Raises
    ------
    ValueError
        For an unknown key in ``--only``.

    Examples
    --------
    >>> import argparse
    >>> parser = argparse.ArgumentParser()
    >>> add_arguments(parser)
    >>> messages = []
    >>> doc, text = build_report(parser.parse_args(["--out", "unused", "--only", "terra"]), messages.append)
    >>> list(doc["sections"]), doc["sections"]["terra"]["status"], len(messages)
    (['terra'], 'ok', 2)
    >>> "<h2 id='terra'>2. terra checked against the equations</h2>" in text
    True
    """
    import datetime
    import platform
    import time
    import traceback

    from validation import html as H

    only = selected_sections(args.only)
    ctx = {"progress": say, "folds": args.folds, "dynamic": args.dynamic, "dynamic_duration": args.dynamic_duration}
    body, summary, doc = [], [], {"sections": {}}
    t_all = time.perf_counter()
    chosen = [s for s in SECTIONS if s[0] in only]
    for i, (key, title, spec) in enumerate(chosen, start=1):
        say(f"validate: [{i}/{len(chosen)}] {title}")
        t0 = time.perf_counter()
        try:
            status, parts, data, why = _run_section(spec, ctx)
        except Exception as exc:  # a failing section is reported, the report goes on
            traceback.print_exc()
            status, parts, data, why = "error", None, None, f"{type(exc).__name__}: {exc}"
        dt = time.perf_counter() - t0
        body.append(f"<h2 id='{key}'>{H.html.escape(title)}</h2>")
        if status == "ok":
            body += parts
        elif status == "not_available":
            body.append(H.notice(f"Not available yet: this capability has not landed in this version ({why})."))
        else:
            body.append(H.notice(f"This section FAILED: {why}. See stderr for the traceback."))
        summary.append([title, status, dt])
        doc["sections"][key] = {"title": title, "status": status, "seconds": dt, "reason": why, "data": data}
        say(f"validate: [{i}/{len(chosen)}] {status} in {dt:.1f} s")
    doc["runtime_s"] = time.perf_counter() - t_all
    doc["generated"] = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    doc["python"] = platform.python_version()
    head = [H.paragraph(f"Generated {doc['generated']} by rovermob validate (Python {doc['python']}), total "
                        f"{doc['runtime_s']:.0f} s. Read top to bottom; each plot's caption says what to see."),
            H.table(["section", "status", "time [s]"], summary, "Sections.")]
    return doc, H.page("rovermob validation report", head + body)


def run(args: argparse.Namespace) -> int:
    """Write DIR/report.html and DIR/report.json; exit code 1 if a section failed."""
    import math
    import os
    import sys

    from rovers import strict_json
    from validation.loop_report import json_ready

    if args.folds < 2:
        raise ValueError(f"--folds = {args.folds} must be >= 2")
    if not (args.dynamic_duration > 0 and math.isfinite(args.dynamic_duration)):
        raise ValueError(f"--dynamic-duration = {args.dynamic_duration} s must be a finite number > 0")
    selected_sections(args.only)

    def say(msg):
        print(msg, file=sys.stderr, flush=True)

    # the output path is checked before any section runs; report.html and report.json appear together at the end
    with open_output_dir(args.out, replace=args.replace, command="validate") as out:
        doc, text = build_report(args, say)
        with open(os.path.join(out.path, "report.html"), "w", encoding="utf-8") as fh:
            fh.write(text)
        strict_json.write_json(os.path.join(out.path, "report.json"), json_ready(doc), indent=1)
    failed = [k for k, v in doc["sections"].items() if v["status"] == "error"]
    say(f"validate: wrote {args.out}/report.html and report.json in {doc['runtime_s']:.0f} s"
        + (f"; FAILED sections: {failed}" if failed else ""))
    return 1 if failed else 0

