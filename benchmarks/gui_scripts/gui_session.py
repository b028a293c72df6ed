"""Timed inside the real FreeCAD GUI (run by benchmarks/bench_gui.py under Xvfb): the recompute
of a 12 x 8 diamond truss chain, the display of the truss, and Cancel of a solver panel."""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "benchmarks"))
import gui_common  # noqa: E402
from gui_chain import build  # noqa: E402


def settle():
    """Seconds until the event loop has nothing left (the display is drawn)."""
    from PySide import QtGui
    start = time.perf_counter()
    app = QtGui.QApplication.instance()
    for _ in range(50):
        app.processEvents()
        if not app.hasPendingEvents():
            break
    return time.perf_counter() - start


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    FreeCADGui.activateWorkbench("TrussWorkbench")
    from TrussWorkbench.gui import reporting
    reporting.SHOW_DIALOGS = False
    doc = FreeCAD.newDocument("Bench")
    objects = build(doc)
    form, truss = objects["form"], objects["truss"]
    settle()
    rounds = []
    for steps in range(100, 107):     # as bench_gui.ROUNDS
        form.Steps = steps
        start = time.perf_counter()
        doc.recompute()
        recompute = time.perf_counter() - start
        display = settle()
        rounds.append({"recompute": recompute, "display": display, "valid": truss.isValid()})
    result["rounds"] = rounds
    # Truss alone (display of the solids): a new diameter, no solve
    truss.Diameter = 10.0
    start = time.perf_counter()
    doc.recompute()
    result["truss_recompute"] = time.perf_counter() - start
    result["truss_display"] = settle()
    assert truss.isValid(), truss.Status
    # Cancel of the FormFinding panel after an Apply
    cancels = []
    for steps in (120, 121):
        form.ViewObject.doubleClicked()
        panel = gui_common.wait_visible(QtGui.QWidget, "TrussFormFindingPanel")
        panel.findChild(QtGui.QSpinBox, "Steps").setValue(steps)
        gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
        settle()
        runs = form.Runs
        start = time.perf_counter()
        gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
        cancel = time.perf_counter() - start + settle()
        cancels.append({"seconds": cancel, "solver_runs": form.Runs - runs,
                        "touched": [o.Name for o in doc.Objects if "Touched" in o.State],
                        "restored": form.Steps == 106, "redo": list(doc.RedoNames)})
    result["cancel"] = cancels
    # the peer: Cancel as it was before issue 12 (undo, then recompute what the undo touched)
    from TrussWorkbench.gui import task_panels
    form.ViewObject.doubleClicked()
    panel = gui_common.wait_visible(QtGui.QWidget, "TrussFormFindingPanel")
    panel.findChild(QtGui.QSpinBox, "Steps").setValue(122)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    settle()
    open_panel = task_panels.open_panel()
    start = time.perf_counter()
    open_panel.finished = True
    doc.abortTransaction()
    doc.recompute()
    open_panel._close()
    result["cancel_with_recompute"] = time.perf_counter() - start + settle()
    result["members"] = truss.MemberCount


gui_common.run(main)
