"""The IFC4 file of `solve --out` (fabrication/ifc_export.py) read back with IfcOpenShell: the
demo roof's members, cut-list types, profile, properties, forces and placements against the
solution itself (issue 25).  Every lane has IfcOpenShell after `make setup`."""

import csv
import importlib.util
import json
import os

import numpy as np
import pytest

from TrussWorkbench import cli
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.fabrication.members import fabricate_truss
from TrussWorkbench.spec import load_spec

# IfcOpenShell is imported when these tests run, never when pytest collects them: imported
# before FreeCAD (which pytest imports while collecting tests/freecad, its conftest), the
# OpenCASCADE inside IfcOpenShell's wrapper crashes FreeCAD 1.1 at its first Part shape (a
# segfault that FreeCAD's handler turns into exit 1, without a word).  After FreeCAD it is
# fine, as in FreeCAD itself, where the export imports it when asked to write.
if importlib.util.find_spec("ifcopenshell") is None:
    pytest.skip("IfcOpenShell is not installed (tools/setup.sh installs it)",
                allow_module_level=True)
ifcopenshell = ifc_element = ifc_placement = None


@pytest.fixture(scope="module", autouse=True)
def _ifcopenshell():
    global ifcopenshell, ifc_element, ifc_placement
    import ifcopenshell
    from ifcopenshell.util import element as ifc_element, placement as ifc_placement

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(ROOT, "examples", "demo.toml")


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("ifc")
    assert cli.main(["solve", DEMO, "--out", str(out), "--quiet"]) == 0
    spec = load_spec(DEMO)
    solution = solve_spec(spec)            # the same truss, deterministic (test_determinism)
    t = spec.truss
    fab = fabricate_truss(solution.V, solution.edges, t.profile, t.diameter, t.wall,
                          t.node_diameter, t.group_tolerance).scaled(spec.mm_per_unit)
    report = json.loads((out / "demo-report.json").read_text())
    return {"out": out, "fab": fab, "model": ifcopenshell.open(str(out / "demo.ifc")),
            "report": report}


def rows(path):
    with open(path, newline="", encoding="utf-8") as stream:
        return list(csv.DictReader(stream))


def by_name(model, kind):
    return {entity.Name: entity for entity in model.by_type(kind)}


def test_counts_spatial_structure_and_units(demo):
    model, fab = demo["model"], demo["fab"]
    assert model.schema == "IFC4"
    assert demo["report"]["files"]["ifc"] == str(demo["out"] / "demo.ifc")
    assert not [w for w in demo["report"]["warnings"] if "IFC" in w]
    assert len(model.by_type("IfcMember")) == len(fab.members.ids) == 438
    assert len(model.by_type("IfcMemberType")) == len(fab.groups) == 39
    assert len(model.by_type("IfcDiscreteAccessory")) == len(fab.nodes.ids) == 163
    for kind in ("IfcProject", "IfcSite", "IfcBuilding", "IfcBuildingStorey",
                 "IfcElementAssembly"):
        assert len(model.by_type(kind)) == 1, kind
    assembly = model.by_type("IfcElementAssembly")[0]
    assert assembly.PredefinedType == "TRUSS" and assembly.Name == "demo"
    parts = ifc_element.get_decomposition(assembly)
    assert len(parts) == 438 + 163
    assert ifc_element.get_container(assembly).is_a("IfcBuildingStorey")
    length = [u for u in model.by_type("IfcSIUnit") if u.UnitType == "LENGTHUNIT"][0]
    assert (length.Prefix, length.Name) == ("MILLI", "METRE")


