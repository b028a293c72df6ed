"""The IFC file in FreeCAD (issue 25): `run` writes <name>.ifc beside the STEP (the forces of
its structural check included), ``tw.export_ifc`` writes one of a document's Truss, and
FreeCAD's own IFC import (BIM's NativeIFC, FreeCAD 1.0 on) reads it back member for member.
Every lane has IfcOpenShell after `make setup`."""

import csv
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()
import Part  # noqa: E402

import TrussWorkbench as tw  # noqa: E402
from spec_runs import ROOT, run_report  # noqa: E402
from TrussWorkbench.objects.truss import fabrication_of  # noqa: E402

ifcopenshell = pytest.importorskip("ifcopenshell", reason="tools/setup.sh installs it")
from ifcopenshell.util import element as ifc_element, placement as ifc_placement  # noqa: E402

DEMO = os.path.join(ROOT, "examples", "demo.toml")
VERSION = tuple(int(part) for part in FreeCAD.Version()[:2])


def rows(path):
    with open(path, newline="", encoding="utf-8") as stream:
        return list(csv.DictReader(stream))


def by_name(model, kind):
    return {entity.Name: entity for entity in model.by_type(kind)}


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    report = run_report(DEMO, out, "demo")
    return out, report, ifcopenshell.open(str(out / "demo.ifc"))


def test_run_writes_the_ifc_with_the_checks_forces(demo_run):
    out, report, model = demo_run
    assert report["files"]["ifc"] == str(out / "demo.ifc") and "step" in report["files"]
    assert len(model.by_type("IfcMember")) == report["truss"]["members"] == 438
    assert len(model.by_type("IfcMemberType")) == report["truss"]["groups"]
    assert len(model.by_type("IfcDiscreteAccessory")) == report["truss"]["nodes"]
    cutlist = rows(out / "demo-cutlist.csv")
    assert sorted(by_name(model, "IfcMemberType")) == [row["group"] for row in cutlist]
    group_of = {m: row["group"] for row in cutlist for m in row["members"].split()}
    nodes = {row["node"]: np.array([float(row[c]) for c in "xyz"]) * 1000.0
             for row in rows(out / "demo-nodes.csv")}
    members = by_name(model, "IfcMember")
    for row in rows(out / "demo-analysis.csv"):
        member = members[row["member"]]
        pset = ifc_element.get_psets(member)["Pset_TrussWorkbench"]
        assert pset["GroupLabel"] == group_of[row["member"]]
        assert pset["AxialForce"] == pytest.approx(float(row["axial_force"]), abs=1e-6)
        assert pset["Utilisation"] == pytest.approx(float(row["utilisation"]), abs=1e-6)
        assert pset["NodeToNodeLength"] == pytest.approx(float(row["length"]) * 1000, abs=1e-3)
        matrix = ifc_placement.get_local_placement(member.ObjectPlacement)
        start, end = nodes[row["node_a"]], nodes[row["node_b"]]
        assert np.abs(matrix[:3, 3] - start).max() < 1e-3          # the CSV's 6 decimals (m)
        assert np.abs(matrix[:3, 3] + pset["NodeToNodeLength"] * matrix[:3, 2] - end).max() \
            < 2e-3


def test_export_ifc_writes_a_document_truss(doc, tmp_path):
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (4000, 0, 0), (4000, 3000, 500), (0, 3000, 0),
                                     (0, 0, 0)]])
    patch = tw.make_patch(tw.make_boundary(doc, [frame]), divisions=(4, 3))
    truss = tw.make_truss(tw.make_form_finding(patch, steps=20, mode="none"), profile="rod",
                          diameter=30, node_diameter=90, group_tolerance=5)
    check = tw.make_structural_check(truss)
    doc.recompute()
    assert truss.isValid() and check.Status.startswith("OK"), (truss.Status, check.Status)
    written = tw.export_ifc(truss, tmp_path / "truss.ifc")
    fab = fabrication_of(truss)
    assert (written["members"], written["nodes"], written["types"]) == \
        (truss.MemberCount, truss.NodeCount, truss.GroupCount)
    model = ifcopenshell.open(str(tmp_path / "truss.ifc"))
    (profile,) = model.by_type("IfcCircleProfileDef")           # a rod: no hollow profile
    assert profile.Radius == pytest.approx(15.0) and not model.by_type("IfcCircleHollowProfileDef")
    assert model.by_type("IfcElementAssembly")[0].Name == truss.Label
    members = by_name(model, "IfcMember")
    for k, label in enumerate(fab.members.labels):
        pset = ifc_element.get_psets(members[label])["Pset_TrussWorkbench"]
        assert pset["GroupLabel"] == fab.groups[fab.group_of_member[k]].id
        assert pset["CutLength"] == pytest.approx(fab.members.cut_length[k], abs=1e-9)
        assert pset["AxialForce"] == pytest.approx(check.AxialForces[k], abs=1e-9)
        assert pset["Utilisation"] == pytest.approx(check.Utilisations[k], abs=1e-12)
        matrix = ifc_placement.get_local_placement(members[label].ObjectPlacement)
        assert np.abs(matrix[:3, 3] - fab.members.start[k]).max() < 1e-6
        assert np.abs(matrix[:3, 2] - fab.members.direction[k]).max() < 1e-9
    # a check that is out of date gives no forces rather than stale ones
    check.touch()
    tw.export_ifc(truss, tmp_path / "stale.ifc")
    stale = ifcopenshell.open(str(tmp_path / "stale.ifc"))
    assert "AxialForce" not in ifc_element.get_psets(stale.by_type("IfcMember")[0])[
        "Pset_TrussWorkbench"]


