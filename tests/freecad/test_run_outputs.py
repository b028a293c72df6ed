"""`run` writes its set atomically (issue 10): a second run on the same --out is refused naming
the first, a full disk under FreeCAD's saveAs (which does not raise) is caught by checking the
saved zip and leaves nothing in --out, and no output goes through a link inside --out."""

import os
import shutil
import signal
import subprocess
import tempfile

import pytest

from test_cli_run import PYTHON, ROOT, SADDLE, run_cli

from TrussWorkbench.output import set_names


def saddle(tmp_path, steps=40):
    path = tmp_path / "saddle.toml"
    path.write_text(SADDLE.replace("steps = 40", f"steps = {steps}"))
    return str(path)


def test_a_second_run_on_the_same_out_is_refused_naming_the_first(tmp_path):
    out = tmp_path / "out"
    first = subprocess.Popen([PYTHON, "-m", "TrussWorkbench", "run", saddle(tmp_path, 200000),
                              "--out", str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        assert "saddle:" in first.stderr.readline()        # solving, the lock is held
        second = run_cli("run", saddle(tmp_path), "--out", str(out), "--quiet")
        assert second.returncode == 2, second.stderr
        (line,) = second.stderr.splitlines()
        assert line.startswith(f"error: --out {out} is in use by another run (pid {first.pid}: ")
        assert "run" in line and line.endswith("; wait for it to finish or choose another --out")
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=60)
    assert first.returncode == 130
    assert os.listdir(out) == []                 # the cancelled run left nothing behind


def test_no_output_goes_through_a_link_inside_out(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    outside = tmp_path / "outside.step"
    outside.write_text("keep me")
    (out / "saddle.step").symlink_to(outside)
    done = run_cli("run", saddle(tmp_path), "--out", str(out), "--quiet")
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        f"error: --out {out}: saddle.step is a symbolic link; outputs are never written through "
        "links: remove it or choose another path"]
    assert outside.read_text() == "keep me" and os.listdir(out) == ["saddle.step"]


def _small_tmpfs(size):
    """A tmpfs of ``size`` (a full disk on demand); None where mounting is not allowed."""
    if os.geteuid() != 0 or not shutil.which("mount"):
        return None
    folder = tempfile.mkdtemp(prefix="truss-full-disk-")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", folder],
                          capture_output=True)
    if done.returncode != 0:
        os.rmdir(folder)
        return None
    return folder


@pytest.mark.parametrize("size", ["60k", "400k"])
def test_a_full_disk_leaves_nothing_in_out(tmp_path, size):
    """60k: FreeCAD's saveAs truncates the FCStd and returns; 400k: the STEP file fails."""
    disk = _small_tmpfs(size)
    if disk is None:
        pytest.skip("needs root and mount to make a small tmpfs (a full disk)")
    try:
        out = os.path.join(disk, "out")
        done = run_cli("run", saddle(tmp_path), "--out", out, "--quiet")
        assert done.returncode == 2, done.stderr
        (line,) = done.stderr.splitlines()
        if size == "60k":
            assert line == ("error: the saved document saddle.FCStd is damaged: not a complete "
                            "zip file (File is not a zip file); is the disk full? free some space "
                            "and rerun")
        else:
            # OCC's own words differ between versions ("Cannot open file: : PATH" on 1.0)
            assert line.startswith(f"error: --out {out}: writing the outputs failed (Cannot "
                                   "open file"), line
            assert f"{out}/saddle.step)" in line and "nothing was changed in the folder" in line
        assert os.listdir(out) == []
    finally:
        subprocess.run(["umount", disk], check=True)
        os.rmdir(disk)


def test_a_truss_error_after_the_solve_names_the_object_once(tmp_path):
    """Nodes of 0.5 m on members of 0.18 m: the Truss fails in `run` ("Truss: Truss: ..."
    before), exit 2, one line, and --out is left empty."""
    path = tmp_path / "bignodes.toml"
    path.write_text(SADDLE.replace("node_diameter = 0.03", "node_diameter = 0.5"))
    out = tmp_path / "out"
    done = run_cli("run", str(path), "--out", str(out), "--quiet")
    assert done.returncode == 2, done.stderr
    (line,) = done.stderr.splitlines()
    assert line.startswith("error: Truss: truss member M") and "Truss: Truss:" not in line
    assert "less than its two setbacks into the nodes (249.95 each, 499.9 together)" in line
    assert line.endswith(
        "use a smaller node_diameter or longer members")
    assert os.listdir(out) == []


def test_a_garbage_step_surface_is_bad_input(tmp_path):
    (tmp_path / "bad.step").write_text("ISO-10303-21;\ngarbage\n")
    path = tmp_path / "badstep.toml"
    path.write_text('name = "badstep"\n[surface]\nfile = "bad.step"\n[mesh]\n'
                    'divisions = [4, 4]\n[flow]\nmodel = "static"\nsteps = 5\n'
                    '[redistribution]\nmode = "uniform"\nomega = 100\n')
    done = run_cli("run", str(path), "--out", str(tmp_path / "out"), "--quiet")
    assert done.returncode == 2, done.stderr
    (line,) = done.stderr.splitlines()
    assert line.startswith("error: surface.file 'bad.step': not a readable STEP file (")
    assert line.endswith("); export the face again as STEP (AP203/AP214)")


def _demo_into(tmp_path, reader, name):
    out, err = tmp_path / name, tmp_path / f"{name}.err"
    script = (f"{PYTHON} -m TrussWorkbench demo --quiet --out {out} 2>{err} | {reader}; "
              "echo \"exit ${PIPESTATUS[0]}\"")
    done = subprocess.run(["bash", "-c", script], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    return out, done.stdout.splitlines(), err.read_text()


# the demo (with [analysis], through FreeCAD) writes every output there is
DEMO_SET = list(set_names("demo").values())


def test_demo_into_a_closed_pipe_ends_quietly(tmp_path):
    """`demo | head -1` said `error: Broken pipe; choose a writable path` and exit 2 after
    writing everything.  `| true` has gone before demo prints (a broken pipe every time):
    demo stops quietly with 141 (128 + SIGPIPE, as for any tool SIGPIPE stops) and its --out
    holds the whole set (committed before the summary is printed).  With `| head -1` the
    rest of the summary may still fit into the pipe before head leaves (then exit 0): either
    way the first line is shown and stderr stays empty."""
    out, lines, err = _demo_into(tmp_path, "true", "closed")
    assert (lines, err) == (["exit 141"], "")
    assert sorted(os.listdir(out)) == sorted(DEMO_SET)
    out, lines, err = _demo_into(tmp_path, "head -1", "head")
    assert lines[0] == f"demo: demo (units m, target 1.0 m), outputs in {out}"
    assert lines[1] in ("exit 0", "exit 141") and err == ""
    assert sorted(os.listdir(out)) == sorted(DEMO_SET)
