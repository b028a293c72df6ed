"""openmesh is optional (issue 9 item 4): with it blocked (tests/no_openmesh/sitecustomize.py,
TRUSS_BLOCK_OPENMESH=1, inherited by child processes) `solve` reads and remeshes a mesh file,
and the half-edge facts come from numpy.  `make test-no-openmesh` runs tests/core and
tests/freecad this way; these tests prove the block itself in every lane."""

import json
import os
import subprocess

from test_cli_solve import PYTHON, ROOT, write_bump_obj

BLOCKED = dict(os.environ, TRUSS_BLOCK_OPENMESH="1", PYTHONPATH=os.pathsep.join(
    [ROOT, os.path.join(ROOT, "tests", "no_openmesh")]))


def test_the_block_reaches_child_processes():
    code = ("import subprocess, sys\n"
            "try:\n    import openmesh\n    print('imported')\n"
            "except ImportError as error:\n    print('blocked:', error)\n"
            "sys.stdout.flush()\n"
            "subprocess.run([sys.executable, '-c', 'import openmesh'], check=False)\n")
    done = subprocess.run([PYTHON, "-c", code], env=BLOCKED, capture_output=True, text=True,
                          timeout=60)
    assert done.stdout.startswith("blocked: No module named 'openmesh' (blocked: "
                                  "TRUSS_BLOCK_OPENMESH=1)"), done.stdout
    assert "ModuleNotFoundError: No module named 'openmesh' (blocked" in done.stderr


def test_solve_remeshes_a_mesh_file_without_openmesh(tmp_path):
    write_bump_obj(tmp_path / "bump.obj")
    spec = tmp_path / "bump.toml"
    spec.write_text('name = "bump"\nunits = "m"\n[surface]\nfile = "bump.obj"\n[mesh]\n'
                    'divisions = [6, 6]\n[flow]\nmodel = "static"\ntime_step = 3.125e-3\n'
                    'steps = 50\n[redistribution]\nmode = "uniform"\nomega = 800\n')
    code = ("import sys; from TrussWorkbench import cli; "
            f"rc = cli.main(['solve', {str(spec)!r}, '--quiet', '--report', "
            f"{str(tmp_path / 'r.json')!r}]); print(rc, 'openmesh' in sys.modules)")
    done = subprocess.run([PYTHON, "-c", code], env=BLOCKED, cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.stdout.strip().splitlines()[-1] == "0 False", done.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    rows = {row["name"]: row for row in report["families"]}
    # the unit square's four straight sides: 24 boundary members of 1/6 (as with openmesh)
    assert rows["boundary"]["members"] == 24
    assert abs(rows["boundary"]["min"] - 1 / 6) < 1e-12 and abs(rows["boundary"]["max"] - 1 / 6) \
        < 1e-12
