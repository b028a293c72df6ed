"""Cancel of a FormFinding panel (after an Apply that changed the Truss) while the document's
undo list is full: every undo step from before the panel is kept, the oldest too
(gui/cancel_display.py commits and undoes the panel's transaction only when there is room)."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    from TrussWorkbench.gui.cancel_display import undo_limit
    FreeCADGui.activateWorkbench("TrussWorkbench")
    doc = FreeCAD.newDocument("FullUndo")
    chain = gui_common.skew_quad_chain(doc)
    form, truss = chain.form, chain.truss
    counter = doc.addObject("App::FeaturePython", "Counter")
    counter.addProperty("App::PropertyInteger", "N")
    result["limit"] = undo_limit()
    for n in range(result["limit"] + 5):
        doc.openTransaction(f"Count {n}")
        counter.N = n
        doc.commitTransaction()
    result["undo_before"] = list(doc.UndoNames)
    steps, lengths_before = form.Steps, list(truss.GroupLengths)
    panel = tree_clicks.open_panel(form, "TrussFormFindingPanel")
    panel.findChild(QtGui.QSpinBox, "Steps").setValue(steps + 30)
    tree_clicks.click_button(panel, "Apply")
    gui_common.wait_until(lambda: "Touched" not in truss.State)
    result["applied"] = {"Steps": form.Steps - steps,
                         "truss_changed": list(truss.GroupLengths) != lengths_before}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    del panel
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    result["after_cancel"] = {"Steps": form.Steps - steps,
                              "lengths_back": list(truss.GroupLengths) == lengths_before,
                              "valid": truss.isValid(), "visible": truss.ViewObject.Visibility}
    result["undo_after"] = list(doc.UndoNames)
    result["redo_after"] = list(doc.RedoNames)


gui_common.run(main)
