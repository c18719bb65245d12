"""docs/derivations/*.md are what ``rovermob derive ROVER --markdown FILE`` writes today (byte for byte)."""
from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from mbs import cli

DOCS = Path(__file__).resolve().parents[2] / "docs" / "derivations"

#: committed file -> the command-line arguments that generate it (as in docs/derivations/README.md)
CASES = {
    "planar_rocker_bogie.md": ["planar_rocker_bogie", "--full"],
    "mer.md": ["mer"],
    "rcle.md": ["rcle"],
    "scarecrow.md": ["scarecrow"],
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_committed_derivation_is_current(name, tmp_path):
    parser = argparse.ArgumentParser()
    cli.add_arguments(parser)
    out = tmp_path / name
    args = parser.parse_args([CASES[name][0], "--markdown", str(out)] + CASES[name][1:])
    assert cli.run(args) == 0
    fresh, committed = out.read_bytes(), (DOCS / name).read_bytes()
    assert fresh == committed, (f"docs/derivations/{name} is stale: regenerate it with "
                                f"`rovermob derive {' '.join(CASES[name])} --markdown docs/derivations/{name}`")


def test_readme_lists_every_generated_file():
    readme = (DOCS / "README.md").read_text()
    for name, argv in CASES.items():
        assert f"rovermob derive {argv[0]} --markdown docs/derivations/{name}" in readme
