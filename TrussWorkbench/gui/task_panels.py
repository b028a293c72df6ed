"""Task panels that edit a Truss object's parameters (Resources/ui/*.ui, Qt Designer files).

Each editable widget in a .ui file is named after the property it edits, so one panel class
serves every object: a QComboBox edits an enumeration, a QSpinBox an integer, a QDoubleSpinBox
a float, a Gui::QuantitySpinBox a length (shown in the user's unit system, bound to the property
with Gui.ExpressionBinding so that an expression can be entered or kept), a QListWidget of
checkable items a list of curve families.  Apply writes the changed properties through
FreeCADGui.doCommand, so the Python console and a recording macro show each assignment.

The panel opens an undo transaction: Apply writes the properties and recomputes (the panel
stays open), OK applies and commits, Cancel aborts the transaction, which restores the
parameters and the previous result without solving again.
"""

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from ..core.catalog import MODES, PATTERNS
from ..objects import outcome
from ..objects.upstream import ErrorsQuiet
from .cancel_display import abort_keeping_shared_shapes
from .outline_fields import outline_fields
from .qt_compat import enum_value, is_button, standard_buttons, svg_icon, translate
from .resources import ui_path
from .selection import kind

LENGTH_MIN_MM = 0.001       # a target member length must be above zero (mode length)
UI_FILES = {"Boundary": "boundary", "Patch": "patch", "CurveNetwork": "network",
            "FormFinding": "form_finding", "Remesh": "remesh", "Truss": "truss",
            "StructuralCheck": "structural_check"}
EDITABLE_KINDS = tuple(UI_FILES)


# The ParameterPanel on screen, if any (FreeCAD shows one task dialog at a time).
_open = {"panel": None}


def open_panel():
    return _open["panel"]


def closing():
    """True while the last panel, closed with OK or Cancel, is still FreeCAD's active dialog
    (Qt deletes it when the event loop next runs; FreeCAD shows no other dialog until then)."""
    panel = _open["panel"]
    return bool(FreeCADGui.Control.activeDialog()) and panel is not None and panel.finished


def blocks_edit():
    """True when an open task panel (one of ours not closed yet, or FreeCAD's) must be closed
    before another edit starts."""
    return bool(FreeCADGui.Control.activeDialog()) and not closing()


def edit_when_closed(obj, attempts=40, interval_ms=50):
    """Start editing ``obj`` once the closing panel is gone (a double-click right after OK or
    Cancel would otherwise be lost)."""
    def attempt(left):
        if closing() and left > 0:
            QtCore.QTimer.singleShot(interval_ms, lambda: attempt(left - 1))
        elif not blocks_edit():
            FreeCADGui.ActiveDocument.setEdit(obj, 0)
    QtCore.QTimer.singleShot(0, lambda: attempt(attempts))


def refuse_second_edit(obj):
    """True (and a word to the user) when a task panel is already open: a second edit would
    close it and commit what it applied, so its Cancel would be lost.  FreeCAD's own tasks
    refuse the same way.  The open panel is brought to the front.  A panel that is closing
    does not count (see edit_when_closed)."""
    if not blocks_edit():
        return False
    panel = _open["panel"]
    if panel is not None and panel.finished:
        panel = None               # ours has closed: what is open is another task dialog
    if panel is not None and panel.obj == obj:
        return True            # already editing this object: nothing to do
    busy = translate("the {} panel").format(panel.obj.Label) if panel is not None else \
        translate("another task panel")
    message = translate("{}: {} is open; close it with OK or Cancel first").format(obj.Label,
                                                                                   busy)
    FreeCAD.Console.PrintWarning(message + "\n")
    FreeCADGui.getMainWindow().statusBar().showMessage(message, 8000)
    FreeCADGui.Control.showTaskView()
    return True


