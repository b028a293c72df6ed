"""Task panels that edit a Truss object's parameters (Resources/ui/*.ui, Qt Designer files).

Each editable widget in a .ui file is named after the property it edits, so one panel class
serves every object: a QComboBox edits an enumeration, a QSpinBox an integer, a QDoubleSpinBox
a float or a length (in mm), a QListWidget of checkable items a list of curve families.

The panel opens an undo transaction: Apply writes the properties and recomputes (the panel
stays open), OK applies and commits, Cancel aborts the transaction, which restores the
parameters and the previous result without solving again.
"""

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from .qt_compat import is_button, standard_buttons
from .resources import ui_path
from .selection import kind

UI_FILES = {"Patch": "patch", "CurveNetwork": "network", "FormFinding": "form_finding",
            "Remesh": "remesh", "Truss": "truss"}
EDITABLE_KINDS = tuple(UI_FILES)


# The ParameterPanel on screen, if any (FreeCAD shows one task dialog at a time).
_open = {"panel": None}


def open_panel():
    return _open["panel"]


def refuse_second_edit(obj):
    """True (and a word to the user) when a task panel is already open: a second edit would
    close it and commit what it applied, so its Cancel would be lost.  FreeCAD's own tasks
    refuse the same way.  The open panel is brought to the front."""
    if not FreeCADGui.Control.activeDialog():
        return False
    panel = _open["panel"]
    if panel is not None and panel.obj == obj:
        return True            # already editing this object: nothing to do
    busy = f"the {panel.obj.Label} panel" if panel is not None else "another task panel"
    message = f"{obj.Label}: {busy} is open; close it with OK or Cancel first"
    FreeCAD.Console.PrintWarning(message + "\n")
    FreeCADGui.getMainWindow().statusBar().showMessage(message, 8000)
    FreeCADGui.Control.showTaskView()
    return True


def cancel_open_panel(obj):
    """Give the open panel of ``obj`` its Cancel semantics if it is closed any other way."""
    panel = _open["panel"]
    if panel is not None and panel.obj == obj and not panel.finished:
        panel.restore()


def panel_for(obj):
    """The task panel of ``obj``, or None for objects without parameters to edit."""
    name = UI_FILES.get(kind(obj))
    return ParameterPanel(obj, name) if name else None


