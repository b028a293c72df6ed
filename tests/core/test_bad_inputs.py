"""Every row of docs/troubleshooting.md, run through the command line.

A row names a spec in tests/data/bad_specs/, the exit code and pieces of the message a user sees
(``…`` separates them).  ``solve`` runs in a subprocess exactly as a user would run it (progress
on), so what is checked is what a user sees: exit code 2, exactly one ``error: ...`` line on
stderr, the last one, holding every piece, no traceback and no report; or, for the rows with
exit code 0, a report whose numbers are all finite and whose warnings hold the pieces.

Also here (issue 5, item 2): nothing in the package calls eval/exec or unpickles.
"""

import io
import json
import os
import re
import subprocess
import tokenize
from concurrent.futures import ThreadPoolExecutor

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TABLE = os.path.join(ROOT, "docs", "troubleshooting.md")
BAD_SPECS = os.path.join(ROOT, "tests", "data", "bad_specs")
PYTHON = "/usr/bin/python3"
TIMEOUT = 20.0          # seconds; a bad input must be refused long before this (a hang fails)
PROGRESS_LINE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*: +\d+ % ")


# --------------------------------------------------------------------------- the table


def code_spans(text):
    """Contents of the markdown code spans in ``text`` (single or double backticks)."""
    spans = []
    for match in re.finditer(r"(`+)(.+?)\1", text):
        content = match.group(2)
        if len(match.group(1)) > 1 and content.startswith(" ") and content.endswith(" "):
            content = content[1:-1]
        spans.append(content)
    return spans


SPEC_TABLE_HEADER = "| Bad input | Spec | Exit | What you see | Fix |"


def read_table(path=TABLE):
    """Rows of every table in the troubleshooting page.

    Returns:
        list of dict: section, input, spec (file name), exit (int), pieces (list of str), fix.
    """
    rows, section, header = [], "", ""
    with open(path, encoding="utf-8") as stream:
        for line in stream:
            if line.startswith("## "):
                section = line[3:].strip()
            if not line.startswith("|"):
                header = ""
                continue
            if not header:
                header = line.strip()
                continue
            # only the tables of spec inputs; the FreeCAD table has other columns
            if line.startswith("|---") or not header.startswith(SPEC_TABLE_HEADER):
                continue
            cells = [cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            if len(cells) != 5:
                raise AssertionError(f"troubleshooting.md: a row needs 5 cells: {line!r}")
            bad_input, spec, exit_code, seen, fix = cells
            pieces = [piece.strip() for span in code_spans(seen) for piece in span.split("…")]
            rows.append({"section": section, "input": bad_input, "spec": code_spans(spec)[0],
                         "exit": int(exit_code), "pieces": [p for p in pieces if p],
                         "fix": fix})
    return rows


ROWS = read_table()


def test_the_table_and_the_bad_specs_match():
    listed = [row["spec"] for row in ROWS]
    assert len(listed) == len(set(listed)), "a spec is listed twice in troubleshooting.md"
    on_disk = sorted(f for f in os.listdir(BAD_SPECS) if f.endswith(".toml"))
    assert sorted(listed) == on_disk
    for row in ROWS:
        assert row["pieces"], f"{row['spec']}: no message pieces in the table"
        assert row["fix"], f"{row['spec']}: no fix in the table"
        assert row["exit"] in (0, 2)


# The issue's list of bad inputs: each must have at least one row (matched in the first column).
ISSUE_CASES = {
    "open boundary": r"open boundary", "gap": r"\bgap\b",
    "fewer sides": r"fewer than (four|three)", "more sides": r"more than (four|eight)",
    "crossing sides": r"sides that cross",
    "zero divisions": r"zero divisions", "negative divisions": r"negative divisions",
    "zero omega": r"zero omega", "negative omega": r"negative omega",
    "zero length": r"zero target length", "negative length": r"negative target length",
    "NaN coordinate": r"nan coordinate", "infinite coordinate": r"infinite coordinate",
    "degenerate mesh": r"degenerate imported mesh", "non-manifold mesh": r"non-manifold",
    "node on three curves": r"node on three curves", "unreachable length": r"cannot be reached",
    "time step far too large": r"time step far too large", "not TOML": r"not toml",
    "wrong value types": r"wrong type", "unknown keys": r"unknown key",
    "unknown families": r"unknown family", "not arithmetic": r"python code|comparison",
}


@pytest.mark.parametrize("case", sorted(ISSUE_CASES))
def test_every_case_of_the_issue_has_a_row(case):
    pattern = re.compile(ISSUE_CASES[case], re.IGNORECASE)
    assert any(pattern.search(row["input"]) for row in ROWS), case


# --------------------------------------------------------------------------- the runs


def run_solve(spec_file, folder):
    """Run ``solve`` on a bad spec like a user (progress on); returns a result dict."""
    report = os.path.join(folder, os.path.splitext(spec_file)[0] + "-report.json")
    command = [PYTHON, "-m", "TrussWorkbench", "solve", os.path.join(BAD_SPECS, spec_file),
               "--report", report]
    try:
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True,
                              timeout=TIMEOUT)
    except subprocess.TimeoutExpired as expired:
        return {"timeout": True, "stderr": expired.stderr or "", "report": report}
    return {"timeout": False, "code": done.returncode, "stdout": done.stdout,
            "stderr": done.stderr, "report": report}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """All rows run at once, three at a time (each is mostly interpreter start-up)."""
    folder = str(tmp_path_factory.mktemp("bad_inputs"))
    with ThreadPoolExecutor(max_workers=3) as pool:
        futures = {row["spec"]: pool.submit(run_solve, row["spec"], folder) for row in ROWS}
    return {spec: future.result() for spec, future in futures.items()}


