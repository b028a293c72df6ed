"""Enumeration properties of a document saved by an older (or newer) version.

FreeCAD saves an enumeration's list of choices with the document and restores that list, so a
file saved before the catalog (core/catalog.py) gained a choice ("grid-alternating") would
never offer it: setting it raised "'grid-alternating' is not part of the enumeration".  On
restore every enumeration gets the catalog's list again, its selected choice kept and the
object not marked touched; a saved choice the catalog does not know is left for the
recompute to refuse in one line.  The same file also lacks the hidden ErrorKind and the
Boundary's Reversed and Sides (added later): they appear with their defaults.
"""

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import Part  # noqa: E402
import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.core.catalog import PATTERNS  # noqa: E402

OLD_PATTERNS = ["grid", "diamond", "annulus"]      # Patch.Pattern before grid-alternating


def saved_old_document(path, pattern_choices=OLD_PATTERNS, pattern="diamond"):
    doc = FreeCAD.newDocument("oldchoices")
    circle = doc.addObject("Sketcher::SketchObject", "Circle")
    circle.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), 6000.0))
    doc.recompute()
    boundary = tw.make_boundary(doc, [circle], sides=4)
    patch = tw.make_patch(boundary, pattern="diamond", divisions=(6, 6))
    doc.recompute()
    assert patch.isValid(), patch.Status
    patch.Pattern = list(pattern_choices)
    patch.Pattern = pattern
    for obj in (boundary, patch):
        obj.removeProperty("ErrorKind")
    boundary.removeProperty("Reversed")
    boundary.removeProperty("Sides")
    doc.recompute()
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)


@pytest.fixture
def reopened(tmp_path):
    opened = []

    def open_saved(**kwargs):
        path = str(tmp_path / "old.FCStd")
        saved_old_document(path, **kwargs)
        doc = FreeCAD.openDocument(path)
        opened.append(doc.Name)
        return doc
    yield open_saved
    for name in opened:
        if name in FreeCAD.listDocuments():
            FreeCAD.closeDocument(name)


def test_an_old_document_offers_the_new_pattern(reopened):
    doc = reopened()
    patch, boundary = doc.getObject("Patch"), doc.getObject("Boundary")
    assert patch.getEnumerationsOfProperty("Pattern") == list(PATTERNS.names)
    assert patch.Pattern == "diamond"
    assert "Touched" not in patch.State
    assert (boundary.Reversed, boundary.Sides, patch.ErrorKind) == (False, 0, "")
    patch.Pattern = "grid-alternating"
    doc.recompute()
    assert patch.isValid(), patch.Status
    # a 6 x 6 grid: 7 * 7 vertices, 2 triangles per cell
    assert patch.Status.startswith("OK: grid-alternating 6 x 6, 49 vertices"), patch.Status


def test_a_saved_choice_the_catalog_does_not_know_is_refused_in_one_line(reopened):
    doc = reopened(pattern_choices=OLD_PATTERNS + ["hexagon"], pattern="hexagon")
    patch = doc.getObject("Patch")
    assert patch.Pattern == "hexagon"
    patch.touch()
    doc.recompute()
    assert not patch.isValid()
    assert patch.ErrorKind == "input"
    assert "hexagon" in patch.Status and "grid-alternating" in patch.Status, patch.Status
    assert "\n" not in patch.Status
