"""A closed panel's form held on by the script: gui_common.dead_forms names it and
tree_clicks.open_panel refuses to open the next panel until it is let go of (a held dead form
is handed out by PySide for a later widget at its address: the errors of an earlier CI run).
Let go of, the Patch panel opens again with every field bound."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    from TrussWorkbench.gui import task_panels
    FreeCADGui.activateWorkbench("TrussWorkbench")
    chain = gui_common.skew_quad_chain(FreeCAD.newDocument("Held"), truss=False)
    result["dead_at_start"] = gui_common.dead_forms()
    panel = tree_clicks.open_panel(chain.patch, "TrussPatchPanel")
    result["fields_first"] = sorted(task_panels.open_panel().fields)
    result["dead_while_open"] = gui_common.dead_forms()
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    result["dead_while_held"] = gui_common.dead_forms()
    try:
        tree_clicks.open_panel(chain.patch, "TrussPatchPanel")
        result["refused"] = None
    except AssertionError as refusal:
        result["refused"] = str(refusal)
    result["opened_while_held"] = bool(FreeCADGui.Control.activeDialog())
    del panel
    result["dead_after_del"] = gui_common.dead_forms()
    panel = tree_clicks.open_panel(chain.patch, "TrussPatchPanel")
    result["fields_again"] = sorted(task_panels.open_panel().fields)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    del panel


gui_common.run(main)
