"""The workbench under the real FreeCAD GUI: listed, activated, toolbar, menu, commands."""

import os
import xml.dom.minidom

from gui_harness import ROOT, run_gui

EXPECTED_COMMANDS = ["Truss_Boundary", "Truss_Edit", "Truss_ExportCutList", "Truss_ExportStep",
                     "Truss_FormFinding", "Truss_Network", "Truss_Patch", "Truss_Remesh",
                     "Truss_Truss"]


def test_workbench_activates_with_toolbar_menu_and_commands(tmp_path):
    rc, result, log = run_gui("activate.py", tmp_path, timeout=60)
    assert rc == 0, result.get("error", log[-2000:])
    assert result["listed"] and result["active"] == "TrussWorkbench"
    # The GUI imported this checkout's package (through the Mod link), not another copy.
    assert result["package_file"] == os.path.join(ROOT, "TrussWorkbench", "__init__.py")
    assert result["commands"] == EXPECTED_COMMANDS
    assert result["active_without_selection"] == []
    assert result["toolbar_visible"]
    menu_texts = [t for t in result["menu_actions"] if t]
    assert menu_texts == ["Boundary", "Patch", "Curve network", "Form finding",
                          "Static remeshing", "Truss", "Edit parameters", "Export STEP",
                          "Export cut list"]
    assert [t for t in result["toolbar_actions"] if t] == menu_texts
    icons = [result["workbench_icon"]] + [r["Pixmap"] for r in result["resources"].values()]
    for icon in icons:
        assert os.path.isfile(icon), icon
        assert xml.dom.minidom.parse(icon).documentElement.tagName == "svg"
    # Qt renders each icon: neither empty nor a filled square.
    coverage = result["icon_coverage"]
    assert sorted(coverage) == sorted(os.path.basename(i) for i in icons)
    assert all(0.08 < share < 0.9 for share in coverage.values()), coverage
