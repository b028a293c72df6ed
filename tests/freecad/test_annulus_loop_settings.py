"""An annulus's Boundary refuses the settings of a disk's one loop (Reversed, Sides) in one
line instead of ignoring them, as a spec refuses boundary.split on an annulus."""

import pytest

from TrussWorkbench.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import Part  # noqa: E402
import TrussWorkbench as tw  # noqa: E402


@pytest.mark.parametrize("keyword, value, named", [("reverse", True, "Reversed"),
                                                   ("sides", 1, "Sides")])
def test_an_annulus_refuses_the_loop_settings_instead_of_ignoring_them(doc, keyword, value,
                                                                       named):
    """Reversed and Sides shape a disk's one loop; on an annulus they were silently ignored
    (a spec refuses boundary.split on an annulus the same way)."""
    rings = []
    for radius, name in ((6000.0, "Outer"), (2000.0, "Inner")):
        ring = doc.addObject("Sketcher::SketchObject", name)
        ring.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), radius))
        rings.append(ring)
    doc.recompute()
    boundary = tw.make_boundary(doc, rings, topology="annulus", **{keyword: value})
    doc.recompute()
    assert not boundary.isValid()
    assert boundary.ErrorKind == "input"
    assert boundary.Status.startswith(f"Error: Boundary: {named} is for a disk"), boundary.Status
    setattr(boundary, named, type(value)(0))
    doc.recompute()
    assert boundary.isValid() and boundary.Status.startswith("OK: 2 rings"), boundary.Status
