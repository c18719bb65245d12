"""The ``rovermob`` command line: one dispatcher, one module per subcommand.

Each subcommand lives in the package that owns its capability and exposes three names:

``HELP``
    one-line description shown by ``rovermob --help``;
``add_arguments(parser)``
    adds its options to an :class:`argparse.ArgumentParser`;
``run(args) -> int``
    does the work and returns the process exit code.

Subcommand modules import heavy dependencies (sympy, matplotlib) inside ``run`` so that ``rovermob --help``
stays fast. A subcommand whose module has not landed yet is listed as such instead of failing.
"""
from __future__ import annotations

import argparse
import importlib
import sys

#: subcommand name -> module implementing it (``HELP``, ``add_arguments``, ``run``)
SUBCOMMANDS: dict[str, str] = {
    "tpm": "terra.cli",
    "simulate": "rovers.simulate_cli",
    "sweep": "rovers.sweep_cli",
    "derive": "mbs.cli",
    "loop": "validation.loop_cli",
    "validate": "validation.validate_cli",
}


class UsageError(ValueError):
    """Bad command-line input; printed as ``rovermob <command>: error: ...`` with exit code 2.

    A subclass of ValueError, so a subcommand may raise either: :func:`main` treats both alike.

    Examples
    --------
    >>> try:
    ...     raise UsageError("--workers must be >= 1, got 0")
    ... except ValueError as exc:
    ...     print(f"rovermob sweep: error: {exc}")
    rovermob sweep: error: --workers must be >= 1, got 0
    """


def _load(module_name: str):
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name == module_name:  # the subcommand itself has not landed; a missing dependency re-raises
            return None
        raise


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, one subparser per entry of :data:`SUBCOMMANDS`.

    Examples
    --------
    Each parsed command carries the module that runs it:

    >>> parser = build_parser()
    >>> args = parser.parse_args(["sweep", "slope", "--out", "out_dir", "--angles", "0:10:5"])
    >>> args._name, args._module.__name__, args.angles, args.rover
    ('sweep', 'rovers.sweep_cli', '0:10:5', 'mer')

    An unknown option is rejected by argparse with exit code 2 (message on stderr):

    >>> import contextlib, io
    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     try:
    ...         parser.parse_args(["sweep", "slope", "--out", "out_dir", "--bogus"])
    ...     except SystemExit as exc:
    ...         print("exit code", exc.code)
    exit code 2
    >>> "unrecognized arguments: --bogus" in err.getvalue()
    True
    """
    parser = argparse.ArgumentParser(
        prog="rovermob",
        description="Planetary rover mobility on soft soil: terramechanics, multibody dynamics, validation.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name in SUBCOMMANDS.items():
        module = _load(module_name)
        if module is None:
            p = sub.add_parser(name, help="(not available in this version)")
            p.set_defaults(_module=None, _name=name)
            continue
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(_module=module, _name=name)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``rovermob`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    if args._module is None:
        print(f"rovermob: the '{args._name}' command is not available in this version", file=sys.stderr)
        return 2
    try:
        return int(args._module.run(args) or 0)
    except (UsageError, ValueError) as exc:
        print(f"rovermob {args._name}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
