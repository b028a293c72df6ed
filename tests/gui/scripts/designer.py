"""The GUI as a designer uses it (issue 12): real clicks at the default layout.

1. A second double-click in the tree while a panel is open must not lose the first panel's
   Cancel.
2. Every panel fits the default combo view; lengths are Gui::QuantitySpinBox fields in the
   user's unit system, refusing zero for a diameter.
3. A broken boundary marks every result after it failed-upstream, in the tree too.
4. The Boundary shows its side numbers in the 3D view; its panel changes which side is first.
7. Preferences (FreeCAD.ParamGet, the Truss preference page) give the commands' defaults.
5. The cut list is a spreadsheet in the document, its group cells in the groups' colours; the
   Truss panel has a legend, and selecting a group selects its members.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402
from panel_fit import panels_fit  # noqa: E402


def build_chain(doc):
    chain = gui_common.skew_quad_chain(doc)
    return chain.frame, chain.boundary, chain.patch, chain.network, chain.form, chain.truss


def second_edit_keeps_cancel(result, doc, form, truss):
    """Point 1: FormFinding panel open (by a tree double-click), Apply with Steps 90, then a
    double-click on Truss; Cancel must still restore Steps 60 and its result."""
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    result["freecad"] = [int(v) for v in FreeCAD.Version()[:2]]
    result["form_clicked"] = tree_clicks.double_click_in_tree(form.Label)
    dialog = FreeCADGui.Control.activeDialog()
    panel = _wait_visible("TrussFormFindingPanel")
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
    # Point 6: Cancel restores the stored results; it recomputes nothing.
    import FreeCAD

    class Recomputed:
        names = []

        def slotRecomputedObject(self, obj):
            self.names.append(obj.Name)
    watcher = Recomputed()
    FreeCAD.addDocumentObserver(watcher)
    cancels = 0
    while FreeCADGui.Control.activeDialog() and cancels < 3:
        gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
        cancels += 1
    gui_common.pump(0.2)
    FreeCAD.removeDocumentObserver(watcher)
    result["after_cancel"] = {"Steps": form.Steps, "StepsTaken": form.StepsTaken,
                              "valid": form.isValid(), "cancels": cancels,
                              "undo": doc.UndoNames[:2]}
    result["recomputed_by_cancel"] = watcher.names
    result["touched_after_cancel"] = [o.Name for o in doc.Objects if "Touched" in o.State]


def units_in_panels(result, doc, truss):
    """Point 2: in inches the Truss panel shows inches; typing "1 in" sets 25.4 mm; a
    diameter of 0 is refused by the field."""
    import FreeCAD
    from PySide import QtGui
    schema = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Units").GetInt("UserSchema")
    FreeCAD.Units.setSchema(3)             # Imperial decimal (in/lb)
    try:
        panel = tree_clicks.edit_by_double_click(truss.Label, "TrussTrussPanel")
        diameter = panel.findChild(QtGui.QWidget, "Diameter")
        wall = panel.findChild(QtGui.QWidget, "Wall")
        result["inch_text"] = {"Diameter": diameter.text(), "Wall": wall.text(),
                               "class": diameter.metaObject().className()}
        result["inch_shot"] = tree_clicks.window_shot("panel_Truss_inches.png")
        diameter.lineEdit().selectAll()
        diameter.lineEdit().insert("1 in")
        gui_common.pump(0.1)
        node = panel.findChild(QtGui.QWidget, "NodeDiameter")
        node.lineEdit().selectAll()
        node.lineEdit().insert("0 mm")
        gui_common.pump(0.1)
        result["zero_typed"] = {"text": node.text(), "raw": node.property("rawValue")}
        gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
        result["inch_after_ok"] = {"Diameter": truss.Diameter.Value,
                                   "NodeDiameter": truss.NodeDiameter.Value,
                                   "valid": truss.isValid()}
        result["console_after_ok"] = [line for line in gui_common.console_text().splitlines()
                                      if ".Diameter = " in line or ".NodeDiameter = " in line]
        doc.undo()
        doc.recompute()
    finally:
        FreeCAD.Units.setSchema(schema)


def target_length_field(result, form):
    """Point 2: the target Length is off in mode uniform and in mode length-start-mean (the
    start sets it); in mode length it starts from the result's mean member length and refuses
    zero."""
    from PySide import QtGui
    panel = tree_clicks.edit_by_double_click(form.Label, "TrussFormFindingPanel")
    length = panel.findChild(QtGui.QWidget, "Length")
    mode = panel.findChild(QtGui.QComboBox, "Mode")
    seen = {"uniform_enabled": length.isEnabled(), "uniform_raw": length.property("rawValue")}
    mode.setCurrentIndex(mode.findText("length-start-mean"))
    gui_common.pump(0.1)
    seen["start_mean_enabled"] = length.isEnabled()
    mode.setCurrentIndex(mode.findText("length"))
    gui_common.pump(0.1)
    seen.update({"length_enabled": length.isEnabled(), "length_raw": length.property("rawValue"),
                 "mean": form.LengthsMean.Value})
    length.lineEdit().selectAll()
    length.lineEdit().insert("0 mm")              # typed, as a person would
    gui_common.pump(0.1)
    from TrussWorkbench.gui import task_panels
    seen["after_zero"] = task_panels.open_panel().values()["Length"]
    result["length_shot"] = tree_clicks.window_shot("panel_FormFinding_length.png")
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    seen["Mode_after_cancel"] = form.Mode
    result["target_length"] = seen


def stale_results_marked(result, doc, frame):
    """Point 3: move one corner of the frame so that the loop breaks, press Recompute; the
    tree shows every result as failed, its tooltip naming the Boundary."""
    import FreeCAD
    import FreeCADGui
    import Part
    good = frame.Shape.copy()
    names = ("Boundary", "Patch", "CurveNetwork", "FormFinding", "Truss")
    icons_before = {name: _tree_icon(doc.getObject(name)) for name in names}
    corners = [FreeCAD.Vector(*p) for p in [(0, 0, 0), (1000, 0, 400), (1000, 1000, 0),
                                            (0, 1000, 400), (0, 0, 0)]]
    corners[1] = FreeCAD.Vector(1200, -300, 400)        # the frame's lines no longer meet
    frame.Shape = Part.Wire([Part.makeLine(corners[0], corners[1] + FreeCAD.Vector(0, 0, 50)),
                             ] + [Part.makeLine(a, b) for a, b in zip(corners[1:], corners[2:])])
    report_before = len(gui_common.report_text())
    FreeCADGui.runCommand("Std_Refresh")
    gui_common.pump(0.3)
    result["stale_report"] = gui_common.report_text()[report_before:]
    seen = {}
    for name in names:
        obj = doc.getObject(name)
        seen[name] = {"valid": obj.isValid(), "Status": obj.Status,
                      # FreeCAD's error mark over the icon: the tree row's pixels change
                      "icon_changed": _tree_icon(obj) != icons_before[name]}
    result["stale"] = seen
    result["stale_shot"] = tree_clicks.window_shot("stale_tree.png")
    frame.Shape = good
    FreeCADGui.runCommand("Std_Refresh")
    gui_common.pump(0.3)
    result["stale_fixed"] = {name: doc.getObject(name).isValid() for name in seen}


def cutlist_and_legend(result, doc, truss):
    """Point 5: the sheet, the legend, and a group selected from the legend."""
    import FreeCADGui
    from PySide import QtGui
    sheet = doc.getObject(truss.Name + "CutList")
    rows = []
    for row in range(2, 2 + truss.GroupCount):
        rows.append({"group": sheet.get(f"A{row}"), "length": sheet.get(f"B{row}"),
                     "count": sheet.get(f"C{row}"),
                     "background": list(sheet.getBackground(f"A{row}") or ())[:3]})
    member_colours = {}
    from TrussWorkbench.objects.truss import fabrication_of
    fab = fabrication_of(truss)
    from TrussWorkbench.gui.appearance import face_colours
    colours = face_colours(truss.ViewObject)
    faces_before = 0
    first_face = []
    for solid in truss.Shape.Solids:
        first_face.append(faces_before)
        faces_before += len(solid.Faces)
    for index, group in enumerate(fab.groups):
        member_colours[index] = list(colours[first_face[int(group.members[0])]])[:3]
    result["sheet"] = {"exists": sheet is not None, "label": sheet.Label, "rows": rows,
                       "GroupLengths": list(truss.GroupLengths),
                       "GroupCounts": list(truss.GroupCounts),
                       "member_colours": member_colours,
                       "in_tree": tree_clicks.tree_item(sheet.Label)[1] is not None}
    panel = tree_clicks.edit_by_double_click(truss.Label, "TrussTrussPanel")
    legend = panel.findChild(QtGui.QTreeWidget, "legend")
    result["legend_rows"] = [[legend.topLevelItem(i).text(c) for c in range(3)]
                             for i in range(legend.topLevelItemCount())]
    # a click on the second group's row, as a person would
    item = legend.topLevelItem(1)
    point = legend.visualItemRect(item).center()
    for kind in ("MouseButtonPress", "MouseButtonRelease"):
        tree_clicks.send_mouse(legend.viewport(), kind, point)
    gui_common.pump(0.2)
    selection = FreeCADGui.Selection.getSelectionEx()
    names = [n for s in selection for n in s.SubElementNames]
    solid_of_face = []
    for k, solid in enumerate(truss.Shape.Solids):
        solid_of_face += [k] * len(solid.Faces)
    result["legend_selection"] = {
        "objects": [s.ObjectName for s in selection],
        "members": sorted({solid_of_face[int(n[4:]) - 1] for n in names}),
        "group_members": sorted(int(m) for m in fab.groups[1].members)}
    result["legend_shot"] = tree_clicks.window_shot("panel_Truss_legend.png")
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    gui_common.pump(0.2)
    view.saveImage(os.path.join(gui_common.OUT, "legend_selection_3d.png"), 800, 600, "White")
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    FreeCADGui.Selection.clearSelection()


def side_numbers(result, doc):
    """Point 4: a boundary of four lines; the 3D view numbers its sides; the Boundary panel
    (tree double-click) makes another side side 1; Cancel puts it back."""
    import FreeCADGui
    from PySide import QtGui
    import TrussWorkbench as tw
    from TrussWorkbench.gui.side_labels import shown_labels
    corners = [(2000, 0, 0), (3000, 0, 300), (3000, 1500, 0), (2000, 1500, 300)]
    lines = []
    for k, (a, b) in enumerate(zip(corners, corners[1:] + corners[:1])):
        line = doc.addObject("Part::Line", f"Edge{k + 1}")
        line.X1, line.Y1, line.Z1 = a
        line.X2, line.Y2, line.Z2 = b
        lines.append(line)
    boundary = tw.make_boundary(doc, lines, name="SideBoundary")
    patch = tw.make_patch(boundary, divisions=(4, 2), name="SidePatch")
    doc.recompute()
    gui_common.pump(0.2)
    seen = {"before": shown_labels(boundary.ViewObject), "names": list(boundary.SideNames)}
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name in ("SideBoundary", "SidePatch")
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewTop()
    view.fitAll()
    gui_common.pump(0.3)
    view.saveImage(os.path.join(gui_common.OUT, "side_numbers.png"), 800, 600, "White")
    seen["patch_first_row"] = _first_row(patch)
    panel = tree_clicks.edit_by_double_click(boundary.Label, "TrussBoundaryPanel")
    seen["panel_open"] = panel is not None
    seen["panel_sides"] = panel.findChild(QtGui.QLabel, "sides").text()
    panel.findChild(QtGui.QSpinBox, "FirstSide").setValue(1)
    apply = [b for b in panel.findChildren(QtGui.QPushButton) if b.text().replace("&", "") ==
             "Apply"][0]
    apply.click()
    gui_common.pump(0.3)
    seen["after_apply"] = shown_labels(boundary.ViewObject)
    seen["names_after_apply"] = list(boundary.SideNames)
    seen["patch_after_apply"] = _first_row(patch)
    view.fitAll()
    gui_common.pump(0.3)
    view.saveImage(os.path.join(gui_common.OUT, "side_numbers_first_side_1.png"), 800, 600,
                   "White")
    seen["panel_shot"] = tree_clicks.window_shot("panel_Boundary.png")
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.pump(0.3)
    seen["after_cancel"] = shown_labels(boundary.ViewObject)
    seen["FirstSide_after_cancel"] = boundary.FirstSide
    seen["corners"] = [[float(c) for c in p] for p in corners]
    result["sides"] = seen
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name in ("Truss",)


def _first_row(patch):
    """The first few vertices of the patch (where side 1 starts decides them)."""
    return [[round(float(c), 6) for c in v] for v in patch.Mesh.Topology[0][:3]]


def export_adds_extension(result, doc, truss):
    """Point 7: a file name typed without an extension in the export dialogs gets one."""
    import FreeCADGui
    from PySide import QtGui
    typed = {"Truss_ExportStep": os.path.join(gui_common.OUT, "typed_step"),
             "Truss_ExportCutList": os.path.join(gui_common.OUT, "typed_cuts")}
    real = QtGui.QFileDialog.getSaveFileName
    written = {}
    try:
        for command, path in typed.items():
            # the user types a bare name in the real command's dialog
            QtGui.QFileDialog.getSaveFileName = staticmethod(
                lambda *args, path=path: (path, ""))
            FreeCADGui.Selection.clearSelection()
            FreeCADGui.Selection.addSelection(truss)
            FreeCADGui.runCommand(command)
            gui_common.pump(0.2)
            written[command] = sorted(name for name in os.listdir(gui_common.OUT)
                                      if name.startswith(os.path.basename(path)))
    finally:
        QtGui.QFileDialog.getSaveFileName = real
    result["typed_exports"] = written


def preferences_page(result, doc, form):
    """Point 7: the Truss page in Edit > Preferences shows the parameters; Truss_Truss takes
    its defaults from them and records them in the console."""
    import FreeCAD
    import FreeCADGui
    from PySide import QtCore, QtGui
    group = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/TrussWorkbench")
    group.SetInt("Profile", 1)
    group.SetFloat("Diameter", 12.0)
    group.SetFloat("NodeDiameter", 30.0)
    seen = {}

    def look_and_close():
        dialog = QtGui.QApplication.activeModalWidget()
        page = dialog.findChild(QtGui.QWidget, "TrussPreferences") if dialog else None
        seen["page"] = page is not None
        if page is not None:
            # click "Truss" in the list of page groups (a list in 0.20, a tree in 1.0): the one
            # item view outside the pages (a page may list workbenches, "Truss" among them)
            groups = [view for view in dialog.findChildren(QtGui.QAbstractItemView)
                      if view.isVisible() and not _inside_pages(view) and view.model()
                      and view.model().rowCount()]
            seen["group_views"] = [type(view).__name__ for view in groups]
            for view in groups:
                model = view.model()
                found = model.match(model.index(0, 0), QtCore.Qt.DisplayRole, "Truss", 1,
                                    QtCore.Qt.MatchExactly | QtCore.Qt.MatchRecursive)
                if found:
                    view.scrollTo(found[0])
                    rect = view.visualRect(found[0])
                    for kind in ("MouseButtonPress", "MouseButtonRelease"):
                        tree_clicks.send_mouse(view.viewport(), kind, rect.center())
            seen["page_current"] = gui_common.wait_until(lambda: _current_page(page), 5.0)
            gui_common.pump(0.3)
            seen["page_visible"] = page.isVisible()
            seen["profile"] = page.findChild(QtGui.QComboBox, "Profile").currentText()
            seen["diameter"] = page.findChild(QtGui.QDoubleSpinBox, "Diameter").value()
            path = os.path.join(gui_common.OUT, "preferences_truss.png")
            dialog.grab().save(path)
            seen["shot"] = path
        if dialog is not None:
            dialog.reject()
    QtCore.QTimer.singleShot(2500, look_and_close)
    FreeCADGui.runCommand("Std_DlgPreferences")
    gui_common.pump(0.3)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(form)
    before = {o.Name for o in doc.Objects}
    FreeCADGui.runCommand("Truss_Truss")
    gui_common.pump(0.2)
    made = [o for o in doc.Objects if o.Name not in before and o.TypeId != "Spreadsheet::Sheet"]
    seen["made"] = [{"Profile": o.Profile, "Diameter": o.Diameter.Value,
                     "NodeDiameter": o.NodeDiameter.Value, "valid": o.isValid()} for o in made]
    seen["console"] = [line for line in gui_common.console_text().splitlines()
                       if "tw.make_truss(" in line]
    for obj in made:
        for sheet in obj.InList:
            doc.removeObject(sheet.Name)
        doc.removeObject(obj.Name)
    for name in ("Profile", "Diameter", "NodeDiameter"):
        group.RemFloat(name) if name != "Profile" else group.RemInt(name)
    result["preferences"] = seen


def _inside_pages(widget):
    """True for a widget on a preference page (inside the dialog's stack of pages)."""
    from PySide import QtGui
    parent = widget.parentWidget()
    while parent is not None:
        if isinstance(parent, QtGui.QStackedWidget):
            return True
        parent = parent.parentWidget()
    return False


def _current_page(page):
    """True when every stack holding ``page`` shows it: the page is what the dialog shows."""
    from PySide import QtGui
    child, parent = page, page.parentWidget()
    while parent is not None:
        if isinstance(parent, QtGui.QStackedWidget) and \
                parent.indexOf(child) != parent.currentIndex():
            return False
        child, parent = parent, parent.parentWidget()
    return page.isVisible()


def _tree_icon(obj):
    """The bytes of the 16 x 16 icon the tree shows for ``obj``."""
    _, item = tree_clicks.tree_item(obj.Label)
    image = item.icon(0).pixmap(16, 16).toImage()
    return bytes(image.constBits())[:image.byteCount()] if hasattr(image, "byteCount") \
        else bytes(image.constBits())


def _wait_visible(name, seconds=10.0):
    from PySide import QtGui
    return gui_common.wait_visible(QtGui.QWidget, name, seconds)


def _visible(name):
    from PySide import QtGui
    found = gui_common.showing(gui_common.widgets(QtGui.QWidget, name))
    return found[0] if found else None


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
    panels_fit(result, doc)
    gui_common.checkpoint(result, "panels fit")
    units_in_panels(result, doc, truss)
    target_length_field(result, form)
    cutlist_and_legend(result, doc, truss)
    gui_common.checkpoint(result, "cut list")
    export_adds_extension(result, doc, truss)
    gui_common.checkpoint(result, "exports")
    preferences_page(result, doc, form)
    gui_common.checkpoint(result, "preferences")
    side_numbers(result, doc)
    gui_common.checkpoint(result, "side numbers")
    stale_results_marked(result, doc, frame)
    gui_common.checkpoint(result, "stale")
    gui_common.checkpoint(result, "units")
    result["report"] = gui_common.report_text()
    result["dialogs"] = catcher.seen
    catcher.stop()


gui_common.run(main)
