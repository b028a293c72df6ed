"""Outlines of 3 to 8 sides in FreeCAD (issue 16): `run` on the four outline specs, and the
document chain built from sketches (a closed five-edge sketch is five sides, not four)."""

import os

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.document.geometry import as_array  # noqa: E402
from spec_runs import run_report  # noqa: E402  (tests/freecad/spec_runs.py)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUTLINES = os.path.join(ROOT, "tests", "data", "outlines")


@pytest.mark.parametrize("name", ["triangle", "pentagon", "hexagon", "l_shape"])
def test_run_builds_the_document_and_the_prescribed_members_are_exact(name, tmp_path):
    out = tmp_path / name
    report = run_report(os.path.join(OUTLINES, f"{name}.toml"), out, name)
    rows = {row["name"]: row for row in report["families"]}
    for family in ("diagonals", "antidiagonals"):
        assert rows[family]["members"] > 10
        assert rows[family]["max_rel_dev"] < 1e-9, rows[family]
        assert abs(rows[family]["mean"] - 1.0) < 1e-9    # metres, as the spec
    assert (out / f"{name}.step").stat().st_size > 0


def regular(count, radius, phase=np.pi / 2):
    angles = phase + 2 * np.pi * np.arange(count) / count
    return [(radius * np.cos(a), radius * np.sin(a)) for a in angles]


def chain(doc, boundary, spacing):
    patch = tw.make_patch(boundary, pattern="diamond", spacing=spacing)
    network = tw.make_network(patch)
    solver = tw.make_form_finding(patch, network, mode="length", length=spacing, omega=800,
                                  steps=300, method="two-phase", refine=2)
    doc.recompute()
    for obj in (boundary, patch, network, solver):
        assert obj.isValid() and obj.Status.startswith("OK"), (obj.Label, obj.Status)
    return patch, network, solver


def test_a_closed_five_edge_sketch_is_a_pentagon(doc, build):
    sketch = build.polygon_sketch(doc, regular(5, 5000.0), "Pentagon")
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    patch, network, solver = chain(doc, boundary, 1000.0)
    assert boundary.SideCount == 5
    corners = as_array(boundary.CornerPoints)[:, :2]
    expected = np.array(regular(5, 5000.0))
    assert max(np.min(np.linalg.norm(expected - c, axis=1)) for c in corners) < 1e-6
    assert "lattice of 1000 mm members" in patch.Status
    assert list(network.Families) == ["diagonals", "antidiagonals", "boundary"]
    names = list(solver.FamilyNames)
    for family in ("diagonals", "antidiagonals"):
        k = names.index(family)
        assert solver.FamilyMembers[k] > 10
        assert solver.FamilyMaxRelDev[k] < 1e-9
        assert abs(solver.FamilyMean[k] - 1000.0) < 1e-6


def test_three_line_sketches_in_space_are_a_triangle(doc, build):
    corners = [(0.0, 0.0, 0.0), (8000.0, 0.0, 1000.0), (4000.0, 6928.2, 0.0)]
    sides = [build.line_sketch(doc, corners[k], corners[(k + 1) % 3], f"Side{k}")
             for k in (2, 0, 1)]                                  # any order
    doc.recompute()
    boundary = tw.make_boundary(doc, sides)
    chain(doc, boundary, 1000.0)
    assert boundary.SideCount == 3


def test_a_two_sided_boundary_is_refused_and_a_patch_without_spacing_says_so(doc, build):
    sketch = build.polygon_sketch(doc, regular(3, 5000.0), "Triangle")
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    patch = tw.make_patch(boundary, pattern="diamond")
    doc.recompute()
    assert boundary.isValid() and boundary.SideCount == 3
    assert not patch.isValid()
    assert "set Spacing" in patch.Status
    boundary.Sides = 2
    doc.recompute()
    assert not boundary.isValid()
    assert "Sides must be 3 to 8" in boundary.Status


@pytest.mark.parametrize("name", ["triangle", "l_shape"])
def test_run_and_solve_give_the_same_truss(name, tmp_path):
    """The document path (mm, FreeCAD objects) and the core alone (m) lay the same lattice."""
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import load_spec
    spec_path = os.path.join(OUTLINES, f"{name}.toml")
    document = run_report(spec_path, tmp_path, name)
    core = solve_spec(load_spec(spec_path)).report
    assert document["mesh"] == core["mesh"]
    assert document["surface"]["area"] == pytest.approx(core["surface"]["area"], rel=1e-9)


def test_a_clipped_grid_alternating_lattice_through_run_and_solve(tmp_path):
    """grid-alternating clipped at a triangle (issue 21 item 4): the document and the core
    lay the same lattice, its rows and columns are the families the uniform mode evens out."""
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import load_spec
    with open(os.path.join(OUTLINES, "triangle.toml")) as stream:
        text = stream.read()
    text = text.replace('pattern = "diamond"', 'pattern = "grid-alternating"').replace(
        'mode = "length"', 'mode = "uniform"').replace("length = 1.0", "").replace(
        "steps = 400", "steps = 100").replace('"diagonals", "antidiagonals"', '"rows", "columns"')
    spec_path = tmp_path / "triangle.toml"
    spec_path.write_text(text)
    document = run_report(spec_path, tmp_path / "run", "triangle")
    core = solve_spec(load_spec(str(spec_path))).report
    assert document["mesh"] == core["mesh"]
    assert {row["name"] for row in document["families"]} == {"rows", "columns"}
    # 100 steps of the uniform mode, not converged: mm and m round apart by ~4e-8
    assert document["surface"]["area"] == pytest.approx(core["surface"]["area"], rel=1e-6)


@pytest.mark.parametrize("spacing, message", [
    (float("nan"), "Spacing = nan must be a length in mm (0: laid out by DivisionsU/V)"),
    (float("inf"), "Spacing = 1.79769e+308 is too long for the outline (about 6.93e+03 "
                   "across): no node would lie inside it; choose a spacing below 3.46e+03"),
    (1e308, "Spacing = 1e+308 is too long for the outline"),
    (30000.0, "Spacing = 30000 is too long for the outline"),
    (1e-300, "Spacing = 1e-300 is far too short for the outline (about 8e+03 x 6.93e+03): use "
             "Spacing of at least about 10.5"),
])
def test_an_extreme_spacing_is_refused_by_name(doc, spacing, message):
    """A triangle of 8 m sides: each extreme Spacing is one line naming the property, and the
    Patch is whole again with a good one (issue 22 items 4 and 5)."""
    corners = [(0.0, 0.0, 0.0), (8000.0, 0.0, 0.0), (4000.0, 6928.2032, 0.0)]
    sides = [dict(x=f"{a[0]} + {b[0] - a[0]}*t", y=f"{a[1]} + {b[1] - a[1]}*t", z="0",
                  range=[0, 1]) for a, b in zip(corners, corners[1:] + corners[:1])]
    boundary = tw.make_boundary(doc, sides)
    patch = tw.make_patch(boundary, pattern="diamond", spacing=1000.0)
    patch.Spacing = spacing
    doc.recompute()
    assert not patch.isValid() and patch.ErrorKind == "input"
    assert patch.Status.startswith(f"Error: Patch: {message}"), patch.Status
    patch.Spacing = 1000.0
    doc.recompute()
    assert patch.isValid() and patch.VertexCount > 10, patch.Status
