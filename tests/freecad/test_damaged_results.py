"""A damaged FCStd reopens with its broken results found and recomputed (issue 22, item 8).

FreeCAD reads a VectorList whose file in the FCStd is cut short as zero vectors, without a
word: a FormFinding whose `Vertices` entry was cut short opened with 25 nodes, 22 of them
(0, 0, 0), said OK, kept its InputHash (so a recompute took the zeros for the stored result),
and touching the Economy after it failed with "Error: ValueError: array must not contain
infs or NaNs", an internal error.  objects.restored.check_restored now checks every restored
result on opening; a broken one is emptied, its InputHash cleared, its Status says what was
damaged and the object is touched, so that the next recompute solves it again.
"""

import json
import shutil
import struct
import subprocess
import textwrap
import xml.etree.ElementTree as ElementTree
import zipfile

import numpy as np
import pytest

from conftest import FreeCAD, ROOT

import TrussWorkbench as tw
from TrussWorkbench.document import geometry
from TrussWorkbench.objects.restored import DAMAGED_PREFIX

SADDLE = [{"x": "t", "y": "0", "z": "0.2*sin(pi*t)", "range": [0, 1]},
          {"x": "1", "y": "t", "z": "-0.2*sin(pi*t)", "range": [0, 1]},
          {"x": "1 - t", "y": "1", "z": "0.2*sin(pi*t)", "range": [0, 1]},
          {"x": "0", "y": "1 - t", "z": "-0.2*sin(pi*t)", "range": [0, 1]}]
NODE = 24            # bytes of one node in a VectorList file, after its 4-byte count


def saddle_chain(doc):
    """A saddle of 4 x 4 grid cells (25 nodes, as in the issue): FormFinding, Economy, Truss on
    the Economy, StructuralCheck with its member table; recomputed."""
    boundary = tw.make_boundary(doc, [dict(side) for side in SADDLE], formula_scale=1000.0)
    patch = tw.make_patch(boundary, divisions=(4, 4), pattern="grid")
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    form = tw.make_form_finding(patch, network, mode="uniform", omega=200.0, steps=40)
    economy = tw.make_economy(form, max_shape_change=4.0)
    truss = tw.make_truss(economy, diameter=10, wall=2, node_diameter=30, group_tolerance=1.0)
    tw.make_structural_check(truss)
    doc.recompute()
    assert_all_ok(doc)


def assert_all_ok(doc):
    bad = [(o.Name, o.Status) for o in doc.Objects if hasattr(o, "Status") and
           (not o.isValid() or not o.Status.startswith("OK"))]
    assert bad == []


def results(doc):
    """Every result the chain computes, as float arrays."""
    table = doc.getObject("StructuralCheckMembers")
    return {
        "form": geometry.as_array(doc.FormFinding.Vertices),
        "economy": geometry.as_array(doc.Economy.Vertices),
        "groups": np.array(doc.Truss.GroupLengths),
        "counts": np.array(doc.Truss.GroupCounts, dtype=float),
        "utilisation": np.array(doc.StructuralCheck.Utilisations),
        "axial": np.array(doc.StructuralCheck.AxialForces),
        "table": np.array([float(table.get(f"H{r}")) for r in range(2, 58)]),
    }


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    folder = tmp_path_factory.mktemp("damaged")
    doc = FreeCAD.newDocument("saddle")
    try:
        saddle_chain(doc)
        path = str(folder / "saddle.FCStd")
        doc.saveAs(path)
        expected = results(doc)
    finally:
        FreeCAD.closeDocument(doc.Name)
    return folder, path, expected


def file_of(path, obj, prop):
    """The name of the file in the FCStd that holds property ``prop`` of object ``obj``."""
    with zipfile.ZipFile(path) as archive:
        root = ElementTree.fromstring(archive.read("Document.xml"))
    for data in root.iter("Object"):
        if data.get("name") == obj and data.find("Properties") is not None:
            for item in data.find("Properties"):
                if item.get("name") == prop:
                    return next(child.get("file") for child in item)
    raise KeyError(f"{obj}.{prop}")


def damaged_copy(path, target, obj, prop, edit):
    """A copy of the FCStd with the file of ``obj.prop`` replaced by ``edit(its bytes)``."""
    name = file_of(path, obj, prop)
    with zipfile.ZipFile(path) as source, zipfile.ZipFile(target, "w",
                                                          zipfile.ZIP_DEFLATED) as copy:
        for info in source.infolist():
            data = source.read(info.filename)
            copy.writestr(info, edit(data) if info.filename == name else data)
    return str(target)


def cut_after(nodes):
    return lambda data: data[:4 + NODE * nodes]           # the count stays: 25


def nan_at(node):
    def edit(data):
        data = bytearray(data)
        data[4 + NODE * node:4 + NODE * node + 8] = struct.pack("<d", float("nan"))
        return bytes(data)
    return edit


def copy_of(node, other):
    def edit(data):
        data = bytearray(data)
        data[4 + NODE * node:4 + NODE * (node + 1)] = data[4 + NODE * other:4 + NODE * (other + 1)]
        return bytes(data)
    return edit


