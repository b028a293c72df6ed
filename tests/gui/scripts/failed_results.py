"""Issue 24, points 2 and 8: what a designer sees when a result fails.  The Truss panel:
Diameter 100 mm Apply, 200 mm Apply (larger than the 160 mm nodes: one clean error), then
Cancel; OK on a failed recompute; the commands on a failed input; the 3D view of a stale
result."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402


def set_length(panel, name, millimetres):
    from PySide import QtGui
    field = [w for w in panel.findChildren(QtGui.QWidget) if w.objectName() == name][0]
    field.setProperty("rawValue", float(millimetres))


def state(doc):
    return {"touched": sorted(o.Name for o in doc.Objects if "Touched" in o.State),
            "invalid": sorted(o.Name for o in doc.Objects if not o.isValid())}


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    import TrussWorkbench as tw

    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.newDocument("Failed")
    chain = gui_common.skew_quad_chain(doc)
    truss = chain.truss
    truss.NodeDiameter = 160.0          # the nodes of issue 24: 100 mm members fit, 200 do not
    tw.make_structural_check(truss)
    doc.recompute()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    result["before"] = state(doc)
    result["node_diameter"] = truss.NodeDiameter.Value
    gui_common.checkpoint(result, "chain built")

    # --- point 2: Apply 100 mm, Apply 200 mm (fails), Cancel
    report_start = len(gui_common.report_text())
    panel = tree_clicks.open_panel(truss, "TrussTrussPanel")
    set_length(panel, "Diameter", 100.0)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    result["after_100"] = dict(state(doc), Diameter=truss.Diameter.Value)
    set_length(panel, "Diameter", 200.0)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    result["after_200"] = dict(state(doc), Diameter=truss.Diameter.Value)
    result["report_200"] = gui_common.report_text()[report_start:]
    report_start = len(gui_common.report_text())
    del panel
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    gui_common.pump(0.3)
    result["after_cancel"] = dict(state(doc), Diameter=truss.Diameter.Value,
                                  panel_open=bool(FreeCADGui.Control.activeDialog()))
    result["report_cancel"] = gui_common.report_text()[report_start:]
    result["dialogs"] = list(catcher.seen)
    gui_common.checkpoint(result, "point 2 done")

    # --- point 8: OK on a recompute that fails keeps the panel open with the error
    panel = tree_clicks.open_panel(truss, "TrussTrussPanel")
    set_length(panel, "Diameter", 200.0)
    status_label = panel.findChild(QtGui.QLabel, "status")
    gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
    gui_common.pump(0.3)
    result["ok_failed"] = {"panel_open": bool(FreeCADGui.Control.activeDialog()),
                           "status_shown": status_label.text(),
                           "panel_visible": status_label.isVisible()}
    set_length(panel, "Diameter", 100.0)
    del panel, status_label
    gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    result["ok_fixed"] = dict(state(doc), Diameter=truss.Diameter.Value,
                              panel_open=bool(FreeCADGui.Control.activeDialog()))
    gui_common.checkpoint(result, "ok done")

    # --- point 8: a broken form finding greys the truss, disables what would fail
    from TrussWorkbench.fabrication.picture import group_colours
    from TrussWorkbench.gui import commands
    from TrussWorkbench.gui.appearance import face_colours
    from TrussWorkbench.gui.view_providers import STALE_COLOUR
    FreeCADGui.Selection.clearSelection()
    result["group_colours"] = [list(c[:3]) for c in group_colours(truss.GroupCount)]
    result["stale_colour"] = list(STALE_COLOUR)
    result["shot_valid"] = tree_clicks.flat_view_shot(doc, {"Truss"}, "valid.png")
    form = chain.form
    form.Mode, form.Length = "length", 0.0
    doc.recompute()
    gui_common.pump(0.3)
    result["broken"] = dict(state(doc), truss_colours=sorted(
        {tuple(round(c, 3) for c in rgb) for rgb in face_colours(truss.ViewObject)}))
    result["shot_broken"] = tree_clicks.flat_view_shot(doc, {"Truss"}, "broken.png")
    actions = {}
    for selection, names in ((form, ("Truss_Truss", "Truss_Economy", "Truss_Remesh")),
                             (truss, ("Truss_StructuralCheck", "Truss_ExportStep",
                                      "Truss_ExportCutList", "Truss_Edit"))):
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(selection)
        gui_common.pump(0.3)
        for name in names:
            tips = [a.toolTip() for a in commands.command_actions(name)]
            actions[name] = {"active": FreeCADGui.isCommandActive(name), "tips": tips}
    result["broken_commands"] = actions
    # an export reached anyway (a macro, a shortcut) refuses before its file dialog
    asked = []
    commands.ask_save_path = lambda *args: asked.append(args) or ""
    dialogs_before = len(catcher.seen)
    before = len(doc.Objects)
    commands.run_command(commands.REGISTRY["Truss_ExportStep"], truss)
    commands.run_command(commands.REGISTRY["Truss_ExportCutList"], truss)
    gui_common.pump(0.2)
    result["broken_export"] = {"asked": len(asked), "dialogs": catcher.seen[dialogs_before:],
                               "new_objects": len(doc.Objects) - before}
    gui_common.checkpoint(result, "broken done")

    form.Mode = "uniform"
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(form)
    gui_common.pump(0.3)
    result["fixed"] = dict(state(doc), truss_colours=len(
        {tuple(rgb) for rgb in face_colours(truss.ViewObject)}),
        truss_active=FreeCADGui.isCommandActive("Truss_Truss"),
        truss_tips=[a.toolTip() for a in commands.command_actions("Truss_Truss")])
    FreeCADGui.Selection.clearSelection()
    result["shot_fixed"] = tree_clicks.flat_view_shot(doc, {"Truss"}, "fixed.png")
    catcher.stop()


gui_common.run(main)
