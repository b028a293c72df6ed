"""Outputs of `solve` are never destructive and never mixed (issue 10): a device node, FIFO or
symbolic link as a target is refused, an input is never overwritten, nothing leaves --out, a
second run on the same --out is refused naming the first, a killed run leaves the old set whole,
and every output path is checked before the solve."""

import fcntl
import json
import os
import signal
import subprocess
import time

import pytest

from TrussWorkbench import output as output_set
from TrussWorkbench.core.errors import TrussError

from test_cli_solve import run_cli, small_spec, write_bump_obj


def one_error_line(done):
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), done.stderr
    return lines[0]


def test_report_onto_a_fifo_or_device_is_refused_and_left_as_it_is(tmp_path):
    spec = small_spec(tmp_path, steps=2)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    line = one_error_line(run_cli("solve", spec, "--quiet", "--report", str(fifo)))
    assert f"--report {fifo} exists and is not a regular file" in line
    assert os.path.exists(fifo) and not os.path.isfile(fifo)
    if os.geteuid() == 0:                        # a copy of /dev/null: a character device
        device = tmp_path / "null"
        os.mknod(device, 0o666 | 0o020000, os.makedev(1, 3))
        line = one_error_line(run_cli("solve", spec, "--quiet", "--report", str(device)))
        assert "is not a regular file" in line
        assert os.stat(device).st_rdev == os.makedev(1, 3)


def test_report_through_a_symbolic_link_is_refused(tmp_path):
    spec = small_spec(tmp_path, steps=2)
    target = tmp_path / "elsewhere.json"
    target.write_text("keep me")
    link = tmp_path / "r.json"
    link.symlink_to(target)
    line = one_error_line(run_cli("solve", spec, "--quiet", "--report", str(link)))
    assert f"--report {link} is a symbolic link" in line
    assert link.is_symlink() and target.read_text() == "keep me"


def test_report_equal_to_an_input_is_refused(tmp_path):
    spec = small_spec(tmp_path, steps=2)
    before = open(spec).read()
    line = one_error_line(run_cli("solve", spec, "--quiet", "--report", spec))
    assert f"is the input file {spec}" in line
    assert open(spec).read() == before
    write_bump_obj(tmp_path / "bump.obj", n=6)
    mesh_spec = tmp_path / "bump.toml"
    mesh_spec.write_text('name = "bump"\n[surface]\nfile = "bump.obj"\n[mesh]\n'
                         'divisions = [4, 4]\n[flow]\nmodel = "static"\nsteps = 2\n'
                         '[redistribution]\nmode = "uniform"\nomega = 100\n')
    mesh = (tmp_path / "bump.obj").read_text()
    line = one_error_line(run_cli("solve", str(mesh_spec), "--quiet", "--report",
                                  str(tmp_path / "." / "bump.obj")))
    assert "is the input file" in line and (tmp_path / "bump.obj").read_text() == mesh


def test_no_output_leaves_out_through_a_link_inside_it(tmp_path):
    spec = small_spec(tmp_path, steps=2)
    out = tmp_path / "out"
    out.mkdir()
    outside = tmp_path / "outside.csv"
    outside.write_text("keep me")
    (out / "small-cutlist.csv").symlink_to(outside)
    (out / "small.png").symlink_to(tmp_path / "no-such.png")       # a dangling link too
    line = one_error_line(run_cli("solve", spec, "--quiet", "--out", str(out)))
    assert f"--out {out}: small-cutlist.csv is a symbolic link" in line
    assert outside.read_text() == "keep me" and not (tmp_path / "no-such.png").exists()
    assert sorted(p.name for p in out.iterdir()) == ["small-cutlist.csv", "small.png"]


def _read_only_folder(tmp_path):
    """A folder nobody may write in: chmod for a user, a read-only tmpfs for root (whom
    permissions do not stop); None where neither is possible."""
    folder = tmp_path / "read-only"
    folder.mkdir()
    if os.geteuid() != 0:
        folder.chmod(0o555)
        return folder
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(folder)],
                          capture_output=True)
    return folder if done.returncode == 0 else None


@pytest.mark.parametrize("where", ["proc", "folder-named-like-an-output", "report-in-proc",
                                   "read-only"])
