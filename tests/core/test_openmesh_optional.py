"""openmesh is optional (issue 9 item 4): with it blocked (tests/no_openmesh/sitecustomize.py,
TRUSS_BLOCK_OPENMESH=1, inherited by child processes) `solve` reads and remeshes a mesh file,
and the half-edge facts come from numpy.  `make test-no-openmesh` runs tests/core and
tests/freecad this way; these tests prove the block itself in every lane."""

import json
import os
import subprocess

import pytest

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
    assert done.stdout.startswith("blocked: No module named 'openmesh'"), done.stdout
    assert "ModuleNotFoundError: No module named 'openmesh'" in done.stderr
    # as a missing package is to the import system (FreeCAD 1.1's Addon Manager asks so)
    code = ("import importlib.metadata, importlib.util\n"
            "print(importlib.util.find_spec('openmesh'))\n"
            "try:\n    print(importlib.metadata.version('openmesh'))\n"
            "except importlib.metadata.PackageNotFoundError:\n    print('no distribution')\n")
    done = subprocess.run([PYTHON, "-c", code], env=BLOCKED, capture_output=True, text=True,
                          timeout=60)
    assert done.stdout.split() == ["None", "no", "distribution"], done.stdout + done.stderr
    # and only the block did it (where tools/setup.sh could install openmesh)
    unblocked = dict(BLOCKED, TRUSS_BLOCK_OPENMESH="0")
    done = subprocess.run([PYTHON, "-c", code], env=unblocked, capture_output=True, text=True,
                          timeout=60)
    if done.stdout.split()[0] == "None":
        pytest.skip("openmesh is not installed here: nothing for the block to hide")
    assert done.stdout.startswith("ModuleSpec(name='openmesh'"), done.stdout + done.stderr
    assert done.stdout.splitlines()[-1] != "no distribution", done.stdout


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
