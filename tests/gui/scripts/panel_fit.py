"""Every task panel of the workbench fits the dock FreeCAD shows it in, in its default layout
(designer.py, point 2): each opened by a double-click in the tree, screenshot, and every field,
button and status measured against the dock's right edge."""
import gui_common
import tree_clicks


PANELS = [("Boundary", "TrussBoundaryPanel"), ("Patch", "TrussPatchPanel"),
          ("CurveNetwork", "TrussNetworkPanel"), ("FormFinding", "TrussFormFindingPanel"),
          ("Truss", "TrussTrussPanel"), ("Remesh", "TrussRemeshPanel"),
          ("StructuralCheck", "TrussStructuralCheckPanel")]


def panels_fit(result, doc):
    """Point 2: open each panel by a tree double-click, screenshot it, measure what is cut.
    Every panel of the workbench: the Remesh and StructuralCheck made for it, removed after."""
    import TrussWorkbench as tw
    extras = [tw.make_remesh(doc.getObject("FormFinding"), divisions=(4, 4), steps=5),
              tw.make_structural_check(doc.getObject("Truss"))]
    doc.recompute()
    # one function a panel: its widgets' wrappers are let go of before the next one opens
    result["panels_fit"] = {label: _fit_of(doc.getObject(label), form_name)
                            for label, form_name in PANELS}
    for extra in extras:
        doc.removeObject(extra.Name)
    doc.recompute()


def _fit_of(obj, form_name):
    """Open the panel of ``obj`` by a tree double-click, screenshot it, measure what its dock
    cuts off at the right, Cancel it."""
    import FreeCADGui
    from PySide import QtGui
    panel = tree_clicks.open_panel(obj, form_name)
    window = FreeCADGui.getMainWindow()
    combo = _dock_of(panel)
    scroll = panel
    while scroll is not None and not isinstance(scroll, QtGui.QScrollArea):
        scroll = scroll.parentWidget()
    viewport = scroll.viewport() if scroll is not None else combo
    right_edge = min(viewport.mapTo(window, viewport.rect().topRight()).x(),
                     combo.mapTo(window, combo.rect().topRight()).x())
    widgets = gui_common.showing(panel.findChildren(QtGui.QWidget)) + [
        button for box in gui_common.showing(window.findChildren(QtGui.QDialogButtonBox))
        for button in gui_common.showing(box.buttons())]
    cut = [widget.objectName() or widget.text() for widget in widgets
           if widget.mapTo(window, widget.rect().topRight()).x() > right_edge
           and widget.objectName() != "qt_scrollarea_viewport"]
    fit = {"cut": sorted(set(cut)), "combo_width": combo.width(),
           "combo_title": combo.windowTitle(), "window": [window.width(), window.height()],
           "panel_min_width": panel.minimumSizeHint().width(),
           "shot": tree_clicks.window_shot(f"panel_{obj.Label}.png")}
    del panel, scroll, viewport, widgets
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    return fit


def _dock_of(panel):
    """The dock that shows the task panel ``panel``: the Combo View (0.20), 1.0's own Tasks
    dock, or 1.1's Tasks dock drawn as an overlay on the 3D view."""
    from PySide import QtGui
    dock = panel
    while dock is not None and not isinstance(dock, QtGui.QDockWidget):
        dock = dock.parentWidget()
    if dock is None:
        raise AssertionError(f"the panel {panel.objectName()} is in no dock")
    return dock
