"""Round trips of a document (issue 5, items 2 and 5).

- save, reopen in a fresh process, recompute with the solver forced to rerun: the evolved
  vertices, the mesh and the cut list are bit-identical;
- a saved document holds no pickled Python data: every PropertyPythonObject is a proxy whose
  saved state is JSON ``null`` (the proxies are stateless);
- a document saved with an older schema of our objects (tests/data/legacy_schema.FCStd: the
  Example 2 chain with properties that later versions added removed from its Document.xml)
  opens, gets the missing properties with their defaults, and recomputes to the same result.

Run this file as a script to rebuild the legacy document (only when the schema really changes
in a way the old file no longer represents):

    /usr/bin/python3 tests/freecad/test_roundtrip_migration.py
"""

import base64
import hashlib
import json
import math
import os
import re
import sys
import tempfile
import textwrap
import zipfile

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from TrussWorkbench.document.freecad_path import ensure_freecad  # noqa: E402

FreeCAD = ensure_freecad()
import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.document import geometry  # noqa: E402
from TrussWorkbench.objects.boundary import (  # noqa: E402
    SideKind, boundary_sides, side_kinds)

LEGACY = os.path.join(ROOT, "tests", "data", "legacy_schema.FCStd")
EXAMPLE2 = [
    {"x": "0.05*(2*t-1)^2 - 0.05", "y": "t", "z": "0.25*sin(pi*t)", "range": [0, 1]},
    {"x": "t", "y": "0", "z": "0", "range": [0, 1]},
    {"x": "1 - 0.05*(2*t-1)^2 + 0.05", "y": "t", "z": "0.25*sin(pi*t)", "range": [0, 1]},
    {"x": "t", "y": "1", "z": "0", "range": [0, 1]},
]
# Properties the legacy document lacks, per object: the values the chain below uses are their
# defaults, so the migrated document must recompute to the same result.
REMOVED = {
    "Boundary": ["Deflection", "FirstSide", "Reversed"],
    "Patch": ["Initial"],
    "FormFinding": ["Refine", "Tolerance", "Warnings", "MaxDistance", "Converged", "Runs",
                    "InputHash"],
    "Truss": ["Nodes"],
}
# The two-phase solve's phases (objects.form_finding.PHASE_PROPERTIES), newer than the file.
PHASES = ("PhaseNames", "PhaseSteps", "PhaseSeconds", "PhaseConverged", "PhaseVertices")
DEFAULTS = {("Boundary", "Deflection"): 0.0, ("Boundary", "FirstSide"): 0,
            ("Boundary", "Reversed"): False,
            ("Patch", "Initial"): "coons", ("FormFinding", "Refine"): 4,
            ("FormFinding", "Tolerance"): 0.0, ("FormFinding", "Runs"): 0,
            ("FormFinding", "InputHash"): "", ("Truss", "Nodes"): True}


def example2_chain(doc, steps=40):
    """The paper's Example 2 (diamond 11 x 6, length 100 mm, omega 800) as a document chain."""
    boundary = tw.make_boundary(doc, [dict(s) for s in EXAMPLE2], formula_scale=1000.0)
    patch = tw.make_patch(boundary, divisions=(11, 6), pattern="diamond")
    network = tw.make_network(patch, families=["diagonals", "antidiagonals", "boundary"])
    solver = tw.make_form_finding(patch, network, mode="length", length=100.0, omega=800.0,
                                  steps=steps)
    truss = tw.make_truss(solver, diameter=8.0, wall=1.0, node_diameter=20.0)
    doc.recompute()
    for obj in (boundary, patch, network, solver, truss):
        assert obj.isValid() and obj.Status.startswith("OK"), (obj.Name, obj.Status)
    return boundary, patch, network, solver, truss


