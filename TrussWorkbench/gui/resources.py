"""Paths of the workbench's icons and Qt Designer files.

Found from the imported package (``TrussWorkbench/__file__``), not from InitGui.py, which FreeCAD
0.20 runs with exec() and no ``__file__``.  ``FreeCAD.getUserAppDataDir()/Mod/TrussWorkbench``
is the fallback for an install without the package's own folder layout.
"""

import os

import TrussWorkbench


def _candidate_roots():
    package_dir = os.path.dirname(os.path.abspath(TrussWorkbench.__file__))
    yield os.path.dirname(package_dir)
    try:
        import FreeCAD
        yield os.path.join(FreeCAD.getUserAppDataDir(), "Mod", "TrussWorkbench")
    except ImportError:
        pass


def resources_dir():
    """The Resources folder of the checkout (contains icons/ and ui/)."""
    for root in _candidate_roots():
        folder = os.path.join(root, "Resources")
        if os.path.isdir(os.path.join(folder, "icons")):
            return folder
    raise FileNotFoundError("TrussWorkbench: Resources/icons not found next to the TrussWorkbench "
                            "package; reinstall the workbench (make setup)")


def icon_path(name):
    """Absolute path of ``Resources/icons/<name>.svg``."""
    return os.path.join(resources_dir(), "icons", name + ".svg")


def ui_path(name):
    """Absolute path of ``Resources/ui/<name>.ui``."""
    return os.path.join(resources_dir(), "ui", name + ".ui")


def translations_dir():
    """``Resources/translations``: TrussWorkbench_<language>.qm (and the .ts they are made
    from), the folder registered with FreeCADGui.addLanguagePath."""
    return os.path.join(resources_dir(), "translations")


def documentation_path():
    """The workbench's user guide in FreeCAD: docs/freecad-gui.md beside Resources."""
    return os.path.join(os.path.dirname(resources_dir()), "docs", "freecad-gui.md")
