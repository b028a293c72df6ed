"""Every Truss_* command clicked on a prepared selection in the real GUI (scripts/chain.py):
the objects it makes, their view providers, undo, the recorded console lines, the exports and
the screenshot of the truss coloured by length group."""

import math
import os

import numpy as np
import pytest

from gui_harness import run_gui
from gui_images import background_fraction, colour_counts, read_rgb8

FRAME_SIDE = math.hypot(1000.0, 400.0)        # each of the four frame lines (mm)
SETBACK = math.sqrt(25.0 ** 2 - 10.0 ** 2)    # node sphere 50 mm, tube 20 mm (make_truss defaults)
NODE_COLOUR = (0.33, 0.34, 0.33)


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    rc, result, log = run_gui("chain.py", tmp_path_factory.mktemp("chain"), timeout=120)
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_each_command_is_active_only_on_its_input_and_makes_a_valid_object(chain):
    expected = {"Truss_Boundary": ("TrussBoundary", "Part::FeaturePython", "ViewProviderBoundary"),
                "Truss_Patch": ("TrussPatch", "Mesh::FeaturePython", "ViewProviderPatch"),
                "Truss_Network": ("TrussCurveNetwork", "Part::FeaturePython",
                                  "ViewProviderCurveNetwork"),
                "Truss_FormFinding": ("TrussFormFinding", "Mesh::FeaturePython",
                                      "ViewProviderFormFinding"),
                "Truss_Truss": ("TrussTruss", "Part::FeaturePython", "ViewProviderTrussStructure"),
                "Truss_Remesh": ("TrussRemesh", "Mesh::FeaturePython", "ViewProviderRemesh")}
    for command, (proxy_type, type_id, view_provider) in expected.items():
        step = chain["steps"][command]
        assert command in step["active"]
        made = [row for row in step["created"] if row[2] is not None]
        [(name, made_type_id, made_proxy, valid, status)] = made
        if command == "Truss_Truss":          # and its cut list, a spreadsheet (issue 12)
            assert [tuple(row[:2]) for row in step["created"] if row[2] is None] == [
                ("TrussCutList", "Spreadsheet::Sheet")]
        assert (made_proxy, made_type_id) == (proxy_type, type_id)
        assert valid and status.startswith("OK"), (command, status)
        assert step["view_provider"] == [view_provider]
        assert os.path.isfile(step["icon"][0])
    # What is active follows the selection: a sketch-like frame only offers the boundary, a
    # patch the network or the plain flow (and editing), a form-finding result the truss and
    # remeshing.
    assert chain["steps"]["Truss_Boundary"]["active"] == ["Truss_Boundary"]
    assert chain["steps"]["Truss_Patch"]["active"] == ["Truss_Edit", "Truss_Patch"]
    assert chain["steps"]["Truss_Network"]["active"] == ["Truss_Edit", "Truss_FormFinding",
                                                         "Truss_Network"]
    assert chain["steps"]["Truss_FormFinding"]["active"] == ["Truss_Edit", "Truss_FormFinding"]
    assert chain["steps"]["Truss_Truss"]["active"] == ["Truss_Economy", "Truss_Edit",
                                                       "Truss_Remesh", "Truss_Truss"]
    assert chain["dialogs"] == []


def test_chain_numbers_against_hand_counts(chain):
    status = {c: [row for row in s["created"] if row[2]][0][4]
              for c, s in chain["steps"].items()}
    assert f"length {4 * FRAME_SIDE:.2f} mm" in status["Truss_Boundary"]
    # grid 10 x 10: (n+1)(m+1) vertices, n(m+1) + m(n+1) + nm edges, 2nm faces
    assert "121 vertices, 320 edges, 200 faces" in status["Truss_Patch"]
    # 9 inner rows + 9 inner columns + 4 boundary sides
    assert status["Truss_Network"].startswith("OK: 22 curves")
    truss = chain["truss"]
    assert (truss["members"], truss["nodes"], truss["solids"]) == (320, 121, 320 + 121)
    assert sum(truss["group_counts"]) == 320
    # The 40 boundary members split the straight frame sides equally: one group of 40 whose
    # cut length is side/10 less a setback at each node.
    boundary_cut = FRAME_SIDE / 10 - 2 * SETBACK
    lengths = [float(row.split(",")[1]) for row in chain["cutlist_rows"][1:]]
    counts = [int(row.split(",")[2]) for row in chain["cutlist_rows"][1:]]
    match = [i for i, length in enumerate(lengths) if abs(length - boundary_cut) < 1e-3]
    assert len(match) == 1 and counts[match[0]] == 40
    assert counts == truss["group_counts"]
    assert chain["form_finding"]["steps"] == 800 and chain["form_finding"]["vertices"] == 121


