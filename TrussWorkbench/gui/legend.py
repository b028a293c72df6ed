"""The legend of a Truss's group colours in its task panel: one row per cut-list group
(colour, group, length, count); selecting rows selects those groups' members in the 3D view."""

import FreeCADGui
from PySide import QtCore, QtGui

from .appearance import NODE_COLOUR
from .qt_compat import translate


def member_faces(shape, members):
    """Sub-element names ("Face12", ...) of the member solids ``members`` (indices into the
    Truss Shape's solids: members first, then nodes)."""
    first = [0]
    for solid in shape.Solids:
        first.append(first[-1] + len(solid.Faces))
    names = []
    for member in members:
        names += [f"Face{k + 1}" for k in range(first[member], first[member + 1])]
    return names


def add_legend(form, truss):
    """A legend list at the end of ``form`` (before its status line); returns it."""
    from ..fabrication.picture import group_colours
    legend = QtGui.QTreeWidget(form)
    legend.setObjectName("legend")
    legend.setRootIsDecorated(False)
    legend.setColumnCount(3)
    legend.setHeaderLabels([QtGui.QApplication.translate("Truss", "Group"),
                            QtGui.QApplication.translate("Truss", "Length"),
                            QtGui.QApplication.translate("Truss", "Count")])
    legend.setSelectionMode(QtGui.QAbstractItemView.ExtendedSelection)
    legend.setToolTip(QtGui.QApplication.translate(
        "Truss", "The colours of the cut-list groups; select a group to select its members"))
    colours = group_colours(len(truss.GroupLengths))
    for index, (length, count) in enumerate(zip(truss.GroupLengths, truss.GroupCounts)):
        item = QtGui.QTreeWidgetItem(legend, [f"G{index + 1:02d}",
                                              _length_text(length), str(count)])
        item.setData(0, QtCore.Qt.UserRole, index)
        item.setIcon(0, _swatch(colours[index]))
    if truss.Nodes:
        item = QtGui.QTreeWidgetItem(legend, [QtGui.QApplication.translate("Truss", "nodes"),
                                              "", str(truss.NodeCount)])
        item.setIcon(0, _swatch(NODE_COLOUR))
        item.setFlags(item.flags() & ~QtCore.Qt.ItemIsSelectable)
    for column in range(3):
        legend.resizeColumnToContents(column)
    legend.setMinimumHeight(110)
    legend.itemSelectionChanged.connect(lambda: select_groups(truss, _selected(legend)))
    layout = form.layout()
    status = form.findChild(QtGui.QLabel, "status")
    index = layout.indexOf(status) if status is not None else -1
    layout.insertWidget(index if index >= 0 else layout.count(), legend)
    return legend


def select_groups(truss, groups):
    """Select the members of cut-list groups ``groups`` (indices) in the 3D view."""
    from ..objects.truss import fabrication_of
    FreeCADGui.Selection.clearSelection()
    if not groups:
        return []
    fab = fabrication_of(truss)
    members = [m for g in groups for m in fab.groups[g].members]
    faces = member_faces(truss.Shape, members)
    FreeCADGui.Selection.addSelection(truss, faces)
    return faces


def _selected(legend):
    return sorted(item.data(0, QtCore.Qt.UserRole) for item in legend.selectedItems()
                  if item.data(0, QtCore.Qt.UserRole) is not None)


def _swatch(colour):
    pixmap = QtGui.QPixmap(14, 14)
    pixmap.fill(QtGui.QColor.fromRgbF(*[float(c) for c in colour[:3]]))
    return QtGui.QIcon(pixmap)


def _length_text(mm):
    import FreeCAD
    return FreeCAD.Units.Quantity(float(mm), FreeCAD.Units.Length).UserString


def utilisation_legend_html(obj):
    """The StructuralCheck's legend: each band's colour, range and member count."""
    from ..analysis.outputs import BAND_COLOURS, BAND_NAMES, utilisation_band
    import numpy as np
    counts = np.bincount(utilisation_band(list(obj.Utilisations)), minlength=len(BAND_NAMES))
    rows = []
    for colour, name, count in zip(BAND_COLOURS, BAND_NAMES, counts):
        hex_colour = "#" + "".join(f"{int(round(255 * c)):02x}" for c in colour)
        rows.append(f"<tr><td style='background-color:{hex_colour}'>&nbsp;&nbsp;&nbsp;&nbsp;"
                    f"</td><td>&nbsp;{name}</td><td align='right'>&nbsp;{count}</td></tr>")
    return f"<b>{translate('Members by utilisation')}</b><table>" + "".join(rows) + "</table>"
