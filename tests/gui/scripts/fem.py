"""Send to FEM in the real GUI, on a document written by headless `run` (TRUSS_DOCUMENT):
select the StructuralCheck, click Truss_SendToFem; record the Analysis it made, FEM's active
analysis, and the FEM workbench activated with it; a second click replaces the Analysis; where
CalculiX is installed, FEM's ccxtools solve it in the GUI."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def analyses(doc):
    return [o for o in doc.Objects if o.TypeId == "Fem::FemAnalysis"]


def main(result):
    import FreeCAD
    import FreeCADGui

    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.openDocument(os.environ["TRUSS_DOCUMENT"])
    check = doc.getObject("StructuralCheck")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(doc.getObject("Truss"))
    gui_common.pump(0.05)
    result["active_on_truss"] = FreeCADGui.isCommandActive("Truss_SendToFem")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(check)
    gui_common.pump(0.05)
    result["active_on_check"] = FreeCADGui.isCommandActive("Truss_SendToFem")
    FreeCADGui.runCommand("Truss_SendToFem")
    gui_common.pump(0.3)
    gui_common.checkpoint(result, "sent")
    [analysis] = analyses(doc)
    result["group"] = sorted(o.TypeId for o in analysis.Group)
    result["invalid"] = [o.Name for o in analysis.Group if not o.isValid()]
    import FemGui
    active = FemGui.getActiveAnalysis()
    result["active_analysis"] = active.Name if active is not None else None
    result["analysis"] = analysis.Name
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(check)
    FreeCADGui.runCommand("Truss_SendToFem")        # again: replaced, not duplicated
    gui_common.pump(0.3)
    result["analyses_after_second"] = len(analyses(doc))
    FreeCADGui.activateWorkbench("FemWorkbench")
    gui_common.pump(0.3)
    result["workbench"] = FreeCADGui.activeWorkbench().name()
    active = FemGui.getActiveAnalysis()
    result["active_in_fem"] = active.Name if active is not None else None
    result["fem_commands_active"] = {name: FreeCADGui.isCommandActive(name)
                                     for name in ("FEM_SolverCalculiXCcxTools",
                                                  "FEM_SolverCalculixCxxtools",
                                                  "FEM_SolverRun")
                                     if name in FreeCADGui.listCommands()}
    # FEM's own ccxtools on the active analysis, in the GUI (where CalculiX is installed)
    import shutil
    if shutil.which("ccx"):
        from TrussWorkbench.document import fem_handoff
        [analysis] = analyses(doc)
        outcome = fem_handoff.solve(analysis, os.path.join(gui_common.OUT, "ccx"))
        gui_common.pump(0.3)
        agreement = fem_handoff.agreement(check, outcome["result"])
        result["solved"] = {"deflection_ratio": agreement["deflection_ratio"],
                            "axial_relative_p95": agreement["axial_relative_p95"],
                            "result_type": outcome["result"].TypeId}
    result["report"] = gui_common.report_text()
    result["dialogs"] = catcher.seen
    catcher.stop()


gui_common.run(main)