def test_output_paths_are_checked_before_any_work(tmp_path, where):
    spec = small_spec(tmp_path, steps=100000)          # minutes of work if it started
    if where == "read-only":
        folder = _read_only_folder(tmp_path)
        if folder is None:
            pytest.skip("root without mount: no folder root cannot write in")
        try:
            line = one_error_line(run_cli("solve", spec, "--out", str(folder / "out")))
            assert line.startswith(f"error: --out {folder / 'out'}: cannot create the folder ")
            line = one_error_line(run_cli("solve", spec, "--report", str(folder / "r.json")))
            assert line.startswith(f"error: --report {folder / 'r.json'}: cannot write in ")
        finally:
            if os.geteuid() == 0:
                subprocess.run(["umount", str(folder)], check=True)
        return
    if where == "proc":
        args, words = ["--out", "/proc/trussworkbench-out"], "--out /proc/trussworkbench-out: " \
            "cannot create the folder"
    elif where == "report-in-proc":
        args, words = ["--report", "/proc/self/trussworkbench.json"], \
            "--report /proc/self/trussworkbench.json: cannot write in /proc/self"
    else:
        (tmp_path / "out" / "small-nodes.csv").mkdir(parents=True)
        args, words = ["--out", str(tmp_path / "out")], \
            f"--out {tmp_path / 'out'}: small-nodes.csv is a folder, not a file"
    started = time.perf_counter()
    line = one_error_line(run_cli("solve", spec, *args))
    assert words in line and "choose" in line
    assert time.perf_counter() - started < 60     # (a guard against the minutes-long solve)


