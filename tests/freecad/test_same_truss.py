"""`solve --out` and `run` of the same spec give the same truss member by member: the same
names, node pairs and lengths in the cut list, node schedule and analysis CSV, the same member
in a setback error, and (issue: the economy step's search amplified the last digits of m
against mm) the same economy result."""

import csv
import json
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"
RELATIVE = 1e-9


def run_cli(*args):
    return subprocess.run([PYTHON, "-m", "TrussWorkbench", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=900)


def both(spec, folder):
    """(solve's folder, run's folder) after both commands wrote their outputs."""
    solved = run_cli("solve", spec, "--quiet", "--out", str(folder / "solve"),
                     "--report", str(folder / "solve" / "report.json"))
    assert solved.returncode == 0, solved.stderr
    ran = run_cli("run", spec, "--quiet", "--out", str(folder / "run"))
    assert ran.returncode == 0, ran.stderr
    return folder / "solve", folder / "run"


def rows(path):
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def assert_same_tables(a, b, name, files=("nodes", "cutlist")):
    for kind in files:
        x, y = rows(a / f"{name}-{kind}.csv"), rows(b / f"{name}-{kind}.csv")
        assert len(x) == len(y) > 0, kind
        for r, s in zip(x, y):
            assert r.keys() == s.keys()
            for key in r:
                try:
                    u, v = float(r[key]), float(s[key])
                except ValueError:           # names, member lists, node pairs: exactly
                    assert r[key] == s[key], (kind, key, r[key], s[key])
                else:                        # printed to 6 digits: the last may round apart
                    assert u == pytest.approx(v, rel=1e-5, abs=2e-6), (kind, key)


def assert_same_lengths(a, b):
    """The report's cut-list groups (full precision): the same lengths to 1e-9 relative."""
    x = json.loads(a.read_text())["members"]["groups"]
    y = json.loads(b.read_text())["members"]["groups"]
    assert [g["count"] for g in x] == [g["count"] for g in y]
    for g, h in zip(x, y):
        for key in ("length", "min", "max"):
            assert g[key] == pytest.approx(h[key], rel=RELATIVE), key


def test_demo_tables_and_analysis_agree(tmp_path):
    a, b = both(os.path.join(ROOT, "examples", "demo.toml"), tmp_path)
    assert_same_tables(a, b, "demo", ("nodes", "cutlist", "analysis"))
    assert_same_lengths(a / "report.json", b / "demo-report.json")


def test_example1_economy_is_one_answer(tmp_path):
    a, b = both(os.path.join(ROOT, "examples", "example1-economy.toml"), tmp_path)
    x = json.loads((a / "report.json").read_text())["economy"]
    y = json.loads((b / "example1-economy-report.json").read_text())["economy"]
    # before the canonical frame: solve 29 groups at 16.8 mm, run 30 groups at 0.40 mm
    assert x["groups_after"] == y["groups_after"] <= 30
    for key in ("max_member_deviation", "max_node_distance"):
        assert x[key] == pytest.approx(y[key], rel=RELATIVE), key
    assert x["max_member_deviation"] <= 0.0025 and x["max_node_distance"] <= 0.036
    assert_same_tables(a, b, "example1-economy")
    assert_same_lengths(a / "report.json", b / "example1-economy-report.json")


def test_a_setback_error_names_the_same_member(tmp_path):
    text = open(os.path.join(ROOT, "examples", "example1.toml")).read()
    assert "node_diameter = 0.016" in text
    spec = tmp_path / "big-nodes.toml"
    spec.write_text(text.replace("node_diameter = 0.016", "node_diameter = 1.1"))
    solved = run_cli("solve", str(spec), "--quiet", "--report", str(tmp_path / "r.json"),
                     "--out", str(tmp_path / "solve"))
    ran = run_cli("run", str(spec), "--quiet", "--out", str(tmp_path / "run"))
    assert solved.returncode == ran.returncode == 2, (solved.stderr, ran.stderr)
    # equal members of a regular grid: before, solve named M0000 (nodes 0-1), run M0009
    # (nodes 3-4), the smallest of equal lengths in m and in mm
    named = [e.split("truss member ")[1].split(" is ")[0] for e in (solved.stderr, ran.stderr)]
    assert named == ["M0000 (nodes 0-1)"] * 2, named