def _finite_json(path):
    def refuse(constant):
        raise AssertionError(f"{path}: non-finite number {constant} in the report")
    with open(path, encoding="utf-8") as stream:
        return json.load(stream, parse_constant=refuse)


def check_error_output(result, pieces):
    """The user-facing contract of a refused input; returns the error line."""
    assert not result["timeout"], f"no answer within {TIMEOUT} s (a hang)"
    stderr = result["stderr"]
    assert "Traceback" not in stderr, stderr
    assert result["code"] == 2, f"exit code {result['code']}: {stderr.strip()}"
    lines = [line for line in stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("error: ")]
    assert len(errors) == 1, stderr
    assert lines[-1] == errors[0], f"the error is not the last line: {stderr}"
    others = [line for line in lines[:-1] if not PROGRESS_LINE.match(line)]
    assert not others, f"stderr holds more than progress and the error: {others}"
    for piece in pieces:
        assert piece in errors[0], f"missing {piece!r} in: {errors[0]}"
    unquoted = re.sub(r"'[^']*'|\"[^\"]*\"", "", errors[0])    # the user's own text may be long
    assert not re.search(r"\d{25}", unquoted), f"an unreadable number in: {errors[0][:300]}"
    assert not os.path.exists(result["report"]), "a report was written for a refused input"
    return errors[0]


@pytest.mark.parametrize("row", ROWS, ids=[row["spec"][:-5] for row in ROWS])
def test_row(row, results):
    result = results[row["spec"]]
    if row["exit"] == 2:
        check_error_output(result, row["pieces"])
        return
    assert not result["timeout"], f"no answer within {TIMEOUT} s (a hang)"
    assert result["code"] == 0, result["stderr"]
    assert "error:" not in result["stderr"] and "Traceback" not in result["stderr"]
    report = _finite_json(result["report"])
    warnings = " ".join(report["warnings"])
    for piece in row["pieces"]:
        assert piece in warnings, f"missing {piece!r} in the warnings: {report['warnings']}"


def loads(spec_file):
    """True when the spec passes load_spec (its error, if any, comes from a later stage)."""
    from TrussWorkbench.core.errors import TrussError
    from TrussWorkbench.spec import load_spec
    try:
        load_spec(os.path.join(BAD_SPECS, spec_file))
    except TrussError:
        return False
    except Exception:   # a crash of the spec check itself: test_row reports it
        return False
    return True


LATER_ROWS = [row for row in ROWS if loads(row["spec"])]


