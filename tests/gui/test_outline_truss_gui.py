"""Issue 16 in the GUI (scripts/outline_truss.py, real clicks under Xvfb): a triangle, a
hexagon and a circle made one loop in the Boundary panel's Sides field, each taken to a Truss
through the Patch (Spacing, Pattern), FormFinding (two-phase) and Boundary panels.

Truths: two-phase prescribes the lattice families, so each member is the Spacing to 1e-9
relative; a triangulated disk has vertices + faces - 1 edges (Euler); the smallest triangle
angle is computed from the solved nodes here, not read from the workbench."""

import numpy as np
import pytest

from gui_harness import run_gui
from gui_images import background_fraction, read_rgb8

SPACING = 1000.0
LATTICE = {"Triangle": ["diagonals", "antidiagonals"], "Hexagon": ["rows", "columns"],
           "Circle": ["diagonals", "antidiagonals"]}


@pytest.fixture(scope="module")
def outlines(tmp_path_factory):
    rc, result, log = run_gui("outline_truss.py", tmp_path_factory.mktemp("outline_truss"),
                              timeout=420)
    assert rc == 0, result.get("error", log[-2000:])
    return result


@pytest.mark.parametrize("name,sides", [("Triangle", 3), ("Hexagon", 6), ("Circle", 1)])
def test_each_outline_becomes_a_valid_truss_with_exact_prescribed_members(outlines, name,
                                                                         sides):
    seen = outlines[name]
    assert seen["sides"] == sides
    for obj, (valid, status) in seen["objects"].items():
        assert valid, (obj, status)
        if status is not None:              # the sketch and the cut-list sheet have none
            assert status.startswith("OK"), (obj, status)
    assert {"Boundary", "Patch", "CurveNetwork", "FormFinding", "Truss"} <= set(seen["objects"])
    assert seen["method"] == ["two-phase", "length", SPACING, 2]
    assert sorted(seen["families"]) == sorted(LATTICE[name])
    for family, row in seen["families"].items():
        assert row["members"] > 5, (family, row)
        assert row["max_rel_dev"] < 1e-9, (family, row)
        assert row["mean"] == pytest.approx(SPACING, rel=1e-9), (family, row)
    assert seen["smallest_angle"] >= 15.0
    truss = seen["truss"]
    assert truss["members"] == truss["vertices"] + truss["faces"] - 1
    # the truss alone over a white background, fitted to the view (truss_<name>.png): thin
    # members cover little of the picture but span most of its width
    pixels = read_rgb8(seen["shot"])
    assert 0.005 < 1.0 - background_fraction(pixels) < 0.9
    drawn_columns = np.flatnonzero((pixels != 255).any(axis=2).any(axis=0))
    assert drawn_columns[-1] - drawn_columns[0] > 0.5 * pixels.shape[1]


def test_the_boundary_panel_makes_the_circle_one_loop(outlines):
    circle = outlines["Circle"]
    assert circle["sides_field"]["range"] == [0, 8] and circle["sides_field"]["value"] == 0
    assert "1 one loop" in circle["sides_field"]["tooltip"]
    # automatic: a smooth loop is four equal arcs; Sides = 1 leaves the one side
    assert circle["side_count_before"] == 4 and circle["side_count_after"] == 1
    assert circle["first_side_range_before"] == [0, 3]
    assert circle["first_side_range_after"] == [0, 0]


@pytest.mark.parametrize("name", ["Triangle", "Hexagon", "Circle"])
def test_the_patch_panel_lays_outlines_by_spacing_and_refuses_divisions(outlines, name):
    seen = outlines[name]
    assert {"grid", "diamond"} <= set(seen["patterns"])
    # a 3- or 6-sided outline, or one loop, is always clipped: the box says so (disabled)
    assert seen["lattices"] == ["clipped (outline)"]
    assert seen["spacing_widget"] == "Gui::QuantitySpinBox"
    assert seen["spacing_command"] > 0                # the command lays it by spacing
    refused = seen["divisions_only"]
    assert not refused["valid"]
    assert "set Spacing" in refused["status"] and "\n" not in refused["status"].strip()
    assert "Traceback" not in refused["report"]
    # each line after FreeCAD's "HH:MM:SS  " stamp
    errors = [line.split("  ", 1)[-1] for line in refused["report"].splitlines()
              if line.strip()]
    assert errors and all(line.startswith("Patch:") or "Recompute" in line
                          for line in errors), errors
    assert f"lattice of {SPACING:g} mm members" in seen["patch_status"]
    assert outlines["dialogs"] == []
