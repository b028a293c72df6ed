"""The workbench is listed, activates, and shows its toolbar, menu and commands."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def main(result):
    import FreeCAD
    import FreeCADGui
    from PySide import QtGui

    result["version"] = list(FreeCAD.Version()[:3])
    result["listed"] = "TrussWorkbench" in FreeCADGui.listWorkbenches()
    FreeCADGui.activateWorkbench("TrussWorkbench")
    gui_common.pump(0.3)
    result["active"] = FreeCADGui.activeWorkbench().name()
    import TrussWorkbench
    result["package_file"] = os.path.realpath(TrussWorkbench.__file__)
    result["workbench_icon"] = FreeCADGui.listWorkbenches()["TrussWorkbench"].Icon

    commands = sorted(c for c in FreeCADGui.listCommands() if c.startswith("Truss_"))
    result["commands"] = commands
    from TrussWorkbench.gui import commands as truss_commands
    result["resources"] = {name: truss_commands.REGISTRY[name].GetResources()
                           for name in commands}
    # Nothing selected, a document open: only the boundary needs nothing Truss-made, and it
    # still needs edges selected, so every command is inactive but Help (which needs nothing).
    FreeCAD.newDocument("Empty")
    gui_common.pump(0.2)
    result["active_without_selection"] = [c for c in commands if FreeCADGui.isCommandActive(c)]

    # Picked edges: the four frame edges of a shape that also has a diagonal make a boundary
    # of those four only; a picked face or vertex is not a boundary input.
    import Part
    doc = FreeCAD.ActiveDocument
    corners = [FreeCAD.Vector(*p) for p in [(0, 0, 0), (100, 0, 0), (100, 100, 0), (0, 100, 0)]]
    edges = [Part.makeLine(corners[i], corners[(i + 1) % 4]) for i in range(4)]
    shape = doc.addObject("Part::Feature", "FrameWithDiagonal")
    shape.Shape = Part.Compound(edges + [Part.makeLine(corners[0], corners[2])])
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(shape, "Vertex1")
    gui_common.pump(0.05)
    result["active_on_vertex"] = FreeCADGui.isCommandActive("Truss_Boundary")
    FreeCADGui.Selection.clearSelection()
    for name in ("Edge1", "Edge2", "Edge3", "Edge4"):
        FreeCADGui.Selection.addSelection(shape, name)
    gui_common.pump(0.05)
    result["active_on_edges"] = FreeCADGui.isCommandActive("Truss_Boundary")
    FreeCADGui.runCommand("Truss_Boundary")
    gui_common.pump(0.1)
    boundary = doc.getObject("Boundary")
    result["picked_boundary"] = {"valid": boundary.isValid(), "sides": boundary.SideCount,
                                 "length": boundary.BoundaryLength.Value,
                                 "links": [list(subs) for _, subs in boundary.Links]}

    window = FreeCADGui.getMainWindow()
    toolbar = window.findChild(QtGui.QToolBar, "Truss")
    result["toolbar_visible"] = bool(toolbar and toolbar.isVisible())
    result["toolbar_actions"] = [a.text() for a in toolbar.actions()] if toolbar else []
    # what the user sees on the toolbar: FreeCAD's own drawing of each command's icon
    result["toolbar_icon_coverage"] = {}
    for action in (toolbar.actions() if toolbar else []):
        if action.text():
            image = action.icon().pixmap(32, 32).toImage()
            opaque = sum(1 for y in range(32) for x in range(32)
                         if image.pixelColor(x, y).alpha() > 0) if not image.isNull() else 0
            result["toolbar_icon_coverage"][action.text()] = opaque / 1024.0
    result["menu_actions"] = []
    for action in window.menuBar().actions():
        if action.text() == "&Truss":
            result["menu_actions"] = [a.text() for a in action.menu().actions()]
    # Every icon through Qt's SVG renderer, drawn as the panels draw it (qt_compat.svg_icon:
    # QtSvg itself, which FreeCAD needs; QIcon(path) needs an icon-engine plugin that Debian's
    # FreeCAD 1.1 lacks): a contact sheet and the share of opaque pixels.
    from TrussWorkbench.gui.qt_compat import svg_icon
    icons = [result["workbench_icon"]] + [r["Pixmap"] for r in result["resources"].values()]
    size = 64
    sheet = QtGui.QImage(size * len(icons), size, QtGui.QImage.Format_ARGB32)
    sheet.fill(QtGui.QColor(255, 255, 255))
    painter = QtGui.QPainter(sheet)
    result["icon_coverage"] = {}
    for index, icon_file in enumerate(icons):
        image = svg_icon(icon_file, size).pixmap(size, size).toImage()
        opaque = sum(1 for y in range(size) for x in range(size)
                     if image.pixelColor(x, y).alpha() > 0) if not image.isNull() else 0
        result["icon_coverage"][os.path.basename(icon_file)] = opaque / float(size * size)
        painter.drawImage(index * size, 0, image)
    painter.end()
    sheet.save(os.path.join(gui_common.OUT, "icons.png"))
    path = os.path.join(gui_common.OUT, "window.png")
    window.grab().save(path)
    result["window_png"] = path


gui_common.run(main)
