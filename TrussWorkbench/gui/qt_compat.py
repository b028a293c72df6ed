"""What differs between PySide2 (FreeCAD 0.20, 1.0) and PySide6 (FreeCAD 1.1) in our panels.

PySide6 turned Qt's enums into Python ``enum.Flag`` members: ``int(QDialogButtonBox.Ok)``
raises TypeError, and FreeCAD 1.1 hands ``clicked`` a ``StandardButton`` instead of an int.
FreeCAD 1.1 reads ``getStandardButtons`` with ``PythonWrapper::toEnum`` (an int, or the
``value`` of an enum), 0.20 and 1.0 with ``Py::Int`` (anything with ``__int__``, which PySide2's
flags have).  So the panels build the binding's own enum combination and hand FreeCAD its
integer value, and compare buttons by value; the integer is always taken the way the binding
allows (``enum_value``), never by ``int()`` of an enum.
"""


def translate(text, context="Truss"):
    """``text`` in the user's language when a translation is installed (the context is what
    lupdate files the string under); the text itself otherwise, or without Qt."""
    try:
        from PySide import QtCore      # FreeCAD's shim: PySide2 or PySide6
    except ImportError:
        return text
    return QtCore.QCoreApplication.translate(context, text)


def enum_value(member):
    """The integer of a Qt enum member or flag combination (PySide2, PySide6) or of an int."""
    value = getattr(member, "value", member)     # PySide6: enum.Flag has .value
    return int(value)                            # PySide2: flags and enums have __int__


def standard_buttons(button_box_class, *names):
    """The combination of ``button_box_class``'s StandardButtons ``names`` ("Ok", "Apply",
    ...), as the binding's own flag type: what getStandardButtons returns."""
    enum = getattr(button_box_class, "StandardButton", button_box_class)
    combined = None
    for name in names:
        member = getattr(enum, name)
        combined = member if combined is None else combined | member
    return combined


def is_button(button, button_box_class, name):
    """True when ``button`` (an int or an enum, whatever FreeCAD passed to ``clicked``) is the
    StandardButton ``name``."""
    enum = getattr(button_box_class, "StandardButton", button_box_class)
    return enum_value(button) == enum_value(getattr(enum, name))


def svg_icon(path, size=64):
    """An icon drawn from the SVG file ``path`` by QtSvg itself, as FreeCAD draws its own.

    ``QIcon(path)`` needs Qt's SVG icon-engine plugin, which Debian's FreeCAD 1.1 (Qt 6) does
    not pull in (qt6-svg-plugins): there it gives an empty icon."""
    from PySide import QtCore, QtGui, QtSvg
    pixmap = QtGui.QPixmap(size, size)
    pixmap.fill(QtCore.Qt.transparent)
    painter = QtGui.QPainter(pixmap)
    QtSvg.QSvgRenderer(path).render(painter)
    painter.end()
    return QtGui.QIcon(pixmap)
