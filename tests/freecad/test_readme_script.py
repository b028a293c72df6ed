"""The README's FreeCADCmd script, run as written: it must build the truss, write its STEP and
cut list, and exit 1 with the failing object's line when an input is bad (freecadcmd itself
exits 0 when a script raises, which is why the script ends with os._exit)."""

import csv
import os
import re
import shutil
import subprocess

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from TrussWorkbench.fabrication.step_export import read_step_summary  # noqa: E402

README = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "README.md")


def readme_script():
    text = open(README, encoding="utf-8").read()
    found = re.search(r"In a FreeCADCmd script[^\n]*\n\n```python\n(.*?)```", text, re.S)
    assert found, "README.md has no FreeCADCmd script block"
    return found.group(1)


def run_script(folder, source):
    freecadcmd = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    assert freecadcmd, "freecadcmd is not installed (make setup)"
    script = folder / "roof.py"
    script.write_text(source)
    return subprocess.run([freecadcmd, str(script)], cwd=folder, capture_output=True,
                          text=True, timeout=600)


def test_the_readme_script_writes_the_step_and_the_cut_list(tmp_path):
    result = run_script(tmp_path, readme_script())
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert "OK: 438 members" in result.stdout and "163 nodes" in result.stdout
    with open(tmp_path / "roof-cutlist.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert sum(int(row["count"]) for row in rows) == 438
    # the STEP read back: one solid per member and per node, every one valid
    solids = read_step_summary(tmp_path / "roof.step")["solids"]
    assert len(solids) == 438 + 163 and all(s.isValid() for s in solids)
    # the target length: the diagonal members cut at 1000 mm within the 5 mm group tolerance
    lengths = [float(row["length"]) for row in rows]
    assert min(abs(length - 1000.0) for length in lengths) < 5.0


def test_the_readme_script_exits_1_naming_the_failed_object(tmp_path):
    source = readme_script().replace("diameter=80, wall=5", "diameter=80, wall=50")
    assert "wall=50" in source
    result = run_script(tmp_path, source)
    assert result.returncode == 1, result.stdout[-2000:] + result.stderr[-2000:]
    assert result.stderr.strip().splitlines()[-1].startswith(
        "Error: Truss: Wall must be less than half of Diameter (40), got 50; use profile rod")
    assert not (tmp_path / "roof.step").exists()
