"""make_* arguments given by a script in a form a person would write: one family as a plain
string (it was split into letters: "unknown family 'r'"), a reverse flag that is not a bool
("no" was truthy and reversed the loop)."""

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import Part  # noqa: E402
import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.core.errors import TrussError  # noqa: E402


def circle(doc, radius=6000.0):
    sketch = doc.addObject("Sketcher::SketchObject", "Circle")
    sketch.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), radius))
    doc.recompute()
    return sketch


def test_one_family_as_a_string_is_that_family(doc):
    boundary = tw.make_boundary(doc, [circle(doc)], sides=4)
    patch = tw.make_patch(boundary, divisions=(4, 4), pattern="grid-alternating")
    network = tw.make_network(patch, families="rows")
    doc.recompute()
    assert list(network.Families) == ["rows"]
    assert network.isValid(), network.Status
    assert network.CurveCount == 3          # the 3 inner rows of a 4 x 4 grid
    assert network.Status == "OK: 3 curves of rows"


@pytest.mark.parametrize("reverse", ["no", 1, None])
def test_reverse_must_be_true_or_false(doc, reverse):
    with pytest.raises(TrussError, match=r"make_boundary: reverse = .* must be True or False"):
        tw.make_boundary(doc, [circle(doc)], sides=3, reverse=reverse)
    assert [o.Name for o in doc.Objects] == ["Circle"]
