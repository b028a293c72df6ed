"""Issue 16 in the GUI: a triangle and a hexagon from one closed sketch each, and a circle
sketch made one loop in the Boundary panel (its Sides field, a real click on Apply), each
taken to a Truss by the commands and the task panels: Patch by member spacing (a Spacing of 0
first, which an outline refuses with one line), CurveNetwork, two-phase FormFinding, Truss.
Each outline gets its own document; a screenshot of the window shows each truss."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402
import tree_clicks  # noqa: E402

SPACING = 1000.0          # mm: the lattice member length, also the target length
# name, corner count (0: a circle), radius in mm, the Patch pattern chosen in its panel
OUTLINES = [("Triangle", 3, 4000.0, "diamond"), ("Hexagon", 6, 3500.0, "grid"),
            ("Circle", 0, 3500.0, "diamond")]
LATTICE_FAMILIES = {"diamond": ["diagonals", "antidiagonals"], "grid": ["rows", "columns"]}


def closed_sketch(doc, name, corners, radius):
    import FreeCAD
    import Part
    sketch = doc.addObject("Sketcher::SketchObject", name)
    if corners == 0:
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1),
                                       radius))
    else:
        points = [FreeCAD.Vector(radius * math.cos(math.pi / 2 + 2 * math.pi * k / corners),
                                 radius * math.sin(math.pi / 2 + 2 * math.pi * k / corners), 0)
                  for k in range(corners)]
        for k in range(corners):
            sketch.addGeometry(Part.LineSegment(points[k], points[(k + 1) % corners]))
    doc.recompute()
    return sketch


def run_command(command, selection):
    import FreeCADGui
    FreeCADGui.Selection.clearSelection()
    for obj in selection:
        FreeCADGui.Selection.addSelection(obj)
    gui_common.pump(0.05)
    FreeCADGui.runCommand(command)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog())


def click_ok(obj):
    import FreeCADGui
    from PySide import QtGui
    gui_common.click_task_button(QtGui.QDialogButtonBox.Ok)
    gui_common.wait_until(lambda: not FreeCADGui.Control.activeDialog()
                          and "Touched" not in obj.State)


def choose(combo, text):
    index = combo.findText(text)
    if index < 0:
        raise AssertionError(f"{combo.objectName()} offers no {text!r}")
    combo.setCurrentIndex(index)


def circle_to_one_loop(boundary, seen):
    """The Boundary panel's Sides field: 1 makes the circle one loop; FirstSide's range then
    shrinks to the one side."""
    from PySide import QtGui
    panel = tree_clicks.open_panel(boundary, "TrussBoundaryPanel")
    sides = panel.findChild(QtGui.QSpinBox, "Sides")
    first_side = panel.findChild(QtGui.QSpinBox, "FirstSide")
    seen["sides_field"] = {"range": [sides.minimum(), sides.maximum()],
                           "tooltip": sides.toolTip(), "value": sides.value()}
    seen["side_count_before"] = boundary.SideCount
    seen["first_side_range_before"] = [first_side.minimum(), first_side.maximum()]
    sides.setValue(1)
    tree_clicks.click_button(panel, "Apply")
    gui_common.wait_until(lambda: boundary.Sides == 1 and "Touched" not in boundary.State)
    seen["side_count_after"] = boundary.SideCount
    seen["first_side_range_after"] = [first_side.minimum(), first_side.maximum()]
    tree_clicks.window_shot("panel_Boundary_circle_one_loop.png")
    click_ok(boundary)


def patch_by_spacing(doc, patch, pattern, seen):
    """The Patch panel: Spacing 0 (divisions only) is refused in one line, then the pattern and
    a Spacing of SPACING make the lattice."""
    from PySide import QtGui
    panel = tree_clicks.open_panel(patch, "TrussPatchPanel")
    spacing = panel.findChild(QtGui.QWidget, "Spacing")
    pattern_box = panel.findChild(QtGui.QComboBox, "Pattern")
    seen["patterns"] = [pattern_box.itemText(i) for i in range(pattern_box.count())]
    seen["lattices"] = [panel.findChild(QtGui.QComboBox, "Lattice").itemText(i) for i in
                        range(panel.findChild(QtGui.QComboBox, "Lattice").count())]
    seen["spacing_widget"] = spacing.metaObject().className()
    seen["spacing_command"] = float(spacing.property("rawValue"))
    report_before = gui_common.report_text()
    spacing.setProperty("rawValue", 0.0)
    tree_clicks.click_button(panel, "Apply")
    gui_common.wait_until(lambda: "Touched" not in patch.State)
    report = gui_common.report_text()[len(report_before):]
    seen["divisions_only"] = {"valid": patch.isValid(), "status": patch.Status,
                              "report": report}
    choose(pattern_box, pattern)
    spacing.setProperty("rawValue", SPACING)
    tree_clicks.click_button(panel, "Apply")
    gui_common.wait_until(lambda: patch.isValid() and "Touched" not in patch.State)
    seen["patch_status"] = patch.Status
    tree_clicks.window_shot(f"panel_Patch_{patch.Document.Name}.png")
    del panel       # this frame outlives the call (tree_clicks.click_button)
    click_ok(patch)


def two_phase(form):
    from PySide import QtGui
    panel = tree_clicks.open_panel(form, "TrussFormFindingPanel")
    choose(panel.findChild(QtGui.QComboBox, "Method"), "two-phase")
    choose(panel.findChild(QtGui.QComboBox, "Mode"), "length")
    panel.findChild(QtGui.QWidget, "Length").setProperty("rawValue", SPACING)
    panel.findChild(QtGui.QDoubleSpinBox, "Omega").setValue(800.0)
    panel.findChild(QtGui.QSpinBox, "Steps").setValue(300)
    panel.findChild(QtGui.QSpinBox, "Refine").setValue(2)
    click_ok(form)


def outline_chain(name, corners, radius, pattern):
    import FreeCAD
    import FreeCADGui
    from TrussWorkbench.core.layouts.outline_patch import smallest_angles
    from TrussWorkbench.document.geometry import as_array
    from TrussWorkbench.objects.patch import build_patch
    doc = FreeCAD.newDocument(f"Outline{name}")
    sketch = closed_sketch(doc, name, corners, radius)
    seen = {}
    run_command("Truss_Boundary", [sketch])
    boundary = doc.getObject("Boundary")
    if corners == 0:
        circle_to_one_loop(boundary, seen)
    seen["sides"] = boundary.SideCount
    run_command("Truss_Patch", [boundary])
    patch = doc.getObject("Patch")
    patch_by_spacing(doc, patch, pattern, seen)
    run_command("Truss_Network", [patch])
    network = doc.getObject("CurveNetwork")
    seen["network_families"] = list(network.Families)
    run_command("Truss_FormFinding", [network])
    form = doc.getObject("FormFinding")
    two_phase(form)
    run_command("Truss_Truss", [form])
    truss = doc.getObject("Truss")
    seen["objects"] = {obj.Name: [obj.isValid(), obj.Status if "Status" in obj.PropertiesList
                                  else None]
                       for obj in doc.Objects}
    seen["method"] = [form.Method, form.Mode, float(form.Length.Value), form.Refine]
    names = list(form.FamilyNames)
    seen["families"] = {family: {"members": form.FamilyMembers[names.index(family)],
                                 "max_rel_dev": form.FamilyMaxRelDev[names.index(family)],
                                 "mean": form.FamilyMean[names.index(family)]}
                        for family in LATTICE_FAMILIES[pattern] if family in names}
    core = build_patch(patch)
    seen["smallest_angle"] = float(smallest_angles(as_array(form.Vertices), core.mesh.F).min())
    # Euler for a triangulated disk: edges = vertices + faces - 1
    seen["truss"] = {"members": truss.MemberCount, "vertices": len(form.Vertices),
                     "faces": len(core.mesh.F), "solids": len(truss.Shape.Solids)}
    for obj in doc.Objects:
        obj.ViewObject.Visibility = obj.Name == "Truss"
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    gui_common.pump(0.3)
    seen["shot"] = os.path.join(gui_common.OUT, f"truss_{name}.png")
    view.saveImage(seen["shot"], 800, 600, "White")
    seen["window_shot"] = tree_clicks.window_shot(f"window_{name}.png")
    FreeCAD.closeDocument(doc.Name)
    gui_common.pump(0.2)
    return seen


def main(result):
    import FreeCADGui
    FreeCADGui.activateWorkbench("TrussWorkbench")
    catcher = gui_common.DialogCatcher()
    try:
        for name, corners, radius, pattern in OUTLINES:
            result[name] = outline_chain(name, corners, radius, pattern)
            gui_common.checkpoint(result, name)
    finally:
        result["report"] = gui_common.report_text()
        result["dialogs"] = catcher.seen
        catcher.stop()


gui_common.run(main)
