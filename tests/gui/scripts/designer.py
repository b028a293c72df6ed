"""The GUI as a designer uses it (issue 12): real clicks at the default layout.

1. A second double-click in the tree while a panel is open must not lose the first panel's
   Cancel.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402


def build_chain(doc):
    import FreeCAD
    import Part
    import TrussWorkbench as tw
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (1000, 0, 400), (1000, 1000, 0),
                                     (0, 1000, 400), (0, 0, 0)]])
    boundary = tw.make_boundary(doc, [frame])
    patch = tw.make_patch(boundary, divisions=(6, 6))
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    form = tw.make_form_finding(patch, network, steps=60)
    truss = tw.make_truss(form)
    doc.recompute()
    return frame, boundary, patch, network, form, truss


def second_edit_keeps_cancel(result, doc, form, truss):
    """Point 1: FormFinding panel open (by a tree double-click), Apply with Steps 90, then a
    double-click on Truss; Cancel must still restore Steps 60 and its result."""
    import FreeCADGui
    from PySide import QtGui
    result["form_clicked"] = tree_clicks.double_click_in_tree(form.Label)
    dialog = FreeCADGui.Control.activeDialog()
    panel = _visible("TrussFormFindingPanel")
    result["form_panel_open"] = bool(dialog) and panel is not None
    panel.findChild(QtGui.QSpinBox, "Steps").setValue(90)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    result["applied_steps"] = form.Steps
    result["truss_clicked"] = tree_clicks.double_click_in_tree(truss.Label)
    result["second_edit_shot"] = tree_clicks.window_shot("second_edit.png")
    result["after_second_click"] = {
        "form_panel": _visible("TrussFormFindingPanel") is not None,
        "truss_panel": _visible("TrussTrussPanel") is not None,
        "undo": doc.UndoNames[:2]}
    # Cancel whichever panel is open now; then Cancel again if the first one is still there.
    cancels = 0
    while FreeCADGui.Control.activeDialog() and cancels < 3:
        gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
        cancels += 1
    result["after_cancel"] = {"Steps": form.Steps, "StepsTaken": form.StepsTaken,
                              "valid": form.isValid(), "cancels": cancels,
                              "undo": doc.UndoNames[:2]}


def _visible(name):
    import FreeCADGui
    from PySide import QtGui
    for widget in FreeCADGui.getMainWindow().findChildren(QtGui.QWidget, name):
        if widget.isVisible():
            return widget
    return None


def main(result):
    import FreeCAD
    import FreeCADGui
    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.newDocument("Designer")
    frame, boundary, patch, network, form, truss = build_chain(doc)
    FreeCADGui.SendMsgToActiveView("ViewFit")
    result["valid"] = {o.Name: o.isValid() for o in doc.Objects}
    gui_common.checkpoint(result, "chain built")
    second_edit_keeps_cancel(result, doc, form, truss)
    gui_common.checkpoint(result, "second edit")
    result["report"] = gui_common.report_text()
    result["dialogs"] = catcher.seen
    catcher.stop()


gui_common.run(main)
