"""The Structural check command and its task panel in the real GUI, on a document written by
headless `run` (TRUSS_DOCUMENT): select the Truss, click Truss_StructuralCheck, set the spec's
loads in the panel, Apply/OK; record the numbers beside the headless object's, the member
colours, the legend and a flat screenshot."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def numbers(obj):
    return {"MaxDeflection": obj.MaxDeflection.Value, "MaxUtilisation": obj.MaxUtilisation,
            "MembersOver1": obj.MembersOver1, "LoadTotal": obj.LoadTotal,
            "ReactionTotal": obj.ReactionTotal, "MaxAxialForce": obj.MaxAxialForce,
            "Utilisations": list(obj.Utilisations), "AxialForces": list(obj.AxialForces),
            "valid": obj.isValid(), "Status": obj.Status}


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui

    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.openDocument(os.environ["TRUSS_DOCUMENT"])
    headless = doc.getObject("StructuralCheck")
    result["headless"] = numbers(headless)
    gui_common.checkpoint(result, "opened")

    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(doc.getObject("Truss"))
    gui_common.pump(0.05)
    result["active"] = FreeCADGui.isCommandActive("Truss_StructuralCheck")
    before = {o.Name for o in doc.Objects}
    FreeCADGui.runCommand("Truss_StructuralCheck")
    gui_common.pump(0.2)
    made = [o for o in doc.Objects if o.Name not in before]
    result["created"] = [(o.Name, o.TypeId) for o in made]
    check = [o for o in made if o.TypeId == "Part::FeaturePython"][0]
    result["defaults"] = numbers(check)
    result["view_provider"] = type(check.ViewObject.Proxy).__name__
    result["truss_visible"] = doc.getObject("Truss").ViewObject.Visibility
    gui_common.checkpoint(result, "created")

    # The spec's [analysis]: area_load 1.0, load_factor 1.5 (S355, fixed, rigid, self weight)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(check)
    result["edit_active"] = FreeCADGui.isCommandActive("Truss_Edit")
    FreeCADGui.runCommand("Truss_Edit")
    gui_common.pump(0.3)
    result["report_after_edit"] = gui_common.report_text()
    gui_common.checkpoint(result, "edit")
    panel = gui_common.wait_visible(QtGui.QWidget, "TrussStructuralCheckPanel")
    result["panel_material"] = panel.findChild(QtGui.QComboBox, "Material").currentText()
    result["panel_self_weight"] = panel.findChild(QtGui.QCheckBox, "SelfWeight").isChecked()
    panel.findChild(QtGui.QDoubleSpinBox, "AreaLoad").setValue(1.0)
    panel.findChild(QtGui.QDoubleSpinBox, "LoadFactor").setValue(1.5)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    gui_common.pump(0.3)
    result["legend"] = panel.findChild(QtGui.QLabel, "legend").text()
    gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
    gui_common.pump(0.3)
    result["gui"] = numbers(check)
    result["line_colours"] = [list(c) for c in check.ViewObject.LineColorArray]
    gui_common.checkpoint(result, "applied")

    # Supports picked in the 3D view: the two ends of member 0 and 1 (vertices of the lines)
    FreeCADGui.Selection.clearSelection()
    for vertex in ("Vertex1", "Vertex2", "Vertex3", "Vertex4"):
        FreeCADGui.Selection.addSelection(check, vertex)
    result["picked_points"] = [list(check.Shape.getElement(v).Point) for v in
                               ("Vertex1", "Vertex2", "Vertex3", "Vertex4")]
    FreeCADGui.runCommand("Truss_Edit")
    gui_common.pump(0.3)
    panel = gui_common.wait_visible(QtGui.QWidget, "TrussStructuralCheckPanel")
    panel.findChild(QtGui.QPushButton, "pickSupports").click()
    gui_common.pump(0.3)
    result["picked"] = {"SupportNodes": list(check.SupportNodes), "valid": check.isValid(),
                        "Status": check.Status}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.pump(0.3)
    result["after_cancel"] = list(check.SupportNodes)

    FreeCADGui.Selection.clearSelection()          # selected lines are drawn highlighted
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name == check.Name
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    FreeCADGui.runCommand("Std_DrawStyle", 4)
    gui_common.pump(0.5)
    shot = os.path.join(gui_common.OUT, "check_flat.png")
    view.saveImage(shot, 1000, 800, "White")
    result["flat_screenshot"] = shot
    from TrussWorkbench.analysis.outputs import BAND_COLOURS
    result["bands"] = [list(c) for c in BAND_COLOURS]
    result["report"] = gui_common.report_text()
    result["dialogs"] = catcher.seen
    catcher.stop()


gui_common.run(main)
