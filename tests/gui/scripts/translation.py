"""Issue 12, point 7: a translation really reaches the Truss strings.  A QTranslator that
answers every string of the Truss contexts with a marked text is installed before the
workbench loads; the commands' menu texts and tool tips, the workbench menu, a task panel's
labels, tool tips and buttons, and the export dialog's title must come out marked, i.e. they
pass through Qt's translate() in a context a .ts file can fill."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402

MARK = "\u00bb"          # what the test translator puts before every text it translates


def make_translator():
    from PySide import QtCore

    class MarkingTranslator(QtCore.QTranslator):
        """Translates the strings of our contexts (Truss, Truss_*, the Truss .ui classes, and
        the workbench's own names in "Workbench") into MARK + text; records the contexts."""

        def __init__(self):
            super().__init__()
            self.contexts = set()

        def isEmpty(self):
            return False

        def translate(self, context, text, disambiguation=None, n=-1):
            # None is Qt's null string, "no translation here" (an empty string would be
            # taken as the translation: FreeCAD 1.0's own texts came out empty)
            if not text or text.startswith(MARK):
                return None
            ours = context.startswith("Truss") or (context == "Workbench" and "Truss" in text)
            if not ours:
                return None
            self.contexts.add(context)
            return MARK + text

    return MarkingTranslator()


def texts_of(widget):
    """(object name, kind, text) of every non-empty static text a panel shows."""
    from PySide import QtGui
    rows = []
    for child in widget.findChildren(QtGui.QWidget):
        name = child.objectName()
        if _inside_quantity_field(child):
            continue        # FreeCAD's own f(x) label ("Enter an expression..."), not ours
        if isinstance(child, QtGui.QGroupBox):
            rows.append((name, "title", child.title()))
        elif isinstance(child, QtGui.QAbstractButton):
            # a standard button's text (Apply) is Qt's own, translated by Qt's catalogue
            if not isinstance(child.parentWidget(), QtGui.QDialogButtonBox):
                rows.append((name, "text", child.text()))
        elif isinstance(child, QtGui.QLabel):
            rows.append((name, "text", child.text()))
        if child.toolTip():
            rows.append((name, "toolTip", child.toolTip()))
    return [row for row in rows if row[2]]


def _inside_quantity_field(widget):
    parent = widget.parentWidget()
    while parent is not None:
        if parent.metaObject().className() == "Gui::QuantitySpinBox":
            return True
        parent = parent.parentWidget()
    return False


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    translator = make_translator()
    QtGui.QApplication.installTranslator(translator)
    FreeCADGui.activateWorkbench("TrussWorkbench")
    gui_common.pump(0.3)
    window = FreeCADGui.getMainWindow()
    from TrussWorkbench.gui import commands
    names = [command.name for command in commands.COMMANDS]
    actions = {}
    for action in window.findChildren(QtGui.QAction):
        if action.objectName() in names:
            actions.setdefault(action.objectName(), (action.text(), action.toolTip()))
    result["commands"] = {command.name: [command.menu, command.tooltip]
                          for command in commands.COMMANDS}
    result["actions"] = actions
    result["menus"] = [a.text() for a in window.menuBar().actions()]
    doc = FreeCAD.newDocument("Translated")
    chain = gui_common.skew_quad_chain(doc, truss=False)
    panel = tree_clicks.edit_by_double_click(chain.boundary.Label, "TrussBoundaryPanel")
    if panel is None:
        raise AssertionError("the Boundary panel did not open")
    result["boundary_panel"] = texts_of(panel)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    panel = tree_clicks.edit_by_double_click(chain.form.Label, "TrussFormFindingPanel")
    if panel is None:
        raise AssertionError("the FormFinding panel did not open")
    result["form_panel"] = texts_of(panel)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    # the export dialog's title (commands.ask_save_path is what tests replace)
    seen = {}

    def fake_dialog(parent, title, start, file_filter):
        seen.update(title=title, filter=file_filter)
        return "", ""
    saved = QtGui.QFileDialog.getSaveFileName
    QtGui.QFileDialog.getSaveFileName = staticmethod(fake_dialog)
    try:
        for title, ending, file_filter in commands.EXPORT_DIALOGS.values():
            commands.ask_save_path(title, "Truss" + ending, file_filter)
            result.setdefault("export_dialogs", []).append(dict(seen))
    finally:
        QtGui.QFileDialog.getSaveFileName = saved
    result["contexts"] = sorted(translator.contexts)


gui_common.run(main)