def test_types_are_the_cut_list_groups(demo):
    model = demo["model"]
    cutlist = rows(demo["out"] / "demo-cutlist.csv")
    types = by_name(model, "IfcMemberType")
    assert sorted(types) == [row["group"] for row in cutlist]
    for row in cutlist:
        typed = sorted(m.Name for m in ifc_element.get_types(types[row["group"]]))
        assert typed == sorted(row["members"].split()), row["group"]
        pset = ifc_element.get_psets(types[row["group"]])["Pset_TrussWorkbenchGroup"]
        assert pset["NominalCutLength"] == pytest.approx(float(row["length"]) * 1000, abs=1e-3)
        assert pset["Count"] == int(row["count"])


def test_profile_is_the_specs_tube(demo):
    model = demo["model"]
    profiles = model.by_type("IfcCircleHollowProfileDef")
    assert len(profiles) == 1          # shared by every member
    assert profiles[0].Radius == pytest.approx(30.0) and \
        profiles[0].WallThickness == pytest.approx(4.0)
    solids = model.by_type("IfcExtrudedAreaSolid")
    assert len(solids) == 438 and {s.SweptArea for s in solids} == {profiles[0]}
    sphere = model.by_type("IfcSphere")
    assert len(sphere) == 1 and sphere[0].Radius == pytest.approx(80.0)


def test_member_properties_equal_the_cut_list_and_the_check(demo):
    model, fab = demo["model"], demo["fab"]
    members = by_name(model, "IfcMember")
    analysis = {row["member"]: row for row in rows(demo["out"] / "demo-analysis.csv")}
    group_of = {m: row["group"] for row in rows(demo["out"] / "demo-cutlist.csv")
                for m in row["members"].split()}
    forces = []
    for k, label in enumerate(fab.members.labels):
        pset = ifc_element.get_psets(members[label])["Pset_TrussWorkbench"]
        assert pset["GroupLabel"] == group_of[label]
        assert pset["CutLength"] == pytest.approx(fab.members.cut_length[k], abs=1e-6)
        assert pset["NodeToNodeLength"] == pytest.approx(fab.members.node_length[k], abs=1e-6)
        assert pset["NominalCutLength"] == pytest.approx(fab.group_length_of_member[k],
                                                         abs=1e-6)
        assert (pset["StartNode"], pset["EndNode"]) == (analysis[label]["node_a"],
                                                        analysis[label]["node_b"])
        assert pset["AxialForce"] == pytest.approx(float(analysis[label]["axial_force"]),
                                                   abs=1e-6)
        assert pset["Utilisation"] == pytest.approx(float(analysis[label]["utilisation"]),
                                                    abs=1e-6)
        forces.append(pset["AxialForce"])
    assert np.ptp(forces) > 1.0          # real forces, not zeros


def test_placements_follow_the_node_coordinates(demo):
    model, fab = demo["model"], demo["fab"]
    members, table = by_name(model, "IfcMember"), fab.members
    for k in (0, 217, 437):
        matrix = ifc_placement.get_local_placement(members[table.labels[k]].ObjectPlacement)
        assert np.abs(matrix[:3, 3] - table.start[k]).max() < 1e-6
        assert np.abs(matrix[:3, 2] - table.direction[k]).max() < 1e-9
        end = matrix[:3, 3] + table.node_length[k] * matrix[:3, 2]
        assert np.abs(end - table.end[k]).max() < 1e-6
        body = [r for r in members[table.labels[k]].Representation.Representations
                if r.RepresentationIdentifier == "Body"][0].Items[0]
        assert body.Depth == pytest.approx(table.cut_length[k], abs=1e-9)
        assert body.Position.Location.Coordinates[2] == pytest.approx(table.setback)
    nodes = by_name(model, "IfcDiscreteAccessory")
    for i in (0, 81, 162):
        matrix = ifc_placement.get_local_placement(nodes[f"N{i:04d}"].ObjectPlacement)
        assert np.abs(matrix[:3, 3] - fab.nodes.V[i]).max() < 1e-6