def fingerprints(doc, folder, solver_name="FormFinding"):
    """sha256 of the solver's exact vertices, of its Mesh (points and facets) and the bytes of
    the cut list CSV of the Truss."""
    solver, truss = doc.getObject(solver_name), doc.getObject("Truss")
    vertices = geometry.as_array(solver.Vertices)
    points, facets = solver.Mesh.Topology
    mesh = np.array([[p.x, p.y, p.z] for p in points], dtype=np.float64).tobytes() + \
        np.array(facets, dtype=np.int64).tobytes()
    path = tw.export_cutlist(truss, os.path.join(folder, "cutlist.csv"))
    with open(path, "rb") as stream:
        cutlist = stream.read()
    return {"vertices": hashlib.sha256(vertices.tobytes()).hexdigest(),
            "mesh": hashlib.sha256(mesh).hexdigest(),
            "cutlist": hashlib.sha256(cutlist).hexdigest(),
            "groups": [float(x) for x in truss.GroupLengths], "count": len(vertices)}


def reopen_in_a_child(path, folder, build, force_rerun=True, solver_name="FormFinding"):
    """Open ``path`` in a fresh process, recompute (rerunning the solver when asked) and return
    the fingerprints and the solver's Runs."""
    code = textwrap.dedent(f"""
        import json, os, sys
        sys.path.insert(0, {os.path.join(ROOT, 'tests', 'freecad')!r})
        from test_roundtrip_migration import FreeCAD, fingerprints
        doc = FreeCAD.openDocument({path!r})
        solver = doc.getObject({solver_name!r})
        runs = solver.Runs
        if {force_rerun!r}:
            solver.InputHash = ""
        doc.recompute()
        bad = [o.Name + ": " + o.Status for o in doc.Objects
               if hasattr(o, "Status") and not o.isValid()]
        out = fingerprints(doc, {folder!r}, {solver_name!r})
        out.update(runs_before=runs, runs_after=solver.Runs, invalid=bad)
        print("RESULT " + json.dumps(out))
        sys.stdout.flush()
        os._exit(0)
    """)
    done = build.run_python(code, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    line = next(l for l in done.stdout.splitlines() if l.startswith("RESULT "))
    return json.loads(line[7:])


def test_save_reopen_recompute_is_bit_identical(doc, tmp_path, build):
    example2_chain(doc)
    before = fingerprints(doc, str(tmp_path))
    path = str(tmp_path / "example2.FCStd")
    doc.saveAs(path)
    child = str(tmp_path / "child")
    os.makedirs(child)
    after = reopen_in_a_child(path, child, build)
    assert after["invalid"] == []
    assert after["runs_after"] == after["runs_before"] + 1      # the solver really ran again
    for key in ("vertices", "mesh", "cutlist", "groups", "count"):
        assert after[key] == before[key], key
    assert before["count"] == 163


def test_a_static_remeshing_document_from_run_round_trips(tmp_path, build):
    """The document ``run`` writes for the Bezier example (a Remesh): reopened in a fresh
    process with the solver forced to rerun, it gives the same bits as saved."""
    import subprocess
    with open(os.path.join(ROOT, "examples", "bezier-remesh.toml"), encoding="utf-8") as stream:
        text = re.sub(r"(?m)^steps = \d+", "steps = 20", stream.read())
    spec = tmp_path / "bezier.toml"
    spec.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    done = subprocess.run(["/usr/bin/python3", "-m", "TrussWorkbench", "run", str(spec),
                           "--out", str(out), "--quiet"], cwd=ROOT, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    path = str(next(out.glob("*.FCStd")))
    doc = FreeCAD.openDocument(path)
    try:
        saved = fingerprints(doc, str(tmp_path), "Remesh")
    finally:
        FreeCAD.closeDocument(doc.Name)
    child = tmp_path / "child"
    child.mkdir()
    after = reopen_in_a_child(path, str(child), build, solver_name="Remesh")
    assert after["invalid"] == [] and after["runs_after"] == after["runs_before"] + 1
    for key in ("vertices", "mesh", "cutlist", "groups", "count"):
        assert after[key] == saved[key], key


def test_reopen_without_changes_does_not_rerun_the_solver(doc, tmp_path, build):
    example2_chain(doc, steps=10)
    before = fingerprints(doc, str(tmp_path))
    path = str(tmp_path / "example2.FCStd")
    doc.saveAs(path)
    child = str(tmp_path / "child")
    os.makedirs(child)
    after = reopen_in_a_child(path, child, build, force_rerun=False)
    assert after["runs_after"] == after["runs_before"]
    assert after["vertices"] == before["vertices"] and after["cutlist"] == before["cutlist"]


# --------------------------------------------------------------------------- no pickles


def python_objects(document_xml):
    """(property name, attributes dict) of every saved PropertyPythonObject."""
    found = []
    for match in re.finditer(r'<Property name="([^"]+)" type="App::PropertyPythonObject"[^>]*>'
                             r'\s*<Python ([^>]*)/>', document_xml):
        attributes = dict(re.findall(r'(\w+)="([^"]*)"', match.group(2)))
        found.append((match.group(1), attributes))
    return found


def test_a_saved_document_holds_no_pickled_python(doc, tmp_path):
    example2_chain(doc, steps=5)
    path = str(tmp_path / "saved.FCStd")
    doc.saveAs(path)
    with zipfile.ZipFile(path) as archive:
        xml = archive.read("Document.xml").decode("utf-8")
    count = xml.count('type="App::PropertyPythonObject"')
    objects = python_objects(xml)
    assert count == len(objects) == 5, (count, len(objects))
    for name, attributes in objects:
        assert name == "Proxy", name
        assert attributes["module"].startswith("TrussWorkbench.objects."), attributes
        assert "pickle" not in " ".join(attributes).lower()
        value = attributes["value"]
        text = base64.b64decode(value).decode("utf-8") if attributes.get("encoded") == "yes" \
            else value
        assert json.loads(text) is None, f"{attributes['class']} saved state {text!r}"
    # nothing that looks like a pickle anywhere in the XML (protocol 0 or 2+ markers)
    assert "cPickle" not in xml and "copy_reg" not in xml and "\\x80" not in xml


def test_the_checker_sees_a_pickled_proxy():
    pickled = ('<Property name="Proxy" type="App::PropertyPythonObject">\n'
               '  <Python value="gASVCAAAAAAAAAB9lC4=" encoded="yes" module="m" class="C"/>'
               '\n</Property>')
    (name, attributes), = python_objects(pickled)
    text = base64.b64decode(attributes["value"])
    assert name == "Proxy" and text.startswith(b"\x80\x04")   # a pickle, not JSON null


# --------------------------------------------------------------------------- migration


def strip_properties(document_xml, removed=REMOVED):
    """Document.xml with the named properties of the named objects removed (Count adjusted)."""
    for object_name, names in removed.items():
        pattern = re.compile(r'(<Object name="%s"(?: [^>]*)?>\s*<Properties Count=")(\d+)'
                             r'("[^>]*>)(.*?)(</Properties>)' % re.escape(object_name), re.S)
        match = [m for m in pattern.finditer(document_xml)]
        assert len(match) == 1, f"{object_name}: its ObjectData block was not found"
        m = match[0]
        body, kept = m.group(4), int(m.group(2))
        for name in names:
            block = re.compile(r'\s*<Property name="%s" .*?</Property>' % re.escape(name), re.S)
            body, hits = block.subn("", body, count=1)
            assert hits == 1, f"{object_name}.{name} not in the document"
            kept -= 1
        document_xml = (document_xml[:m.start()] + m.group(1) + str(kept) + m.group(3) + body
                        + m.group(5) + document_xml[m.end():])
    return document_xml


def build_legacy_document(path):
    """Save the Example 2 chain and remove REMOVED from its Document.xml (the "old" schema)."""
    doc = FreeCAD.newDocument("legacy")
    try:
        example2_chain(doc)
        with tempfile.TemporaryDirectory() as folder:
            fresh = os.path.join(folder, "fresh.FCStd")
            doc.saveAs(fresh)
            with zipfile.ZipFile(fresh) as source, \
                    zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as target:
                for item in source.infolist():
                    data = source.read(item.filename)
                    if item.filename == "Document.xml":
                        data = strip_properties(data.decode("utf-8")).encode("utf-8")
                    target.writestr(item, data)
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_the_legacy_document_really_lacks_the_newer_properties():
    with zipfile.ZipFile(LEGACY) as archive:
        xml = archive.read("Document.xml").decode("utf-8")
    for object_name, names in REMOVED.items():
        block = re.search(r'<Object name="%s"(?: [^>]*)?>\s*<Properties.*?</Properties>'
                          % object_name, xml, re.S).group(0)
        for name in names:
            assert f'<Property name="{name}" ' not in block, (object_name, name)
        declared = int(re.search(r'Count="(\d+)"', block).group(1))
        assert declared == block.count("<Property name=")


def test_a_legacy_document_opens_migrates_and_recomputes(tmp_path):
    doc = FreeCAD.openDocument(LEGACY)
    try:
        solver = doc.getObject("FormFinding")
        stored = geometry.as_array(solver.Vertices).copy()
        assert stored.shape == (163, 3)
        for (object_name, name), default in DEFAULTS.items():
            obj = doc.getObject(object_name)
            assert name in obj.PropertiesList, f"{object_name}.{name} was not migrated"
            value = getattr(obj, name)
            value = getattr(value, "Value", value)
            assert value == default, (object_name, name, value)
        for name in PHASES:         # added after the file: empty, read-only results
            assert len(getattr(solver, name)) == 0, name
            assert solver.getEditorMode(name) == ["ReadOnly"], name
        for obj in doc.Objects:
            if hasattr(obj, "Proxy") and hasattr(obj.Proxy, "Type"):
                assert obj.Proxy.Type.startswith("Truss"), obj.Proxy.Type
        for obj in doc.Objects:     # FreeCAD does not recompute on open: ask for everything
            obj.touch()
        doc.recompute()
        invalid = [(o.Name, o.Status) for o in doc.Objects
                   if hasattr(o, "Status") and not o.isValid()]
        assert invalid == []
        assert solver.Runs == 1     # no fingerprint in the old file: the solver ran once more
        migrated = geometry.as_array(solver.Vertices).copy()
        assert all(len(getattr(solver, name)) == 0 for name in PHASES)   # coupled: no phases
        truss = doc.getObject("Truss")
        assert truss.MemberCount == 438 and truss.Status.startswith("OK")
        migrated_cutlist = fingerprints(doc, str(tmp_path))["cutlist"]
    finally:
        FreeCAD.closeDocument(doc.Name)
    # the stored result came from the solver of its day: the same shape (1e-3 of the 1 m span:
    # the solver may have been improved since), not necessarily the same bits
    assert np.abs(migrated - stored).max() < 1.0, np.abs(migrated - stored).max()
    # the migrated chain is exactly the chain built today with the same inputs
    fresh = FreeCAD.newDocument("fresh")
    try:
        example2_chain(fresh)
        assert geometry.as_array(fresh.getObject("FormFinding").Vertices).tobytes() == \
            migrated.tobytes()
        assert fingerprints(fresh, str(tmp_path))["cutlist"] == migrated_cutlist
    finally:
        FreeCAD.closeDocument(fresh.Name)


def test_a_legacy_boundary_reads_its_side_kinds_without_a_recompute():
    """The file's SideKinds strings ("formula 2 reversed") become the typed side lists on
    restore, the strings go, and the Boundary's sides rebuild from the stored results as they
    are, bit for bit as a fresh chain's, with nothing to recompute."""
    doc = FreeCAD.openDocument(LEGACY)
    try:
        boundary = doc.getObject("Boundary")
        assert "SideKinds" not in boundary.PropertiesList
        assert side_kinds(boundary) == [SideKind(True, 0), SideKind(True, 3),
                                        SideKind(True, 2, reversed=True),
                                        SideKind(True, 1, reversed=True)]
        # FreeCAD 1.0 and 1.1 mark an object touched when its properties change while it is
        # restored (the CurveNetwork and the Truss of this file, which gain properties, are
        # too); 0.20 does not
        if tuple(int(v) for v in FreeCAD.Version()[:2]) < (1, 0):
            assert "Touched" not in boundary.State
        legacy = [side.points_at_fractions(np.linspace(0, 1, 17))[0]
                  for side in boundary_sides(boundary)]
    finally:
        FreeCAD.closeDocument(doc.Name)
    fresh = FreeCAD.newDocument("freshsides")
    try:
        example2_chain(fresh)
        boundary = fresh.getObject("Boundary")
        fresh_sides = boundary_sides(boundary)
        assert side_kinds(boundary)[2] == SideKind(True, 2, reversed=True)
        for old, new in zip(legacy, fresh_sides):
            assert old.tobytes() == new.points_at_fractions(np.linspace(0, 1, 17))[0].tobytes()
    finally:
        FreeCAD.closeDocument(fresh.Name)


BEFORE_FOLDERS = os.path.join(ROOT, "tests", "data", "before_folders.FCStd")


def test_a_document_saved_before_the_folders_opens_and_recomputes():
    """tests/data/before_folders.FCStd was saved by `run` of the release before the loose
    modules moved into folders (issue 21 item 5; a 4 m vault, 5 x 5 grid, uniform mode, with
    [economy] and [analysis]): it opens, every object recomputes valid, and the numbers are the
    ones that release reported (9 groups, 85 members, area 16.8965 m^2; max utilisation
    0.0366752 and load 17.9163 kN before the EN 1993-1-1 member design and the node spheres'
    weight: now 0.0285666, the plastic section of its class 1 D50x4 tubes, and 17.9163 kN plus
    1.5 x 36 spheres of 120 mm, 7850 x 9.81 x pi 0.12^3 / 6 = 69.68 N each, recomputed by an
    independent script)."""
    doc = FreeCAD.openDocument(BEFORE_FOLDERS)
    try:
        ours = [o for o in doc.Objects if hasattr(o, "Proxy") and hasattr(o.Proxy, "Type")]
        assert {o.Proxy.Type for o in ours} == {
            "TrussBoundary", "TrussPatch", "TrussCurveNetwork", "TrussFormFinding",
            "TrussEconomy", "TrussTruss", "TrussStructuralCheck"}
        assert doc.getObject("StructuralCheck").Pressure == 0.0      # added since: migrated
        for obj in doc.Objects:
            obj.touch()
        doc.recompute()
        assert [(o.Name, o.Status) for o in ours if not o.isValid()] == []
        check, economy = doc.getObject("StructuralCheck"), doc.getObject("Economy")
        assert check.MaxUtilisation == pytest.approx(0.02856659950180358, rel=1e-9)
        spheres = 1.5 * 36 * 7850 * 9.81 * math.pi * 0.12 ** 3 / 6 / 1e3
        assert check.LoadTotal == pytest.approx(17.916285613849926 + spheres, rel=1e-9)
        # the combinations' inputs added since (issue 23 item 4): the single combination
        assert check.CombinationRule == "load_factor" and check.DeflectionLimit == 250.0
        assert check.GoverningCombination.startswith("ULS: ")
        assert economy.GroupsAfter == 9
        assert doc.getObject("Truss").MemberCount == 85
        area = doc.getObject("FormFinding").Mesh.Area / 1e6
        assert area == pytest.approx(16.89652546701168, rel=1e-6)
    finally:
        FreeCAD.closeDocument(doc.Name)


if __name__ == "__main__":
    build_legacy_document(LEGACY)
    print(f"wrote {LEGACY} ({os.path.getsize(LEGACY)} bytes)")
