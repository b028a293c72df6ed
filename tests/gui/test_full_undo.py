"""A panel's Cancel keeps every undo step from before it, with the document's undo list full
(scripts/full_undo.py)."""

from gui_harness import run_gui


def test_cancel_with_a_full_undo_list_keeps_its_oldest_step(tmp_path):
    rc, result, log = run_gui("full_undo.py", tmp_path, timeout=150)
    assert rc == 0, result.get("error", log[-2000:])
    limit = result["limit"]
    assert limit == 20          # FreeCAD's default: the harness's fresh HOME holds no preference
    assert len(result["undo_before"]) == limit and result["undo_before"][-1] == "Count 5"
    assert result["applied"] == {"Steps": 30, "truss_changed": True}
    assert result["after_cancel"] == {"Steps": 0, "lengths_back": True, "valid": True,
                                      "visible": True}
    assert result["undo_after"] == result["undo_before"]
    assert result["redo_after"] == []
