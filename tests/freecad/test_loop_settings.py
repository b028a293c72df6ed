"""The Boundary's settings of one closed loop, refused in one line where they cannot apply:
on an annulus (Reversed, Sides were ignored; a spec refuses boundary.split there too), and a
closed formula of zero area cut into sides (out and back along a line: its pieces were called
closed, "use topology = annulus")."""

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import Part  # noqa: E402
import TrussWorkbench as tw  # noqa: E402


def annulus_rings(doc):
    """Two concentric circle sketches, radii 6000 and 2000 mm, recomputed."""
    rings = []
    for radius, name in ((6000.0, "Outer"), (2000.0, "Inner")):
        ring = doc.addObject("Sketcher::SketchObject", name)
        ring.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), radius))
        rings.append(ring)
    doc.recompute()
    return rings


@pytest.mark.parametrize("keyword, value, named", [("reverse", True, "Reversed"),
                                                   ("sides", 1, "Sides")])
def test_an_annulus_refuses_the_loop_settings_instead_of_ignoring_them(doc, keyword, value,
                                                                       named):
    """Reversed and Sides shape a disk's one loop; on an annulus they were silently ignored
    (a spec refuses boundary.split on an annulus the same way)."""
    rings = annulus_rings(doc)
    boundary = tw.make_boundary(doc, rings, topology="annulus", **{keyword: value})
    doc.recompute()
    assert not boundary.isValid()
    assert boundary.ErrorKind == "input"
    assert boundary.Status.startswith(f"Error: Boundary: {named} is for a disk"), boundary.Status
    setattr(boundary, named, type(value)(0))
    doc.recompute()
    assert boundary.isValid() and boundary.Status.startswith("OK: 2 rings"), boundary.Status


@pytest.mark.parametrize("sides", [1, 3, 5])
def test_a_closed_formula_of_no_area_is_refused_before_it_is_cut(doc, sides):
    out_and_back = {"x": "6*cos(t)", "y": "0", "z": "0", "range": [0, 6.283185307179586]}
    boundary = tw.make_boundary(doc, formulas=[out_and_back], sides=sides, formula_scale=1000)
    doc.recompute()
    assert not boundary.isValid()
    assert boundary.ErrorKind == "input"
    assert "encloses no area" in boundary.Status, boundary.Status
    assert "annulus" not in boundary.Status


def test_one_loop_with_a_spacing_longer_than_it_is_wide_names_the_property(doc):
    """A circle of radius 6000 mm as one loop: a spacing of 1e7 mm puts one node on it (it was
    a QhullError); the Patch names its Spacing (mm) and a spacing that works (half the width)."""
    circle = doc.addObject("Sketcher::SketchObject", "Circle")
    circle.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), 6000.0))
    doc.recompute()
    boundary = tw.make_boundary(doc, [circle], sides=1)
    patch = tw.make_patch(boundary, pattern="diamond", spacing=1e7)
    doc.recompute()
    assert boundary.isValid() and not patch.isValid()
    assert patch.ErrorKind == "input"
    assert patch.Status.startswith("Error: Patch: Spacing = 1e+07 is too long for the outline "
                                   "(about 1.2e+04 across)"), patch.Status
    assert patch.Status.endswith("choose a spacing below 6e+03"), patch.Status
    patch.Spacing = 6000.0
    doc.recompute()
    assert patch.isValid(), patch.Status


def test_an_annulus_patch_refuses_the_clipped_lattice(doc):
    """Lattice = clipped on an annulus was ignored (the rings-and-meridians patch was laid out
    anyway); a spec refuses mesh.lattice on an annulus."""
    rings = annulus_rings(doc)
    boundary = tw.make_boundary(doc, rings, topology="annulus")
    patch = tw.make_patch(boundary, divisions=(12, 3), pattern="annulus")
    doc.recompute()
    assert patch.isValid() and patch.VertexCount == 12 * 4   # 12 around, 4 rings of nodes
    patch.Lattice = "clipped"
    doc.recompute()
    assert not patch.isValid()
    assert patch.ErrorKind == "input"
    assert patch.Status.startswith("Error: Patch: Lattice clipped is for a disk"), patch.Status
