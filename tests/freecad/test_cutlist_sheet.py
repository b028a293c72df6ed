"""make_truss adds the cut list as a Spreadsheet, refilled at each recompute of the truss
(objects/cutlist_sheet.py)."""

from conftest import FreeCAD

import Part
import TrussWorkbench as tw


def test_the_sheet_follows_the_truss(doc):
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (1000, 0, 0), (1000, 1000, 0), (0, 1000, 0),
                                     (0, 0, 0)]])
    patch = tw.make_patch(tw.make_boundary(doc, [frame]), divisions=(4, 4))
    form = tw.make_form_finding(patch, steps=0, mode="none")
    truss = tw.make_truss(form, group_tolerance=0.5)
    doc.recompute()
    sheet = doc.getObject("TrussCutList")
    assert sheet.Truss == truss
    assert all(o.isValid() for o in doc.Objects), [(o.Name, o.Status) for o in doc.Objects if not o.isValid()]
    # a flat 4 x 4 grid of 250 mm cells: 40 sides of 250 and 16 diagonals of 353.55
    setback = 2 * (25.0 ** 2 - 10.0 ** 2) ** 0.5
    assert [sheet.get("A1"), sheet.get("B1"), sheet.get("C1")] == ["group", "length", "count"]
    assert (sheet.get("A2"), sheet.get("C2")) == ("G01", 40)
    assert abs(sheet.get("B2") - (250.0 - setback)) < 1e-6
    assert (sheet.get("A3"), sheet.get("C3")) == ("G02", 16)
    assert abs(sheet.get("B3") - (250.0 * 2 ** 0.5 - setback)) < 1e-6
    # a bigger node: shorter cuts, the sheet refilled, nothing left touched
    truss.NodeDiameter = 80.0
    doc.recompute()
    assert abs(sheet.get("B2") - (250.0 - 2 * (40.0 ** 2 - 10.0 ** 2) ** 0.5)) < 1e-6
    assert all(o.State == ["Up-to-date"] for o in doc.Objects)
    # one group left: the second row is emptied, not left over from before
    truss.GroupTolerance = 200.0
    doc.recompute()
    assert truss.GroupCount == 1 and sheet.get("C2") == 56
    assert sheet.getContents("A3") == ""