def test_a_second_run_on_the_same_out_is_refused_naming_the_first(tmp_path):
    spec = small_spec(tmp_path, steps=2)
    out = tmp_path / "out"
    out.mkdir()
    with open(out / output_set.LOCK_NAME, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        lock.write("pid 4242: python3 -m TrussWorkbench run other.toml\n")
        lock.flush()
        line = one_error_line(run_cli("solve", spec, "--quiet", "--out", str(out)))
    assert line == (f"error: --out {out} is in use by another run (pid 4242: python3 -m "
                    "TrussWorkbench run other.toml); wait for it to finish or choose another --out")
    assert sorted(p.name for p in out.iterdir()) == [output_set.LOCK_NAME]
    done = run_cli("solve", spec, "--quiet", "--out", str(out))   # the lock was released
    assert done.returncode == 0, done.stderr
    assert not (out / output_set.LOCK_NAME).exists()
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


def test_a_run_killed_during_a_rerun_leaves_the_old_set_whole(tmp_path):
    out = tmp_path / "out"
    first = run_cli("solve", small_spec(tmp_path, steps=2), "--quiet", "--out", str(out))
    assert first.returncode == 0, first.stderr
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert "small-report.json" in before and len(before) == 6       # with small.ifc
    process = subprocess.Popen(["/usr/bin/python3", "-m", "TrussWorkbench", "solve",
                                small_spec(tmp_path, steps=100000), "--out", str(out)],
                               cwd=os.path.dirname(os.path.dirname(os.path.dirname(__file__))),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert "small:" in process.stderr.readline()        # solving: the lock is held
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=30)
    assert {p.name: p.read_bytes() for p in out.iterdir()
            if not p.name.startswith(".")} == before
    again = run_cli("solve", small_spec(tmp_path, steps=3), "--quiet", "--out", str(out))
    assert again.returncode == 0, again.stderr        # the dead run's lock and staging are gone
    assert sorted(p.name for p in out.iterdir()) == sorted(before)
    assert json.loads((out / "small-report.json").read_text())["solver"]["steps"] == 3


def test_a_commit_cut_short_never_leaves_a_report_over_a_mixed_set(tmp_path, monkeypatch):
    out = tmp_path / "out"
    names = output_set.set_names("x")
    with output_set.OutputSet(out, "x") as outputs:
        for label in ("cutlist", "nodes", "report"):
            open(outputs.path(label), "w").write(f"old {label}")
        outputs.commit()
    real_replace, calls = os.replace, []

    def dying_replace(source, target):       # the process "dies" after moving one file
        calls.append(target)
        if len(calls) > 1:
            raise KeyboardInterrupt
        real_replace(source, target)
    with pytest.raises(KeyboardInterrupt):
        with output_set.OutputSet(out, "x") as outputs:
            for label in ("cutlist", "nodes", "report"):
                open(outputs.path(label), "w").write(f"new {label}")
            monkeypatch.setattr(os, "replace", dying_replace)
            outputs.commit()
    monkeypatch.setattr(os, "replace", real_replace)
    assert not (out / names["report"]).exists()          # no report claims the mixed files
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == \
        sorted([names["cutlist"], names["nodes"]])
    assert output_set.recover(out) == 1      # the commit's journal: the new set goes in, whole
    assert {p.name: p.read_text() for p in out.iterdir()} == {
        names[label]: f"new {label}" for label in ("cutlist", "nodes", "report")}


def test_the_outputs_table_names_every_file_once():
    """output.OUTPUTS is the one list: the names of a set, the FreeCAD-free labels of
    `solve`, every file name distinct (a clash would let one output replace another)."""
    assert output_set.set_names("x") == {
        "document": "x.FCStd", "step": "x.step", "ifc": "x.ifc", "cutlist": "x-cutlist.csv",
        "nodes": "x-nodes.csv", "picture": "x.png", "convergence": "x-convergence.png",
        "analysis": "x-analysis.csv", "reactions": "x-reactions.csv",
        "analysis_picture": "x-analysis.png", "report": "x-report.json"}
    assert output_set.output_labels(freecad=False) == (
        "ifc", "cutlist", "nodes", "picture", "convergence", "analysis", "reactions",
        "analysis_picture", "report")
    assert len(set(output_set.set_names("x").values())) == len(output_set.OUTPUTS)


def test_commit_refuses_a_staged_file_it_does_not_know(tmp_path):
    """A writer's file that no OUTPUTS row names is refused, not dropped without a word, as
    the internal error it is (RuntimeError: exit 1, not the input's exit 2); the folder keeps
    the earlier set whole."""
    out = tmp_path / "out"
    with output_set.OutputSet(out, "x") as outputs:
        open(outputs.path("report"), "w").write("old")
        outputs.commit()
    with pytest.raises(RuntimeError, match=r"^--out .*: x-wind\.csv was written but is no file "
                                         r"of this set \(output_set\.OUTPUTS\); nothing was "
                                         r"changed in the folder$"):
        with output_set.OutputSet(out, "x") as outputs:
            open(outputs.path("report"), "w").write("new")
            open(os.path.join(outputs.staging, "x-wind.csv"), "w").write("wind")
            outputs.commit()
    assert sorted(p.name for p in out.iterdir()) == ["x-report.json"]
    assert (out / "x-report.json").read_text() == "old"


def test_a_damaged_fcstd_is_detected(tmp_path):
    import zipfile
    good = tmp_path / "good.FCStd"
    with zipfile.ZipFile(good, "w") as archive:
        archive.writestr("Document.xml", "<Document/>" * 1000)
        archive.writestr("GuiDocument.xml", "<Gui/>")
    output_set.verify_fcstd(str(good))
    cut = tmp_path / "cut.FCStd"
    cut.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(TrussError, match="cut.FCStd is damaged: not a complete zip file"):
        output_set.verify_fcstd(str(cut))
    with pytest.raises(TrussError, match="is the disk full"):
        output_set.verify_fcstd(str(tmp_path / "none.FCStd"))


def test_runtime_warnings_never_reach_stderr(tmp_path):
    """One line on stderr: a numpy RuntimeWarning raised during a solve is not printed."""
    code = ("import numpy as np\n"
            "from TrussWorkbench import cli\n"
            "from TrussWorkbench.core import pipeline\n"
            "solve = pipeline.solve_spec\n"
            "def noisy(*args, **kwargs):\n"
            "    np.log(np.zeros(1))   # divide by zero encountered in log\n"
            "    return solve(*args, **kwargs)\n"
            "pipeline.solve_spec = noisy\n"
            f"raise SystemExit(cli.main(['solve', {small_spec(tmp_path, steps=2)!r}, '--quiet', "
            f"'--report', {str(tmp_path / 'r.json')!r}]))\n")
    done = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                          cwd=os.path.dirname(os.path.dirname(os.path.dirname(__file__))),
                          timeout=120)
    assert done.returncode == 0 and done.stderr == "", done.stderr


