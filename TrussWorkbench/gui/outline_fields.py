"""Panel fields that show what an outline allows: the Boundary's corner vertices and the
Patch's lattice when the outline decides it (task_panels.ParameterPanel calls them).

Each field has ``changes()`` (the properties the user changed, for Apply) and ``refresh()``
(show the object again after a recompute).
"""

import numpy as np
from PySide import QtCore, QtGui

from ..core.layouts.boundary import DISK_SIDES
from .qt_compat import translate
from .selection import kind

CLIPPED_TEXT = "clipped (outline)"


def outline_fields(panel):
    """The extra fields of ``panel``'s object (none for most kinds)."""
    if kind(panel.obj) == "Boundary" and panel.form.findChild(QtGui.QListWidget, "cornerList"):
        return [CornerField(panel)]
    if kind(panel.obj) == "Patch" and "Lattice" in panel.fields:
        return [LatticeTruth(panel)]
    return []


class LatticeTruth:
    """A disk outline that is not four-sided (or one smooth loop laid out by spacing) is always
    laid out by the clipped lattice, whatever Lattice says, sized by its spacing alone: the box
    then reads "clipped (outline)", disabled, Apply leaves the property alone, and the
    Divisions fields are disabled too."""

    def __init__(self, panel):
        self.panel = panel
        self.widget = panel.fields["Lattice"]
        self.tooltip = self.widget.toolTip()
        self.division_tips = {}
        # the box's own minimum width, taken before any refresh widens it for the forced text
        self.narrow_width = self.widget.minimumWidth()
        self.refresh()

    def changes(self):
        return {}

    def refresh(self):
        forced = always_clipped(self.panel.obj)
        widget, fields = self.widget, self.panel.fields
        widget.blockSignals(True)
        if forced:
            fields.pop("Lattice", None)     # the generic binding neither reads nor writes it
            widget.clear()
            widget.addItem(translate(CLIPPED_TEXT))
            if forced == 1:
                why = translate("This outline is one loop: it always takes the lattice "
                                "clipped at the outline")
            elif forced == 4:           # four arcs of a smooth loop, laid out by spacing
                why = translate("This smooth loop, laid out by spacing, always takes the "
                                "lattice clipped at the outline")
            else:
                why = translate("This outline has {} sides: it always takes the lattice "
                                "clipped at the outline").format(forced)
            widget.setToolTip(why)
            # wide enough for the whole text: the form then puts the box under its label
            # (fit_narrow's WrapLongRows) instead of cutting it to "clipped (out"
            widget.setMinimumWidth(_text_width(widget, widget.itemText(0)) + 40)
        elif "Lattice" not in fields:       # the outline has four sides again
            fields["Lattice"] = widget
            widget.clear()
            widget.addItems(self.panel.obj.getEnumerationsOfProperty("Lattice"))
            widget.setCurrentIndex(widget.findText(str(self.panel.obj.Lattice)))
            widget.setToolTip(self.tooltip)
            widget.setMinimumWidth(self.narrow_width)
            self.panel.loaded["Lattice"] = widget.currentText()
        widget.setEnabled(not forced)
        widget.blockSignals(False)
        # such an outline is sized by its member spacing alone: the divisions do not count
        for name in ("DivisionsU", "DivisionsV"):
            divisions = fields.get(name)
            if divisions is None:
                continue
            own = self.division_tips.setdefault(name, divisions.toolTip())
            divisions.setEnabled(not forced)
            divisions.setToolTip(translate("Not used: this outline is laid out by Member "
                                           "spacing") if forced else own)


def _text_width(widget, text):
    metrics = widget.fontMetrics()
    advance = getattr(metrics, "horizontalAdvance", None)      # Qt 5.11 and later
    return advance(text) if advance is not None else metrics.width(text)


def always_clipped(patch):
    """The number of sides (1 for one loop) when ``patch``'s outline takes the clipped lattice
    whatever its Lattice; 0 when the choice counts or the boundary is not computed."""
    from ..core.errors import TrussError
    from ..core.layouts.layout import clipped_layout
    from ..objects.boundary import boundary_sides
    boundary = getattr(patch, "Boundary", None)
    if boundary is None or not len(getattr(boundary, "SideIndex", ())):
        return 0
    try:
        sides = boundary_sides(boundary)
    except TrussError:
        return 0
    spacing = float(patch.Spacing.Value) or None
    if clipped_layout(boundary.Topology, sides, "structured", spacing):
        return len(sides)
    return 0


