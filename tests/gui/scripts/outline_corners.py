"""Issue 12: the Boundary panel chooses a one-loop outline's corners by clicks on its vertex
list (and Automatic gives them back to Sides); the Patch panel's Lattice box says "clipped
(outline)", disabled, while the outline is not four-sided, and offers the choice again once it
is."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402

HEXAGON = [(0, 0, 0), (2000, 0, 200), (3000, 1500, 0), (2000, 3000, 200), (0, 3000, 0),
           (-1000, 1500, 200)]


def toggle(corner_list, row):
    """Click the check box of the list's row, where the style draws it."""
    from PySide import QtGui
    item = corner_list.item(row)
    corner_list.scrollToItem(item)
    option = QtGui.QStyleOptionViewItem()
    option.rect = corner_list.visualItemRect(item)
    option.features = QtGui.QStyleOptionViewItem.HasCheckIndicator
    box = corner_list.style().subElementRect(QtGui.QStyle.SE_ItemViewItemCheckIndicator, option,
                                             corner_list)
    tree_clicks.click(corner_list.viewport(), box.center())
    gui_common.pump(0.05)


def checked(corner_list):
    from PySide import QtCore
    return [i for i in range(corner_list.count())
            if corner_list.item(i).checkState() == QtCore.Qt.Checked]


def lattice_box(panel):
    from PySide import QtGui
    box = panel.findChild(QtGui.QComboBox, "Lattice")
    divisions = [panel.findChild(QtGui.QWidget, name) for name in ("DivisionsU", "DivisionsV")]
    return {"enabled": box.isEnabled(), "items": [box.itemText(i) for i in range(box.count())],
            "current": box.currentText(),
            "divisions_enabled": [widget.isEnabled() for widget in divisions],
            "min_width": box.minimumWidth()}


def main(result):
    import FreeCAD
    import FreeCADGui
    import Part
    from PySide import QtGui
    import TrussWorkbench as tw
    FreeCADGui.activateWorkbench("TrussWorkbench")
    doc = FreeCAD.newDocument("Corners")
    frame = doc.addObject("Part::Feature", "Hex")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in HEXAGON + HEXAGON[:1]])
    boundary = tw.make_boundary(doc, [frame], name="HexBoundary")
    patch = tw.make_patch(boundary, pattern="diamond", spacing=800.0, name="HexPatch")
    doc.recompute()
    gui_common.pump(0.2)
    result["start"] = {"sides": boundary.SideCount, "patch": patch.Status,
                       "lattice": patch.Lattice}
    # the six-sided outline: the Patch's Lattice box tells the truth
    panel = tree_clicks.open_panel(patch, "TrussPatchPanel")
    result["lattice_six_sides"] = lattice_box(panel)
    box = panel.findChild(QtGui.QComboBox, "Lattice")
    result["lattice_tooltip"] = box.toolTip()
    # the whole text is shown: the box is wider than the text and its drop-down arrow
    result["lattice_room"] = box.width() - box.fontMetrics().boundingRect(box.currentText()).width()
    result["patch_shot"] = tree_clicks.window_shot("panel_Patch_clipped_outline.png")
    tree_clicks.click_button(panel, "Apply")          # Apply must leave Lattice alone
    result["lattice_after_apply"] = {"Lattice": patch.Lattice, "valid": patch.isValid()}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    del panel, box          # no form may outlive its widget (gui_common.dead_forms)
    # the Boundary panel: every vertex of the loop, the corners checked
    panel = tree_clicks.open_panel(boundary, "TrussBoundaryPanel")
    corner_list = panel.findChild(QtGui.QListWidget, "cornerList")
    sides = panel.findChild(QtGui.QSpinBox, "Sides")
    result["list"] = [corner_list.item(i).text() for i in range(corner_list.count())]
    result["checked_before"] = checked(corner_list)
    result["sides_enabled_before"] = sides.isEnabled()
    toggle(corner_list, 2)
    toggle(corner_list, 5)
    result["checked_after_clicks"] = checked(corner_list)
    result["sides_enabled_after_clicks"] = sides.isEnabled()
    result["hint"] = panel.findChild(QtGui.QLabel, "cornerHint").text()
    tree_clicks.click_button(panel, "Apply")
    gui_common.wait_until(lambda: list(boundary.Corners) == [0, 1, 3, 4]
                          and "Touched" not in patch.State)
    result["after_apply"] = {"Corners": list(boundary.Corners), "sides": boundary.SideCount,
                             "corner_points": [list(p) for p in boundary.CornerPoints],
                             "checked": checked(corner_list), "valid": boundary.isValid(),
                             "patch": patch.Status}
    FreeCADGui.SendMsgToActiveView("ViewFit")
    result["shot"] = tree_clicks.window_shot("panel_Boundary_corners.png")
    gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
    del panel, corner_list, sides
    # four sides now: the Lattice choice counts again
    panel = tree_clicks.open_panel(patch, "TrussPatchPanel")
    result["lattice_four_sides"] = lattice_box(panel)
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    del panel
    # Automatic gives the corners back to Sides; Cancel restores the chosen ones
    panel = tree_clicks.open_panel(boundary, "TrussBoundaryPanel")
    corner_list = panel.findChild(QtGui.QListWidget, "cornerList")
    tree_clicks.click_button(panel, "Automatic")
    tree_clicks.click_button(panel, "Apply")
    gui_common.wait_until(lambda: not list(boundary.Corners) and "Touched" not in patch.State)
    result["after_automatic"] = {"Corners": list(boundary.Corners), "sides": boundary.SideCount,
                                 "checked": checked(corner_list)}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: list(boundary.Corners) == [0, 1, 3, 4])
    result["after_cancel"] = {"Corners": list(boundary.Corners), "sides": boundary.SideCount}
    result["report"] = gui_common.report_text()


gui_common.run(main)
