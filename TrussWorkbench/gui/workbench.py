"""The TrussWorkbench workbench: toolbar, menu and context menu of the Truss_* commands."""

import FreeCADGui
from FreeCAD import Qt

from .resources import icon_path

# FreeCAD translates workbench texts and toolbar/menu names in the "Workbench" context; these
# mark them for lupdate.
QT_TRANSLATE_NOOP = Qt.QT_TRANSLATE_NOOP

# Order of the toolbar and menu: the parametric chain, then editing and output.
CHAIN_COMMANDS = ["Truss_Boundary", "Truss_Patch", "Truss_Network", "Truss_FormFinding",
                  "Truss_Remesh", "Truss_Economy", "Truss_Truss", "Truss_StructuralCheck"]
EDIT_COMMANDS = ["Truss_Edit"]
EXPORT_COMMANDS = ["Truss_ExportStep", "Truss_ExportIfc", "Truss_ExportCutList",
                   "Truss_SendToFem"]
HELP_COMMANDS = ["Truss_Help"]


def register_translations():
    """Let FreeCAD load Resources/translations/TrussWorkbench_<language>.qm for the user's
    language (Edit > Preferences > General), now and whenever the language changes; InitGui.py
    calls this when the GUI starts, before any command or menu is made."""
    from .resources import translations_dir
    FreeCADGui.addLanguagePath(translations_dir())
    FreeCADGui.updateLocale()


class TrussWorkbench(FreeCADGui.Workbench):
    """Truss structures with members of equal length on minimal and free-form surfaces."""

    MenuText = QT_TRANSLATE_NOOP("Workbench", "Truss")
    ToolTip = QT_TRANSLATE_NOOP("Workbench", "Truss structures with equal members: form "
                                "finding by mean curvature flow, length-oriented remeshing, "
                                "struts, nodes, cut list and STEP")
    Icon = icon_path("TrussWorkbench")

    def Initialize(self):
        from . import commands, preferences
        commands.register_all()
        preferences.add_page()
        commands_in_order = (CHAIN_COMMANDS + ["Separator"] + EDIT_COMMANDS + ["Separator"]
                             + EXPORT_COMMANDS)
        self.appendToolbar(QT_TRANSLATE_NOOP("Workbench", "Truss"), commands_in_order)
        self.appendMenu(QT_TRANSLATE_NOOP("Workbench", "&Truss"), commands_in_order)
        # FreeCAD finds its own Help menu by this untranslated name and adds the entry to it
        self.appendMenu(["&Help"], HELP_COMMANDS)
        commands.install_whats_this()

    def Activated(self):
        from . import commands, progress
        progress.install()
        commands.install_whats_this()      # the actions exist once the menus are made

    def Deactivated(self):
        pass

    def ContextMenu(self, recipient):
        if recipient == "Tree":
            from . import commands
            active = [name for name in CHAIN_COMMANDS + EDIT_COMMANDS + EXPORT_COMMANDS
                      if commands.is_active(name)]
            if active:
                self.appendContextMenu(QT_TRANSLATE_NOOP("Workbench", "Truss"), active)

    def GetClassName(self):
        return "Gui::PythonWorkbench"
