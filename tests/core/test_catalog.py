"""The catalog (core/catalog.py) is the one declaration of every choice: the spec, the core's
dispatch and docs/choices.md read it, and an unknown name is one line listing the names."""

import os
import sys

import numpy as np
import pytest

from TrussWorkbench.core import catalog
from TrussWorkbench.core.errors import MeshError, SpecError, TrussError
from TrussWorkbench.core.layouts.boundary import formula_side
from TrussWorkbench.core.layouts.limits import patch_vertices
from TrussWorkbench.core.layouts.patch import MAKERS
from TrussWorkbench.spec import parse_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SQUARE = [("0", "t", "0"), ("t", "1", "0"), ("1", "1-t", "0"), ("1-t", "0", "0")]


def square_sides():
    return [formula_side(*xyz, (0, 1), f"side {k + 1}") for k, xyz in enumerate(SQUARE)]


def spec_of(pattern=None, truss="", units="m"):
    sides = [{"x": x, "y": y, "z": z, "range": [0, 1]} for x, y, z in SQUARE]
    mesh = {"divisions": [3, 2]}
    if pattern:
        mesh["pattern"] = pattern
    data = {"units": units, "boundary": {"sides": sides}, "mesh": mesh}
    if truss:
        data["truss"] = truss
    return parse_spec(data, "t.toml")


def test_docs_page_is_the_catalog():
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    try:
        from write_choices_doc import choices_markdown
    finally:
        sys.path.pop(0)
    with open(os.path.join(ROOT, "docs", "choices.md"), encoding="utf-8") as stream:
        assert stream.read() == choices_markdown(), \
            "docs/choices.md is out of date: run /usr/bin/python3 tools/write_choices_doc.py"


def test_unknown_name_is_one_line_listing_the_names():
    with pytest.raises(MeshError) as raised:
        catalog.PATTERNS.check("hexagon", "mesh.pattern", MeshError)
    names = ", ".join(row.name for row in catalog.PATTERNS)
    assert str(raised.value) == f"mesh.pattern = 'hexagon' must be one of {names}"
    with pytest.raises(TrussError, match="redistribution.mode = 5 must be one of none,"):
        catalog.MODES.check(5)
    assert catalog.MODES.check("length") == "length"


@pytest.mark.parametrize("row", [r for r in catalog.PATTERNS if r.topology == "disk"],
                         ids=lambda r: r.name)
def test_disk_pattern_rows_match_their_lattice(row):
    """What the catalog says of a pattern holds for the patch its maker lays out: the families
    offered exist, the vertex bound of the size check bounds the count, the lattice's (u, v)
    sit on the steps_per_division grid the Bezier reference is refined by."""
    for n, m in ((1, 1), (3, 2), (5, 7)):
        patch = MAKERS[row.name](square_sides(), (n, m), "coons")
        assert patch.pattern == row.name
        assert set(row.families) <= set(patch.families), (row.families, patch.families)
        assert set(row.default_families) <= set(row.families)
        assert patch.mesh.vertex_count <= patch_vertices((n, m), row.name)
        steps = np.asarray(patch.uv) * [n * row.steps_per_division, m * row.steps_per_division]
        np.testing.assert_allclose(steps, np.rint(steps), atol=1e-12)


def test_spec_reads_defaults_and_choices_from_the_catalog():
    spec = spec_of()
    assert spec.mesh.pattern == catalog.PATTERNS.default == "grid"
    assert spec.redistribution.families == catalog.PATTERNS["grid"].default_families
    assert (spec.flow.time_step, spec.flow.steps) == (catalog.TIME_STEP, catalog.STEPS)
    defaults = catalog.TRUSS_DEFAULTS
    # units m: the mm defaults / 1000 (node_diameter is at least 2.5 x the diameter)
    assert spec.truss.diameter == pytest.approx(defaults.diameter / 1000, rel=1e-15)
    assert spec.truss.wall == pytest.approx(defaults.wall / 1000, rel=1e-15)
    assert spec.truss.node_diameter == pytest.approx(defaults.node_diameter / 1000, rel=1e-15)
    assert spec.truss.group_tolerance == pytest.approx(defaults.group_tolerance / 1000,
                                                       rel=1e-15)
    with pytest.raises(SpecError, match="mesh.pattern must be one of grid, diamond, "
                                        "grid-alternating;"):
        spec_of("hexagon")


def test_every_spec_choice_is_a_catalog_name():
    """A spec accepts exactly the catalog's names (the annulus pattern needs an annulus)."""
    for row in catalog.PATTERNS:
        if row.topology == "disk":
            assert spec_of(row.name).mesh.pattern == row.name
    for profile in catalog.PROFILES.names:
        assert spec_of(truss={"profile": profile}).truss.profile == profile
    with pytest.raises(SpecError, match="truss.profile must be one of tube, rod"):
        spec_of(truss={"profile": "I-beam"})


@pytest.mark.parametrize("value, words", [
    (5e-324, "5e-324 must be at least 1e-09"),
    (1.5, "1.5 is dimensionless (geometry scaled to unit size) and must be at most 1;"),
])
def test_one_time_step_limit_for_the_spec_and_the_solver(value, words):
    """The spec and the solver refuse a time step with the same line (catalog.check_time_step);
    the TimeStep property's range reaches beyond the limit so that a typo meets that line
    instead of a silent clamp (checked with FreeCAD in tests/freecad/test_bad_input_objects)."""
    from TrussWorkbench.core.errors import SolverError
    from TrussWorkbench.core.solvers.flow import FlowSettings, _check_settings
    sides = [{"x": x, "y": y, "z": z, "range": [0, 1]} for x, y, z in SQUARE]
    data = {"boundary": {"sides": sides}, "mesh": {"divisions": [3, 2]},
            "flow": {"time_step": value}}
    with pytest.raises(SpecError) as spec_error:
        parse_spec(data, "t.toml")
    with pytest.raises(SolverError) as solver_error:
        _check_settings(FlowSettings(time_step=value), None)
    assert f"flow.time_step {words}" in str(spec_error.value)
    assert str(solver_error.value) in str(spec_error.value)
    assert catalog.check_time_step(catalog.MAX_TIME_STEP) == 1.0
    assert catalog.MIN_TIME_STEP < catalog.TIME_STEP < catalog.MAX_TIME_STEP \
        < catalog.TIME_STEP_PROPERTY_MAX
