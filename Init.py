# FreeCAD runs this file at start-up in every mode (FreeCADCmd and the GUI), before any
# workbench loads.  It stays cheap and App-only on purpose: the document objects and the
# scripting API (`import TrussWorkbench as tw`) are imported on first use, never here, so a
# FreeCADCmd session that does not use the workbench pays nothing for it.

# The self-test a user runs in their own FreeCAD (Test framework, or `freecadcmd -t TestTrussApp`).
FreeCAD.__unit_test__ += ["TestTrussApp"]  # noqa: F821 (a builtin in Init.py)
