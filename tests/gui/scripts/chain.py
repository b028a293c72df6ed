"""Every Truss_* command on a prepared selection, through FreeCADGui.runCommand as a click.

A skew quadrilateral frame (a Part feature of four lines) -> Boundary -> Patch -> Network ->
FormFinding -> Truss, a Remesh of the form-finding result, the two exports, undo, and a
screenshot of the truss coloured by length group.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402

CHAIN = [("Truss_Boundary", "Frame", "Boundary"), ("Truss_Patch", "Boundary", "Patch"),
         ("Truss_Network", "Patch", "CurveNetwork"), ("Truss_FormFinding", "CurveNetwork",
                                                      "FormFinding"),
         ("Truss_Truss", "FormFinding", "Truss"), ("Truss_Remesh", "FormFinding", "Remesh")]


def select(doc, name):
    import FreeCADGui
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(doc.getObject(name))
    gui_common.pump(0.05)


def active_commands():
    """The Truss commands the selection enables (Help, always active, left out)."""
    import FreeCADGui
    return sorted(c for c in FreeCADGui.listCommands()
                  if c.startswith("Truss_") and c != "Truss_Help" and
                  FreeCADGui.isCommandActive(c))


def main(result):
    import FreeCAD
    import FreeCADGui
    import Part

    FreeCADGui.activateWorkbench("TrussWorkbench")
    from TrussWorkbench.gui import commands
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.newDocument("Chain")
    corners = [FreeCAD.Vector(*p) for p in gui_common.SKEW_QUAD + gui_common.SKEW_QUAD[:1]]
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon(corners)
    doc.recompute()

    steps = {}
    for command, selection, made in CHAIN:
        select(doc, selection)
        active = active_commands()
        names_before = {o.Name for o in doc.Objects}
        FreeCADGui.runCommand(command)
        gui_common.pump(0.1)
        new = [o for o in doc.Objects if o.Name not in names_before]
        steps[command] = {
            "active": active,
            "created": [(o.Name, o.TypeId, getattr(getattr(o, "Proxy", None), "Type", None),
                         o.isValid(), getattr(o, "Status", "")) for o in new],
            "view_provider": [type(o.ViewObject.Proxy).__name__ for o in new
                              if getattr(o.ViewObject, "Proxy", None) is not None],
            "icon": [o.ViewObject.Proxy.getIcon() for o in new
                     if getattr(o.ViewObject, "Proxy", None) is not None],
        }
    result["steps"] = steps

    truss = doc.getObject("Truss")
    from TrussWorkbench.gui.appearance import face_colours
    result["truss"] = {"members": truss.MemberCount, "nodes": truss.NodeCount,
                       "groups": truss.GroupCount, "group_counts": list(truss.GroupCounts),
                       "faces": len(truss.Shape.Faces), "solids": len(truss.Shape.Solids),
                       "colours": [list(c) for c in face_colours(truss.ViewObject)]}
    network = doc.getObject("CurveNetwork").ViewObject
    result["network_style"] = {"colour": list(network.LineColor), "width": network.LineWidth}
    form = doc.getObject("FormFinding")
    result["form_finding"] = {"steps": form.StepsTaken, "area": form.Area.Value,
                              "vertices": len(form.Vertices), "mode": form.Mode}

    # Exports: the file dialog is replaced; the command records the export call.
    out = gui_common.OUT
    paths = {"Truss_ExportStep": os.path.join(out, "truss.step"),
             "Truss_ExportIfc": os.path.join(out, "truss.ifc"),
             "Truss_ExportCutList": os.path.join(out, "truss-cutlist.csv")}
    for command, path in paths.items():
        commands.ask_save_path = lambda title, name, filt, path=path: path
        select(doc, "Truss")
        FreeCADGui.runCommand(command)
        gui_common.pump(0.1)
    result["exports"] = {c: (os.path.getsize(p) if os.path.exists(p) else 0)
                         for c, p in paths.items()}
    result["ifc_path"] = paths["Truss_ExportIfc"]
    with open(paths["Truss_ExportCutList"]) as stream:
        result["cutlist_rows"] = [line.rstrip("\n") for line in stream]

    # The remeshing panel, from the Edit command: pattern, divisions and families loaded.
    from PySide import QtCore, QtGui
    select(doc, "Remesh")
    FreeCADGui.runCommand("Truss_Edit")
    gui_common.pump(0.2)
    panel = gui_common.wait_visible(QtGui.QWidget, "TrussRemeshPanel")
    families = panel.findChild(QtGui.QListWidget, "Families")
    result["remesh_panel"] = {
        "Pattern": panel.findChild(QtGui.QComboBox, "Pattern").currentText(),
        "DivisionsU": panel.findChild(QtGui.QSpinBox, "DivisionsU").value(),
        "Mode": panel.findChild(QtGui.QComboBox, "Mode").currentText(),
        "Families": {families.item(i).text(): families.item(i).checkState() == QtCore.Qt.Checked
                     for i in range(families.count())}}
    pattern = panel.findChild(QtGui.QComboBox, "Pattern")
    pattern.setCurrentIndex(pattern.findText("diamond"))
    result["remesh_panel_diamond"] = {
        families.item(i).text(): families.item(i).checkState() == QtCore.Qt.Checked
        for i in range(families.count())}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    result["remesh_panel_closed"] = not FreeCADGui.Control.activeDialog()

    # Undo: the last creation (Remesh) goes away, redo brings it back.
    result["undo_names"] = doc.UndoNames[:3]
    doc.undo()
    result["after_undo"] = doc.getObject("Remesh") is not None
    doc.redo()
    result["after_redo"] = doc.getObject("Remesh") is not None

    # Screenshot of the truss alone, from an axonometric direction, on white.
    result["visible_before_screenshot"] = sorted(o.Name for o in doc.Objects
                                                 if o.ViewObject.Visibility)
    FreeCADGui.Selection.clearSelection()
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name == "Truss"
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.setViewDirection((0.35, 0.55, -0.75))
    view.fitAll()
    gui_common.pump(0.3)
    shot = os.path.join(out, "truss.png")
    view.saveImage(shot, 1000, 800, "White")
    result["screenshot"] = shot
    # The same view without lighting ("No shading" draw style): every pixel of a member is
    # exactly its group's colour, so the colours can be counted.
    FreeCADGui.runCommand("Std_DrawStyle", 4)
    gui_common.pump(0.3)
    flat = os.path.join(out, "truss_flat.png")
    view.saveImage(flat, 1000, 800, "White")
    result["flat_screenshot"] = flat
    # The curve network over its patch, and the evolved surface, in the same flat style.
    from TrussWorkbench.gui import view_providers
    result["style_colours"] = {name: getattr(view_providers, name) for name in
                               ("NETWORK_COLOUR", "SURFACE_COLOUR", "EVOLVED_COLOUR")}
    for names, picture in ((("Patch", "CurveNetwork"), "network_flat.png"),
                           (("FormFinding",), "surface_flat.png")):
        for obj in doc.Objects:
            obj.ViewObject.Visibility = obj.Name in names
        view.fitAll()
        gui_common.pump(0.3)
        view.saveImage(os.path.join(out, picture), 1000, 800, "White")
        result[picture] = os.path.join(out, picture)
    FreeCADGui.runCommand("Std_DrawStyle", 0)
    from TrussWorkbench.fabrication.picture import group_colours
    result["palette"] = [list(map(float, c[:3])) for c in group_colours(truss.GroupCount)]

    # The whole window (tree with the Truss icons, toolbar), the truss selected.
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name in ("Truss", "Boundary")
    select(doc, "Truss")
    gui_common.pump(0.3)
    window_shot = os.path.join(out, "window.png")
    FreeCADGui.getMainWindow().grab().save(window_shot)
    result["window_png"] = window_shot

    result["console"] = gui_common.console_text()
    result["report"] = gui_common.report_text()
    result["dialogs"] = catcher.seen
    catcher.stop()


gui_common.run(main)
