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
    # still needs edges selected, so every command is inactive.
    FreeCAD.newDocument("Empty")
    gui_common.pump(0.2)
    result["active_without_selection"] = [c for c in commands if FreeCADGui.isCommandActive(c)]

    window = FreeCADGui.getMainWindow()
    toolbar = window.findChild(QtGui.QToolBar, "Truss")
    result["toolbar_visible"] = bool(toolbar and toolbar.isVisible())
    result["toolbar_actions"] = [a.text() for a in toolbar.actions()] if toolbar else []
    result["menu_actions"] = []
    for action in window.menuBar().actions():
        if action.text() == "&Truss":
            result["menu_actions"] = [a.text() for a in action.menu().actions()]
    # Every icon through Qt's SVG renderer: a contact sheet and the share of opaque pixels.
    icons = [result["workbench_icon"]] + [r["Pixmap"] for r in result["resources"].values()]
    size = 64
    sheet = QtGui.QImage(size * len(icons), size, QtGui.QImage.Format_ARGB32)
    sheet.fill(QtGui.QColor(255, 255, 255))
    painter = QtGui.QPainter(sheet)
    result["icon_coverage"] = {}
    for index, icon_file in enumerate(icons):
        image = QtGui.QIcon(icon_file).pixmap(size, size).toImage()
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