# case -> (object, its damaged property, edit, words of its Status)
CASES = {
    "vertices cut short": ("FormFinding", "Vertices", cut_after(3),
                           ["23 nodes of Vertices coincide", "(0, 0, 0)"]),
    "a NaN node": ("FormFinding", "Vertices", nan_at(7), ["node N0007 of Vertices is not finite"]),
    "two nodes alike": ("FormFinding", "Vertices", copy_of(7, 8),
                        ["2 nodes of Vertices coincide (N0007 and N0008"]),
    "economy cut short": ("Economy", "Vertices", cut_after(10),
                          ["16 nodes of Vertices coincide"]),
    "groups cut short": ("Truss", "GroupLengths", lambda data: struct.pack("<I", 3) + data[4:28],
                         ["GroupLengths 3, GroupCounts"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_damaged_result_is_named_and_recomputed_to_the_saved_numbers(case, saved):
    folder, path, expected = saved
    name, prop, edit, words = CASES[case]
    target = damaged_copy(path, folder / f"{case.replace(' ', '-')}.FCStd", name, prop, edit)
    doc = FreeCAD.openDocument(target)
    try:
        damaged = doc.getObject(name)
        assert damaged.Status.startswith(DAMAGED_PREFIX) and \
            damaged.Status.endswith("; marked to be recomputed"), damaged.Status
        for piece in words:
            assert piece in damaged.Status, damaged.Status
        assert "Touched" in damaged.State
        assert getattr(damaged, "InputHash", "") == ""
        others = [o.Name for o in doc.Objects if o is not damaged and
                  str(getattr(o, "Status", "")).startswith(DAMAGED_PREFIX)]
        assert others == []
        runs = doc.FormFinding.Runs
        doc.recompute()
        assert_all_ok(doc)
        assert doc.FormFinding.Runs == runs + (name == "FormFinding")   # solved again
        for key, values in results(doc).items():
            assert values.shape == expected[key].shape, key
            np.testing.assert_allclose(values, expected[key], rtol=0, atol=1e-9, err_msg=key)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_an_object_after_a_damaged_one_fails_in_one_line_when_recomputed_alone(saved):
    """The issue's Economy, recomputed by itself before its FormFinding solved again: the
    damaged nodes are gone, so it says its input has no result (input, not internal)."""
    folder, path, expected = saved
    target = damaged_copy(path, folder / "alone.FCStd", "FormFinding", "Vertices", cut_after(3))
    doc = FreeCAD.openDocument(target)
    try:
        assert len(doc.FormFinding.Vertices) == 0
        doc.Economy.recompute()
        assert not doc.Economy.isValid() and doc.Economy.ErrorKind == "input"
        assert doc.Economy.Status == ("Error: Economy: FormFinding has no result yet; "
                                      "recompute it")
        doc.recompute()
        assert [o.Name for o in doc.Objects if not o.isValid()] == []
        for key, values in results(doc).items():
            np.testing.assert_allclose(values, expected[key], rtol=0, atol=1e-9, err_msg=key)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_the_issue_in_freecadcmd_touching_the_economy_recomputes_cleanly(saved):
    """The issue's steps in a fresh FreeCAD: open the file with Vertices cut short, touch the
    Economy, recompute."""
    folder, path, expected = saved
    target = damaged_copy(path, folder / "issue.FCStd", "FormFinding", "Vertices", cut_after(3))
    out = folder / "issue.json"
    script = folder / "issue.py"
    script.write_text(textwrap.dedent(f"""
        import json, os, sys
        sys.path.insert(0, {ROOT!r})
        from TrussWorkbench.document.freecad_path import ensure_freecad
        FreeCAD = ensure_freecad()
        doc = FreeCAD.openDocument({target!r})
        opened = doc.FormFinding.Status
        doc.Economy.touch()
        doc.recompute()
        states = {{o.Name: [o.isValid(), o.Status] for o in doc.Objects if hasattr(o, "Status")}}
        vertices = [[v.x, v.y, v.z] for v in doc.FormFinding.Vertices]
        with open({str(out)!r}, "w") as stream:
            json.dump({{"opened": opened, "states": states, "vertices": vertices}}, stream)
        os._exit(0)
    """))
    command = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    command = [command, str(script)] if command else ["/usr/bin/python3", str(script)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.exists(), done.stdout[-2000:] + done.stderr[-2000:]
    found = json.loads(out.read_text())
    assert found["opened"].startswith(DAMAGED_PREFIX + "23 nodes of Vertices coincide")
    bad = {name: state for name, state in found["states"].items()
           if not state[0] or not state[1].startswith("OK")}
    assert bad == {}
    np.testing.assert_allclose(found["vertices"], expected["form"], rtol=0, atol=1e-9)


def test_a_whole_file_reopens_untouched_and_is_not_solved_again(saved):
    _, path, expected = saved
    doc = FreeCAD.openDocument(path)
    try:
        assert [o.Name for o in doc.Objects if "Touched" in o.State] == []
        assert not any(str(getattr(o, "Status", "")).startswith(DAMAGED_PREFIX)
                       for o in doc.Objects)
        runs = doc.FormFinding.Runs
        doc.FormFinding.touch()
        doc.recompute()
        assert doc.FormFinding.Runs == runs                 # the stored result stood
        np.testing.assert_array_equal(results(doc)["form"], expected["form"])
    finally:
        FreeCAD.closeDocument(doc.Name)
