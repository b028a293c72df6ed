"""Redistribution modes are read through their catalog row (core/catalog.py ``Mode``: curves,
length, goal), never by their name: a new mode is a row (and its formula), not a hunt through
the files that used to compare ``mode == "length"``."""

import ast
import pathlib

import pytest

from TrussWorkbench.core import catalog
from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.spec import parse_spec

SOURCE = pathlib.Path(__file__).resolve().parents[2] / "TrussWorkbench"
SQUARE = [("0", "t", "0"), ("t", "1", "0"), ("1", "1-t", "0"), ("1-t", "0", "0")]


def _names_mode(node):
    """True for an expression that reads a mode: mode, s.mode, obj.Mode, r.mode ..."""
    if isinstance(node, ast.Name):
        return node.id.lower() == "mode"
    if isinstance(node, ast.Attribute):
        return node.attr.lower() == "mode"
    return False


def name_comparisons():
    """file:line of every ``<mode> == / != / in "<a mode name>"`` outside the catalog."""
    found = []
    for path in sorted(SOURCE.rglob("*.py")):
        if path.name == "catalog.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Compare):
                continue
            sides = [node.left] + list(node.comparators)
            constants = [s.value for s in sides if isinstance(s, ast.Constant)]
            for s in sides:
                if isinstance(s, (ast.Tuple, ast.List, ast.Set)):
                    constants += [e.value for e in s.elts if isinstance(e, ast.Constant)]
            if any(_names_mode(s) for s in sides) and \
                    any(c in catalog.MODES for c in constants if isinstance(c, str)):
                found.append(f"{path.relative_to(SOURCE)}:{node.lineno}")
    return found


def test_no_source_file_branches_on_a_mode_name():
    assert name_comparisons() == []


def test_the_walk_finds_a_comparison_it_should():
    # the check must be able to fail: the pattern it looks for, parsed the same way
    tree = ast.parse('if settings.mode == "length":\n    pass\n')
    compare = tree.body[0].test
    assert _names_mode(compare.left) and compare.comparators[0].value in catalog.MODES


def test_rows_declare_what_the_code_branches_on():
    rows = {row.name: (row.curves, row.length, row.takes_length) for row in catalog.MODES}
    assert rows == {"none": (False, False, False), "uniform": (True, False, False),
                    "length": (True, True, True), "length-start-mean": (True, True, False)}
    assert catalog.curve_modes() == '"uniform" or "length" or "length-start-mean"'
    assert catalog.MODES["length"].goal.format(length=1.5) == "prescribed length 1.5"
    assert catalog.MODES["none"].weight(800.0) == 0.0
    assert catalog.MODES["uniform"].weight(800.0) == 800.0
    assert catalog.MODES["uniform"].target(2.0) is None
    assert catalog.MODES["length"].target(2.0) == 2.0


def spec_with(redistribution, flow=None):
    sides = [{"x": x, "y": y, "z": z, "range": [0, 1]} for x, y, z in SQUARE]
    data = {"units": "m", "boundary": {"sides": sides}, "mesh": {"divisions": [3, 2]},
            "redistribution": redistribution}
    if flow:
        data["flow"] = flow
    return parse_spec(data, "t.toml")


def test_spec_messages_name_the_modes_from_the_rows():
    with pytest.raises(SpecError, match='set mode = "uniform" or "length"'):
        spec_with({"mode": "none", "omega": 800})
    with pytest.raises(SpecError, match='only used with mode = "length" \\(mode is "uniform"\\)'):
        spec_with({"mode": "uniform", "omega": 800, "length": 0.2})
    with pytest.raises(SpecError, match='remeshes along curves: set redistribution.mode = '
                                        '"uniform" or "length" or "length-start-mean" '
                                        '\\(mode "none"'):
        spec_with({"mode": "none"}, {"method": "two-phase"})
    spec = spec_with({"mode": "length", "omega": 800, "length": 0.3})
    assert spec.redistribution.length == 0.3
