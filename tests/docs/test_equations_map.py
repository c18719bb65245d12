"""docs/equations.md stays true: every function and test it names exists, and every public function of the
law modules appears in it."""
import importlib
import inspect
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).parents[2]
TABLE = (ROOT / "docs" / "equations.md").read_text(encoding="utf-8")
ROWS = [line for line in TABLE.splitlines() if line.startswith("| ") and not line.startswith("| Eq. |")
        and not line.startswith("| name |")]

#: modules that implement equations; each public function must have a row
LAW_MODULES = ["terra.pressure_sinkage", "terra.bekker_law", "terra.slip", "terra.shear_displacement", "terra.shear",
               "terra.stress_distribution", "terra.contact", "terra.steady_state", "terra.rigid_ground",
               "terra.rheology", "terra.rheology_curves", "terra.rheology_fit",
               "terra.multipass", "terra.cell_reading", "terra.lateral", "terra.batch_contact", "terra.quadrature",
               "terra.combined_shear", "terra.repetitive_shear", "terra.transient_shear", "terra.slip_sinkage",
               "terra.bulldozing", "terra.grousers", "terra.contact_frame", "validation.effects",
               "validation.effect_laws", "validation.dependence"]


def _cell(row, k):
    return [c.strip() for c in row.strip("|").split(" | ")][k]


def _names(cell):
    return re.findall(r"`([A-Za-z_][\w.]*)`", cell)


def _tests(cell):
    return re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", cell)


def test_table_has_every_paper_equation():
    numbers = {_cell(row, 0) for row in ROWS}
    assert {str(k) for k in range(1, 25)} <= numbers


@pytest.mark.parametrize("row", ROWS, ids=[_cell(r, 0)[:40] for r in ROWS])
def test_every_named_function_and_test_exists(row):
    functions = [n for n in _names(_cell(row, 3)) if "." in n]
    assert functions, f"row without an implementing function: {row[:80]}"
    for dotted in functions:
        module_name, _, attr = dotted.rpartition(".")
        module = importlib.import_module(module_name)
        assert callable(getattr(module, attr, None)), f"{dotted} does not exist"
    tests = _tests(_cell(row, 4))
    assert tests, f"row without a test: {row[:80]}"
    for path, name in tests:
        source = (ROOT / path).read_text(encoding="utf-8")
        assert re.search(rf"^def {name}\(", source, re.M), f"{path}::{name} does not exist"


@pytest.mark.parametrize("module_name", LAW_MODULES)
def test_every_public_function_of_a_law_module_is_in_the_table(module_name):
    module = importlib.import_module(module_name)
    public = [name for name, obj in vars(module).items()
              if inspect.isfunction(obj) and obj.__module__ == module_name and not name.startswith("_")]
    listed = {n for row in ROWS for n in _names(_cell(row, 3))}
    missing = [f"{module_name}.{name}" for name in public if f"{module_name}.{name}" not in listed]
    assert not missing, f"law functions missing from docs/equations.md: {missing}"
