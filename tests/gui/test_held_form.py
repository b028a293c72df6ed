"""The guard of the GUI scripts against a closed panel's form held past its deletion
(scripts/held_form.py; gui_common.dead_forms, tree_clicks.open_panel)."""

from gui_harness import run_gui

PATCH_FORM = "DivisionsU, DivisionsV, Initial"        # the first fields of patch.ui, sorted


def test_a_held_closed_form_is_named_and_the_next_panel_waits_until_it_is_let_go_of(tmp_path):
    rc, result, log = run_gui("held_form.py", tmp_path, timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    assert result["dead_at_start"] == []
    assert result["dead_while_open"] == []                    # the open form is alive
    assert result["dead_while_held"] == [PATCH_FORM]
    assert PATCH_FORM in result["refused"], result["refused"]
    assert not result["opened_while_held"]                    # refused before any click
    assert result["dead_after_del"] == []
    assert result["fields_again"] == result["fields_first"]
    assert {"DivisionsU", "DivisionsV", "Pattern", "Spacing"} <= set(result["fields_first"])
