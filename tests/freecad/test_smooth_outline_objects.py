"""Smooth closed outlines in FreeCAD (issue 16): a circle or an ellipse sketch as one loop
(``Sides = 1``) or cut into ``Sides`` arcs by the rule of a spec's ``boundary.split``
(core/loops.loop_corners), and `run` of the split specs.

Truths: an ellipse of semi-axes 6000 and 4000 mm cut into 4 equal arcs from the sketch's start
(6000, 0) has its corners at the ends of the axes (symmetry); a flat disk's truss has the area
of the polygon of its boundary nodes, all on the circle."""

import os

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import Part  # noqa: E402
import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.document.geometry import as_array  # noqa: E402
from spec_runs import run_report  # noqa: E402  (tests/freecad/spec_runs.py)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUTLINES = os.path.join(ROOT, "tests", "data", "outlines")


def ellipse_sketch(doc, a, b, name):
    sketch = doc.addObject("Sketcher::SketchObject", name)
    if a == b:
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), a))
    else:
        sketch.addGeometry(Part.Ellipse(FreeCAD.Vector(a, 0, 0), FreeCAD.Vector(0, b, 0),
                                        FreeCAD.Vector(0, 0, 0)))
    doc.recompute()
    return sketch


def solved(doc, boundary, spacing=1000.0):
    patch = tw.make_patch(boundary, pattern="diamond", spacing=spacing)
    network = tw.make_network(patch, families=["diagonals", "antidiagonals"])
    solver = tw.make_form_finding(patch, network, mode="length", length=spacing, omega=800,
                                  steps=300, method="two-phase", refine=2)
    doc.recompute()
    for obj in (boundary, patch, network, solver):
        assert obj.isValid() and obj.Status.startswith("OK"), (obj.Label, obj.Status)
    names = list(solver.FamilyNames)
    for family in ("diagonals", "antidiagonals"):
        k = names.index(family)
        assert solver.FamilyMembers[k] > 20
        assert solver.FamilyMaxRelDev[k] < 1e-9
        assert abs(solver.FamilyMean[k] - spacing) < 1e-6
    return patch, solver


@pytest.mark.parametrize("sides", [4, 6])
def test_an_ellipse_sketch_is_cut_into_equal_arcs(doc, sides):
    sketch = ellipse_sketch(doc, 6000.0, 4000.0, "Ellipse")
    boundary = tw.make_boundary(doc, [sketch], sides=sides)
    doc.recompute()
    assert boundary.isValid() and boundary.SideCount == sides, boundary.Status
    points, offsets = as_array(boundary.SidePoints), list(boundary.SideOffsets)
    lengths = np.array([np.linalg.norm(np.diff(points[a:b], axis=0), axis=1).sum()
                        for a, b in zip(offsets, offsets[1:])])
    step = np.linalg.norm(np.diff(points, axis=0), axis=1).max()
    assert np.allclose(lengths, lengths.sum() / sides, atol=2 * step), lengths
    corners = as_array(boundary.CornerPoints)
    if sides == 4:
        expected = [(6000, 0, 0), (0, 4000, 0), (-6000, 0, 0), (0, -4000, 0)]
        for corner in expected:
            assert np.min(np.linalg.norm(corners - corner, axis=1)) < step
    solved(doc, boundary)


def test_a_circle_sketch_as_one_loop_is_a_flat_disk(doc):
    sketch = ellipse_sketch(doc, 6000.0, 6000.0, "Circle")
    boundary = tw.make_boundary(doc, [sketch], sides=1)
    doc.recompute()
    assert boundary.isValid() and boundary.SideCount == 1, boundary.Status
    assert len(boundary.CornerPoints) == 1        # the start of the loop, no corner
    patch, solver = solved(doc, boundary)
    from TrussWorkbench.core.layouts.outline_patch import smallest_angles
    from TrussWorkbench.objects.patch import build_patch
    core = build_patch(patch)
    assert [len(c) for c in [core.families["boundary"]]] == [1]
    assert core.families["boundary"][0].closed
    V = as_array(solver.Vertices)
    assert np.abs(V[:, 2]).max() < 1e-6
    loop = core.families["boundary"][0].vertices
    # on the sampled circle: its chords lie within the automatic deflection (1e-5 of the
    # diagonal, 0.17 mm) inside it
    radius = np.linalg.norm(V[loop, :2], axis=1)
    deflection = 1e-5 * np.hypot(12000.0, 12000.0)
    assert (radius <= 6000.0 * (1 + 1e-9)).all() and (radius >= 6000.0 - deflection).all()
    assert smallest_angles(V, core.mesh.F).min() >= 15.0


def test_sides_one_on_an_open_curve_is_refused(doc, build):
    sketch = build.line_sketch(doc, (0, 0, 0), (1000, 0, 0))
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch], sides=1)
    doc.recompute()
    assert not boundary.isValid()
    assert "\n" not in boundary.Status.strip()


@pytest.mark.parametrize("name", ["circle_loop", "ellipse_6"])
def test_run_of_a_split_spec_is_exact_and_agrees_with_solve(name, tmp_path):
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import load_spec
    spec_path = os.path.join(OUTLINES, f"{name}.toml")
    document = run_report(spec_path, tmp_path, name)
    rows = {row["name"]: row for row in document["families"]}
    for family in ("diagonals", "antidiagonals"):
        assert rows[family]["max_rel_dev"] < 1e-9, rows[family]
        assert abs(rows[family]["mean"] - 1.0) < 1e-9
    core = solve_spec(load_spec(spec_path)).report
    assert document["mesh"] == core["mesh"]
    assert document["surface"]["area"] == pytest.approx(core["surface"]["area"], rel=1e-6)


@pytest.mark.parametrize("name", ["triangle", "pentagon", "hexagon", "l_shape"])
def test_run_lays_the_clipped_grid_and_its_rows_and_columns_are_exact(name, tmp_path):
    """The grid pattern on the outlines of issue 16 (the test specs with pattern = "grid" and
    the rows and columns prescribed), built as a document by `run`."""
    import re
    text = open(os.path.join(OUTLINES, f"{name}.toml")).read()
    text = text.replace('pattern = "diamond"', 'pattern = "grid"')
    text = re.sub(r"families = \[[^\]]*\]", 'families = ["rows", "columns"]', text)
    assert 'pattern = "grid"' in text and '"rows", "columns"' in text
    spec_path = tmp_path / f"{name}.toml"
    spec_path.write_text(text)
    out = tmp_path / "out"
    report = run_report(spec_path, out, name)
    rows = {row["name"]: row for row in report["families"]}
    for family in ("rows", "columns"):
        assert rows[family]["members"] > 10
        assert rows[family]["max_rel_dev"] < 1e-9, rows[family]
        assert abs(rows[family]["mean"] - 1.0) < 1e-9
