"""The GUI as a designer uses it (issue 12), in the real GUI under Xvfb with real clicks
(scripts/designer.py)."""

import pytest

from gui_harness import run_gui


@pytest.fixture(scope="module")
def designer(tmp_path_factory):
    rc, result, log = run_gui("designer.py", tmp_path_factory.mktemp("designer"), timeout=240)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_a_second_double_click_in_the_tree_keeps_the_first_panel_and_its_cancel(designer):
    assert all(designer["valid"].values()), designer["valid"]
    assert designer["form_clicked"] and designer["form_panel_open"]
    assert designer["applied_steps"] == 90
    # The double-click on Truss is refused: the FormFinding panel stays, nothing committed.
    assert designer["truss_clicked"]
    assert designer["after_second_click"]["form_panel"]
    assert not designer["after_second_click"]["truss_panel"]
    assert "the FormFinding panel is open" in designer["report"]
    # One Cancel restores what was there before the panel opened.
    assert designer["after_cancel"] == {"Steps": 60, "StepsTaken": 60, "valid": True,
                                        "cancels": 1, "undo": []}
    # Cancel brings the stored results back from the undo step: nothing recomputed, nothing
    # left needing a recompute (benchmarks/bench_gui.py times it)
    assert designer["recomputed_by_cancel"] == []
    assert designer["touched_after_cancel"] == []


def test_every_panel_fits_the_default_combo_view(designer):
    fits = designer["panels_fit"]
    assert set(fits) == {"Boundary", "Patch", "CurveNetwork", "FormFinding", "Truss", "Remesh",
                         "StructuralCheck"}
    # the dock of the default layout, not a wider one: 0.20's Combo View, 1.0's Tasks dock,
    # 1.1's Tasks dock drawn over the 3D view (in the harness's 1280 x 1000 window)
    default = {"Combo View": 264, "Tasks": 264 if designer["freecad"] < [1, 1] else 388}
    for label, fit in fits.items():
        assert fit["combo_width"] <= default[fit["combo_title"]], fit
        assert fit["cut"] == [], (label, fit["cut"])   # no field, button or status cut off


def test_lengths_follow_the_unit_system_and_refuse_zero(designer):
    # Imperial decimal: the Truss panel shows inches; "1 in" typed is 25.4 mm on the object.
    assert designer["inch_text"]["class"] == "Gui::QuantitySpinBox"
    assert designer["inch_text"]["Diameter"] == "0.79 in"      # 20 mm
    assert designer["inch_after_ok"]["Diameter"] == pytest.approx(25.4)
    assert designer["inch_after_ok"]["NodeDiameter"] == 50.0   # "0 mm" typed: refused
    assert designer["inch_after_ok"]["valid"]
    # the panel's assignment is in the Python console (a macro records it)
    assert designer["console_after_ok"] == [
        ">>> FreeCAD.getDocument('Designer').getObject('Truss').Diameter = 25.4"]
    length = designer["target_length"]
    assert not length["uniform_enabled"] and length["length_enabled"]
    assert not length["start_mean_enabled"]          # length-start-mean: the start sets it
    assert length["length_raw"] == pytest.approx(length["mean"], abs=0.005)
    assert length["after_zero"] > 0
    assert length["Mode_after_cancel"] == "uniform"


def test_a_broken_boundary_marks_every_result_in_the_tree(designer):
    stale = designer["stale"]
    root = stale["Boundary"]["Status"]
    assert root.startswith("Error: Boundary: the boundary is open")
    for name in ("Patch", "CurveNetwork", "FormFinding", "Truss"):
        assert not stale[name]["valid"], name
        assert stale[name]["Status"] == "Failed upstream: " + root[len("Error: "):], name
    # the Report view has the Boundary's error (its line and FreeCAD's traceback of it); the
    # four marks add no traceback of their own.  FreeCAD 1.0 itself lists every invalid object
    # after a recompute, one line each: at most that.
    report = designer["stale_report"]
    assert "Boundary: the boundary is open" in report
    assert "UpstreamFailed" not in report, report
    marks = [line for line in report.splitlines() if "Failed upstream" in line]
    assert len(marks) <= (4 if designer["freecad"] >= [1, 0] else 0), report
    # FreeCAD's error mark on every row of the chain (stale_tree.png)
    assert all(row["icon_changed"] for row in stale.values()), stale
    # the frame put back: the chain is valid again
    assert all(designer["stale_fixed"].values()), designer["stale_fixed"]