IMPORT = """\
import json, os, sys, traceback
import FreeCAD
result = {}
try:
    from nativeifc import ifc_import, ifc_tools
    doc = FreeCAD.newDocument("ifcimport")
    ifc_import.insert(os.environ["TRUSS_IFC"], doc.Name, strategy=2, shapemode=0,
                      switchwb=False, silent=True, singledoc=False)
    (assembly,) = [o for o in doc.Objects if getattr(o, "Class", "") == "IfcElementAssembly"]
    result["assembly_solids"] = len(assembly.Shape.Solids)
    ifc_tools.create_children(assembly, recursive=True)
    doc.recompute()
    result["classes"] = sorted(getattr(o, "Class", o.TypeId) for o in doc.Objects)
    wanted = os.environ["TRUSS_WANTED"].split(",")          # GlobalIds: labels may be renamed
    result["shapes"] = {o.GlobalId: [o.Shape.Volume, [len(o.Shape.Solids)],
                                     list(o.Shape.Solids[0].CenterOfMass)]
                        for o in doc.Objects if getattr(o, "GlobalId", None) in wanted}
except Exception:
    result["error"] = traceback.format_exc()
with open(os.environ["TRUSS_RESULT"], "w") as stream:
    json.dump(result, stream)
"""


@pytest.mark.skipif(VERSION < (1, 0), reason="FreeCAD 0.20's IFC import (Arch importIFC) needs "
                    "IfcOpenShell 0.7's geometry settings (USE_BREP_DATA), which 0.8 removed and "
                    "PyPI no longer has; its NativeIFC importer came with FreeCAD 1.0")
def test_freecads_own_import_reads_the_run_ifc(demo_run, tmp_path):
    out, report, model = demo_run
    script, result = tmp_path / "import_ifc.py", tmp_path / "result.json"
    script.write_text(IMPORT)
    command = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    members = by_name(model, "IfcMember")
    node = by_name(model, "IfcDiscreteAccessory")["N0081"]
    wanted = [members["M0000"].GlobalId, members["M0217"].GlobalId, node.GlobalId]
    env = dict(os.environ, TRUSS_IFC=str(out / "demo.ifc"), TRUSS_RESULT=str(result),
               TRUSS_WANTED=",".join(wanted))
    done = subprocess.run([command, str(script)], capture_output=True, text=True, timeout=600,
                          env=env, cwd=tmp_path)
    assert result.exists(), done.stdout[-2000:] + done.stderr[-2000:]
    found = json.loads(result.read_text())
    assert "error" not in found, found["error"]
    assert found["assembly_solids"] == 438 + 163
    classes = found["classes"]
    assert (classes.count("IfcMember"), classes.count("IfcDiscreteAccessory")) == (438, 163)
    for kind in ("IfcProject", "IfcSite", "IfcBuilding", "IfcBuildingStorey"):
        assert classes.count(kind) == 1, kind
    for label in ("M0000", "M0217"):
        pset = ifc_element.get_psets(members[label])["Pset_TrussWorkbench"]
        volume, solids, centre = found["shapes"][members[label].GlobalId]
        assert solids == [1]
        assert volume == pytest.approx(np.pi * (30 ** 2 - 26 ** 2) * pset["CutLength"], rel=1e-3)
        matrix = ifc_placement.get_local_placement(members[label].ObjectPlacement)
        middle = matrix[:3, 3] + 0.5 * pset["NodeToNodeLength"] * matrix[:3, 2]
        assert np.abs(np.array(centre) - middle).max() < 1e-3
    volume, solids, centre = found["shapes"][node.GlobalId]
    assert solids == [1]
    assert volume == pytest.approx(4 / 3 * np.pi * 80 ** 3, rel=1e-3)
    assert np.abs(np.array(centre) -
                  ifc_placement.get_local_placement(node.ObjectPlacement)[:3, 3]).max() < 1e-3
