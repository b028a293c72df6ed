"""FreeCAD solids, spreadsheets and pictures of a truss, checked against hand geometry."""

import math

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from TrussWorkbench.fabrication import Profile, fabricate  # noqa: E402
from TrussWorkbench.fabrication import picture, schedules, solids  # noqa: E402
from domes import dome  # noqa: E402  (tests/freecad/domes.py)

TUBE = Profile("tube", 40.0, 3.0)
ROD = Profile("rod", 24.0)


@pytest.fixture(scope="module")
def fab():
    mesh = dome()
    return fabricate(mesh.V, mesh.edges, TUBE, 100.0, tolerance=2.0)


@pytest.mark.parametrize("profile, length", [(TUBE, 908.35), (ROD, 1234.5)])
def test_prototype_volume_and_extent(profile, length):
    solid = solids.member_prototype(profile, length)
    assert solid.ShapeType == "Solid" and solid.isValid()
    assert solid.Volume == pytest.approx(profile.area * length, rel=1e-9)
    box = solid.BoundBox
    assert (box.ZMin, box.ZMax) == pytest.approx((0.0, length), abs=1e-9)
    assert box.XMax == pytest.approx(profile.outer_radius, rel=1e-9)
    inner_area = [f.Area for f in solid.Faces if f.Surface.__class__.__name__ == "Cylinder"]
    expected = [2 * math.pi * profile.outer_radius * length]
    if profile.kind == "tube":
        expected.append(2 * math.pi * profile.inner_radius * length)
    assert sorted(inner_area) == pytest.approx(sorted(expected), rel=1e-9)


def test_node_prototype_is_the_node_sphere():
    sphere = solids.node_prototype(100.0)
    assert sphere.isValid()
    assert sphere.Volume == pytest.approx(4.0 / 3.0 * math.pi * 50.0 ** 3, rel=1e-9)


@pytest.mark.parametrize("direction", [(0, 0, 1), (0, 0, -1), (1, 0, 0), (0.6, -0.8, 0),
                                       (1 / math.sqrt(3),) * 3])
def test_member_placement_maps_z_to_the_member_axis(direction):
    placement = solids.member_placement((1.0, 2.0, 3.0), direction)
    tip = placement.multVec(FreeCAD.Vector(0, 0, 10.0))
    np.testing.assert_allclose([tip.x, tip.y, tip.z],
                               np.array([1.0, 2.0, 3.0]) + 10.0 * np.array(direction), atol=1e-12)


def test_truss_shape_has_one_solid_per_member_and_node_in_place(fab):
    shape = solids.truss_shape(fab)
    members, nodes = len(fab.members.ids), len(fab.nodes.ids)
    assert shape.ShapeType == "Compound" and shape.isValid()
    assert len(shape.Solids) == members + nodes
    middle = 0.5 * (fab.members.start + fab.members.end)
    nominal = fab.group_length_of_member
    for k, solid in enumerate(shape.Solids[:members]):
        centre = solid.CenterOfMass
        np.testing.assert_allclose([centre.x, centre.y, centre.z], middle[k], atol=1e-6)
        assert solid.Volume == pytest.approx(TUBE.area * nominal[k], rel=1e-9)
        # the axis: the end vertices project onto the member line at the prototype's ends
        along = [np.dot(np.array([p.X, p.Y, p.Z]) - middle[k], fab.members.direction[k])
                 for p in solid.Vertexes]
        assert (min(along), max(along)) == pytest.approx((-nominal[k] / 2, nominal[k] / 2),
                                                         abs=1e-6)
    for n, solid in enumerate(shape.Solids[members:]):
        centre = solid.CenterOfMass
        np.testing.assert_allclose([centre.x, centre.y, centre.z], fab.nodes.V[n], atol=1e-6)


