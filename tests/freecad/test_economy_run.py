"""`run` with [economy]: the Economy object sits between the FormFinding and the Truss, and the
cut list, node schedule, STEP and report use its moved nodes; `solve` gives the same result."""

import csv
import json
import os
import subprocess

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from TrussWorkbench.core.errors import TrussError  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"

SADDLE = """\
name = "saddle"
units = "m"
[boundary]
[[boundary.sides]]
x = "t"
y = "0"
z = "0.2*sin(pi*t)"
range = [0, 1]
[[boundary.sides]]
points = [[1, 0, 0], [1, 0.5, -0.2], [1, 1, 0]]
[[boundary.sides]]
x = "1 - t"
y = "1"
z = "0.2*sin(pi*t)"
range = [0, 1]
[[boundary.sides]]
points = [[0, 1, 0], [0, 0.5, -0.2], [0, 0, 0]]
[mesh]
divisions = [6, 6]
pattern = "grid"
[flow]
steps = 40
[redistribution]
mode = "uniform"
omega = 200
families = ["rows", "columns", "boundary"]
[truss]
diameter = 0.01
wall = 0.002
node_diameter = 0.03
group_tolerance = 0.001
[economy]
max_shape_change = 0.004
"""


def run_cli(*args):
    return subprocess.run([PYTHON, "-m", "TrussWorkbench", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("economy")
    spec_path = folder / "saddle.toml"
    spec_path.write_text(SADDLE)
    ran = run_cli("run", str(spec_path), "--out", str(folder / "run"))
    solved = run_cli("solve", str(spec_path), "--quiet", "--out", str(folder / "solve"))
    return folder, ran, solved


def cut_list(path):
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def test_run_reports_the_economy_and_its_cut_list(runs):
    folder, ran, solved = runs
    assert ran.returncode == 0, ran.stderr
    report = json.loads((folder / "run" / "saddle-report.json").read_text())
    economy = report["economy"]
    assert economy["met"] is True and economy["max_groups"] == "auto"
    assert economy["groups_after"] < economy["groups_before"]
    assert economy["max_member_deviation"] <= 0.0005
    assert economy["max_node_distance"] <= 0.004
    rows = cut_list(folder / "run" / "saddle-cutlist.csv")
    assert len(rows) == report["truss"]["groups"] <= economy["groups_after"]
    assert report["members"]["distinct_lengths"] == len(rows)
    assert "economy:" in ran.stdout and "groups (met)" in ran.stdout


def test_solve_gives_the_same_economy(runs):
    folder, ran, solved = runs
    assert ran.returncode == 0 and solved.returncode == 0, (ran.stderr, solved.stderr)
    a = json.loads((folder / "run" / "saddle-report.json").read_text())["economy"]
    b = json.loads((folder / "solve" / "saddle-report.json").read_text())["economy"]
    # the same section: every key of solve's (the finer reference's distance aside) in run's
    assert set(b) - {"max_distance_to_reference"} <= set(a), set(b) - set(a)
    for key in ("groups_before", "groups_after", "met", "symmetry_order", "flipped"):
        assert a[key] == b[key], key
    # the document computes in mm, solve in m: the same optimum to far below the tolerance
    assert a["max_member_deviation"] == pytest.approx(b["max_member_deviation"], abs=1e-6)
    assert a["max_node_distance"] == pytest.approx(b["max_node_distance"], abs=1e-6)
    x = cut_list(folder / "run" / "saddle-cutlist.csv")
    y = cut_list(folder / "solve" / "saddle-cutlist.csv")
    assert [r["count"] for r in x] == [r["count"] for r in y]


def test_document_chain_and_no_rerun_on_reopen(runs):
    folder, ran, solved = runs
    assert ran.returncode == 0, ran.stderr
    doc = FreeCAD.openDocument(str(folder / "run" / "saddle.FCStd"))
    try:
        kinds = {o.Proxy.Type: o for o in doc.Objects if hasattr(o, "Proxy")}
        economy, truss = kinds["TrussEconomy"], kinds["TrussTruss"]
        assert truss.Surface == economy and economy.Surface == kinds["TrussFormFinding"]
        assert economy.Status.startswith("OK: ") and economy.Met
        assert truss.GroupCount <= economy.GroupsAfter < economy.GroupsBefore
        moved = np.array([[v.x, v.y, v.z] for v in economy.Vertices])
        status = economy.Status
        doc.recompute()
        for obj in doc.Objects:
            assert obj.isValid(), (obj.Label, getattr(obj, "Status", ""))
        assert economy.Status == status           # the same inputs: the stored result stands
        again = np.array([[v.x, v.y, v.z] for v in economy.Vertices])
        assert np.array_equal(moved, again)
        # the Truss's members are the Economy's nodes
        form = np.array([[v.x, v.y, v.z] for v in kinds["TrussFormFinding"].Vertices])
        assert np.abs(moved - form).max() > 1e-3          # something moved (mm)
        assert np.abs(moved - form).max() < 100.0
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_make_economy_refuses_a_bad_number_and_leaves_nothing(doc):
    import TrussWorkbench as tw
    mesh = doc.addObject("Mesh::Feature", "Surface")
    before = len(doc.Objects)
    with pytest.raises(TrussError, match='make_economy: max_groups must be "auto" or a whole '
                       'number from 1 to 100000, got 0'):
        tw.make_economy(mesh, max_groups=0)
    with pytest.raises(TrussError, match="make_economy: tolerance"):
        tw.make_economy(mesh, tolerance=-1.0)
    assert len(doc.Objects) == before


def test_economy_on_a_plain_mesh_says_what_to_link(doc):
    import TrussWorkbench as tw
    mesh = doc.addObject("Mesh::Feature", "Surface")
    economy = tw.make_economy(mesh)
    doc.recompute()
    assert not economy.isValid()
    assert "is not a FormFinding or Remesh" in economy.Status


def test_a_missed_group_count_is_the_same_warning_in_run_and_solve(tmp_path):
    """max_groups = 1 on the saddle cannot be met within 4 mm of the surface: `run` reports the
    Economy object's warning (its Warnings property, not its Status text) as `solve` does."""
    spec = tmp_path / "saddle.toml"
    spec.write_text(SADDLE.replace("[economy]", "[economy]\nmax_groups = 1"))
    done = run_cli("run", str(spec), "--out", str(tmp_path / "run"), "--quiet")
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "run" / "saddle-report.json").read_text())
    solved = run_cli("solve", str(spec), "--report", str(tmp_path / "solve.json"), "--quiet")
    assert solved.returncode == 0, solved.stderr
    core = json.loads((tmp_path / "solve.json").read_text())
    missed = [w for w in report["warnings"] if w.startswith("economy.max_groups = 1 not met")]
    assert len(missed) == 1 and report["economy"]["met"] is False
    core_missed = [w for w in core["warnings"] if w.startswith("economy.max_groups")]
    assert len(core_missed) == 1
    # the same limits and the same fewest count; the numbers differ only by the mm round trip
    assert missed[0].split(" at ")[0] == core_missed[0].split(" at ")[0]
    assert report["economy"]["groups_met"] == core["economy"]["groups_met"]