def cancel_open_panel(obj):
    """Give the open panel of ``obj`` its Cancel semantics if it is closed any other way."""
    panel = _open["panel"]
    if panel is not None and panel.obj == obj and not panel.finished:
        panel.restore(redraw_shared=False)      # the document may be closing: a plain abort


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
        self.form.setWindowIcon(svg_icon(obj.ViewObject.Proxy.getIcon()))
        self.fields = {name: widget for name, widget in self._named_widgets()
                       if name in obj.PropertiesList}
        self.applied = 0
        self.finished = False
        # what needed a recompute before the panel opened still does after a Cancel
        self.touched_before = {o.Name for o in self.doc.Objects if "Touched" in o.State}
        self.valid_before = {o.Name for o in self.doc.Objects if o.isValid()}
        self.undo_names_before = list(self.doc.UndoNames)      # (gui/cancel_display.py)
        self.doc.openTransaction(translate("Edit {}").format(obj.Label))
        _open["panel"] = self
        _limit_first_side(self.fields.get("FirstSide"), obj)
        set_ranges(self.fields, getattr(obj.Proxy, "INPUTS", ()))
        self.load()
        self._bind_expressions()
        fit_narrow(self.form)
        # the corners of a one-loop Boundary, the lattice an outline decides (outline_fields)
        self.extras = outline_fields(self)
        self.apply_button = add_apply_button(self.form, self.apply)
        self.legend = None
        if kind(obj) == "Truss" and len(obj.GroupLengths):
            from .legend import add_legend
            self.legend = add_legend(self.form, obj)
        if {"Mode", "Length"} <= set(self.fields):
            self._mode_changed()
            self.fields["Mode"].currentIndexChanged.connect(self._mode_changed)
        if kind(obj) == "Remesh" and {"Pattern", "Families"} <= set(self.fields):
            self.fields["Pattern"].currentIndexChanged.connect(self._pattern_changed)
        pick = self.form.findChild(QtGui.QPushButton, "pickSupports")
        if pick is not None:
            pick.clicked.connect(self.pick_supports)

    # --- FreeCAD task dialog protocol -----------------------------------------------------

    def getStandardButtons(self):
        # Apply is the panel's own button (add_apply_button): OK, Cancel and Apply side by side
        # are wider than the default combo view and pushed the whole panel off its edge.
        # A plain int, taken with enum_value (never int() of a PySide6 enum): FreeCAD 0.20
        # and 1.0 read it with Py::Int, newer FreeCAD with PythonWrapper::toEnum; an int
        # suits both, a PySide6 enum only the second (gui/qt_compat.py).
        return enum_value(standard_buttons(QtGui.QDialogButtonBox, "Ok", "Cancel"))

    def clicked(self, button):
        if is_button(button, QtGui.QDialogButtonBox, "Apply"):
            self.apply()

    def accept(self):
        self.apply()
        if not self.obj.isValid() and not outcome.is_cancelled(self.obj):
            # the recompute failed: the panel stays with its one-line error (apply printed it
            # and show_status shows it), for the user to correct or Cancel (issue 24, point 8)
            return False
        self.finished = True
        self.doc.commitTransaction()
        self._close()
        return True

    def reject(self):
        self.restore()
        self._close()
        return True

    def restore(self, redraw_shared=True):
        """Cancel: undo what the panel applied.  The transaction holds the results too
        (solver vertices, shapes, Status), so they come back as they were and nothing is
        recomputed: the objects the undo touched are marked up to date again."""
        self.finished = True
        if self.applied and redraw_shared:
            # 0.20's undo restores a truss as an unshared copy (gui/cancel_display.py)
            abort_keeping_shared_shapes(self.doc, self.undo_names_before)
        else:
            self.doc.abortTransaction()
        for other in self.doc.Objects:
            if other.Name in self.valid_before and not other.isValid():
                # a solve cancelled during an Apply: the undo restores the result but not
                # FreeCAD's error mark; recomputing finds the result up to date (InputHash)
                # and solves nothing
                other.recompute()
        # a second pass: recompute() of one object leaves it (and what follows it) touched,
        # and a failed Apply left both the Truss and its StructuralCheck so (issue 24, point 2)
        for other in self.doc.Objects:
            if "Touched" in other.State and other.Name not in self.touched_before \
                    and other.isValid():
                other.purgeTouched()

    # --- binding ------------------------------------------------------------------------

    def _named_widgets(self):
        for widget in self.form.findChildren(QtGui.QWidget):
            if isinstance(widget, (QtGui.QComboBox, QtGui.QSpinBox, QtGui.QDoubleSpinBox,
                                   QtGui.QListWidget, QtGui.QCheckBox)) or _is_quantity(widget):
                yield widget.objectName(), widget

    def _bind_expressions(self):
        """Gui.ExpressionBinding on every length field: the f(x) button, and a property
        driven by an expression shows it instead of being overwritten."""
        self.bindings = {}
        for name, widget in self.fields.items():
            if _is_quantity(widget):
                binding = FreeCADGui.ExpressionBinding(widget)
                binding.bind(self.obj, name)
                self.bindings[name] = binding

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
            elif isinstance(widget, QtGui.QCheckBox):
                widget.setChecked(bool(value))
            elif _is_quantity(widget):
                widget.setProperty("rawValue", float(getattr(value, "Value", value)))
            else:
                widget.setValue(float(getattr(value, "Value", value)))
        self.loaded = self.values()
        self.show_status()

    def _mode_changed(self, *_):
        """The target Length counts only in a mode that takes it from the user (length, not
        length-start-mean, whose start sets it): it must then be above zero (the field's
        minimum) and starts from the result's mean member length when unset."""
        length = self.fields["Length"]
        in_use = MODES.get(self.fields["Mode"].currentText()).takes_length
        length.setEnabled(in_use)
        if not in_use:
            length.setProperty("minimum", 0.0)
            return
        length.setProperty("minimum", LENGTH_MIN_MM)
        if float(length.property("rawValue")) <= LENGTH_MIN_MM:
            mean = getattr(getattr(self.obj, "LengthsMean", None), "Value", 0.0)
            if mean > 0:
                length.setProperty("rawValue", float(mean))

    def _pattern_changed(self, _index):
        """A Remesh's families follow its pattern: offer the new pattern's, check its default."""
        pattern = PATTERNS.rows.get(self.fields["Pattern"].currentText())
        _fill_checklist(self.fields["Families"], pattern.families if pattern else (),
                        pattern.default_families if pattern else ())

    def values(self):
        """The widgets' values by property name (lengths in mm, as floats)."""
        values = {}
        for name, widget in self.fields.items():
            if isinstance(widget, QtGui.QComboBox):
                values[name] = widget.currentText()
            elif isinstance(widget, QtGui.QListWidget):
                values[name] = [widget.item(i).text() for i in range(widget.count())
                                if widget.item(i).checkState() == QtCore.Qt.Checked]
            elif isinstance(widget, QtGui.QCheckBox):
                values[name] = widget.isChecked()
            elif _is_quantity(widget):
                values[name] = float(widget.property("rawValue"))
            else:
                values[name] = widget.value()
        return values

    def changed(self):
        """The properties whose widget the user changed and whose value differs from the
        object's (a field that clamped what it was shown, e.g. a Length of 0 in a field whose
        minimum is above zero, changes nothing until the user edits it)."""
        changes = {}
        loaded = getattr(self, "loaded", {})
        for name, value in self.values().items():
            if name in loaded and _same(loaded[name], value):
                continue
            if _expression_of(self.obj, name):
                continue            # an expression drives it: the binding keeps it
            current = getattr(self.obj, name)
            current = getattr(current, "Value", current)
            if isinstance(current, bool):
                different = current != value
            elif isinstance(current, (list, tuple)):
                different = list(current) != list(value)
            elif isinstance(current, float):
                different = abs(current - value) > 1e-12 * max(1.0, abs(current))
            else:
                different = str(current) != str(value)
            if different:
                changes[name] = value
        for extra in getattr(self, "extras", ()):
            changes.update(extra.changes())
        return changes

    def apply(self):
        """Write the changed properties and recompute; errors go to the Report view."""
        changes = self.changed()
        target = f"FreeCAD.getDocument({self.doc.Name!r}).getObject({self.obj.Name!r})"
        for name, value in changes.items():
            # the console shows (and a macro records) the assignment the panel makes
            FreeCADGui.doCommand(f"{target}.{name} = {value!r}")
        for name, binding in getattr(self, "bindings", {}).items():
            if binding.hasExpression():
                binding.apply(f"{target}.{name}")
        self.loaded = self.values()
        statuses_before = {o.Name: str(getattr(o, "Status", "")) for o in self.doc.Objects}
        if changes or "Touched" in self.obj.State or not self.obj.isValid():
            # the errors are printed below, each once (FreeCAD 1.x printed a failed Apply's
            # line three times: the object's, its own again, its failed-upstream check's)
            with ErrorsQuiet():
                self.doc.recompute()
        # a new Sides (or new links) changes how many sides FirstSide may pick from
        _limit_first_side(self.fields.get("FirstSide"), self.obj)
        for extra in self.extras:
            extra.refresh()
        self.applied += 1
        if self.legend is not None:             # the groups may have changed
            from .legend import add_legend
            self.legend.setParent(None)
            self.legend = add_legend(self.form, self.obj)
        self.show_status()
        # one line per failure: the panel's object always (Apply never passes in silence),
        # another object only for a new error of its own (a failed-upstream mark says what
        # the first line said)
        for other in self.doc.Objects:
            if other.isValid() or outcome.is_cancelled(other):
                continue
            own_new_error = outcome.kind_of(other) in (outcome.INPUT, outcome.INTERNAL) and \
                str(getattr(other, "Status", "")) != statuses_before.get(other.Name)
            if other == self.obj or own_new_error:
                message = outcome.message_of(other)
                if not message.startswith(other.Label + ": "):
                    message = f"{other.Label}: {message}"
                FreeCAD.Console.PrintError(message + "\n")
        return changes

    def show_status(self):
        label = self.form.findChild(QtGui.QLabel, "status")
        status = getattr(self.obj, "Status", "")
        if label is not None and status:
            label.setText(status)
        legend = self.form.findChild(QtGui.QLabel, "legend")
        if legend is not None:
            from .legend import utilisation_legend_html
            legend.setText(utilisation_legend_html(self.obj))

        sides = self.form.findChild(QtGui.QLabel, "sides")
        if sides is not None and "SideNames" in self.obj.PropertiesList:
            from .side_labels import side_label_texts
            texts = side_label_texts(len(self.obj.SideNames), self.obj.Topology)
            sides.setText("\n".join(f"{text}: {name}" for text, name in
                                     zip(texts, self.obj.SideNames)))

    def pick_supports(self):
        """SupportNodes from the vertices selected in the 3D view (empty: the boundary)."""
        from ..objects.structural_check import nodes_at
        points = [tuple(shape.Point) for item in FreeCADGui.Selection.getSelectionEx()
                  for name, shape in zip(item.SubElementNames, item.SubObjects)
                  if name.startswith("Vertex")]
        try:
            self.obj.SupportNodes = nodes_at(self.obj, points) if points else []
        except Exception as error:      # a point off the nodes: say so, keep the supports
            FreeCAD.Console.PrintError(f"{error}\n")
            return
        self.doc.recompute()
        self.show_status()

    def _close(self):
        # _open keeps the finished panel: closing() tells it from a dialog still open
        FreeCADGui.ActiveDocument.resetEdit()


