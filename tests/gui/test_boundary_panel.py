"""The Boundary panel reverses the loop and offers every side as side 1 (scripts/
boundary_panel.py, real clicks under Xvfb)."""

import pytest

from gui_harness import run_gui


@pytest.fixture(scope="module")
def boundary_panel(tmp_path_factory):
    rc, result, log = run_gui("boundary_panel.py", tmp_path_factory.mktemp("boundary_panel"),
                              timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_the_check_box_reverses_the_loop_and_cancel_restores_it(boundary_panel):
    corners = boundary_panel["corners"]
    mid = [[(a[i] + b[i]) / 2 for i in range(3)] for a, b in zip(corners, corners[1:] +
                                                                  corners[:1])]
    before = boundary_panel["before"]
    assert before["names"] == ["Edge1", "Edge2", "Edge3", "Edge4"]
    assert [label for label, _ in before["labels"]] == ["1 (V)", "2 (U)", "3 (V)", "4 (U)"]
    assert [point for _, point in before["labels"]] == mid
    assert boundary_panel["checked"]
    after = boundary_panel["after_apply"]
    # side 1 stays Edge1; the side before it (Edge4) is side 2 now, and the labels follow
    assert after["Reversed"] is True
    assert after["names"] == ["Edge1", "Edge4", "Edge3", "Edge2"]
    assert [point for _, point in after["labels"]] == [mid[0], mid[3], mid[2], mid[1]]
    assert after["panel_sides"] == "1 (V): Edge1\n2 (U): Edge4\n3 (V): Edge3\n4 (U): Edge2"
    assert after["valid"] == [True, True] and after["patch"].startswith("OK")
    assert boundary_panel["after_cancel"] == {"Reversed": False, "names": before["names"],
                                              "labels": before["labels"]}


def test_first_side_offers_exactly_the_sides(boundary_panel):
    assert boundary_panel["quad_first_side_range"] == [0, 3]
    assert boundary_panel["pentagon_first_side_range"] == [0, 4]
    # the five lines join into one loop split at its five corners: side k of 5 is named "k/5"
    before = boundary_panel["pentagon_before"]
    assert [name.rsplit(" ", 1)[1] for name in before] == ["1/5", "2/5", "3/5", "4/5", "5/5"]
    after = boundary_panel["pentagon_after_apply"]
    assert after["valid"] and after["names"] == before[4:] + before[:4]
