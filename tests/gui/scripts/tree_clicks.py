"""Clicks a person makes: a real double-click on a tree item, a screenshot of the window."""
import os

import gui_common


def show_tab(text):
    """Click the combo view's tab ``text`` ("Model", "Tasks") as a person would."""
    import FreeCADGui
    from PySide import QtGui
    for tabs in FreeCADGui.getMainWindow().findChildren(QtGui.QTabWidget):
        bar = tabs.tabBar()
        for index in range(bar.count()):
            if bar.tabText(index).replace("&", "") == text and bar.isVisible():
                point = bar.tabRect(index).center()
                send_mouse(bar, "MouseButtonPress", point)
                send_mouse(bar, "MouseButtonRelease", point)
                gui_common.pump(0.1)
                return tabs.currentIndex() == index
    return False


def tree_widget():
    """FreeCAD's document tree (Gui::TreeWidget, the Model tab of the combo view)."""
    import FreeCADGui
    from PySide import QtGui
    show_tab("Model")
    trees = [t for t in FreeCADGui.getMainWindow().findChildren(QtGui.QTreeWidget)
             if t.isVisible() and t.topLevelItemCount()]
    return trees[0] if trees else None


def tree_item(label):
    """(tree, the first row showing ``label``, depth first) or (tree, None).  Qt searches the
    tree (findItems, recursive), so no parent row's wrapper is made on the way (see
    double_click_in_tree)."""
    from PySide import QtCore
    gui_common.pump(0.05)
    tree = tree_widget()
    found = tree.findItems(label, QtCore.Qt.MatchExactly | QtCore.Qt.MatchRecursive, 0)
    return tree, (found[0] if found else None)


def double_click_in_tree(label):
    """Double-click the tree row of the object labelled ``label`` (expanding its parents).

    Returns True when the row was found and clicked."""
    tree, item = tree_item(label)
    if item is None:
        return False
    # Expanding a parent may rebuild its children's items: find the row again after each.
    # A row's wrapper lives only as long as the wrappers of the parents reached from it:
    # PySide6 (6.11, FreeCAD 1.1) invalidates a wrapper's children with it ("Internal C++
    # object (QTreeWidgetItem) already deleted").  So the parents are let go of together with
    # the row, before it is looked up again, and held while it is clicked.
    for _ in range(10):
        parents = [item.parent()]
        while parents[-1] is not None and parents[-1].isExpanded():
            parents.append(parents[-1].parent())
        if parents[-1] is None:
            break
        parents[-1].setExpanded(True)
        del parents, item
        gui_common.pump(0.1)
        tree, item = tree_item(label)
        if item is None:
            return False
    tree.scrollToItem(item)
    gui_common.pump(0.1)
    point = tree.visualItemRect(item).center()
    # The event sequence of a double-click (QTest's, which Debian's PySide2 lacks): press,
    # release, double-click, release, delivered to the tree's viewport as the mouse would.
    for kind in ("MouseButtonPress", "MouseButtonRelease", "MouseButtonDblClick",
                 "MouseButtonRelease"):
        send_mouse(tree.viewport(), kind, point)
    gui_common.pump(0.3)
    return True


def window_shot(name):
    """The whole main window as a PNG in the output folder; returns its path."""
    import FreeCADGui
    gui_common.pump(0.2)
    path = os.path.join(gui_common.OUT, name)
    FreeCADGui.getMainWindow().grab().save(path)
    return path


def send_mouse(widget, kind, point):
    from PySide import QtCore, QtGui
    buttons = QtCore.Qt.NoButton if kind == "MouseButtonRelease" else QtCore.Qt.LeftButton
    event = QtGui.QMouseEvent(getattr(QtCore.QEvent, kind), QtCore.QPointF(point),
                              widget.mapToGlobal(point), QtCore.Qt.LeftButton, buttons,
                              QtCore.Qt.NoModifier)
    QtGui.QApplication.sendEvent(widget, event)
    gui_common.pump(0.02)


def edit_by_double_click(label, panel_name, tries=3):
    """Double-click ``label`` in the tree until its task panel ``panel_name`` shows, as a person
    would click again when nothing opened (on a loaded machine a click that lands while a
    closing dialog is still modal is lost).  Returns the panel, or None after ``tries``."""
    import FreeCADGui
    from PySide import QtGui
    for _ in range(tries):
        double_click_in_tree(label)
        panel = gui_common.wait_visible(QtGui.QWidget, panel_name, seconds=8.0)
        if panel is not None or FreeCADGui.Control.activeDialog():
            return panel
    return None


def click(widget, point=None):
    """A left click (at ``point``, else where a person aims: the box of a check box or radio
    button, the middle of anything else), as the mouse gives it."""
    point = aim(widget) if point is None else point
    for kind in ("MouseButtonPress", "MouseButtonRelease"):
        send_mouse(widget, kind, point)


def aim(widget):
    """Where a person clicks ``widget``.  A check box takes clicks on its box and text only: in
    a wide panel (FreeCAD 1.1's task overlay) the middle of the widget is empty space."""
    from PySide import QtCore, QtGui
    centre = widget.rect().center()
    if isinstance(widget, (QtGui.QCheckBox, QtGui.QRadioButton)):
        metric = (QtGui.QStyle.PM_IndicatorWidth if isinstance(widget, QtGui.QCheckBox)
                  else QtGui.QStyle.PM_ExclusiveIndicatorWidth)
        return QtCore.QPoint(widget.style().pixelMetric(metric, None, widget) // 2 + 1,
                             centre.y())
    return centre


def panel_button(panel, text):
    """The shown push button of ``panel`` whose text (without its & shortcut) is ``text``."""
    from PySide import QtGui
    return [b for b in gui_common.showing(panel.findChildren(QtGui.QPushButton))
            if b.text().replace("&", "") == text][0]


def click_button(panel, text):
    """A click on ``panel``'s push button ``text`` (panel_button).  The form is let go of
    before the click: FreeCAD (0.20 here) keeps the traceback of an error raised in a
    recompute, and with it every frame then running and its locals (gui_common.dead_forms)."""
    button = panel_button(panel, text)
    del panel
    click(button)


def open_panel(obj, panel_name):
    """The task panel ``panel_name`` of ``obj``, opened by double clicks in the tree once no
    other dialog is open and no closed form is held (gui_common.dead_forms)."""
    import FreeCADGui
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    dead = gui_common.dead_forms()
    if dead:
        raise AssertionError(f"opening the {obj.Label} panel: Python still holds closed panel "
                             f"forms ({'; '.join(dead)}); del them after closing a panel "
                             "(gui_common.dead_forms)")
    panel = edit_by_double_click(obj.Label, panel_name)
    if panel is None:
        raise AssertionError(f"the {obj.Label} panel did not open")
    return panel


def flat_view_shot(doc, names, picture):
    """A 1000 x 800 PNG of the 3D view showing only the objects ``names``, unlit ("No shading"
    draw style: every pixel of a face is exactly its colour, so colours can be counted), on
    white; returns its path.  The draw style is put back."""
    import FreeCADGui
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name in names
    view = FreeCADGui.getDocument(doc.Name).ActiveView
    view.viewIsometric()
    view.fitAll()
    FreeCADGui.runCommand("Std_DrawStyle", 4)
    gui_common.pump(0.3)
    path = os.path.join(gui_common.OUT, picture)
    view.saveImage(path, 1000, 800, "White")
    FreeCADGui.runCommand("Std_DrawStyle", 0)
    return path
