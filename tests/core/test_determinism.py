"""Two runs of the same spec give bit-identical reports, but for timings (issue 5, item 5).

Each spec is solved twice in separate processes with different hash seeds (so set and dict
orders, if anything depended on them, would differ), and the two reports are compared after
dropping every entry whose key mentions seconds.  JSON keeps every double exactly (repr), so
equal reports mean equal bits.  In one process, two solves give bit-identical vertex arrays.
"""

import json
import os
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"
EXAMPLES = os.path.join(ROOT, "examples")
# (example, steps, edits): short runs of the paper's examples and the static remeshing one
CASES = {
    "example2": ("example2.toml", 60, {}),
    "example1-origin": ("example1.toml", 40, {}),
    "bezier-remesh": ("bezier-remesh.toml", 30, {}),
    "example2-two-phase": ("example2.toml", 30,
                           {'method = "coupled"': 'method = "two-phase"\nrefine = 2'}),
}


def short_spec(folder, label):
    example, steps, edits = CASES[label]
    with open(os.path.join(EXAMPLES, example), encoding="utf-8") as stream:
        text = stream.read()
    text = re.sub(r"(?m)^steps = \d+", f"steps = {steps}", text)
    for old, new in edits.items():
        assert old in text, (example, old)
        text = text.replace(old, new)
    path = os.path.join(folder, f"{label}.toml")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text)
    return path


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if "second" not in k}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def solve_report(spec, report, hash_seed):
    environment = dict(os.environ, PYTHONHASHSEED=str(hash_seed))
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve", spec, "--quiet",
                           "--report", report], cwd=ROOT, env=environment,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with open(report, encoding="utf-8") as stream:
        return json.load(stream)


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    folder = str(tmp_path_factory.mktemp("determinism"))
    jobs = {}
    with ThreadPoolExecutor(max_workers=2) as pool:
        for label in CASES:
            spec = short_spec(folder, label)
            for run, seed in enumerate((1, 12345)):
                report = os.path.join(folder, f"{label}-{run}.json")
                jobs[label, run] = pool.submit(solve_report, spec, report, seed)
    return {key: job.result() for key, job in jobs.items()}


@pytest.mark.parametrize("label", sorted(CASES))
def test_two_runs_give_identical_reports(label, reports):
    first, second = reports[label, 0], reports[label, 1]
    assert first["solver"]["steps"] == CASES[label][1] or first.get("phases")
    assert first["members"]["count"] > 0
    assert without_timings(first) == without_timings(second)
    # the timings are really there (and really dropped above), not the whole report
    assert "seconds" in first["solver"]
    assert json.dumps(without_timings(first), sort_keys=True) == \
        json.dumps(without_timings(second), sort_keys=True)


def test_two_solves_in_one_process_give_identical_vertices(tmp_path):
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import load_spec
    spec = load_spec(short_spec(str(tmp_path), "example2"))
    first, second = solve_spec(spec), solve_spec(spec)
    assert first.V.dtype == np.float64 and first.V.shape == (163, 3)
    assert first.V.tobytes() == second.V.tobytes()
    assert without_timings(first.report) == without_timings(second.report)


def test_the_comparison_sees_a_one_ulp_change(reports):
    """A difference in the last bit of one length makes the reports differ."""
    changed = json.loads(json.dumps(reports["example2", 0]))
    group = changed["members"]["groups"][0]
    group["length"] = float(np.nextafter(group["length"], np.inf))
    assert without_timings(changed) != without_timings(reports["example2", 0])


def run_report(spec, out, hash_seed):
    environment = dict(os.environ, PYTHONHASHSEED=str(hash_seed))
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "run", spec, "--quiet", "--out", out],
                          cwd=ROOT, env=environment, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with open(os.path.join(out, "example2-report.json"), encoding="utf-8") as stream:
        report = json.load(stream)
    with open(os.path.join(out, "example2-cutlist.csv"), "rb") as stream:
        cutlist = stream.read()
    return report, cutlist


def test_two_runs_of_the_document_give_identical_reports_and_cut_lists(tmp_path):
    """``run`` (the FreeCAD document) twice: the same report but for timings, the same cut list
    byte for byte."""
    spec = short_spec(str(tmp_path), "example2")
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = [pool.submit(run_report, spec, str(tmp_path / f"out{k}"), seed)
                for k, seed in enumerate((3, 777))]
    (first, first_csv), (second, second_csv) = (job.result() for job in jobs)
    assert first["members"]["count"] == 438
    # the report lists where its files went: the two output folders differ by design
    assert set(first.pop("files")) == set(second.pop("files"))
    assert without_timings(first) == without_timings(second)
    assert first_csv == second_csv and len(first_csv) > 1000
