"""The Structural check command in the real GUI gives the numbers of the headless `run` of the
same spec (scripts/structural.py), colours the members by utilisation and shows the legend."""

import json

import numpy as np
import pytest

from gui_harness import run_demo_headless, run_gui
from gui_images import colour_counts, read_rgb8



@pytest.fixture(scope="module")
def structural(tmp_path_factory):
    folder = tmp_path_factory.mktemp("structural")
    run_demo_headless(folder)          # examples/demo.toml, [analysis] included
    report = json.loads((folder / "run" / "demo-report.json").read_text())
    rc, result, log = run_gui("structural.py", folder, timeout=180,
                              env={"TRUSS_DOCUMENT": str(folder / "run" / "demo.FCStd")})
    assert rc == 0, result.get("error", log[-2000:])
    result["run_report"] = report
    return result


def test_gui_command_gives_the_headless_numbers(structural):
    assert structural["active"]
    assert structural["view_provider"] == "ViewProviderStructuralCheck"
    assert [t for _, t in structural["created"]] == ["Part::FeaturePython", "Spreadsheet::Sheet"]
    assert structural["panel_material"] == "S355" and structural["panel_self_weight"]
    gui, headless = structural["gui"], structural["headless"]
    assert gui["valid"] and gui["Status"].startswith("OK"), gui["Status"]
    analysis = structural["run_report"]["analysis"]
    assert gui["MaxDeflection"] == pytest.approx(analysis["max_deflection"] * 1000, rel=1e-9)
    for name, key in (("MaxUtilisation", "max_utilisation"), ("LoadTotal", "load_total"),
                      ("ReactionTotal", "reaction_total"), ("MembersOver1", "members_over_1")):
        assert gui[name] == pytest.approx(analysis[key], rel=1e-9), name
        assert headless[name] == pytest.approx(analysis[key], rel=1e-9), name
    assert np.allclose(gui["AxialForces"], headless["AxialForces"], rtol=1e-9, atol=1e-9)
    # the defaults (self weight only, factor 1) carry 23.63 kN of tubes and 163 solid steel
    # spheres of 160 mm (7850 x 9.81 x pi 0.16^3 / 6 = 165.16 N each, 26.92 kN): the panel's
    # edits took effect
    sphere = 7850 * 9.81 * np.pi * 0.16 ** 3 / 6 / 1e3
    assert structural["defaults"]["LoadTotal"] == pytest.approx(23.63 + 163 * sphere, abs=0.01)
    assert not structural["truss_visible"]
    assert structural["dialogs"] == []


def test_members_coloured_by_utilisation_with_a_legend(structural):
    bands = np.array(structural["bands"])
    colours = np.array(structural["line_colours"])[:, :3]
    utilisation = np.array(structural["gui"]["Utilisations"])
    assert len(colours) == len(utilisation) == 438
    band = np.searchsorted([0.1, 0.25, 0.5, 0.8, 1.0], utilisation, side="left")
    assert np.allclose(colours, bands[band], atol=1e-6)
    legend = structural["legend"]
    assert "Members by utilisation" in legend and "over 1.0" in legend
    counts = np.bincount(band, minlength=6)
    assert f"&nbsp;{counts[0]}</td>" in legend
    flat = read_rgb8(structural["flat_screenshot"])
    shown = colour_counts(flat, bands[np.unique(band)])
    assert shown.min() > 100, shown          # every band in use is drawn


def test_supports_picked_in_the_3d_view(structural):
    """Vertices 1-4 are the ends of members M0000 (N0000-N0001) and M0001 (N0000-N0013): the
    supports become those three nodes; the truss then hangs from them (a mechanism-free frame
    with three fixed nodes in a row is still stable) and Cancel restores the boundary."""
    picked = structural["picked"]
    assert picked["SupportNodes"] == [0, 1, 13]
    assert picked["valid"] and picked["Status"].startswith("OK"), picked["Status"]
    assert structural["after_cancel"] == []
