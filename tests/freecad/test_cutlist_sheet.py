"""make_truss adds the cut list as a Spreadsheet, refilled at each recompute of the truss
(objects/cutlist_sheet.py)."""

from conftest import FreeCAD

import Part
import TrussWorkbench as tw


def flat_grid_truss(doc):
    """A Truss (with its cut-list sheet) on a flat 1 m square in 4 x 4 cells, computed."""
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (1000, 0, 0), (1000, 1000, 0), (0, 1000, 0),
                                     (0, 0, 0)]])
    patch = tw.make_patch(tw.make_boundary(doc, [frame]), divisions=(4, 4))
    form = tw.make_form_finding(patch, steps=0, mode="none")
    truss = tw.make_truss(form, group_tolerance=0.5)
    doc.recompute()
    return truss


def test_the_sheet_follows_the_truss(doc):
    truss = flat_grid_truss(doc)
    sheet = doc.getObject("TrussCutList")
    assert sheet.Truss == truss
    assert all(o.isValid() for o in doc.Objects), [(o.Name, o.Status) for o in doc.Objects
                                                   if not o.isValid()]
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


class _SheetChanges:
    """Counts the property changes of one sheet (every cell written is one)."""

    def __init__(self, sheet):
        self.name, self.count, self.props = sheet.Name, 0, []

    def slotChangedObject(self, obj, prop):
        if obj.Name == self.name and prop not in ("Label", "ExpressionEngine"):
            self.count += 1
            self.props.append(prop)


def test_a_recompute_that_changes_no_value_writes_no_cell(doc):
    """The GUI answers every cell written (benchmarks/bench_gui.py): the sheet is written only
    where its contents change."""
    truss = flat_grid_truss(doc)
    sheet = doc.getObject("TrussCutList")
    before = [sheet.get(f"{c}{r}") for c in "ABCDEFG" for r in (1, 2, 3)]
    changes = _SheetChanges(sheet)
    FreeCAD.addDocumentObserver(changes)
    try:
        truss.touch()
        doc.recompute()
        unchanged = changes.count
        truss.NodeDiameter = 80.0       # the lengths change (5 cells a group), not the rest
        doc.recompute()
    finally:
        FreeCAD.removeDocumentObserver(changes)
    assert unchanged == 0
    # two groups' length, min, max and total: 8 cells, each announced when written and when
    # the sheet recomputes it
    assert 0 < changes.count <= 2 * 8, changes.props
    assert before[0:3] == ["group", "G01", "G02"]
    assert [sheet.get(f"A{r}") for r in (1, 2, 3)] == ["group", "G01", "G02"]
