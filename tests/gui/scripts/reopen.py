"""Point 7 of issue 12: reopening Example 2 (sketches and B-spline edges) in the GUI and
recomputing does not solve again (TRUSS_REOPEN names the saved document)."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def main(result):
    import FreeCAD
    import FreeCADGui
    FreeCADGui.activateWorkbench("TrussWorkbench")
    doc = FreeCAD.openDocument(os.environ["TRUSS_REOPEN"])
    gui_common.pump(0.5)
    solvers = [o for o in doc.Objects if "Runs" in o.PropertiesList]
    result["runs_opened"] = {o.Name: o.Runs for o in solvers}
    result["touched_opened"] = sorted(o.Name for o in doc.Objects if "Touched" in o.State)
    FreeCADGui.runCommand("Std_Refresh")          # the Recompute button
    doc.recompute()
    gui_common.pump(0.3)
    result["runs_after"] = {o.Name: o.Runs for o in solvers}
    result["valid_after"] = {o.Name: o.isValid() for o in doc.Objects}
    result["report"] = gui_common.report_text()


gui_common.run(main)