# The default combo view is 264 px wide; labels, margins and these fields fit in it (a
# number field shows "50.00 mm" and its f(x) button, a list field a word).
FIELD_MIN_WIDTH = 80
NUMBER_MIN_WIDTH = 104


def fit_narrow(form):
    """Let the fields shrink to FIELD_MIN_WIDTH: a spin box's own minimum width is that of
    its largest value with every decimal (up to 180 px), which cut the panels off."""
    for layout in form.findChildren(QtGui.QFormLayout):
        layout.setRowWrapPolicy(QtGui.QFormLayout.WrapLongRows)    # narrow: field under label
        layout.setFieldGrowthPolicy(QtGui.QFormLayout.AllNonFixedFieldsGrow)
    for widget in form.findChildren(QtGui.QWidget):
        if isinstance(widget, (QtGui.QAbstractSpinBox, QtGui.QComboBox)):
            number = isinstance(widget, QtGui.QAbstractSpinBox) and not \
                isinstance(widget, QtGui.QSpinBox)
            widget.setMinimumWidth(NUMBER_MIN_WIDTH if number else FIELD_MIN_WIDTH)
            policy = widget.sizePolicy()
            policy.setHorizontalPolicy(QtGui.QSizePolicy.Expanding)
            widget.setSizePolicy(policy)
            if isinstance(widget, QtGui.QComboBox):
                widget.setSizeAdjustPolicy(QtGui.QComboBox.AdjustToMinimumContentsLengthWithIcon)
                widget.setMinimumContentsLength(6)