RUN_DRIVER = """
import json, os, sys, tempfile
sys.path.insert(0, {root!r})
from TrussWorkbench import cli
results = {{}}
for spec, out in {jobs!r}:
    with tempfile.TemporaryFile(mode="w+") as capture:
        sys.stderr.flush()
        saved = os.dup(2)
        os.dup2(capture.fileno(), 2)          # C++ writes to fd 2 are caught too
        try:
            code = cli.main(["run", spec, "--out", out])
        except BaseException as error:        # cli.main must not raise
            code = "raised " + type(error).__name__ + ": " + str(error)
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
        capture.seek(0)
        results[spec] = {{"code": code, "stderr": capture.read()}}
print("RESULTS " + json.dumps(results))
sys.stdout.flush()
os._exit(0)
"""


@pytest.fixture(scope="module")
def run_results(tmp_path_factory):
    """``run`` (the FreeCAD document) on every later row, in one child process that calls the
    CLI's main once per spec (FreeCAD starts once; stderr is captured at the file descriptor)."""
    folder = str(tmp_path_factory.mktemp("bad_inputs_run"))
    jobs = [(os.path.join(BAD_SPECS, row["spec"]), os.path.join(folder, row["spec"][:-5]))
            for row in LATER_ROWS]
    done = subprocess.run([PYTHON, "-c", RUN_DRIVER.format(root=ROOT, jobs=jobs)], cwd=ROOT,
                          capture_output=True, text=True, timeout=40 * len(jobs))
    assert done.returncode == 0, f"the run driver crashed ({done.returncode}): {done.stderr}"
    line = next(l for l in done.stdout.splitlines() if l.startswith("RESULTS "))
    results = {}
    for spec, out in jobs:
        result = json.loads(line[8:])[spec]
        reports = [f for f in os.listdir(out) if f.endswith("-report.json")] \
            if os.path.isdir(out) else []
        results[os.path.basename(spec)] = dict(
            result, timeout=False, out=out,
            report=os.path.join(out, reports[0]) if reports else os.path.join(out, "none"))
    return results


def test_the_later_stages_have_rows():
    """Rows that get past the spec check reach the boundary, network, mesh and solver."""
    assert len(LATER_ROWS) >= 10, [row["spec"] for row in LATER_ROWS]


@pytest.mark.parametrize("row", LATER_ROWS, ids=[row["spec"][:-5] for row in LATER_ROWS])
def test_row_through_run(row, run_results):
    """The same contract from ``run`` (FreeCAD objects; lengths there are in mm, so only the
    contract is checked, not the pieces): exit 2, one error line, no traceback, no outputs."""
    result = run_results[row["spec"]]
    if row["exit"] == 2:
        line = check_error_output(result, [])
        assert "internal error" not in line, line
        written = os.listdir(result["out"]) if os.path.isdir(result["out"]) else []
        assert not [f for f in written if f.endswith((".FCStd", ".step", ".csv"))], written
    else:
        assert not result["timeout"] and result["code"] == 0, result["stderr"]
        assert "Traceback" not in result["stderr"]
        assert _finite_json(result["report"])["warnings"]


def test_no_formula_is_executed(tmp_path):
    """The spec that tries to run Python creates nothing (the formula is only parsed)."""
    marker = "/tmp/truss_pwned"
    if os.path.exists(marker):
        os.remove(marker)
    result = run_solve("expression_import.toml", str(tmp_path))
    assert result["code"] == 2
    assert not os.path.exists(marker)


def test_the_error_line_is_the_whole_stderr_with_quiet(tmp_path):
    """--quiet leaves exactly the one error line on stderr."""
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve",
                           os.path.join(BAD_SPECS, "gap.toml"), "--quiet"], cwd=ROOT,
                          capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("error: boundary: ")
    assert done.stdout == ""


def test_a_missing_spec_file_is_one_line(tmp_path):
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve",
                           str(tmp_path / "nothing.toml"), "--quiet"], cwd=ROOT,
                          capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == 2
    assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1
    assert "no such spec file" in done.stderr


# --------------------------------------------------------------------------- nothing executed

FORBIDDEN_NAMES = {"eval", "exec", "execfile", "__import__", "pickle", "cPickle", "marshal",
                   "shelve", "dill", "cloudpickle"}