def test_a_truss_on_an_economy_follows_its_tolerance(doc, tmp_path):
    """make_truss on an Economy without a group_tolerance (as the Truss command makes it) groups
    in the Economy's window, twice its Tolerance, by an expression that follows it; the cut
    list then has the Economy's groups (issue 22 item 2: 0.5 mm gave 43 where it said 19)."""
    import TrussWorkbench as tw
    import FreeCAD as App
    spec_path = tmp_path / "saddle.toml"
    spec_path.write_text(SADDLE)
    assert run_cli("run", str(spec_path), "--out", str(tmp_path / "run")).returncode == 0
    saved = App.openDocument(str(tmp_path / "run" / "saddle.FCStd"))
    try:
        economy, form = saved.getObject("Economy"), saved.getObject("FormFinding")
        truss = tw.make_truss(economy, name="Follower")
        default = tw.make_truss(form, name="Plain")
        saved.recompute()
        assert truss.ExpressionEngine == [("GroupTolerance", "Economy.Tolerance * 2")]
        assert truss.GroupTolerance.Value == pytest.approx(2 * economy.Tolerance.Value)
        assert truss.GroupCount == economy.GroupsAfter
        assert default.GroupTolerance.Value == 0.5 and not default.ExpressionEngine
        economy.Tolerance = 0.8
        saved.recompute()
        assert truss.GroupTolerance.Value == pytest.approx(1.6) and truss.isValid()
        assert truss.GroupCount == economy.GroupsAfter
        tw.follow_economy(default, economy)
        saved.recompute()
        assert default.Surface == economy and default.GroupCount == truss.GroupCount
        with pytest.raises(TrussError, match="follow_economy: FormFinding is not an Economy"):
            tw.follow_economy(default, form)
        saved.saveAs(str(tmp_path / "again.FCStd"))
    finally:
        App.closeDocument(saved.Name)
    reopened = App.openDocument(str(tmp_path / "again.FCStd"))
    try:
        truss = reopened.getObject("Follower")
        assert truss.ExpressionEngine == [("GroupTolerance", "Economy.Tolerance * 2")]
    finally:
        App.closeDocument(reopened.Name)