def add_apply_button(form, apply):
    """An Apply button in the panel, above its status line (or at the end)."""
    box = QtGui.QDialogButtonBox(standard_buttons(QtGui.QDialogButtonBox, "Apply"), form)
    box.setObjectName("applyButtons")
    button = box.button(QtGui.QDialogButtonBox.Apply)
    button.setToolTip(translate("Recompute with these values; the panel stays open and Cancel "
                                "still restores what was there before it opened"))
    button.clicked.connect(lambda *_: apply())
    layout = form.layout()
    status = form.findChild(QtGui.QLabel, "status")
    index = layout.indexOf(status) if status is not None else -1
    if index >= 0:
        layout.insertWidget(index, box)
    else:
        layout.addWidget(box)
    return button


def _limit_first_side(field, obj):
    """A Boundary's FirstSide picks one of its sides: 0 to SideCount - 1 (the .ui's 3 is a
    four-sided disk's), never below the value it has (so that setting the range never
    changes the field: the panel would see an edit the user did not make)."""
    if field is None or "SideCount" not in obj.PropertiesList:
        return
    field.setMaximum(max(int(obj.SideCount) - 1, int(obj.FirstSide), 0))


def _expression_of(obj, name):
    for path, expression in getattr(obj, "ExpressionEngine", ()):
        if path.lstrip(".") == name:
            return expression
    return None


