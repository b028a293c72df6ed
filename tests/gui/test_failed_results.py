"""Issue 24, points 2 and 8 in the real GUI (scripts/failed_results.py): Cancel after a failed
Apply, OK on a failed recompute, a stale truss drawn grey, and the commands and exports that
a failed input disables."""

import numpy as np
import pytest

from gui_harness import run_gui
from gui_images import colour_counts, read_rgb8


@pytest.fixture(scope="module")
def failed(tmp_path_factory):
    rc, result, log = run_gui("failed_results.py", tmp_path_factory.mktemp("failed"),
                              timeout=240)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_cancel_after_a_failed_apply_restores_without_a_traceback(failed):
    assert failed["before"] == {"touched": [], "invalid": []}
    assert failed["after_100"] == {"touched": [], "invalid": [], "Diameter": 100.0}
    after = failed["after_200"]
    assert after["Diameter"] == 200.0 and "Truss" in after["invalid"]
    # one clean line for the failed Apply
    errors = [line for line in failed["report_200"].splitlines() if "NodeDiameter" in line]
    assert len(errors) == 1 and "Traceback" not in failed["report_200"], failed["report_200"]
    # Cancel: the values from before the panel opened, nothing left to recompute, no traceback
    assert failed["after_cancel"] == {"touched": [], "invalid": [], "Diameter": 20.0,
                                      "panel_open": False}
    assert "Traceback" not in failed["report_cancel"], failed["report_cancel"]
    assert failed["dialogs"] == []


def test_ok_on_a_failed_recompute_keeps_the_panel_with_its_error(failed):
    ok = failed["ok_failed"]
    assert ok["panel_open"] and ok["panel_visible"]
    assert ok["status_shown"].startswith("Error: Truss: NodeDiameter (160) must be larger")
    assert failed["ok_fixed"] == {"touched": [], "invalid": [], "Diameter": 100.0,
                                  "panel_open": False}


def group_and_stale_pixels(failed, shot):
    pixels = read_rgb8(failed[shot])
    groups = colour_counts(pixels, np.array(failed["group_colours"]))
    [stale] = colour_counts(pixels, [failed["stale_colour"]])
    return groups.sum(), stale


def test_a_truss_on_a_broken_form_finding_is_drawn_grey(failed):
    assert set(failed["broken"]["invalid"]) == {"FormFinding", "Truss", "StructuralCheck"}
    assert failed["broken"]["truss_colours"] == [failed["stale_colour"]]
    groups, stale = group_and_stale_pixels(failed, "shot_valid")
    assert groups > 20000 and stale == 0, (groups, stale)
    groups, stale = group_and_stale_pixels(failed, "shot_broken")
    assert groups == 0 and stale > 20000, (groups, stale)
    # fixed: the group colours come back
    assert failed["fixed"]["invalid"] == [] and failed["fixed"]["truss_colours"] > 2
    groups, stale = group_and_stale_pixels(failed, "shot_fixed")
    assert groups > 20000 and stale == 0, (groups, stale)


def test_commands_on_a_failed_input_are_disabled_saying_why(failed):
    commands = failed["broken_commands"]
    for name in ("Truss_Truss", "Truss_Economy", "Truss_Remesh", "Truss_StructuralCheck",
                 "Truss_ExportStep", "Truss_ExportCutList"):
        assert not commands[name]["active"], name
        assert commands[name]["tips"], name
        for tip in commands[name]["tips"]:
            assert "Unavailable until the input is fixed" in tip, (name, tip)
            assert "positive Length" in tip, (name, tip)
    # Edit parameters is how the failure is fixed: it stays
    assert commands["Truss_Edit"]["active"]
    fixed = failed["fixed"]
    assert fixed["truss_active"]
    assert all("Unavailable" not in tip for tip in fixed["truss_tips"]), fixed["truss_tips"]


def test_an_export_of_an_invalid_truss_refuses_before_its_file_dialog(failed):
    export = failed["broken_export"]
    assert export["asked"] == 0 and export["new_objects"] == 0
    assert [d["title"] for d in export["dialogs"]] == ["Truss_ExportStep", "Truss_ExportCutList"]
    assert export["dialogs"][0]["text"].startswith("export_step: Truss is invalid")
