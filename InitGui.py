# FreeCAD runs this file with exec() inside a function (0.20) or as a module (later versions):
# __file__ may be missing and names defined here are not visible inside functions defined here.
# So everything real lives in the importable package; this file only registers the workbench.
import FreeCADGui

from TrussWorkbench.gui.workbench import TrussWorkbench as _TrussWorkbench
from TrussWorkbench.gui.workbench import register_translations as _register_translations
from TrussWorkbench.gui.view_providers import install_restore_hook as _install_restore_hook

_register_translations()
_install_restore_hook()         # documents saved headless get their view providers
FreeCADGui.addWorkbench(_TrussWorkbench())
