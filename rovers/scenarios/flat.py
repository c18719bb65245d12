"""``rovermob simulate flat``: drive straight on flat soft soil at a commanded speed (default 0.05 m/s).

The middle and rear wheels run in the ruts left by the wheels ahead, or partly over them (multipass, the terrain
remembers; a wheel reads the ruts across its width).
Checks: a symmetric rover keeps its heading within 1 deg and its roll within 0.5 deg.
"""
from __future__ import annotations

from rovers.scenarios import common

HELP = "drive straight on flat soft soil at a commanded speed (multipass: rear wheels in the front ruts)"


def add_arguments(parser):
    common.add_common_arguments(parser, duration=10.0)


def run(args):
    return common.run_cli(args, "flat")