def test_member_geometry_is_the_cut_tube(demo):
    """IfcOpenShell's own geometry of a member (world coordinates, metres): on its axis within
    the tube's radius, from one setback to the other."""
    import ifcopenshell.geom
    model, table = demo["model"], demo["fab"].members
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    k = 217
    shape = ifcopenshell.geom.create_shape(settings, by_name(model, "IfcMember")[table.labels[k]])
    verts = np.asarray(shape.geometry.verts).reshape(-1, 3) * 1000.0
    along = (verts - table.start[k]) @ table.direction[k]
    off = np.linalg.norm(verts - table.start[k] - along[:, None] * table.direction[k], axis=1)
    assert along.min() == pytest.approx(table.setback, abs=1e-3)
    assert along.max() == pytest.approx(table.setback + table.cut_length[k], abs=1e-3)
    assert off.max() == pytest.approx(30.0, abs=1e-3)


def test_same_truss_same_ids(demo, tmp_path):
    """GlobalIds come from the name and labels: a second run gives the same ones."""
    assert cli.main(["solve", DEMO, "--out", str(tmp_path), "--quiet"]) == 0
    again = ifcopenshell.open(str(tmp_path / "demo.ifc"))
    ids = sorted(e.GlobalId for e in demo["model"].by_type("IfcRoot"))
    assert ids == sorted(e.GlobalId for e in again.by_type("IfcRoot"))
    assert len(set(ids)) == len(ids)


def test_the_file_is_valid_ifc4(demo):
    """IfcOpenShell's schema validation (types, attribute counts, inverse cardinalities)."""
    import logging
    import ifcopenshell.validate

    class Collect(logging.Handler):
        def __init__(self):
            super().__init__()
            self.problems = []

        def emit(self, record):
            self.problems.append(record.getMessage())
    logger = logging.getLogger("truss-ifc-validate")
    logger.propagate = False
    handler = Collect()
    logger.addHandler(handler)
    ifcopenshell.validate.validate(demo["model"], logger, express_rules=False)
    assert [p for p in handler.problems if p] == []


def test_the_structural_analysis_model(demo):
    """The check's IfcStructuralAnalysisModel: a curve member per member on an edge between its
    nodes' vertices, a point connection per node, the supports of the reactions CSV, and point
    actions that add up to the check's load (kN)."""
    model, fab = demo["model"], demo["fab"]
    (analysis_model,) = model.by_type("IfcStructuralAnalysisModel")
    assert analysis_model.PredefinedType == "LOADING_3D"
    members = by_name(model, "IfcStructuralCurveMember")
    connections = by_name(model, "IfcStructuralPointConnection")
    assert (len(members), len(connections)) == (438, 163)
    assert {m.PredefinedType for m in members.values()} == {"RIGID_JOINED_MEMBER"}   # rigid
    for k in (0, 217, 437):
        edge = members[fab.members.labels[k]].Representation.Representations[0].Items[0]
        start = np.array(edge.EdgeStart.VertexGeometry.Coordinates)
        end = np.array(edge.EdgeEnd.VertexGeometry.Coordinates)
        assert np.abs(start - fab.members.start[k]).max() < 1e-6
        assert np.abs(end - fab.members.end[k]).max() < 1e-6
    supported = sorted(name for name, c in connections.items() if c.AppliedCondition)
    # the reactions CSV has a row per support and combination: the governing one's supports
    governing = demo["report"]["analysis"]["governing_combination"]
    reactions = [row for row in rows(demo["out"] / "demo-reactions.csv")
                 if row["combination"] == governing]
    assert len(reactions) == 48 and supported == [row["node"] for row in reactions]
    condition = connections[supported[0]].AppliedCondition
    assert condition.RotationalStiffnessX.wrappedValue is True                         # fixed
    forces = np.array([a.AppliedLoad.ForceZ for a in model.by_type("IfcStructuralPointAction")])
    assert -forces.sum() == pytest.approx(demo["report"]["analysis"]["load_total"], rel=1e-9)
    assert analysis_model.LoadedBy[0].is_a("IfcStructuralLoadGroup")