def python_files():
    files = [os.path.join(ROOT, name) for name in ("Init.py", "InitGui.py")
             if os.path.isfile(os.path.join(ROOT, name))]
    for folder, _, names in os.walk(os.path.join(ROOT, "TrussWorkbench")):
        files += [os.path.join(folder, n) for n in names if n.endswith(".py")]
    return sorted(files)


def forbidden_uses(source):
    """(line, name) of forbidden names used as code (not in strings or comments, not as an
    attribute such as Qt's ``dialog.exec()``)."""
    hits, previous = [], None
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.NAME and token.string in FORBIDDEN_NAMES:
            if not (previous is not None and previous.type == tokenize.OP
                    and previous.string == "."):
                hits.append((token.start[0], token.string))
        if token.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.COMMENT,
                              tokenize.INDENT, tokenize.DEDENT):
            previous = token
    return hits


def test_the_checker_finds_what_it_looks_for():
    source = ("import pickle\nx = eval('1')\nexec(code)\nq.exec()\n# eval(x)\n"
              "s = 'exec(x)'\nf = __import__('os')\n")
    assert forbidden_uses(source) == [(1, "pickle"), (2, "eval"), (3, "exec"), (7, "__import__")]


def test_the_package_never_evaluates_or_unpickles():
    files = python_files()
    assert len(files) > 20, "the package was not found"
    found = []
    for path in files:
        with open(path, encoding="utf-8") as stream:
            for line, name in forbidden_uses(stream.read()):
                found.append(f"{os.path.relpath(path, ROOT)}:{line}: {name}")
    assert not found, "eval/exec/pickle in the package: " + "; ".join(found)


# --------------------------------------------------------------------------- valid inputs


def test_the_papers_start_is_accepted_on_the_diamond_lattice():
    """Example 2 with the paper's own initial condition (S = 0, ``initial = "origin"``) is a
    valid spec: its diagonal curves must not be refused for "parallel tangents" measured on the
    collapsed start, where every inner vertex sits at the origin."""
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import load_spec
    import dataclasses
    spec = load_spec(os.path.join(ROOT, "examples", "example2.toml"))
    spec = dataclasses.replace(spec, mesh=dataclasses.replace(spec.mesh, initial="origin"),
                               flow=dataclasses.replace(spec.flow, steps=15))
    solution = solve_spec(spec)
    assert solution.report["mesh"] == {"vertices": 163, "faces": 276, "edges": 438}


TWO_PHASE = """
name = "two-phase"
units = "m"
[boundary]
topology = "disk"
[[boundary.sides]]
points = [[0, 1, 0], [0, 0.5, -0.25], [0, 0, -0.5]]
[[boundary.sides]]
x = "t"
y = "1"
z = "0"
range = [0, 1]
[[boundary.sides]]
x = "1"
y = "1 - t"
z = "0.1*sin(pi*t)"
range = [0, 1]
[[boundary.sides]]
x = "1 - t"
y = "0"
z = "-0.5*t"
range = [0, 1]
[mesh]
divisions = [3, 5]
pattern = "diamond"
[flow]
method = "two-phase"
refine = 2
time_step = 0.02
steps = 11
[redistribution]
mode = "uniform"
omega = 50
families = ["diagonals", "antidiagonals"]
"""


def test_a_warning_names_a_key_that_helps():
    """When the two-phase method's fine flow does not settle, the warning's advice must be a
    key that changes it: the fine flow takes at most core.solvers.two_phase.FINE_STEPS steps
    whatever flow.steps is, so "raise flow.steps" cannot help."""
    import dataclasses
    import tomllib
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import parse_spec
    spec = parse_spec(tomllib.loads(TWO_PHASE))
    first = solve_spec(spec)
    unsettled = [w for w in first.report["warnings"] if "fine flow" in w]
    if not unsettled:
        return   # nothing to advise on
    more_steps = dataclasses.replace(spec, flow=dataclasses.replace(spec.flow, steps=50))
    second = solve_spec(more_steps)
    fine_steps = [s["steps"] for s in (first.report.get("phases") or [])[:1]] + \
        [s["steps"] for s in (second.report.get("phases") or [])[:1]]
    if "raise flow.steps" in unsettled[0]:
        assert len(set(fine_steps)) == 2, \
            f"raising flow.steps left the fine flow at {fine_steps} steps: {unsettled[0]}"
