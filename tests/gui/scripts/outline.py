"""A pentagon from one closed sketch of five lines, through the Truss commands as clicks:
Boundary (five sides, not four), Patch (laid by member length), Network, FormFinding."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402

CHAIN = [("Truss_Boundary", "Pentagon", "Boundary"), ("Truss_Patch", "Boundary", "Patch"),
         ("Truss_Network", "Patch", "CurveNetwork"),
         ("Truss_FormFinding", "CurveNetwork", "FormFinding")]


def main(result):
    import FreeCAD
    import FreeCADGui
    import Part

    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.newDocument("Outline")
    sketch = doc.addObject("Sketcher::SketchObject", "Pentagon")
    corners = [FreeCAD.Vector(4000 * math.cos(math.pi / 2 + 2 * math.pi * k / 5),
                              4000 * math.sin(math.pi / 2 + 2 * math.pi * k / 5), 0)
               for k in range(5)]
    for k in range(5):
        sketch.addGeometry(Part.LineSegment(corners[k], corners[(k + 1) % 5]))
    doc.recompute()
    made = {}
    for command, selection, name in CHAIN:
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(doc.getObject(selection))
        gui_common.pump(0.05)
        FreeCADGui.runCommand(command)
        gui_common.pump(0.1)
        obj = doc.getObject(name)
        made[command] = [obj.isValid(), obj.Status]
        gui_common.checkpoint(result, command)
    result["made"] = made
    boundary, patch = doc.getObject("Boundary"), doc.getObject("Patch")
    result["sides"] = boundary.SideCount
    result["spacing"] = patch.Spacing.Value
    result["pattern"] = patch.Pattern
    result["families"] = list(doc.getObject("CurveNetwork").Families)
    form = doc.getObject("FormFinding")
    result["vertices"] = len(form.Vertices)
    result["console"] = gui_common.console_text()
    result["dialogs"] = catcher.seen
    catcher.stop()


gui_common.run(main)