def test_members_of_a_group_share_one_topology(fab):
    """Members of a group are one TShape under different locations (the 3D view meshes it once:
    docs/freecad-facts.md), so the shape holds one face set per group plus one sphere."""
    shape = solids.truss_shape(fab)
    members = len(fab.members.ids)
    group = fab.group_of_member
    first = {}
    for k, solid in enumerate(shape.Solids[:members]):
        first.setdefault(int(group[k]), k)
        assert solid.isPartner(shape.Solids[first[int(group[k])]])
    leaders = sorted(first.values())
    assert len(leaders) == len(fab.groups) > 1
    assert not shape.Solids[leaders[0]].isPartner(shape.Solids[leaders[1]])
    nodes = shape.Solids[members:]
    assert all(node.isPartner(nodes[0]) for node in nodes)
    assert not nodes[0].isSame(nodes[1])        # same topology, another place


def test_outer_rims_of_the_cut_ends_lie_on_the_node_spheres(fab):
    # an exact cut's outer rim is at sqrt(setback^2 + r^2) = R from the node centre; the group
    # prototype is shifted along the axis by delta = (cut - nominal) / 2 at both ends
    shape = solids.truss_shape(fab, nodes=False)
    r, back = TUBE.outer_radius, fab.members.setback
    delta = 0.5 * (fab.members.cut_length - fab.group_length_of_member)
    assert math.hypot(back, r) == pytest.approx(50.0, rel=1e-15)
    for k, solid in enumerate(shape.Solids):
        rims = [e for e in solid.Edges
                if hasattr(e.Curve, "Radius") and abs(e.Curve.Radius - r) < 1e-9]
        assert len(rims) == 2
        for rim in rims:
            point = np.array(rim.valueAt(rim.FirstParameter))
            node = min((fab.members.start[k], fab.members.end[k]),
                       key=lambda c: np.linalg.norm(point - c))
            assert np.linalg.norm(point - node) == pytest.approx(math.hypot(back + delta[k], r),
                                                                 abs=1e-7)


def test_spreadsheets_hold_the_cut_list_and_node_schedule(fab):
    doc = FreeCAD.newDocument("TrussSheets")
    try:
        sheet = schedules.cutlist_sheet(doc, fab)
        nodes = schedules.node_sheet(doc, fab)
        doc.recompute()
        assert sheet.isValid() and nodes.isValid()
        assert [sheet.get(f"{c}1") for c in "ABCDEFG"] == schedules.CUTLIST_HEADER
        rows = len(fab.groups)
        assert sum(int(sheet.get(f"C{r}")) for r in range(2, rows + 2)) == len(fab.members.ids)
        first = fab.groups[0]
        assert sheet.get("A2") == first.id
        assert sheet.get("B2") == pytest.approx(first.length, abs=1e-6)
        assert sheet.get("G2").split() == [fab.members.labels[m] for m in first.members]
        assert sum(int(nodes.get(f"E{r}")) for r in range(2, len(fab.nodes.ids) + 2)) == \
            2 * len(fab.members.ids)
        # refilling reuses the sheet instead of adding another
        schedules.cutlist_sheet(doc, fab)
        assert len(doc.findObjects("Spreadsheet::Sheet")) == 2
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_structure_png_shows_every_group_colour(fab, tmp_path):
    from matplotlib.image import imread
    mesh = dome()
    path = picture.structure_png(mesh.V, mesh.edges, fab.group_of_member, fab.groups,
                                 str(tmp_path / "dome.png"), "dome")
    with open(path, "rb") as handle:
        assert handle.read(8) == b"\x89PNG\r\n\x1a\n"
    pixels = imread(path)[..., :3]
    colours = picture.group_colours(len(fab.groups))[:, :3]
    for g, colour in enumerate(colours):
        close = np.abs(pixels - colour).max(axis=2) < 0.02
        assert close.sum() > 20, f"group {fab.groups[g].id} colour missing from the picture"


def test_convergence_png_is_written(tmp_path):
    from matplotlib.image import imread
    history = {"length_error": np.geomspace(1.0, 1e-6, 50),
               "area_change": np.r_[0.0, np.geomspace(1e-2, 1e-9, 49)]}
    path = picture.convergence_png(history, str(tmp_path / "conv.png"))
    image = imread(path)
    assert image.shape[0] > 300 and image.shape[1] > 500
    # both curves drawn: tab10 blue and orange present
    for colour in ([0.12, 0.47, 0.71], [1.0, 0.5, 0.05]):
        assert (np.abs(image[..., :3] - colour).max(axis=2) < 0.03).sum() > 50
