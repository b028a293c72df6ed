"""The workbench's preferences: one parameter group, read through FreeCAD.ParamGet, written by
the preference page (Resources/ui/preferences.ui, Edit > Preferences > Truss).

They are the defaults of what the GUI commands make (the commands put the values into the
``tw.make_*`` call they record, so a macro replays the same design whatever the preferences
are then) and whether a failed command shows a dialog.  Headless scripts pass their values.
"""

import FreeCAD

from ..core.catalog import PROFILES as PROFILE_CHOICES, TRUSS_DEFAULTS

PARAMETER_PATH = "User parameter:BaseApp/Preferences/Mod/TrussWorkbench"
PROFILES = list(PROFILE_CHOICES.names)   # the page's combo box order (stored as its index)

# name: (kind, default); the names are the page widgets' prefEntry
DEFAULTS = {
    "Profile": ("int", 0),
    "Diameter": ("float", TRUSS_DEFAULTS.diameter),
    "Wall": ("float", TRUSS_DEFAULTS.wall),
    "NodeDiameter": ("float", TRUSS_DEFAULTS.node_diameter),
    "Tolerance": ("float", 0.0),
    "ShowDialogs": ("bool", True),
}


def parameters():
    return FreeCAD.ParamGet(PARAMETER_PATH)


def get(name):
    """The preference ``name`` (its default when never set)."""
    kind, default = DEFAULTS[name]
    group = parameters()
    if kind == "int":
        return group.GetInt(name, default)
    if kind == "bool":
        return group.GetBool(name, default)
    return group.GetFloat(name, default)


def truss_arguments():
    """Keyword arguments of make_truss from the preferences."""
    index = get("Profile")
    return {"profile": PROFILES[index] if 0 <= index < len(PROFILES) else PROFILES[0],
            "diameter": get("Diameter"), "wall": get("Wall"),
            "node_diameter": get("NodeDiameter")}


def solver_arguments():
    """Keyword arguments of make_form_finding / make_remesh from the preferences."""
    return {"tolerance": get("Tolerance")}


def show_dialogs():
    return get("ShowDialogs")


def add_page():
    """Register the preference page (idempotent per session)."""
    import FreeCADGui
    from .resources import ui_path
    if not _added["page"]:
        import os
        from .resources import icon_path
        # the page group's icon is looked up as "preferences-truss"
        FreeCADGui.addIconPath(os.path.dirname(icon_path("preferences-truss")))
        FreeCADGui.addPreferencePage(ui_path("preferences"), "Truss")
        _added["page"] = True


_added = {"page": False}