def test_console_records_the_make_calls_and_undo_reverts(chain):
    console = chain["console"]
    for call in ["tw.make_boundary(FreeCAD.ActiveDocument, "
                 "[FreeCAD.ActiveDocument.getObject('Frame')])",
                 "tw.make_patch(FreeCAD.ActiveDocument.getObject('Boundary'))",
                 "tw.make_network(FreeCAD.ActiveDocument.getObject('Patch'), "
                 "families=['rows', 'columns', 'boundary'])",
                 # the preference defaults (gui/preferences.py) written into the call
                 "tw.make_form_finding(FreeCAD.ActiveDocument.getObject('Patch'), "
                 "FreeCAD.ActiveDocument.getObject('CurveNetwork'), tolerance=0.0)",
                 "tw.make_truss(FreeCAD.ActiveDocument.getObject('FormFinding'), "
                 "profile='tube', diameter=20.0, wall=2.0, node_diameter=50.0)",
                 "tw.make_remesh(FreeCAD.ActiveDocument.getObject('FormFinding'), "
                 "tolerance=0.0)",
                 "tw.export_step(FreeCAD.ActiveDocument.getObject('Truss'), ",
                 "tw.export_cutlist(FreeCAD.ActiveDocument.getObject('Truss'), "]:
        assert ">>> " + call in console, call
    # One undo step per creating command, named after it; exports add none.
    assert chain["undo_names"] == ["Static remeshing", "Truss", "Form finding"]
    assert chain["after_undo"] is False and chain["after_redo"] is True


def test_remesh_panel_loads_its_parameters(chain):
    assert chain["remesh_panel"] == {
        "Pattern": "grid", "DivisionsU": 10, "Mode": "uniform",
        "Families": {"rows": True, "columns": True, "diagonals": False, "boundary": True}}
    # choosing the diamond pattern offers its families, its default ones checked
    assert chain["remesh_panel_diamond"] == {"diagonals": True, "antidiagonals": True,
                                             "boundary": True}
    assert chain["remesh_panel_closed"]


def test_exports_write_files(chain):
    assert chain["exports"]["Truss_ExportStep"] > 10000
    assert chain["cutlist_rows"][0] == "group,length,count,min,max,total,members"
    assert len(chain["cutlist_rows"]) == 1 + chain["truss"]["groups"]


def test_export_ifc_writes_the_truss(chain):
    """Export IFC, clicked as Export STEP is, writes the truss read back by IfcOpenShell: a
    member per member, a type per cut-list group, a node per node."""
    import ifcopenshell    # every lane has it after make setup (tools/setup.sh)
    model = ifcopenshell.open(chain["ifc_path"])
    assert len(model.by_type("IfcMember")) == chain["truss"]["members"]
    assert len(model.by_type("IfcMemberType")) == chain["truss"]["groups"]
    assert len(model.by_type("IfcDiscreteAccessory")) == chain["truss"]["nodes"]
    assert sorted(t.Name for t in model.by_type("IfcMemberType")) == \
        [row.split(",")[0].strip('"') for row in chain["cutlist_rows"][1:]]


def test_view_styles_network_highlighted_and_members_coloured_by_group(chain):
    network = chain["network_style"]
    assert network["width"] == 4.0 and network["colour"][:3] == pytest.approx([0.96, 0.47, 0.0],
                                                                             abs=1e-6)
    truss = chain["truss"]
    assert len(truss["colours"]) == truss["faces"]
    palette = np.array(chain["palette"])
    colours = np.array(truss["colours"])[:, :3]
    used = {tuple(np.round(c, 3)) for c in colours}
    assert used == {tuple(np.round(c, 3)) for c in palette} | {NODE_COLOUR}


def test_screenshot_shows_every_length_group_colour(chain):
    shaded = read_rgb8(chain["screenshot"])
    assert shaded.shape == (800, 1000, 3)
    assert 0.05 < 1.0 - background_fraction(shaded) < 0.9      # something drawn, not all
    flat = read_rgb8(chain["flat_screenshot"])
    palette = np.array(chain["palette"])
    groups = colour_counts(flat, palette)
    nodes = colour_counts(flat, [NODE_COLOUR])[0]
    assert len(groups) == chain["truss"]["groups"] >= 5
    assert groups.min() >= 200, groups           # every group is visible (G14: 2 members)
    assert nodes > 5000
    # Members of the biggest group cover more of the picture than those of the smallest.
    counts = np.array(chain["truss"]["group_counts"])
    assert groups[counts.argmax()] > groups[counts.argmin()]
    # Without lighting nothing but the group colours, the nodes, the edge lines and the
    # white background appears.
    drawn = 1.0 - background_fraction(flat)
    lines = colour_counts(flat, [(25 / 255, 25 / 255, 25 / 255)])[0]
    assert (groups.sum() + nodes + lines) / (drawn * flat.shape[0] * flat.shape[1]) > 0.99


def test_network_drawn_highlighted_over_its_patch_and_surface_drawn(chain):
    styles = chain["style_colours"]
    NETWORK_COLOUR, SURFACE_COLOUR, EVOLVED_COLOUR = (
        styles["NETWORK_COLOUR"], styles["SURFACE_COLOUR"], styles["EVOLVED_COLOUR"])
    assert NETWORK_COLOUR == pytest.approx(chain["network_style"]["colour"][:3], abs=1e-6)
    network = read_rgb8(chain["network_flat.png"])
    orange, patch = colour_counts(network, [NETWORK_COLOUR, SURFACE_COLOUR])
    assert orange > 5000 and patch > 20000, (orange, patch)
    surface = read_rgb8(chain["surface_flat.png"])
    [evolved] = colour_counts(surface, [EVOLVED_COLOUR])
    assert evolved > 50000
    assert colour_counts(surface, [NETWORK_COLOUR])[0] == 0
