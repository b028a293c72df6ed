"""IfcOpenShell is optional (issue 25): with it hidden (tests/no_openmesh/sitecustomize.py,
TRUSS_BLOCK_IFCOPENSHELL=1, inherited by child processes) `solve --out` writes every other
file and says in one warning why there is no IFC; an explicit request (write_ifc, and
tw.export_ifc in tests/freecad/test_ifc_missing.py) is refused with one line naming how to
install it."""

import json
import os
import subprocess

from test_cli_solve import PYTHON, ROOT, small_spec

BLOCKED = dict(os.environ, TRUSS_BLOCK_IFCOPENSHELL="1", PYTHONPATH=os.pathsep.join(
    [ROOT, os.path.join(ROOT, "tests", "no_openmesh")]))


def test_the_block_hides_ifcopenshell():
    code = ("import importlib.util\nprint(importlib.util.find_spec('ifcopenshell'))\n"
            "from TrussWorkbench.fabrication import ifc_export\n"
            "print(ifc_export.ifcopenshell_or_none())\n")
    done = subprocess.run([PYTHON, "-c", code], env=BLOCKED, cwd=ROOT, capture_output=True,
                          text=True, timeout=60)
    assert done.stdout.split() == ["None", "None"], done.stdout + done.stderr


def test_solve_out_writes_no_ifc_and_says_why(tmp_path):
    out = tmp_path / "out"
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve", small_spec(tmp_path, steps=3),
                           "--out", str(out)], env=BLOCKED, cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["small-cutlist.csv", "small-nodes.csv", "small.png", "small-convergence.png",
         "small-report.json"])
    report = json.loads((out / "small-report.json").read_text())
    assert "ifc" not in report["files"]
    (warning,) = [w for w in report["warnings"] if "IFC" in w]
    assert warning == ("no IFC file: IfcOpenShell is not installed (run make setup, or pip "
                       "install ifcopenshell==0.8.4.post1 into FreeCAD's Python)")


def test_an_explicit_ifc_request_is_refused_in_one_line(tmp_path):
    code = ("from TrussWorkbench.core.errors import TrussError\n"
            "from TrussWorkbench.fabrication.ifc_export import write_ifc\n"
            "try:\n    write_ifc(None, 'x.ifc')\n"
            "except TrussError as error:\n    print('refused:', error)\n")
    done = subprocess.run([PYTHON, "-c", code], env=BLOCKED, cwd=tmp_path, capture_output=True,
                          text=True, timeout=60)
    assert done.stdout.splitlines() == [
        "refused: IFC file x.ifc: IFC export needs IfcOpenShell, which is not installed; run "
        "make setup, or pip install ifcopenshell==0.8.4.post1 into FreeCAD's Python"], done.stderr
    assert not (tmp_path / "x.ifc").exists()
