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
