"""Output sets where features meet (issue 22, items 9, 10 and 12): a set never removes or
replaces a file of another set in the same folder, names as long as every real one are
probed before the solve, and a commit killed at any step leaves exactly the old set or the new
one once the next run (or output_set.recover) has looked at the folder."""

import errno
import json
import os
import signal
import subprocess
import sys

import pytest

from TrussWorkbench import cli
from TrussWorkbench import output as output_set
from TrussWorkbench.core.errors import TrussError
from TrussWorkbench.headless import run as headless

from test_cli_solve import PYTHON, ROOT, run_cli, small_spec

SOLVE_LABELS = output_set.output_labels(freecad=False)


def visible(out):
    """{name: bytes} of the files a user sees in ``out`` (not the hidden staging or lock)."""
    return {p.name: p.read_bytes() for p in out.iterdir() if not p.name.startswith(".")}


def everything(out):
    return sorted(p.name for p in out.iterdir())


@pytest.fixture
def solves(monkeypatch):
    """cli.main in this process, counting the solves that started (the checks must come
    before any)."""
    started = []
    real = headless.form_finding

    def counted(*args, **kwargs):
        started.append(1)
        return real(*args, **kwargs)
    monkeypatch.setattr(headless, "form_finding", counted)
    return started


def run_main(capsys, *args):
    code = cli.main(list(args))
    return code, capsys.readouterr().err.splitlines()


# --------------------------------------------------------------- 9: one set, its own files


def test_a_set_never_deletes_a_file_of_a_set_whose_name_it_prefixes(tmp_path, solves, capsys):
    """`x-analysis` then `x` into one --out: `x`'s commit removed x-analysis.png (its own
    analysis picture's name, "stale") although x-analysis-report.json lists it.  Now `x` is
    refused before the solve, naming both sets, and x-analysis's set stays whole."""
    out = tmp_path / "out"
    first = run_cli("solve", small_spec(tmp_path, steps=2, name="x-analysis"), "--quiet",
                    "--out", str(out))
    assert first.returncode == 0, first.stderr
    before = visible(out)
    listed = json.loads((out / "x-analysis-report.json").read_text())["files"]
    assert listed["picture"] == str(out / "x-analysis.png")
    code, err = run_main(capsys, "solve", small_spec(tmp_path, steps=2, name="x"), "--quiet",
                         "--out", str(out))
    assert (code, err, solves) == (2, [
        f"error: --out {out}: set 'x' would write x-analysis.png, a file of set 'x-analysis' "
        "there (the two names share a prefix); give one of the specs another name, or choose "
        "another --out"], [])
    assert visible(out) == before and everything(out) == sorted(before)
    assert all(os.path.isfile(path) for path in listed.values())
    code, _ = run_main(capsys, "solve", small_spec(tmp_path, steps=2, name="x"), "--quiet",
                       "--out", str(tmp_path / "other"))
    assert code == 0 and visible(out) == before


def _commit(out, name, labels, text="new"):
    """One set committed through OutputSet, its report listing its files as solve's does."""
    with output_set.OutputSet(out, name, labels=SOLVE_LABELS) as outputs:
        for label in labels:
            open(outputs.path(label), "w").write(f"{text} {name} {label}")
        files = dict(outputs.staged(), report=outputs.final("report"))
        open(outputs.path("report"), "w").write(json.dumps({"name": name, "files": files}))
        return outputs.commit()


def test_a_set_never_overwrites_a_file_of_a_set_its_name_extends(tmp_path):
    """The reverse order: `x` with an analysis wrote x-analysis.png; `x-analysis` then
    replaced it by its own picture.  Now refused at once (no staging folder, no lock left)."""
    out = tmp_path / "out"
    _commit(out, "x", ("cutlist", "analysis", "analysis_picture"))
    before = visible(out)
    with pytest.raises(TrussError) as caught:
        with output_set.OutputSet(out, "x-analysis", labels=SOLVE_LABELS):
            pytest.fail("the set was staged")
    assert str(caught.value) == (
        f"--out {out}: set 'x-analysis' would write x-analysis.png, a file of set 'x' there "
        "(the two names share a prefix); give one of the specs another name, or choose "
        "another --out")
    assert visible(out) == before and everything(out) == sorted(before)


