"""The project's packages at an earlier revision, importable beside the present ones (a baseline in one process).

``load(rev)`` exports ``terra``, ``mbs`` and ``rovers`` at git revision ``rev`` of this checkout into a temporary
directory as ``terra_baseline``, ``mbs_baseline`` and ``rovers_baseline`` (their absolute imports of each other
renamed, nothing else changed), puts it on ``sys.path`` and returns the three modules. A benchmark then times the
code before and after a change alternately in the same process, under the same machine load. Needs git and the
revision in this repository's history; the directory is removed at exit.

Usage (in a benchmark): ``terra_old, mbs_old, rovers_old = baseline_packages.load("8f4ed87")``.
"""
from __future__ import annotations

import atexit
import importlib
import io
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

#: the packages exported, in the order returned
PACKAGES = ("terra", "mbs", "rovers")
SUFFIX = "_baseline"
ROOT = Path(__file__).resolve().parent.parent

_IMPORT = re.compile(r"\b(from|import)\s+(" + "|".join(PACKAGES) + r")\b(?!\w)")
_RESOURCE = re.compile(r"""resources\.files\(["'](""" + "|".join(PACKAGES) + r""")["']\)""")
#: modules imported by name (``importlib.import_module(f"rovers.{name}")`` in older revisions)
_BY_NAME = re.compile(r"""(import_module\(f?["'])(""" + "|".join(PACKAGES) + r""")\.""")


def _rename(text: str) -> str:
    """Absolute imports of the exported packages, modules imported by name and their package resources, under the
    baseline names.

    >>> _rename("import terra"), _rename("from mbs.build import build_system")
    ('import terra_baseline as terra', 'from mbs_baseline.build import build_system')
    >>> _rename('importlib.import_module(f"rovers.{name}")')
    'importlib.import_module(f"rovers_baseline.{name}")'
    """
    def imported(match):
        keyword, package = match.group(1), match.group(2)
        if keyword == "import":   # `import terra` -> `import terra_baseline as terra` (attribute use unchanged)
            return f"import {package}{SUFFIX} as {package}"
        return f"from {package}{SUFFIX}"

    text = re.sub(r"\bimport\s+(" + "|".join(PACKAGES) + r")\.(\w+)", lambda m: f"import {m.group(1)}{SUFFIX}.{m.group(2)}",
                  text)
    text = _IMPORT.sub(imported, text)
    text = _BY_NAME.sub(lambda m: f"{m.group(1)}{m.group(2)}{SUFFIX}.", text)
    return _RESOURCE.sub(lambda m: f'resources.files("{m.group(1)}{SUFFIX}")', text)


def load(rev: str):
    """(terra, mbs, rovers) at git revision ``rev`` as the modules ``terra_baseline``, ``mbs_baseline``,
    ``rovers_baseline``."""
    if not re.fullmatch(r"[0-9A-Za-z_./~^-]+", rev):
        raise ValueError(f"revision {rev!r} is not a plain git revision name")
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", rev, *PACKAGES],
                             capture_output=True, check=True).stdout
    target = Path(tempfile.mkdtemp(prefix="rovermob-baseline-"))
    atexit.register(shutil.rmtree, target, ignore_errors=True)
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(target, filter="data")
    for package in PACKAGES:
        (target / package).rename(target / f"{package}{SUFFIX}")
    for path in target.rglob("*.py"):
        path.write_text(_rename(path.read_text(encoding="utf-8")), encoding="utf-8")
    sys.path.insert(0, str(target))
    return tuple(importlib.import_module(f"{package}{SUFFIX}") for package in PACKAGES)