def test_solve_replaces_its_own_files_and_leaves_a_runs_document_alone(tmp_path):
    """`solve --out` writes no FreeCAD files: an earlier `run`'s FCStd and STEP stay, a stale
    convergence picture of the same set (no history this time) goes."""
    out = tmp_path / "out"
    out.mkdir()
    for filename in ("x.FCStd", "x.step", "x-convergence.png", "x-report.json"):
        (out / filename).write_text("old")
    with output_set.OutputSet(out, "x", labels=output_set.output_labels(freecad=False)) \
            as outputs:
        for label in ("cutlist", "nodes", "report"):
            open(outputs.path(label), "w").write("new")
        files = outputs.commit()
    assert sorted(files) == ["cutlist", "nodes", "report"]
    assert sorted(p.name for p in out.iterdir()) == ["x-cutlist.csv", "x-nodes.csv",
                                                     "x-report.json", "x.FCStd", "x.step"]
    assert (out / "x.FCStd").read_text() == "old" and (out / "x-report.json").read_text() == "new"


def _solve_with_a_closed_pipe(tmp_path, stream, *args):
    """`solve` whose stdout or stderr is a pipe that nobody reads any more (``| head -1``)."""
    read_end, write_end = os.pipe()
    os.close(read_end)                   # the reader has gone before the first write
    other = subprocess.PIPE
    process = subprocess.run(["/usr/bin/python3", "-m", "TrussWorkbench", "solve",
                              small_spec(tmp_path, steps=2), *args],
                             cwd=os.path.dirname(os.path.dirname(os.path.dirname(__file__))),
                             stdout=write_end if stream == "stdout" else other,
                             stderr=write_end if stream == "stderr" else other, timeout=120)
    os.close(write_end)
    return process


def test_a_closed_stdout_ends_quietly_like_sigpipe(tmp_path):
    """`demo | head -1` said `error: Broken pipe; choose a writable path` and exit 2 after
    every file was written.  Now exit 141 (128 + SIGPIPE, what the shell reports for a tool
    that SIGPIPE stopped) and nothing on stderr; the set is committed whole."""
    out = tmp_path / "out"
    done = _solve_with_a_closed_pipe(tmp_path, "stdout", "--quiet", "--out", str(out))
    assert (done.returncode, done.stderr) == (141, b"")
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["small.ifc", "small-cutlist.csv", "small-nodes.csv", "small.png",
         "small-convergence.png", "small-report.json"])
    done = _solve_with_a_closed_pipe(tmp_path, "stdout", "--quiet")      # the JSON report
    assert (done.returncode, done.stderr) == (141, b"")


def test_a_closed_stderr_stops_the_run_and_leaves_out_as_it_was(tmp_path):
    """Progress lines into a closed pipe (`solve ... 2>&1 | head -1`): the run stops at the
    first one, quietly, and --out keeps no staging folder, lock or part of a set."""
    out = tmp_path / "out"
    done = _solve_with_a_closed_pipe(tmp_path, "stderr", "--out", str(out))
    assert (done.returncode, done.stdout) == (141, b"")
    assert list(out.iterdir()) == []


def test_a_broken_pipe_elsewhere_is_still_an_error(tmp_path, monkeypatch, capsys):
    """Only a closed stdout or stderr is quiet: a BrokenPipeError from anything else (here a
    solve that raises one, with both streams open) is the one error line and exit 2."""
    from TrussWorkbench import cli
    from TrussWorkbench.core import pipeline

    def broken(*args, **kwargs):
        raise BrokenPipeError(32, "Broken pipe")
    monkeypatch.setattr(pipeline, "solve_spec", broken)
    assert cli.main(["solve", small_spec(tmp_path, steps=2), "--quiet"]) == 2
    assert capsys.readouterr().err == "error: Broken pipe; choose a writable path\n"


@pytest.mark.parametrize("error", [
    lambda path: OSError(28, "No space left on device", path),    # open() on a full disk
    lambda path: OSError("Cannot open file: "),                   # OCC on FreeCAD 1.1
])
def test_a_failed_write_names_the_file_in_out(tmp_path, error):
    """The one line names the file, never the staging folder; where the error carries no
    file name (OCC's "Cannot open file: " on 1.1), the writer adds it (naming_the_file)."""
    out = tmp_path / "out"
    with pytest.raises(TrussError) as caught:
        with output_set.OutputSet(out, "x") as outputs:
            path = outputs.path("cutlist")
            raised = error(path)
            if raised.filename is None:
                raised = output_set.naming_the_file(raised, path)
            raise raised
    message = str(caught.value)
    assert f"{out}/x-cutlist.csv" in message, message
    assert ".truss-staging" not in message and "nothing was changed in the folder" in message
    assert os.listdir(out) == []