def test_sets_whose_names_only_look_alike_share_a_folder(tmp_path):
    """Names that share a prefix but no file (`x-analysis.png` is set x's only while x's
    report lists it): `x` without an analysis, then `x-analysis`, both stay whole; a file of
    set x's own names that its report does not list is still x's to remove (a stale one)."""
    out = tmp_path / "out"
    _commit(out, "x", ("cutlist", "picture"))
    _commit(out, "x-analysis", ("cutlist", "picture"))
    assert sorted(visible(out)) == ["x-analysis-cutlist.csv", "x-analysis-report.json",
                                    "x-analysis.png", "x-cutlist.csv", "x-report.json", "x.png"]
    _commit(out, "y", ("cutlist", "convergence"))
    _commit(out, "y", ("cutlist",))                     # y's own stale convergence picture goes
    assert "y-convergence.png" not in visible(out) and "y-cutlist.csv" in visible(out)


# --------------------------------------------------------------- 10: names probed in full


def test_a_long_legal_report_name_is_written(tmp_path):
    """A 250-character report name (legal: at most 255) failed after the whole solve
    ("cannot write in ..."): its temporary name was 10 characters longer.  Now written."""
    report = tmp_path / ("r" * 245 + ".json")
    done = run_cli("solve", small_spec(tmp_path, steps=2), "--quiet", "--report", str(report))
    assert done.returncode == 0, done.stderr
    assert json.loads(report.read_text())["name"] == "small"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["small.toml", report.name])


def test_an_over_long_report_name_fails_before_the_solve(tmp_path, solves, capsys):
    report = tmp_path / ("r" * 251 + ".json")            # 256 characters
    code, err = run_main(capsys, "solve", small_spec(tmp_path, steps=2), "--quiet",
                         "--report", str(report))
    assert (code, err, solves) == (2, [
        f"error: --report {report}: the name is too long for the file system (File name too "
        "long); give --report a shorter file name or folder"], [])


@pytest.fixture
def names_of_at_most_100(monkeypatch):
    """A file system that creates names of at most 100 characters (os.open, which the probe
    and the writes use; its lstat answers for longer names, as some FUSE ones do)."""
    real = os.open

    def limited(path, *args, **kwargs):
        if len(os.path.basename(os.fspath(path))) > 100 and len(args) and args[0] & os.O_CREAT:
            raise OSError(errno.ENAMETOOLONG, "File name too long", path)
        return real(path, *args, **kwargs)
    monkeypatch.setattr(os, "open", limited)


@pytest.mark.parametrize("length", [95, 100])
def test_a_name_the_file_system_takes_is_written(tmp_path, solves, capsys, names_of_at_most_100,
                                                 length):
    """95 or 100 characters where 100 is the limit: the old temporary name (10 longer) failed
    after the solve; the probe and the write now use one name as long as the real one."""
    report = tmp_path / ("r" * (length - 5) + ".json")
    code, err = run_main(capsys, "solve", small_spec(tmp_path, steps=2), "--quiet",
                         "--report", str(report))
    assert (code, err, len(solves)) == (0, [], 1)
    assert json.loads(report.read_text())["name"] == "small"


def test_a_name_the_file_system_refuses_fails_before_the_solve(tmp_path, solves, capsys,
                                                               names_of_at_most_100):
    """101 characters where 100 is the limit: the old probe's short name passed and the solve
    ran before the write failed; now the probe has the real name's length."""
    report = tmp_path / ("r" * 96 + ".json")
    code, err = run_main(capsys, "solve", small_spec(tmp_path, steps=2), "--quiet",
                         "--report", str(report))
    assert (code, solves) == (2, [])
    assert err == [f"error: --report {report}: the name is too long for the file system (File "
                   "name too long); give --report a shorter file name or folder"]


def _folder_of_length(tmp_path, length):
    """A folder whose absolute path is ``length`` characters long."""
    path = str(tmp_path)
    while len(path) < length:
        path = os.path.join(path, "d" * min(200, length - len(path) - 1))
    assert len(path) == length
    os.makedirs(path)
    return path


