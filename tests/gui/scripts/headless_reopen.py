"""Issue 24, point 1: a document written by headless `run` (TRUSS_DOCUMENT) opened in the GUI
looks and behaves as one the GUI made: every Truss object has its view provider and icon, the
truss its group colours over hidden inputs, and a double-click on the Truss opens its panel."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    from TrussWorkbench.fabrication.picture import group_colours
    from TrussWorkbench.gui.appearance import NODE_COLOUR, face_colours
    from TrussWorkbench.gui.selection import kind

    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.openDocument(os.environ["TRUSS_DOCUMENT"])
    gui_common.pump(0.5)
    ours = [o for o in doc.Objects if kind(o)]
    result["objects"] = {}
    for o in ours:
        proxy = getattr(o.ViewObject, "Proxy", None)    # 0 or None when it has none
        result["objects"][o.Name] = {
            "kind": kind(o), "provider": type(proxy).__name__,
            "icon": proxy.getIcon() if hasattr(proxy, "getIcon") else None,
            "visible": o.ViewObject.Visibility,
            "children": [c.Name for c in proxy.claimChildren()]
            if hasattr(proxy, "claimChildren") else None}
    result["visible"] = sorted(o.Name for o in doc.Objects if o.ViewObject.Visibility)
    result["touched"] = sorted(o.Name for o in doc.Objects if "Touched" in o.State)
    truss = doc.getObject("Truss")
    shown = face_colours(truss.ViewObject)
    result["truss"] = {"colours": len(shown), "faces": len(truss.Shape.Faces),
                       "distinct": len(set(shown)), "groups": truss.GroupCount}
    result["group_colours"] = [list(c[:3]) for c in group_colours(truss.GroupCount)]
    result["node_colour"] = list(NODE_COLOUR[:3])
    gui_common.checkpoint(result, "opened")
    # the 3D view as restored (what is visible stays so), unlit so colours count
    view = FreeCADGui.getDocument(doc.Name).ActiveView
    view.viewIsometric()
    view.fitAll()
    FreeCADGui.runCommand("Std_DrawStyle", 4)
    gui_common.pump(0.3)
    result["shot"] = os.path.join(gui_common.OUT, "reopened.png")
    view.saveImage(result["shot"], 1000, 800, "White")
    FreeCADGui.runCommand("Std_DrawStyle", 0)
    result["window_shot"] = tree_clicks.window_shot("reopened_window.png")
    # the tree nests each result's inputs under it, as in a document the GUI made
    result["tree_parents"] = {}
    for o in ours:
        _, item = tree_clicks.tree_item(o.Label)
        parent = item.parent() if item is not None else None
        result["tree_parents"][o.Name] = parent.text(0) if parent is not None else None
        del item, parent
    result["truss_shot"] = tree_clicks.flat_view_shot(doc, {"Truss"}, "reopened_truss.png")
    from TrussWorkbench.analysis.outputs import BAND_COLOURS
    result["band_colours"] = [list(c[:3]) for c in BAND_COLOURS]
    # a real double-click on the Truss row
    panel = tree_clicks.edit_by_double_click(truss.Label, "TrussTrussPanel")
    result["panel_open"] = panel is not None
    result["dialog"] = type(FreeCADGui.Control.activeDialog()).__name__ \
        if FreeCADGui.Control.activeDialog() else None
    result["editing"] = str(FreeCADGui.ActiveDocument.getInEdit().Object.Name) \
        if FreeCADGui.ActiveDocument.getInEdit() else None
    del panel
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    result["touched_after_cancel"] = sorted(o.Name for o in doc.Objects
                                            if "Touched" in o.State)
    result["dialogs"] = list(catcher.seen)
    result["report"] = gui_common.report_text()
    catcher.stop()


gui_common.run(main)
