"""Issue 12: a one-loop Boundary's corners chosen in its panel by clicks, and the Patch
panel's Lattice box showing the lattice the outline decides (scripts/outline_corners.py)."""

import pytest

from gui_harness import run_gui

HEXAGON = [(0, 0, 0), (2000, 0, 200), (3000, 1500, 0), (2000, 3000, 200), (0, 3000, 0),
           (-1000, 1500, 200)]


@pytest.fixture(scope="module")
def corners(tmp_path_factory):
    rc, result, log = run_gui("outline_corners.py", tmp_path_factory.mktemp("corners"),
                              timeout=150)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_the_panel_lists_the_loop_vertices_with_the_corners_checked(corners):
    assert corners["start"]["sides"] == 6
    assert corners["list"] == [f"{k}: ({x}, {y}, {z}) mm" for k, (x, y, z) in enumerate(HEXAGON)]
    assert corners["checked_before"] == [0, 1, 2, 3, 4, 5]    # automatic: every sharp turn
    assert corners["sides_enabled_before"]


def test_unchecking_two_vertices_makes_a_four_sided_outline(corners):
    assert corners["checked_after_clicks"] == [0, 1, 3, 4]
    assert not corners["sides_enabled_after_clicks"]         # Corners decides, not Sides
    assert "4 sides" in corners["hint"]
    after = corners["after_apply"]
    assert after["Corners"] == [0, 1, 3, 4] and after["sides"] == 4 and after["valid"]
    assert after["corner_points"] == [list(map(float, HEXAGON[k])) for k in (0, 1, 3, 4)]
    assert after["checked"] == [0, 1, 3, 4]
    assert after["patch"].startswith("OK"), after["patch"]


def test_automatic_gives_the_corners_back_to_sides_and_cancel_restores(corners):
    assert corners["after_automatic"] == {"Corners": [], "sides": 6,
                                          "checked": [0, 1, 2, 3, 4, 5]}
    assert corners["after_cancel"] == {"Corners": [0, 1, 3, 4], "sides": 4}


def test_the_lattice_box_says_clipped_while_the_outline_is_not_four_sided(corners):
    assert corners["start"]["lattice"] == "structured"      # the property, which is ignored
    six, four = dict(corners["lattice_six_sides"]), dict(corners["lattice_four_sides"])
    # widened for the whole "clipped (outline)"; the four-sided outline's box keeps its own width
    assert four.pop("min_width") < six.pop("min_width")
    assert six == {"enabled": False, "items": ["clipped (outline)"],
                   "current": "clipped (outline)", "divisions_enabled": [False, False]}
    assert "6 sides" in corners["lattice_tooltip"]
    assert corners["lattice_room"] >= 20, corners["lattice_room"]   # not cut to "clipped (out"
    assert corners["lattice_after_apply"] == {"Lattice": "structured", "valid": True}
    assert four == {"enabled": True, "items": ["structured", "clipped"],
                    "current": "structured", "divisions_enabled": [True, True]}
