"""SIGTERM is handled like Ctrl-C, and ccx ends with the check that started it (issue 22,
item 11).

``solve`` gets SIGTERM or SIGINT while CalculiX runs: it exits 143 or 130 with the one line
``error: interrupted (SIGTERM|Ctrl-C); stopped``, no process of ccx's group is left and its deck
folder is gone from TMPDIR (a fresh folder per test).  The commands are started in a session
of their own and signalled once the ``ccx`` child is seen in /proc, which the test then stops
(SIGSTOP): it cannot finish before the signal, and a stopped ccx must be ended all the same.
Before the fix the CLI died of SIGTERM (-15) leaving ccx running and its deck behind, and on
Ctrl-C it removed the deck under a ccx that ran on.  In-process: an exception or a cancel
while ccx runs ends its group too; SIGTERM in the flow solve keeps the previous --out set.
The FreeCAD half (``run``) is tests/freecad/test_signals_run.py.
"""

import hashlib
import os
import signal
import subprocess
import time

import numpy as np
import pytest

from child_processes import (PYTHON, ccx_spec, finish, group_members, kill_leftovers,
                             long_spec, processes, start, wait_for_child, wait_for_line)
from TrussWorkbench.analysis import calculix
from TrussWorkbench.analysis.check import AnalysisSettings, structural_check
from TrussWorkbench.analysis.sections import Section
from TrussWorkbench.core.errors import Interrupted, SolveCancelled
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import load_spec

needs_ccx = pytest.mark.skipif(calculix.ccx_path() is None,
                               reason="CalculiX (ccx) is not installed: apt-get install "
                                      "calculix-ccx")
SIGNALS = [(signal.SIGTERM, 143, "SIGTERM"), (signal.SIGINT, 130, "Ctrl-C")]


def fresh(folder):
    folder.mkdir()
    return folder


def assert_ended(ccx, pgid):
    """ccx and the rest of its group are gone, and the group was ccx's own."""
    assert ccx not in processes(), "ccx is left running"
    assert group_members(pgid) == [], processes()
    assert pgid == ccx, "ccx did not run in a process group of its own"
    with pytest.raises(ProcessLookupError):         # not even a zombie: the CLI reaped ccx
        os.killpg(pgid, 0)


def wait_until_gone(pgid, deadline=10.0):
    """The group's live members once there are none or after ``deadline`` s: a process that
    is not ours to reap ends when the kernel has delivered its SIGKILL (polled, not slept on)."""
    ends = time.monotonic() + deadline
    while group_members(pgid) and time.monotonic() < ends:
        time.sleep(0.01)
    return group_members(pgid)


@needs_ccx
@pytest.mark.parametrize("signum, code, name", SIGNALS, ids=["SIGTERM", "SIGINT"])
def test_a_signal_during_ccx_ends_its_group_and_removes_the_deck(tmp_path, signum, code, name):
    tmpdir = fresh(tmp_path / "tmp")
    report = tmp_path / "report.json"
    process = start([PYTHON, "-m", "TrussWorkbench", "solve", ccx_spec(str(tmp_path)),
                     "--report", str(report), "--quiet"], tmpdir)
    ccx = None
    try:
        ccx = wait_for_child(process, "ccx")
        pgid = os.getpgid(ccx)
        os.kill(ccx, signal.SIGSTOP)              # it cannot finish before the signal now
        (deck,) = os.listdir(tmpdir)
        assert deck.startswith("truss-ccx-")
        process.send_signal(signum)
        returncode, out, err = finish(process)
        assert returncode == code, err
        assert err.splitlines() == [f"error: interrupted ({name}); stopped"]
        assert out == "" and not report.exists()
        assert_ended(ccx, pgid)
        assert os.listdir(tmpdir) == []
    finally:
        kill_leftovers(process, *([ccx] if ccx else []))


@needs_ccx
def test_ccx_ends_when_the_cli_is_killed(tmp_path):
    """SIGKILL: no cleanup runs; ccx, asked by PR_SET_PDEATHSIG, ends with its parent (its
    deck folder stays: nothing is left to remove it)."""
    tmpdir = fresh(tmp_path / "tmp")
    process = start([PYTHON, "-m", "TrussWorkbench", "solve", ccx_spec(str(tmp_path)),
                     "--quiet"], tmpdir)
    ccx = None
    try:
        ccx = wait_for_child(process, "ccx")
        pgid = os.getpgid(ccx)
        os.kill(ccx, signal.SIGSTOP)
        process.kill()
        assert finish(process)[0] == -signal.SIGKILL
        assert pgid == ccx and wait_until_gone(pgid) == []
    finally:
        kill_leftovers(process, *([ccx] if ccx else []))


