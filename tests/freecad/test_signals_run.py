"""`run` (the FreeCAD document) stops on SIGTERM as on Ctrl-C (issue 22, item 11): inside
doc.recompute the signal asks the solver, or the StructuralCheck's ccx, to stop; exit 143 (130
for SIGINT), the one error line last, ccx's process group gone, its deck folder gone from
TMPDIR, and --out as the output set leaves it: nothing new in a fresh folder, the previous set
byte for byte.  The helpers and the core half are in tests/core (child_processes.py,
test_signals.py)."""

import hashlib
import os
import signal
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "core"))
from child_processes import (PYTHON, ROOT, ccx_spec, finish, group_members,  # noqa: E402
                             kill_leftovers, long_spec, processes, start, wait_for_child,
                             wait_for_line)
from TrussWorkbench.analysis import calculix  # noqa: E402


def last_error(err, name):
    assert "Traceback" not in err, err
    errors = [line for line in err.splitlines() if line.startswith("error:")]
    assert errors == [err.strip().splitlines()[-1]] == \
        [f"error: interrupted ({name}); stopped"], err


@pytest.mark.skipif(calculix.ccx_path() is None, reason="CalculiX (ccx) is not installed")
@pytest.mark.parametrize("signum, code, name", [(signal.SIGTERM, 143, "SIGTERM"),
                                                (signal.SIGINT, 130, "Ctrl-C")],
                         ids=["SIGTERM", "SIGINT"])
def test_a_signal_during_the_checks_ccx_stops_run_cleanly(tmp_path, signum, code, name):
    out, tmpdir = tmp_path / "out", tmp_path / "tmp"
    tmpdir.mkdir()
    process = start([PYTHON, "-m", "TrussWorkbench", "run", ccx_spec(str(tmp_path)), "--out",
                     str(out), "--quiet"], tmpdir)
    ccx = None
    try:
        ccx = wait_for_child(process, "ccx")
        pgid = os.getpgid(ccx)
        os.kill(ccx, signal.SIGSTOP)              # it cannot finish before the signal now
        assert [n for n in os.listdir(tmpdir) if n.startswith("truss-ccx-")]
        process.send_signal(signum)
        returncode, _, err = finish(process)
        assert returncode == code, err
        last_error(err, name)
        assert ccx not in processes() and group_members(pgid) == [] and pgid == ccx
        assert os.listdir(tmpdir) == []
        assert not out.exists() or os.listdir(out) == []
    finally:
        kill_leftovers(process, *([ccx] if ccx else []))


def folder_bytes(folder):
    return {name: hashlib.sha256((folder / name).read_bytes()).hexdigest()
            for name in sorted(os.listdir(folder))}


def test_sigterm_in_the_flow_keeps_the_previous_run(tmp_path):
    out, tmpdir = tmp_path / "out", tmp_path / "tmp"
    tmpdir.mkdir()
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "run",
                           long_spec(str(tmp_path), steps=5, name="short.toml"), "--out",
                           str(out), "--quiet"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    before = folder_bytes(out)
    assert "example2.FCStd" in before and "example2-cutlist.csv" in before
    process = start([PYTHON, "-m", "TrussWorkbench", "run", long_spec(str(tmp_path)), "--out",
                     str(out)], tmpdir)
    try:
        lines = wait_for_line(process, "flow step")
        process.send_signal(signal.SIGTERM)
        returncode, _, err = finish(process)
    finally:
        kill_leftovers(process)
    err = "".join(lines) + err
    assert returncode == 143, err
    last_error(err, "SIGTERM")
    assert folder_bytes(out) == before
    assert os.listdir(tmpdir) == []
