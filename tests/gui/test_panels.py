"""Task panels, the solve progress dialog and error reporting in the real GUI
(scripts/panels.py)."""

import pytest

from gui_harness import run_gui, workbench_lines
from TrussWorkbench.core.catalog import PATTERNS


@pytest.fixture(scope="module")
def panels(tmp_path_factory):
    rc, result, log = run_gui("panels.py", tmp_path_factory.mktemp("panels"), timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_double_click_opens_the_solver_panel_apply_writes_and_cancel_restores(panels):
    assert all(panels["valid"].values()), panels["valid"]
    assert panels["form_panel_open"]
    assert panels["form_panel_loaded"] == {"Steps": 60, "Mode": "uniform", "TimeStep": 0.00625}
    # Apply: the property changes, the solver reruns once for 90 steps, the panel stays.
    assert panels["after_apply"] == {"Steps": 90, "StepsTaken": 90, "runs": 1, "valid": True,
                                     "panel_open": True}
    # Cancel (after Apply and another edit): parameters and result are those from before the
    # panel opened, without another solver run, and the panel is closed.
    # The undo and redo lists are as an abort leaves them, and the truss is drawn from its
    # shared prototypes again (gui/cancel_display.py).
    assert panels["after_cancel"] == {"Steps": 60, "StepsTaken": 60, "Omega": 800.0, "runs": 0,
                                      "valid": True, "panel_open": False, "undo": True,
                                      "redo": [], "truss_shares": True}


def test_patch_and_network_panels(panels):
    # the combo box offers the catalog's patterns (grid-alternating too: no GUI edit needed)
    assert panels["patch_panel_loaded"] == {"Pattern": "grid", "Patterns": list(PATTERNS.names),
                                            "DivisionsU": 6}
    assert "grid-alternating" in panels["patch_panel_loaded"]["Patterns"]
    # 7 x 6 cells: 8 x 7 vertices, and the form finding downstream follows.
    assert panels["patch_after_apply"] == {"VertexCount": 56, "form_vertices": 56}
    assert panels["patch_after_cancel"] == {"DivisionsU": 6, "VertexCount": 49,
                                            "form_vertices": 49, "valid": [True, True, True]}
    # The grid offers rows, columns, diagonals and boundary; the network uses three of them.
    assert panels["network_panel_loaded"] == {"boundary": True, "columns": True,
                                              "diagonals": False, "rows": True}
    assert panels["network_panel_closed"]


def test_edit_command_opens_the_truss_panel_and_ok_recomputes(panels):
    assert panels["edit_active"] and panels["truss_panel_open"]
    assert panels["truss_panel_loaded"] == {"Diameter": 20.0, "Profile": "tube"}
    assert panels["after_ok"] == {"Diameter": 30.0, "Profile": "rod", "valid": True,
                                  "touched": False, "panel_open": False, "undo": ["Edit Truss"]}


def test_progress_dialog_cancel_stops_the_solve_and_keeps_the_result(panels):
    seen = panels["progress"]
    assert seen["visible"] and seen["modal"] and seen["clicked"]
    assert seen["maximum"] == 1000 and 0 < seen["value"] < 1000
    assert seen["label"].startswith("Solving FormFinding\nflow step ")
    after = panels["after_solve_cancel"]
    assert after["Status"].startswith("Cancelled")
    assert after["StepsTaken"] == after["StepsTaken_before"] == 60
    assert not after["dialog_left_open"]
    assert after["error_dialogs"] == 0            # a cancel the user asked for: no dialog
    # ... and one calm line in the Report view: no traceback, no "Recompute failed!"
    lines = workbench_lines(panels["cancel_report"])
    assert len(lines) == 1, lines
    assert lines[0].endswith("Cancelled by the user: FormFinding keeps its last result")
    # the same from the FormFinding panel's Apply; the panel's Cancel then restores
    assert panels["apply_cancel_clicked"]
    lines = workbench_lines(panels["apply_cancel_report"])
    assert len(lines) == 1 and lines[0].endswith("Cancelled by the user: FormFinding keeps "
                                                 "its last result"), lines
    # valid again (the undo alone left FreeCAD's error mark), without solving again
    assert panels["apply_cancel_restored"] == {"Steps": 60, "valid": True, "solver_runs": 0}


def test_errors_dialog_only_for_a_new_object_report_view_always(panels):
    later = panels["later_error"]
    assert not later["valid"] and later["Status"].startswith("Error: ")
    assert later["error_dialogs"] == 0
    [dialog] = panels["command_error_dialogs"]
    assert dialog["name"] == "TrussErrorDialog" and dialog["title"] == "Truss_Boundary"
    assert "the boundary is open" in dialog["text"]
    [(name, valid, status)] = panels["bad_boundary"]
    assert not valid and "the boundary is open" in status
    report = panels["report"]
    assert "Truss_Boundary: " + name in report
    assert later["Status"][len("Error: "):] in report      # the later error, Report view only


def test_a_command_that_raises_shows_its_message(panels):
    export = panels["export_error"]
    assert export["truss_valid"] is False and export["file"] is False
    # greyed out, and refused before the file dialog (issue 24, point 8)
    assert export["active"] is False and export["asked"] == []
    [dialog] = export["dialogs"]
    assert dialog["title"] == "Truss_ExportStep"
    assert dialog["text"].startswith("export_step: Truss is invalid")


def test_export_ifc_without_ifcopenshell_is_refused_before_the_file_dialog(panels):
    refused = panels["export_ifc_refused"]
    assert refused["asked"] == []
    [dialog] = refused["dialogs"]
    assert dialog["title"] == "Truss_ExportIfc"
    assert dialog["text"] == ("Export IFC: IFC export needs IfcOpenShell, which is not "
                              "installed; run make setup, or pip install "
                              "ifcopenshell==0.8.4.post1 into FreeCAD's Python")


def test_reopened_document_keeps_view_providers_colours_and_editing(panels):
    reopened = panels["reopened"]
    assert reopened["view_providers"] == {
        "Boundary": "ViewProviderBoundary", "Patch": "ViewProviderPatch",
        "CurveNetwork": "ViewProviderCurveNetwork", "FormFinding": "ViewProviderFormFinding",
        "Truss": "ViewProviderTrussStructure", "Boundary001": "ViewProviderBoundary"}
    assert reopened["truss_colours"] == reopened["truss_faces"]
    assert reopened["distinct_colours"] == reopened["group_count"] + 1     # groups and nodes
    assert reopened["panel_open"]
