"""Task panels (double-click, Apply, Cancel, OK), the solve progress dialog with Cancel, and
errors: a dialog after a command, only the Report view after a later recompute."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def find(widget_class, name, seconds=10.0):
    """The visible widget of that class and name (closed dialogs may linger until deleted),
    waiting up to ``seconds`` for it: an edit asked for while the last panel is still being
    deleted opens once it is gone, later on a loaded machine."""
    import time
    end = time.monotonic() + seconds
    while True:
        found = gui_common.showing(gui_common.widgets(widget_class, name))
        if found:
            return found[0]
        if time.monotonic() > end:
            return None
        gui_common.pump(0.05)


def main(result):
    import FreeCAD
    import FreeCADGui
    import Part
    from PySide import QtCore, QtGui
    from TrussWorkbench.gui import cancel_display

    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    doc = FreeCAD.newDocument("Panels")
    chain = gui_common.skew_quad_chain(doc)
    patch, network, form, truss = chain.patch, chain.network, chain.form, chain.truss
    result["valid"] = {o.Name: o.isValid() for o in doc.Objects}

    gui_common.checkpoint(result, "chain built")
    # --- FormFinding panel by double-click: Apply changes Steps and reruns, Cancel restores.
    runs_before = form.Runs
    undo_before = list(doc.UndoNames)
    form.ViewObject.doubleClicked()
    gui_common.pump(0.2)
    panel = find(QtGui.QWidget, "TrussFormFindingPanel")
    result["form_panel_open"] = panel is not None and panel.isVisible()
    result["form_panel_loaded"] = {"Steps": panel.findChild(QtGui.QSpinBox, "Steps").value(),
                                   "Mode": panel.findChild(QtGui.QComboBox, "Mode").currentText(),
                                   "TimeStep": panel.findChild(QtGui.QDoubleSpinBox,
                                                               "TimeStep").value()}
    panel.findChild(QtGui.QSpinBox, "Steps").setValue(90)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    result["after_apply"] = {"Steps": form.Steps, "StepsTaken": form.StepsTaken,
                             "runs": form.Runs - runs_before, "valid": form.isValid(),
                             "panel_open": bool(FreeCADGui.Control.activeDialog())}
    panel.findChild(QtGui.QDoubleSpinBox, "Omega").setValue(123.0)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    result["after_cancel"] = {"Steps": form.Steps, "StepsTaken": form.StepsTaken,
                              "Omega": form.Omega, "runs": form.Runs - runs_before,
                              "valid": form.isValid(),
                              "panel_open": bool(FreeCADGui.Control.activeDialog()),
                              "undo": list(doc.UndoNames) == undo_before,
                              "redo": list(doc.RedoNames),
                              "truss_shares": cancel_display.shares_prototypes(truss)}

    gui_common.checkpoint(result, "form panel done")

    # --- Patch and network panels: loaded from the objects; Apply then Cancel on the patch.
    patch.ViewObject.doubleClicked()
    gui_common.pump(0.2)
    panel = find(QtGui.QWidget, "TrussPatchPanel")
    result["patch_panel_loaded"] = {
        "Pattern": panel.findChild(QtGui.QComboBox, "Pattern").currentText(),
        "Patterns": [panel.findChild(QtGui.QComboBox, "Pattern").itemText(i)
                     for i in range(panel.findChild(QtGui.QComboBox, "Pattern").count())],
        "DivisionsU": panel.findChild(QtGui.QSpinBox, "DivisionsU").value()}
    panel.findChild(QtGui.QSpinBox, "DivisionsU").setValue(7)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    result["patch_after_apply"] = {"VertexCount": patch.VertexCount,
                                   "form_vertices": len(form.Vertices)}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    result["patch_after_cancel"] = {"DivisionsU": patch.DivisionsU,
                                    "VertexCount": patch.VertexCount,
                                    "form_vertices": len(form.Vertices),
                                    "valid": [patch.isValid(), form.isValid(), truss.isValid()]}
    network.ViewObject.doubleClicked()
    gui_common.pump(0.2)
    panel = find(QtGui.QWidget, "TrussNetworkPanel")
    families = panel.findChild(QtGui.QListWidget, "Families")
    result["network_panel_loaded"] = {
        families.item(i).text(): families.item(i).checkState() == QtCore.Qt.Checked
        for i in range(families.count())}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    result["network_panel_closed"] = not FreeCADGui.Control.activeDialog()
    gui_common.checkpoint(result, "patch and network panels done")
    # --- Truss panel through the Truss_Edit command: OK writes, recomputes, closes.
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(truss)
    # as a person would, click the button once it is enabled: it stays off while the closed
    # Network panel is still being deleted (a second edit would lose the first's Cancel)
    result["edit_active"] = gui_common.wait_until(
        lambda: FreeCADGui.isCommandActive("Truss_Edit"))
    FreeCADGui.runCommand("Truss_Edit")
    gui_common.pump(0.2)
    panel = find(QtGui.QWidget, "TrussTrussPanel", seconds=5.0)
    if panel is None:
        # The closed Network panel is still FreeCAD's active dialog: its deleteLater() waits
        # for the event loop, which this script holds (a person's clicks return to it).  Seen
        # in about 1 run in 3 of the whole suite; close it as the loop would and click again.
        from TrussWorkbench.gui import task_panels
        result["truss_edit_retried"] = {"closing": task_panels.closing(),
                                        "active": bool(FreeCADGui.Control.activeDialog())}
        if task_panels.closing():
            FreeCADGui.Control.closeDialog()      # the waiting edit then opens by itself
        panel = find(QtGui.QWidget, "TrussTrussPanel", seconds=3.0)
        if panel is None:
            gui_common.wait_until(lambda: FreeCADGui.isCommandActive("Truss_Edit"))
            FreeCADGui.runCommand("Truss_Edit")
            panel = find(QtGui.QWidget, "TrussTrussPanel")
    result["truss_panel_open"] = panel is not None and panel.isVisible()
    if panel is None:
        raise AssertionError(f"the Truss panel did not open: {result.get('truss_edit_retried')}")
    diameter = panel.findChild(QtGui.QWidget, "Diameter")      # a Gui::QuantitySpinBox
    result["truss_panel_loaded"] = {"Diameter": diameter.property("rawValue"),
                                    "Profile": panel.findChild(QtGui.QComboBox,
                                                               "Profile").currentText()}
    diameter.setProperty("rawValue", 30.0)
    panel.findChild(QtGui.QComboBox, "Profile").setCurrentIndex(
        panel.findChild(QtGui.QComboBox, "Profile").findText("rod"))
    gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
    result["after_ok"] = {"Diameter": truss.Diameter.Value, "Profile": truss.Profile,
                          "valid": truss.isValid(), "touched": "Touched" in truss.State,
                          "panel_open": bool(FreeCADGui.Control.activeDialog()),
                          "undo": doc.UndoNames[:1]}

    gui_common.checkpoint(result, "truss panel done")
    # --- The export of an invalid truss (a tube wall of half the diameter) is greyed out;
    # reached anyway (a macro) it refuses with its message in a dialog before asking for a
    # file name, and writes no file.
    truss.Profile, truss.Wall = "tube", 15.0
    doc.recompute()
    from TrussWorkbench.gui import commands
    step_path = os.path.join(gui_common.OUT, "invalid.step")
    asked = []
    commands.ask_save_path = lambda title, name, file_filter: asked.append(name) or step_path
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(doc.getObject("Truss"))
    gui_common.pump(0.05)
    before = len(catcher.seen)
    active = FreeCADGui.isCommandActive("Truss_ExportStep")
    commands.run_command(commands.REGISTRY["Truss_ExportStep"], doc.getObject("Truss"))
    gui_common.pump(0.3)
    result["export_error"] = {"truss_valid": doc.getObject("Truss").isValid(),
                              "active": active, "asked": asked,
                              "dialogs": catcher.seen[before:],
                              "file": os.path.exists(step_path)}
    truss.Profile, truss.Wall = "rod", 2.0
    doc.recompute()
    # --- Progress: a long solve, cancelled from the dialog's Cancel button.
    seen = {}

    def press_cancel():
        dialog = find(QtGui.QProgressDialog, "TrussSolveProgress", seconds=0)
        if dialog is None:
            QtCore.QTimer.singleShot(100, press_cancel)
            return
        seen.update(visible=True, value=dialog.value(), maximum=dialog.maximum(),
                    label=dialog.labelText(), modal=dialog.isModal())
        for button in dialog.findChildren(QtGui.QPushButton):
            if button.text().replace("&", "") == "Cancel":
                button.click()
                seen["clicked"] = True

    steps_taken = form.StepsTaken
    form.Steps = 20000
    QtCore.QTimer.singleShot(100, press_cancel)
    dialogs_before = len(catcher.seen)
    report_before = gui_common.report_text()
    doc.recompute()
    gui_common.pump(0.2)
    result["progress"] = seen
    result["cancel_report"] = gui_common.report_text()[len(report_before):]
    result["after_solve_cancel"] = {"Status": form.Status, "StepsTaken": form.StepsTaken,
                                    "StepsTaken_before": steps_taken, "valid": form.isValid(),
                                    "dialog_left_open": bool(
                                        find(QtGui.QProgressDialog, "TrussSolveProgress",
                                             seconds=0)),
                                    "error_dialogs": len(catcher.seen) - dialogs_before}

    gui_common.checkpoint(result, "progress done")
    # --- The same Cancel during a panel's Apply: still one calm line, nothing in red.
    form.Steps = 60
    doc.recompute()
    runs_before_panel = form.Runs
    form.ViewObject.doubleClicked()
    panel = find(QtGui.QWidget, "TrussFormFindingPanel")
    panel.findChild(QtGui.QSpinBox, "Steps").setValue(20000)
    seen.clear()
    QtCore.QTimer.singleShot(100, press_cancel)
    report_before = gui_common.report_text()
    gui_common.click_task_button(QtGui.QDialogButtonBox.Apply)
    gui_common.pump(0.2)
    result["apply_cancel_report"] = gui_common.report_text()[len(report_before):]
    result["apply_cancel_clicked"] = seen.get("clicked", False)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    result["apply_cancel_restored"] = {"Steps": form.Steps, "valid": form.isValid(),
                                       "solver_runs": form.Runs - runs_before_panel}
    gui_common.checkpoint(result, "apply cancel done")
    # --- Errors: a later recompute failure reaches the Report view only ...
    form.Steps = 60
    form.Mode = "length"
    form.Length = 0.0
    doc.recompute()
    gui_common.pump(0.1)
    result["later_error"] = {"valid": form.isValid(), "Status": form.Status,
                             "error_dialogs": len(catcher.seen) - dialogs_before}
    gui_common.checkpoint(result, "later error done")
    # ... and a command whose new object fails shows one dialog (an open line is no loop).
    line = doc.addObject("Part::Feature", "Line")
    line.Shape = Part.makeLine(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(100, 0, 0))
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(line)
    gui_common.pump(0.05)
    FreeCADGui.runCommand("Truss_Boundary")
    gui_common.pump(0.3)
    result["command_error_dialogs"] = catcher.seen[dialogs_before:]
    bad = [o for o in doc.Objects if o.Name.startswith("Boundary") and o.Name != "Boundary"]
    result["bad_boundary"] = [(o.Name, o.isValid(), o.Status) for o in bad]
    gui_common.checkpoint(result, "command error done")

    # --- Save and reopen: view providers come back from their saved module path, with the
    # group colours, and double-click still opens the panel.  (The form finding is mended
    # first: a truss on a failed one is drawn grey, gui/view_providers.is_stale.)
    form.Mode = "uniform"
    doc.recompute()
    path = os.path.join(gui_common.OUT, "panels.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    gui_common.pump(0.1)
    doc = FreeCAD.openDocument(path)
    gui_common.pump(0.3)
    truss = doc.getObject("Truss")
    from TrussWorkbench.gui.appearance import face_colours
    shown = face_colours(truss.ViewObject)
    result["reopened"] = {
        "view_providers": {o.Name: type(o.ViewObject.Proxy).__name__ for o in doc.Objects
                           if getattr(o.ViewObject, "Proxy", None) is not None},
        "truss_colours": len(shown), "truss_faces": len(truss.Shape.Faces),
        "distinct_colours": len(set(shown)),
        "group_count": truss.GroupCount}
    doc.getObject("FormFinding").ViewObject.doubleClicked()
    gui_common.pump(0.2)
    result["reopened"]["panel_open"] = find(QtGui.QWidget, "TrussFormFindingPanel") is not None
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    result["report"] = gui_common.report_text()
    # --- Export IFC without IfcOpenShell: refused in one line before the file dialog (last,
    # after the Report view was read: on FreeCAD 1.1 the Report view then gets Qt painter
    # warnings, which the progress checks above counted as lines of their own).
    from TrussWorkbench.gui import commands
    asked = []
    commands.ask_save_path = lambda title, name, file_filter: asked.append(name) or ""
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(truss)
    gui_common.pump(0.05)
    hidden = sys.modules.get("ifcopenshell", False)
    sys.modules["ifcopenshell"] = None                 # `import ifcopenshell` raises
    before = len(catcher.seen)
    try:
        FreeCADGui.runCommand("Truss_ExportIfc")
        gui_common.pump(0.3)
    finally:
        if hidden is False:
            del sys.modules["ifcopenshell"]
        else:
            sys.modules["ifcopenshell"] = hidden
    result["export_ifc_refused"] = {"dialogs": catcher.seen[before:], "asked": asked}
    catcher.stop()


gui_common.run(main)
