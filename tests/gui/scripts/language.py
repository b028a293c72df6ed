"""Issue 24, point 11: the Help menu's TrussWorkbench documentation entry, What's This texts,
and the German translation shipped in Resources/translations, loaded by FreeCAD when the
language is switched (FreeCADGui.setLocale), as Edit > Preferences > General does."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def command_texts(names):
    """{command: (menu text, tool tip, What's This)} of the main window's actions."""
    import FreeCADGui
    from PySide import QtGui
    texts = {}
    for action in FreeCADGui.getMainWindow().findChildren(QtGui.QAction):
        try:
            if action.objectName() in names:
                texts.setdefault(action.objectName(),
                                 (action.text(), action.toolTip(), action.whatsThis()))
        except RuntimeError:
            pass
    return texts


def help_menu_entries():
    """The texts of the main window's Help menu."""
    import FreeCADGui
    for action in FreeCADGui.getMainWindow().menuBar().actions():
        menu = action.menu()
        if menu is not None and action.text().replace("&", "") in ("Help", "Hilfe"):
            return [entry.text() for entry in menu.actions()]
    return []


def main(result):
    import FreeCADGui
    from PySide import QtCore
    from TrussWorkbench.gui import commands
    from TrussWorkbench.gui.resources import translations_dir

    FreeCADGui.activateWorkbench("TrussWorkbench")
    gui_common.pump(0.3)
    names = [command.name for command in commands.COMMANDS]
    result["tables"] = {c.name: [c.menu, c.tooltip] for c in commands.COMMANDS}
    result["english"] = command_texts(names)
    result["help_menu"] = help_menu_entries()
    opened = []
    commands.open_documentation = opened.append
    FreeCADGui.runCommand("Truss_Help")
    gui_common.pump(0.1)
    result["help_opened"] = opened
    # the compiled file itself, through Qt's translator
    qm = os.path.join(translations_dir(), "TrussWorkbench_de.qm")
    translator = QtCore.QTranslator()
    result["qm"] = {"path": qm, "loaded": bool(translator.load(qm)),
                    "Truss_Truss": translator.translate("Truss_Truss", "Truss"),
                    "panel": translator.translate("TrussTrussPanel", "Diameter")}
    # the user switches to German: FreeCAD loads every registered *_de.qm
    FreeCADGui.setLocale("German")
    gui_common.pump(0.5)
    result["locale"] = FreeCADGui.getLocale()
    result["german"] = command_texts(names)
    result["german_help_menu"] = help_menu_entries()
    FreeCADGui.setLocale("English")
    gui_common.pump(0.3)
    result["back_to_english"] = command_texts(["Truss_Truss"])


gui_common.run(main)
