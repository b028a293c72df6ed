"""examples/example2_freecad.py under FreeCADCmd: builds Example 2 from sketches and B-spline
edges, writes the document, STEP and cut list, and exits non-zero on failure."""

import csv
import os
import shutil
import subprocess

import FreeCAD

from TrussWorkbench.document.geometry import as_array

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "examples", "example2_freecad.py")


def run_example(out, steps):
    freecadcmd = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    assert freecadcmd, "freecadcmd is not installed (make setup)"
    env = dict(os.environ, TRUSS_OUT=str(out), TRUSS_STEPS=str(steps))
    return subprocess.run([freecadcmd, SCRIPT], capture_output=True, text=True, timeout=300,
                          env=env)


def test_example2_script_writes_document_step_and_cutlist(tmp_path):
    result = run_example(tmp_path, steps=40)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert "members 438" in result.stdout
    # the solver's progress reaches the command line once per tenth, ending at 100 %
    assert "FormFinding: 50 %: flow step 20/40" in result.stdout
    assert "FormFinding: 100 %: flow step 40/40" in result.stdout
    for name in ("example2.FCStd", "example2.step", "example2-cutlist.csv"):
        assert (tmp_path / name).stat().st_size > 0, name
    with open(tmp_path / "example2-cutlist.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert sum(int(r["count"]) for r in rows) == 438
    # tw.export_ifc in a freecadcmd script (every lane has IfcOpenShell after make setup)
    import ifcopenshell
    model = ifcopenshell.open(str(tmp_path / "example2.ifc"))
    assert len(model.by_type("IfcMember")) == 438
    assert len(model.by_type("IfcMemberType")) == len(rows)
    assert f"example2.ifc: 438 members, {len(rows)} member types" in result.stdout
    doc = FreeCAD.openDocument(str(tmp_path / "example2.FCStd"))
    try:
        surface = doc.getObject("FormFinding")
        truss = doc.getObject("Truss")
        assert surface.StepsTaken == 40 and surface.Runs == 1
        assert as_array(surface.Vertices).shape == (163, 3)
        assert truss.MemberCount == 438 and truss.NodeCount == 163
        # the sketches of gamma_2 and gamma_4 lie in the planes y = 0 and y = 10 000 mm
        for name, y in (("Gamma2", 0.0), ("Gamma4", 10000.0)):
            box = doc.getObject(name).Shape.BoundBox
            assert abs(box.YMin - y) < 1e-9 and abs(box.YMax - y) < 1e-9
            assert abs(box.XMax - box.XMin - 10000.0) < 1e-6
        corners = as_array(doc.getObject("Boundary").CornerPoints)
        assert sorted(map(tuple, corners.round(6).tolist())) == \
            [(0, 0, 0), (0, 10000, 0), (10000, 0, 0), (10000, 10000, 0)]
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_example2_script_exits_non_zero_on_failure(tmp_path):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the output folder should go")
    result = run_example(blocker, steps=2)
    assert result.returncode == 1
    assert "example2_freecad: failed:" in result.stderr