class CornerField:
    """The vertices of a one-loop Boundary as a checklist: the checked ones are its corners
    (``Corners``).  With Corners empty the sides come from ``Sides``, and the vertices that are
    corners now are shown checked; checking or unchecking one writes Corners, Automatic clears
    it.  Sides is disabled while Corners decides."""

    def __init__(self, panel):
        self.panel = panel
        form = panel.form
        self.list = form.findChild(QtGui.QListWidget, "cornerList")
        self.hint = form.findChild(QtGui.QLabel, "cornerHint")
        self.group = form.findChild(QtGui.QGroupBox, "groupCorners")
        self.automatic = form.findChild(QtGui.QPushButton, "cornersAutomatic")
        self.list.itemChanged.connect(self._edited)
        if self.automatic is not None:
            self.automatic.clicked.connect(self._automatic)
        self.refresh()

    def checked(self):
        return [i for i in range(self.list.count())
                if self.list.item(i).checkState() == QtCore.Qt.Checked]

    def changes(self):
        obj = self.panel.obj
        if self.clear_corners:
            return {"Corners": []} if list(obj.Corners) else {}
        checked = self.checked()
        return {"Corners": checked} if checked != self.loaded else {}

    def refresh(self):
        from ..objects.boundary import loop_vertices
        obj = self.panel.obj
        self.clear_corners = False
        vertices = loop_vertices(obj)
        usable = len(vertices) >= DISK_SIDES[0]
        self.list.blockSignals(True)
        self.list.clear()
        corners = _corner_vertices(obj, vertices) if usable else []
        for index, point in enumerate(vertices if usable else ()):
            text = f"{index}: ({point[0]:.6g}, {point[1]:.6g}, {point[2]:.6g}) mm"
            item = QtGui.QListWidgetItem(text, self.list)
            item.setFlags(item.flags() | QtCore.Qt.ItemIsUserCheckable)
            item.setCheckState(QtCore.Qt.Checked if index in corners else QtCore.Qt.Unchecked)
        self.list.blockSignals(False)
        self.loaded = self.checked()
        for widget in (self.list, self.automatic):
            if widget is not None:
                widget.setEnabled(usable)
        if not usable:
            self.hint.setText(translate("Corners apply when the linked edges join into one "
                                        "closed loop of at least 3 vertices"))
        self._show_rule()

    def _edited(self, _item):
        self.clear_corners = False
        self._show_rule()

    def _automatic(self, *_):
        self.list.blockSignals(True)
        for i in range(self.list.count()):
            self.list.item(i).setCheckState(QtCore.Qt.Unchecked)
        self.list.blockSignals(False)
        self.clear_corners = True
        self._show_rule()

    def _show_rule(self):
        """Sides counts only while Corners is empty: say which rule Apply will use."""
        corners = self.changes().get("Corners", list(self.panel.obj.Corners))
        sides = self.panel.form.findChild(QtGui.QSpinBox, "Sides")
        if sides is not None:
            sides.setEnabled(not corners)
        if self.list.count() == 0:
            return
        if corners:
            self.hint.setText(translate("The checked vertices are the corners ({} sides); "
                                        "Sides is not used").format(len(corners)))
        else:
            self.hint.setText(translate("Automatic: Sides decides the corners (checked: "
                                        "where they are now); check vertices to choose them"))


def _corner_vertices(obj, vertices):
    """Indices of the loop ``vertices`` that are corners of the computed Boundary."""
    if list(obj.Corners):
        return {int(c) for c in obj.Corners}
    points = np.array([tuple(p) for p in obj.CornerPoints], dtype=np.float64).reshape(-1, 3)
    if not len(points) or not obj.isValid():
        return set()
    size = float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))) or 1.0
    distances = np.linalg.norm(vertices[:, None, :] - points[None, :, :], axis=2)
    return {int(i) for i in np.nonzero(distances.min(axis=1) <= 1e-6 * size)[0]}