def set_ranges(fields, table):
    """Each number field's range, step and decimals from its core.inputs row (the object's
    INPUTS), so the panel offers what the spec and the object accept; a field whose value
    must be above its minimum starts one step of its decimals above it, and a "not given"
    value (E = 0: the preset's) stays reachable."""
    for inp in table:
        widget = fields.get(inp.prop)
        if not isinstance(widget, (QtGui.QDoubleSpinBox, QtGui.QSpinBox)) or inp.kind in (
                "flag", "choice", "nodes", "loads"):
            continue
        low = 0 if inp.kind == "groups" else inp.low
        if isinstance(widget, QtGui.QDoubleSpinBox):
            widget.setDecimals(inp.decimals)
            if inp.open_low and low is not None:
                low += 10.0 ** -inp.decimals
        if inp.unset is not None and low is not None:
            low = min(low, inp.unset)
        if low is not None:
            widget.setMinimum(low)
        if inp.high is not None:
            widget.setMaximum(inp.high)
        widget.setSingleStep(inp.step)


def _is_quantity(widget):
    try:
        return widget.metaObject().className() == "Gui::QuantitySpinBox"
    except RuntimeError:        # a widget Qt deleted meanwhile (a closed panel's)
        return False


def _same(a, b):
    if isinstance(a, float) and isinstance(b, float):
        return abs(a - b) <= 1e-12 * max(1.0, abs(a))
    return a == b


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
        offered = list(PATTERNS[obj.Pattern].families)
    else:
        offered = list(getattr(getattr(obj, "Patch", None), "Families", []) or [])
    return offered + [family for family in obj.Families if family not in offered] or None