def test_the_cut_list_is_a_sheet_and_the_panel_a_legend_that_selects(designer):
    sheet = designer["sheet"]
    assert sheet["exists"] and sheet["in_tree"] and sheet["label"] == "Truss cut list"
    counts, lengths = sheet["GroupCounts"], sheet["GroupLengths"]
    assert sum(counts) == 120                    # 6 x 6 grid: 120 edges, every one a member
    assert [row["group"] for row in sheet["rows"]] == [f"G{i + 1:02d}"
                                                       for i in range(len(counts))]
    assert [row["count"] for row in sheet["rows"]] == counts
    assert [row["length"] for row in sheet["rows"]] == pytest.approx(lengths, abs=1e-6)
    # each group cell has the colour its members have in the 3D view
    for index, row in enumerate(sheet["rows"]):
        assert row["background"] == pytest.approx(sheet["member_colours"][str(index)],
                                                  abs=1.5 / 255)
    legend = designer["legend_rows"]
    assert legend[:-1] == [[f"G{i + 1:02d}", f"{lengths[i]:.2f} mm", str(counts[i])]
                           for i in range(len(counts))]
    assert legend[-1] == ["nodes", "", "49"]
    picked = designer["legend_selection"]
    assert picked["objects"] == ["Truss"]
    assert picked["members"] == picked["group_members"] and len(picked["members"]) == counts[1]


def test_the_boundary_numbers_its_sides_and_its_panel_picks_side_1(designer):
    sides = designer["sides"]
    x0, y0 = sides["corners"][0][:2]
    # "1 (V)" at the middle of Edge1 (corners 0 -> 1), then round the loop
    mid = [[(a[i] + b[i]) / 2 for i in range(3)] for a, b in
           zip(sides["corners"], sides["corners"][1:] + sides["corners"][:1])]
    assert sides["before"] == [["1 (V)", mid[0]], ["2 (U)", mid[1]], ["3 (V)", mid[2]],
                               ["4 (U)", mid[3]]]
    assert sides["panel_open"]
    assert sides["panel_sides"] == "1 (V): Edge1\n2 (U): Edge2\n3 (V): Edge3\n4 (U): Edge4"
    # FirstSide 1 in the panel, Apply: Edge2 is side 1, the labels and the patch follow
    assert sides["names_after_apply"] == ["Edge2", "Edge3", "Edge4", "Edge1"]
    assert [label[1] for label in sides["after_apply"]] == mid[1:] + mid[:1]
    assert sides["patch_after_apply"][0] != sides["patch_first_row"][0]
    # Cancel: the first side and the labels as before
    assert sides["FirstSide_after_cancel"] == 0
    assert sides["after_cancel"] == sides["before"]
    assert [x0, y0] == [2000.0, 0.0]


def test_export_dialogs_add_the_extension_to_a_bare_name(designer):
    assert designer["typed_exports"] == {"Truss_ExportStep": ["typed_step.step"],
                                         "Truss_ExportCutList": ["typed_cuts.csv"]}


def test_preferences_give_the_commands_their_defaults(designer):
    prefs = designer["preferences"]
    assert prefs["page"] and prefs["page_visible"]      # Edit > Preferences > Truss
    # shown for real: the click on "Truss" in the page groups made it every stack's current
    assert prefs["page_current"], prefs["group_views"]
    assert prefs["made"] == [{"Profile": "rod", "Diameter": 12.0, "NodeDiameter": 30.0,
                              "valid": True}]
    assert prefs["console"] == [
        ">>> tw.make_truss(FreeCAD.ActiveDocument.getObject('FormFinding'), profile='rod', "
        "diameter=12.0, wall=2.0, node_diameter=30.0)"]
