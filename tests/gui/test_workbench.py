"""The workbench under the real FreeCAD GUI: listed, activated, toolbar, menu, commands."""

import os
import xml.dom.minidom

import pytest

from gui_harness import ROOT, run_gui

EXPECTED_COMMANDS = ["Truss_Boundary", "Truss_Economy", "Truss_Edit", "Truss_ExportCutList",
                     "Truss_ExportIfc", "Truss_ExportStep",
                     "Truss_FormFinding", "Truss_Help", "Truss_Network", "Truss_Patch",
                     "Truss_Remesh", "Truss_SendToFem", "Truss_StructuralCheck", "Truss_Truss"]


@pytest.fixture(scope="module")
def activated(tmp_path_factory):
    rc, result, log = run_gui("activate.py", tmp_path_factory.mktemp("activate"), timeout=60)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_workbench_activates_with_toolbar_menu_and_commands(activated):
    result = activated
    assert result["listed"] and result["active"] == "TrussWorkbench"
    # The GUI imported this checkout's package (through the Mod link), not another copy.
    assert result["package_file"] == os.path.join(ROOT, "TrussWorkbench", "__init__.py")
    assert result["commands"] == EXPECTED_COMMANDS
    assert result["active_without_selection"] == ["Truss_Help"]     # Help needs nothing
    assert result["toolbar_visible"]
    menu_texts = [t for t in result["menu_actions"] if t]
    assert menu_texts == ["Boundary", "Patch", "Curve network", "Form finding",
                          "Static remeshing", "Economy", "Truss", "Structural check",
                          "Edit parameters",
                          "Export STEP",
                          "Export IFC",
                          "Export cut list", "Send to FEM"]
    assert [t for t in result["toolbar_actions"] if t] == menu_texts
    icons = [result["workbench_icon"]] + [r["Pixmap"] for r in result["resources"].values()]
    for icon in icons:
        assert os.path.isfile(icon), icon
        assert xml.dom.minidom.parse(icon).documentElement.tagName == "svg"
    # Qt renders each icon: neither empty nor a filled square.
    coverage = result["icon_coverage"]
    # (Help shows the workbench's icon)
    assert sorted(coverage) == sorted({os.path.basename(i) for i in icons})
    assert all(0.08 < share < 0.9 for share in coverage.values()), coverage
    shown = result["toolbar_icon_coverage"]
    assert sorted(shown) == sorted(menu_texts)
    assert all(0.08 < share < 0.9 for share in shown.values()), shown


def test_boundary_from_picked_edges(activated):
    result = activated
    assert result["active_on_vertex"] is False and result["active_on_edges"] is True
    picked = result["picked_boundary"]
    # the square's four sides, not the diagonal: 4 x 100 mm
    assert picked["valid"] and picked["sides"] == 4
    assert abs(picked["length"] - 400.0) < 1e-9
    assert picked["links"] == [["Edge1", "Edge2", "Edge3", "Edge4"]]