def test_staged_paths_too_long_fail_before_the_solve(tmp_path, solves, capsys):
    """--out whose files fit the path limit (4095 characters) but whose staged files, one
    folder deeper, do not: the solve ran, then every write failed.  Now refused first."""
    limit = os.pathconf(str(tmp_path), "PC_PATH_MAX") - 1
    staging = len(output_set.STAGING_PREFIX) + 8 + 1
    out = _folder_of_length(tmp_path, limit - staging - len("/small-cutlist.csv") + 2)
    assert len(os.path.join(out, "small-convergence.png")) <= limit
    code, err = run_main(capsys, "solve", small_spec(tmp_path, steps=2), "--quiet", "--out", out)
    assert (code, solves) == (2, [])
    assert err == [f"error: --out {out}: small-cutlist.csv: the name is too long for the file "
                   "system (File name too long); choose a shorter --out folder or give the "
                   "spec a shorter name"]
    assert os.listdir(out) == []


def test_the_documents_temporary_name_is_probed(tmp_path):
    """FreeCAD saves a document as <file>.<uuid> (37 characters longer) and renames it: a
    staging folder where the document's own name fits but that one does not is refused when
    the set is opened, not when the document is saved after the recompute."""
    limit = os.pathconf(str(tmp_path), "PC_PATH_MAX") - 1
    staging = len(output_set.STAGING_PREFIX) + 8 + 1
    out = _folder_of_length(tmp_path, limit - staging - 1 - len("x.FCStd") - 20)
    with output_set.OutputSet(out, "x", labels=SOLVE_LABELS):      # no document: fits
        pass
    with pytest.raises(TrussError, match=r": x\.FCStd \(saved as x\.FCStd\.<uuid> first\): "
                                         r"the name is too long for the file system \(File "
                                         r"name too long\); choose a shorter --out folder"):
        with output_set.OutputSet(out, "x"):
            pytest.fail("the set was staged")
    assert os.listdir(out) == []


# --------------------------------------------------------------- 12: a kill inside the commit

OLD = ("cutlist", "nodes", "picture", "report")
NEW = ("cutlist", "nodes", "convergence", "report")
# the journal, then: remove the old report, remove x.png (stale), move 3 files, the report
STEPS = 1 + 6

COMMIT = """\
import sys
from TrussWorkbench import output as output_set
out, text, labels = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
with output_set.OutputSet(out, "x", labels=output_set.output_labels(freecad=False)) as outputs:
    for label in labels:
        open(outputs.path(label), "w").write(text + " " + label)
    outputs.commit()
"""


