"""Without IfcOpenShell (issue 25) `run` writes its set but no IFC and says why in one warning,
and tw.export_ifc is refused with one line naming how to install it, before it reads the
truss (tests/core/test_ifc_optional.py: `solve` and the block itself)."""

import json
import os
import subprocess
import sys

import pytest

from test_cli_run import PYTHON, ROOT, SADDLE

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.core.errors import TrussError  # noqa: E402

BLOCKED = dict(os.environ, TRUSS_BLOCK_IFCOPENSHELL="1", PYTHONPATH=os.pathsep.join(
    [ROOT, os.path.join(ROOT, "tests", "no_openmesh")]))
REFUSAL = ("export_ifc: IFC export needs IfcOpenShell, which is not installed; run make setup, "
           "or pip install ifcopenshell==0.8.4.post1 into FreeCAD's Python")


def test_run_writes_no_ifc_and_says_why(tmp_path):
    spec = tmp_path / "saddle.toml"
    spec.write_text(SADDLE.replace("steps = 40", "steps = 5"))
    out = tmp_path / "out"
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "run", str(spec), "--out", str(out)],
                          env=BLOCKED, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    names = sorted(p.name for p in out.iterdir())
    assert "saddle.step" in names and "saddle.FCStd" in names and "saddle.ifc" not in names
    report = json.loads((out / "saddle-report.json").read_text())
    assert "ifc" not in report["files"]
    (warning,) = [w for w in report["warnings"] if "IFC" in w]
    assert warning.startswith("no IFC file: IfcOpenShell is not installed (run make setup")
    assert f"warning: {warning}" in done.stderr.splitlines()


def test_export_ifc_is_refused_in_one_line(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "ifcopenshell", None)       # `import ifcopenshell` fails
    with pytest.raises(TrussError) as refused:
        tw.export_ifc(object(), tmp_path / "truss.ifc")         # never looked at
    assert str(refused.value) == REFUSAL
    assert not (tmp_path / "truss.ifc").exists()
