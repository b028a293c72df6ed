"""Issue 24, point 1: a document written by headless `run` opens in the GUI as one the GUI
made (scripts/headless_reopen.py): view providers with the workbench's icons, the tree nesting
inputs under results, the inputs hidden, the group and utilisation colours, and a
double-click on the Truss opening its task panel (not FreeCAD's Transform dragger)."""

import os

import numpy as np
import pytest

from gui_harness import run_demo_headless, run_gui
from gui_images import background_fraction, colour_counts, read_rgb8

PROVIDERS = {"Boundary": "ViewProviderBoundary", "Patch": "ViewProviderPatch",
             "CurveNetwork": "ViewProviderCurveNetwork",
             "FormFinding": "ViewProviderFormFinding", "Truss": "ViewProviderTrussStructure",
             "StructuralCheck": "ViewProviderStructuralCheck"}


@pytest.fixture(scope="module")
def reopened(tmp_path_factory):
    folder = tmp_path_factory.mktemp("headless")
    run_demo_headless(folder)          # examples/demo.toml, [analysis] included
    rc, result, log = run_gui("headless_reopen.py", folder, timeout=180,
                              env={"TRUSS_DOCUMENT": str(folder / "run" / "demo.FCStd")})
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_every_object_has_its_view_provider_and_icon(reopened):
    objects = reopened["objects"]
    assert {name: o["provider"] for name, o in objects.items()} == PROVIDERS
    for name, o in objects.items():
        assert o["icon"] and os.path.exists(o["icon"]), (name, o["icon"])
        assert os.path.basename(o["icon"]).startswith("Truss_"), o["icon"]
    # the tree nests each result's inputs under it, as for a document the GUI made
    assert reopened["tree_parents"] == {"Boundary": "Patch", "Patch": "FormFinding",
                                        "CurveNetwork": "FormFinding", "FormFinding": "Truss",
                                        "Truss": "StructuralCheck", "StructuralCheck": "demo"}
    # inputs hidden as the commands hide them; nothing marked for recompute
    assert reopened["visible"] == ["Boundary", "StructuralCheck"]
    assert reopened["touched"] == []


def test_the_truss_has_its_group_colours(reopened):
    truss = reopened["truss"]
    assert truss["colours"] == truss["faces"]
    assert truss["distinct"] == truss["groups"] + 1          # the groups and the nodes
    pixels = read_rgb8(reopened["truss_shot"])
    groups = colour_counts(pixels, np.array(reopened["group_colours"]))
    [nodes] = colour_counts(pixels, [reopened["node_colour"]])
    assert (groups > 0).sum() >= 0.8 * len(groups), groups
    assert nodes > 1000


def test_the_view_shows_the_check_in_band_colours_and_no_black_mesh(reopened):
    pixels = read_rgb8(reopened["shot"])
    drawn = (1.0 - background_fraction(pixels)) * pixels.shape[0] * pixels.shape[1]
    bands = colour_counts(pixels, np.array(reopened["band_colours"]))
    assert bands.sum() > 0.3 * drawn, (bands, drawn)
    # a mesh drawn lit on one side only came out black over the truss
    dark = int(np.all(pixels < 40, axis=-1).sum())
    assert dark < 0.02 * drawn, (dark, drawn)


def test_double_click_opens_the_truss_panel(reopened):
    assert reopened["panel_open"] and reopened["editing"] == "Truss"
    assert reopened["touched_after_cancel"] == [] and reopened["dialogs"] == []
    assert "Traceback" not in reopened["report"], reopened["report"]