class ParameterPanel:
    """A task panel bound to the properties its .ui file names."""

    def __init__(self, obj, ui_name):
        self.obj = obj
        self.doc = obj.Document
        self.form = FreeCADGui.PySideUic.loadUi(ui_path(ui_name))
        self.form.setWindowIcon(QtGui.QIcon(obj.ViewObject.Proxy.getIcon()))
        self.fields = {name: widget for name, widget in self._named_widgets()
                       if name in obj.PropertiesList}
        self.applied = 0
        self.finished = False
        self.doc.openTransaction(f"Edit {obj.Label}")
        _open["panel"] = self
        self.load()
        if kind(obj) == "Remesh" and {"Pattern", "Families"} <= set(self.fields):
            self.fields["Pattern"].currentIndexChanged.connect(self._pattern_changed)

    # --- FreeCAD task dialog protocol -----------------------------------------------------

    def getStandardButtons(self):
        return standard_buttons(QtGui.QDialogButtonBox, "Ok", "Apply", "Cancel")

    def clicked(self, button):
        if is_button(button, QtGui.QDialogButtonBox, "Apply"):
            self.apply()

    def accept(self):
        self.apply()
        self.finished = True
        self.doc.commitTransaction()
        self._close()
        return True

    def reject(self):
        self.restore()
        self._close()
        return True

    def restore(self):
        """Cancel: undo what the panel applied (parameters and results alike)."""
        self.finished = True
        self.doc.abortTransaction()
        self.doc.recompute()

    # --- binding ------------------------------------------------------------------------

    def _named_widgets(self):
        for widget in self.form.findChildren(QtGui.QWidget):
            if isinstance(widget, (QtGui.QComboBox, QtGui.QSpinBox, QtGui.QDoubleSpinBox,
                                   QtGui.QListWidget)):
                yield widget.objectName(), widget

    def load(self):
        """Show the object's current values."""
        for name, widget in self.fields.items():
            value = getattr(self.obj, name)
            if isinstance(widget, QtGui.QComboBox):
                widget.clear()
                widget.addItems(self.obj.getEnumerationsOfProperty(name))
                widget.setCurrentIndex(widget.findText(str(value)))
            elif isinstance(widget, QtGui.QListWidget):
                _fill_checklist(widget, _choices_of(self.obj, name) or list(value), value)
            elif isinstance(widget, QtGui.QSpinBox):
                widget.setValue(int(value))
            else:
                widget.setValue(float(getattr(value, "Value", value)))
        self.show_status()

    def _pattern_changed(self, _index):
        """A Remesh's families follow its pattern: offer the new pattern's, check its default."""
        from ..spec import DEFAULT_FAMILIES, FAMILIES
        pattern = self.fields["Pattern"].currentText()
        _fill_checklist(self.fields["Families"], FAMILIES.get(pattern, ()),
                        DEFAULT_FAMILIES.get(pattern, ()))

    def values(self):
        """The widgets' values by property name (lengths in mm, as floats)."""
        values = {}
        for name, widget in self.fields.items():
            if isinstance(widget, QtGui.QComboBox):
                values[name] = widget.currentText()
            elif isinstance(widget, QtGui.QListWidget):
                values[name] = [widget.item(i).text() for i in range(widget.count())
                                if widget.item(i).checkState() == QtCore.Qt.Checked]
            else:
                values[name] = widget.value()
        return values

    def changed(self):
        """The properties whose widget value differs from the object's."""
        changes = {}
        for name, value in self.values().items():
            current = getattr(self.obj, name)
            current = getattr(current, "Value", current)
            if isinstance(current, (list, tuple)):
                different = list(current) != list(value)
            elif isinstance(current, float):
                different = abs(current - value) > 1e-12 * max(1.0, abs(current))
            else:
                different = str(current) != str(value)
            if different:
                changes[name] = value
        return changes

    def apply(self):
        """Write the changed properties and recompute; errors go to the Report view."""
        changes = self.changed()
        for name, value in changes.items():
            setattr(self.obj, name, value)
        if changes or "Touched" in self.obj.State or not self.obj.isValid():
            self.doc.recompute()
        self.applied += 1
        self.show_status()
        if not self.obj.isValid():
            FreeCAD.Console.PrintError(f"{self.obj.Label}: {getattr(self.obj, 'Status', '')}\n")
        return changes

    def show_status(self):
        label = self.form.findChild(QtGui.QLabel, "status")
        status = getattr(self.obj, "Status", "")
        if label is not None and status:
            label.setText(status)

    def _close(self):
        if _open["panel"] is self:
            _open["panel"] = None
        FreeCADGui.ActiveDocument.resetEdit()


def _fill_checklist(widget, choices, chosen):
    widget.clear()
    chosen = set(chosen)
    for choice in choices:
        item = QtGui.QListWidgetItem(choice, widget)
        item.setFlags(item.flags() | QtCore.Qt.ItemIsUserCheckable)
        item.setCheckState(QtCore.Qt.Checked if choice in chosen else QtCore.Qt.Unchecked)


def _choices_of(obj, name):
    """The families a CurveNetwork may use (those its Patch offers) or a Remesh (those of its
    pattern), then any chosen one not among them."""
    if name != "Families":
        return None
    if kind(obj) == "Remesh":
        from ..spec import FAMILIES
        offered = list(FAMILIES.get(obj.Pattern, ()))
    else:
        offered = list(getattr(getattr(obj, "Patch", None), "Families", []) or [])
    return offered + [family for family in obj.Families if family not in offered] or None