@pytest.fixture(scope="module")
def ccx_model(tmp_path_factory):
    """The 22 x 12 demo's truss in mm (its ccx takes seconds)."""
    solution = solve_spec(load_spec(ccx_spec(str(tmp_path_factory.mktemp("ccx")))))
    return np.asarray(solution.V) * 1000.0, solution.edges, solution.F


class Stop(Exception):
    """What the progress callback raises in the middle of a ccx run."""


@needs_ccx
@pytest.mark.parametrize("how", ["exception", "cancel"])
def test_an_exception_or_cancel_during_ccx_ends_its_group(ccx_model, tmp_path, monkeypatch,
                                                          how):
    monkeypatch.setattr(calculix.tempfile, "tempdir", str(fresh(tmp_path / "tmp")))
    seen = []

    def running():
        """ccx is running (seen, then stopped so that it cannot finish first)."""
        if not seen:
            found = [(pid, group) for pid, (ppid, group, _, comm) in processes().items()
                     if ppid == os.getpid() and comm == "ccx"]
            if found:
                os.kill(found[0][0], signal.SIGSTOP)
                seen.append(found[0])
        return bool(seen)

    def progress(fraction, message):
        if how == "exception" and fraction > 0.1 and running():
            raise Stop
    cancel = (lambda: running()) if how == "cancel" else None
    settings = AnalysisSettings(area_load=1.0, solver="calculix")
    try:
        with pytest.raises(Stop if how == "exception" else SolveCancelled):
            structural_check(*ccx_model, Section(60.0, 4.0), settings, name="demo",
                             progress=progress, cancel=cancel)
        ((ccx, pgid),) = seen
        assert_ended(ccx, pgid)
        assert os.listdir(tmp_path / "tmp") == []
    finally:
        for pid, _ in seen:
            if pid in processes():
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)


def test_stop_group_ends_a_group_that_ignores_sigterm():
    """A leader and its child that ignore SIGTERM: SIGKILL after the grace, both gone."""
    process = calculix.start_child(["/bin/sh", "-c", "trap '' TERM; sleep 60 & echo $!; wait"],
                                   stdout=subprocess.PIPE, text=True)
    try:
        child = int(process.stdout.readline())
        assert os.getpgid(child) == process.pid == os.getsid(process.pid)
        calculix.stop_group(process, grace=0.3)
        assert process.returncode == -signal.SIGKILL       # the leader, reaped: SIGTERM failed
        assert wait_until_gone(process.pid) == []           # its child, SIGKILLed with it
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        process.stdout.close()


def test_held_signals_run_the_handler_after_the_block():
    """A signal inside held_signals is the CLI's Interrupted once the block has ended."""
    def handler(signum, _frame):
        raise Interrupted(signum)
    previous = signal.signal(signal.SIGTERM, handler)
    done = []
    try:
        with pytest.raises(Interrupted) as caught:
            with calculix.held_signals():
                signal.raise_signal(signal.SIGTERM)    # its handler runs before this returns
                done.append("the block ran to its end")
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert done and caught.value.signum == signal.SIGTERM
    assert isinstance(caught.value, KeyboardInterrupt)


def folder_bytes(folder):
    return {name: hashlib.sha256((folder / name).read_bytes()).hexdigest()
            for name in sorted(os.listdir(folder))}


def test_sigterm_in_the_flow_solve_keeps_the_previous_out_set(tmp_path):
    """SIGTERM in the core's solve (no ccx): exit 143, the one error line last, and --out
    holds the earlier set byte for byte."""
    out, tmpdir = tmp_path / "out", fresh(tmp_path / "tmp")
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve",
                           long_spec(str(tmp_path), steps=5, name="short.toml"), "--out",
                           str(out), "--quiet"], capture_output=True, text=True, timeout=300,
                          cwd=os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
    assert done.returncode == 0, done.stderr
    before = folder_bytes(out)
    assert "example2-report.json" in before and "example2-cutlist.csv" in before
    process = start([PYTHON, "-m", "TrussWorkbench", "solve", long_spec(str(tmp_path)),
                     "--out", str(out)], tmpdir)
    try:
        lines = wait_for_line(process, "flow step")
        process.send_signal(signal.SIGTERM)
        returncode, _, err = finish(process)
    finally:
        kill_leftovers(process)
    err = "".join(lines) + err
    assert returncode == 143, err
    errors = [line for line in err.splitlines() if line.startswith("error:")]
    assert errors == [err.splitlines()[-1]] == ["error: interrupted (SIGTERM); stopped"], err
    assert "Traceback" not in err
    assert folder_bytes(out) == before
    assert os.listdir(tmpdir) == []
