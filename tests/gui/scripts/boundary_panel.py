"""Issue 12, point 4: the Boundary panel reverses the loop (a real click on its check box and
on Apply) and its FirstSide field offers exactly the boundary's sides (four, then five)."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402


def lines_through(doc, corners, prefix):
    lines = []
    for k, (a, b) in enumerate(zip(corners, corners[1:] + corners[:1])):
        line = doc.addObject("Part::Line", f"{prefix}{k + 1}")
        line.X1, line.Y1, line.Z1 = a
        line.X2, line.Y2, line.Z2 = b
        lines.append(line)
    return lines


def open_panel(boundary):
    panel = tree_clicks.edit_by_double_click(boundary.Label, "TrussBoundaryPanel")
    if panel is None:
        raise AssertionError(f"the {boundary.Label} panel did not open")
    return panel


def apply_button(panel):
    from PySide import QtGui
    return [b for b in gui_common.showing(panel.findChildren(QtGui.QPushButton))
            if b.text().replace("&", "") == "Apply"][0]


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui
    import TrussWorkbench as tw
    from TrussWorkbench.gui.side_labels import shown_labels
    FreeCADGui.activateWorkbench("TrussWorkbench")
    doc = FreeCAD.newDocument("BoundaryPanel")
    corners = [(0, 0, 0), (1000, 0, 300), (1000, 800, 0), (0, 800, 300)]
    quad = tw.make_boundary(doc, lines_through(doc, corners, "Edge"), name="Quad")
    patch = tw.make_patch(quad, divisions=(4, 2), name="QuadPatch")
    doc.recompute()
    gui_common.pump(0.2)
    result["corners"] = [list(map(float, c)) for c in corners]
    result["before"] = {"names": list(quad.SideNames), "labels": shown_labels(quad.ViewObject)}
    panel = open_panel(quad)
    first_side = panel.findChild(QtGui.QSpinBox, "FirstSide")
    reverse = panel.findChild(QtGui.QCheckBox, "Reversed")
    result["quad_first_side_range"] = [first_side.minimum(), first_side.maximum()]
    tree_clicks.click(reverse)
    result["checked"] = reverse.isChecked()
    tree_clicks.click(apply_button(panel))
    gui_common.wait_until(lambda: quad.Reversed and "Touched" not in quad.State)
    gui_common.pump(0.2)
    result["after_apply"] = {"Reversed": quad.Reversed, "names": list(quad.SideNames),
                             "labels": shown_labels(quad.ViewObject),
                             "panel_sides": panel.findChild(QtGui.QLabel, "sides").text(),
                             "valid": [quad.isValid(), patch.isValid()],
                             "patch": patch.Status}
    FreeCADGui.SendMsgToActiveView("ViewFit")
    result["panel_shot"] = tree_clicks.window_shot("panel_Boundary_reversed.png")
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    gui_common.wait_until(lambda: not quad.Reversed)
    result["after_cancel"] = {"Reversed": quad.Reversed, "names": list(quad.SideNames),
                              "labels": shown_labels(quad.ViewObject)}
    # five sides: FirstSide reaches the fifth (the .ui alone stops at 3)
    pentagon = [(3000, 0, 0), (4000, 0, 200), (4300, 900, 0), (3500, 1500, 200), (2700, 900, 0)]
    five = tw.make_boundary(doc, lines_through(doc, pentagon, "Side"), name="Pentagon")
    doc.recompute()
    result["pentagon_before"] = list(five.SideNames)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())
    panel = open_panel(five)
    first_side = panel.findChild(QtGui.QSpinBox, "FirstSide")
    result["pentagon_first_side_range"] = [first_side.minimum(), first_side.maximum()]
    first_side.setValue(4)
    tree_clicks.click(apply_button(panel))
    gui_common.wait_until(lambda: five.FirstSide == 4 and "Touched" not in five.State)
    result["pentagon_after_apply"] = {"names": list(five.SideNames), "valid": five.isValid()}
    gui_common.click_task_button(QtGui.QDialogButtonBox.Cancel)
    result["report"] = gui_common.report_text()


gui_common.run(main)