def commit_in_a_process(out, text, labels, kill_after=None):
    env = dict(os.environ)
    env.pop(output_set.KILL_IN_COMMIT, None)
    if kill_after is not None:
        env[output_set.KILL_IN_COMMIT] = str(kill_after)
    return subprocess.run([sys.executable, "-c", COMMIT, str(out), text, ",".join(labels)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)


def set_of(text, labels):
    names = output_set.set_names("x")
    return {names[label]: f"{text} {label}".encode() for label in labels}


def whole_set_on_view(out):
    """What a reader who does not recover sees: never a report over a mix (the old report
    goes first, the new one last)."""
    files = visible(out)
    report = files.get("x-report.json")
    if report is not None:
        assert files in (set_of("old", OLD), set_of("new", NEW)), sorted(files)


@pytest.mark.parametrize("after", ["recover", "next run"])
@pytest.mark.parametrize("kill_after", range(STEPS + 1))
def test_a_commit_killed_after_any_step_leaves_one_whole_set(tmp_path, kill_after, after):
    """SIGKILL after K steps of the commit (TRUSS_TEST_KILL_IN_COMMIT=K, the process kills
    itself): K = 0 before the journal is in place leaves the old set, every later K the new one,
    once output.recover or the next run on the folder has rolled the journal forward; no
    staging folder, journal or lock remains.  The old commit (remove the report, then move the
    files one by one) left new and old files side by side with no report."""
    out = tmp_path / "out"
    assert commit_in_a_process(out, "old", OLD).returncode == 0
    assert visible(out) == set_of("old", OLD) and everything(out) == sorted(set_of("old", OLD))
    done = commit_in_a_process(out, "new", NEW, kill_after)
    assert done.returncode == -signal.SIGKILL, (done.returncode, done.stderr)
    whole_set_on_view(out)
    expected = set_of("old", OLD) if kill_after == 0 else set_of("new", NEW)
    if after == "recover":
        assert output_set.recover(out) == 1
        assert output_set.recover(out) == 0                  # nothing left to do
    else:
        with output_set.OutputSet(out, "x", labels=SOLVE_LABELS) as outputs:
            assert visible(out) == expected                  # recovered under the lock
            open(outputs.path("cutlist"), "w").write("third cutlist")
            open(outputs.path("report"), "w").write("third report")
            outputs.commit()
        expected = set_of("third", ("cutlist", "report"))
    assert visible(out) == expected
    assert everything(out) == sorted(expected)               # nothing hidden left behind


def test_a_commit_with_no_kill_takes_exactly_the_steps_counted(tmp_path):
    """K = STEPS + 1 is past the last step: the process ends normally (the count above is the
    commit's, not a guess), with the new set whole."""
    out = tmp_path / "out"
    assert commit_in_a_process(out, "old", OLD).returncode == 0
    done = commit_in_a_process(out, "new", NEW, STEPS + 1)
    assert done.returncode == 0, done.stderr
    assert visible(out) == set_of("new", NEW) and everything(out) == sorted(set_of("new", NEW))


SOLVE_STEPS = 1 + 1 + 5 + 1      # the journal, remove the old report, 5 files (.ifc), the report


@pytest.mark.parametrize("kill_after", range(SOLVE_STEPS + 2))
def test_solve_killed_inside_its_commit_leaves_one_whole_set(tmp_path, kill_after):
    """The same through `solve --out`: after the kill and recovery the folder holds the set of
    one run only (its report's steps and files, every file it lists and nothing else)."""
    out = tmp_path / "out"
    first = run_cli("solve", small_spec(tmp_path, steps=2), "--quiet", "--out", str(out))
    assert first.returncode == 0, first.stderr
    old = visible(out)
    env = dict(os.environ, **{output_set.KILL_IN_COMMIT: str(kill_after)})
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve",
                           small_spec(tmp_path, steps=3), "--quiet", "--out", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    killed = kill_after <= SOLVE_STEPS
    assert done.returncode == (-signal.SIGKILL if killed else 0), done.stderr
    whole = os.path.exists(out / "small-report.json")
    assert not whole or visible(out) == old or kill_after >= SOLVE_STEPS
    assert output_set.recover(out) == (1 if killed else 0)
    report = json.loads((out / "small-report.json").read_text())
    assert report["solver"]["steps"] == (2 if kill_after == 0 else 3)
    assert everything(out) == sorted(os.path.basename(path) for path in report["files"].values())
    if kill_after == 0:
        assert visible(out) == old


@pytest.mark.parametrize("kill_after", [0, 3, SOLVE_STEPS])
def test_the_next_solve_finishes_a_killed_commit_first(tmp_path, kill_after):
    """No recover call: the next `solve` on the folder rolls the journal forward (or discards
    the staging) before its checks, then commits its own set; nothing else is left."""
    out = tmp_path / "out"
    assert run_cli("solve", small_spec(tmp_path, steps=2), "--quiet", "--out",
                   str(out)).returncode == 0
    env = dict(os.environ, **{output_set.KILL_IN_COMMIT: str(kill_after)})
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve",
                           small_spec(tmp_path, steps=3), "--quiet", "--out", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == -signal.SIGKILL
    again = run_cli("solve", small_spec(tmp_path, steps=4), "--quiet", "--out", str(out))
    assert again.returncode == 0, again.stderr
    report = json.loads((out / "small-report.json").read_text())
    assert report["solver"]["steps"] == 4
    assert everything(out) == sorted(os.path.basename(path) for path in report["files"].values())
