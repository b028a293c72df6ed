"""`python3 -m TrussWorkbench run SPEC --out DIR`: every file written, the document reopens with
every object valid, and the document's result is the core's `solve` result."""

import csv
import json
import math
import os
import subprocess

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from TrussWorkbench.core.pipeline import solve_spec  # noqa: E402
from TrussWorkbench.spec import load_spec  # noqa: E402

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
"""

FILES = ("saddle.FCStd", "saddle.step", "saddle.ifc", "saddle-cutlist.csv", "saddle-nodes.csv",
         "saddle-report.json", "saddle.png", "saddle-convergence.png")


def run_cli(*args):
    return subprocess.run([PYTHON, "-m", "TrussWorkbench", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def saddle_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("run")
    spec_path = folder / "saddle.toml"
    spec_path.write_text(SADDLE)
    out = folder / "out"
    done = run_cli("run", str(spec_path), "--out", str(out))
    return spec_path, out, done


def test_run_writes_every_file(saddle_run):
    _, out, done = saddle_run
    assert done.returncode == 0, done.stderr
    for name in FILES:
        path = out / name
        assert path.is_file() and path.stat().st_size > 0, name
    with open(out / "saddle.png", "rb") as stream:
        assert stream.read(8) == b"\x89PNG\r\n\x1a\n"
    report = json.loads((out / "saddle-report.json").read_text())
    assert report["mesh"] == {"vertices": 49, "faces": 72, "edges": 120}
    assert report["units"] == "m" and report["truss"]["members"] == 120
    assert report["truss"]["nodes"] == 49
    with open(out / "saddle-cutlist.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert sum(int(r["count"]) for r in rows) == 120
    assert len(rows) == report["truss"]["groups"]
    with open(out / "saddle-nodes.csv", newline="") as stream:
        assert len(list(csv.DictReader(stream))) == 49
    assert "saddle:" in done.stderr and "100 %" in done.stderr.splitlines()[-1]
    assert str(out / "saddle.FCStd") in done.stdout


def test_document_reopens_valid_and_matches_the_core(saddle_run):
    spec_path, out, done = saddle_run
    assert done.returncode == 0, done.stderr
    doc = FreeCAD.openDocument(str(out / "saddle.FCStd"))
    try:
        kinds = {getattr(getattr(o, "Proxy", None), "Type", None): o for o in doc.Objects}
        assert {"TrussBoundary", "TrussPatch", "TrussCurveNetwork", "TrussFormFinding",
                "TrussTruss"} <= set(kinds)
        form = kinds["TrussFormFinding"]
        assert form.Runs == 1 and form.StepsTaken == 40
        doc.recompute()
        for obj in doc.Objects:
            assert obj.isValid(), (obj.Label, getattr(obj, "Status", ""))
        assert form.Runs == 1                  # same inputs after the reopen: no second solve
        assert kinds["TrussTruss"].MemberCount == 120
        V_document = np.array([[v.x, v.y, v.z] for v in form.Vertices]) / 1000.0
    finally:
        FreeCAD.closeDocument(doc.Name)
    solution = solve_spec(load_spec(str(spec_path)))
    np.testing.assert_allclose(V_document, solution.V, rtol=0, atol=1e-9)
    report = json.loads((out / "saddle-report.json").read_text())
    for a, b in zip(report["families"], solution.report["families"]):
        assert a["name"] == b["name"] and a["members"] == b["members"]
        assert a["mean"] == pytest.approx(b["mean"], rel=1e-9)


def test_solve_out_writes_the_same_cut_list(saddle_run, tmp_path):
    """`solve --out` (no FreeCAD) and `run` give the same cut list for the same spec."""
    spec_path, out, done = saddle_run
    assert done.returncode == 0, done.stderr
    solved = run_cli("solve", str(spec_path), "--quiet", "--out", str(tmp_path / "solve"))
    assert solved.returncode == 0, solved.stderr

    def rows(path):
        with open(path, newline="") as stream:
            return list(csv.DictReader(stream))
    a, b = rows(out / "saddle-cutlist.csv"), rows(tmp_path / "solve" / "saddle-cutlist.csv")
    assert [(r["group"], r["count"], r["members"]) for r in a] == \
        [(r["group"], r["count"], r["members"]) for r in b]
    for x, y in zip(a, b):
        assert float(x["length"]) == pytest.approx(float(y["length"]), abs=2e-6)


def test_step_has_one_instance_per_member_and_node(saddle_run):
    _, out, done = saddle_run
    assert done.returncode == 0, done.stderr
    from TrussWorkbench.fabrication.step_export import read_step_summary
    summary = read_step_summary(str(out / "saddle.step"))
    names = summary["instances"]
    assert sum(1 for n in names if n.startswith("M")) == 120
    assert sum(1 for n in names if n.startswith("N")) == 49


def test_run_bad_spec_exits_2(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(SADDLE.replace('pattern = "grid"', 'pattern = "hexagon"'))
    done = run_cli("run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        "error: bad.toml: mesh.pattern must be one of grid, diamond, grid-alternating; got "
        "'hexagon'"]
    assert not (tmp_path / "out").exists()


def test_run_static_bezier_matches_solve(tmp_path):
    """The Bezier net as a Part face remeshed by the Remesh object gives the core's result
    (core/layouts/bezier.py) up to the two reference triangulations."""
    text = open(os.path.join(ROOT, "examples", "bezier-remesh.toml")).read()
    text = text.replace("steps = 150", "steps = 30").replace("[16, 8]", "[8, 4]") \
        .replace("length = 0.13", "length = 0.26").replace('name = "bezier-remesh"',
                                                           'name = "shell"')
    path = tmp_path / "shell.toml"
    path.write_text(text)
    done = run_cli("run", str(path), "--out", str(tmp_path / "out"), "--quiet")
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "out" / "shell-report.json").read_text())
    assert report["model"] == "static" and report["mesh"]["vertices"] == 45
    # the nodes stay on the 2 m x 1 m shell: within 1 mm of its reference triangulation
    assert report["surface"]["max_distance_to_reference"] < 1e-3
    core = solve_spec(load_spec(str(path))).report
    for a, b in zip(report["families"], core["families"]):
        assert (a["name"], a["members"]) == (b["name"], b["members"])
        assert a["mean"] == pytest.approx(b["mean"], rel=1e-3)
        if a["target"] is not None:
            assert a["max_rel_dev"] < 1e-9 and a["mean"] == pytest.approx(0.26, rel=1e-9)
    assert report["surface"]["area"] == pytest.approx(core["surface"]["area"], rel=1e-3)


def write_round_mesh(path, rings=6, spokes=40):
    """A dome over a circle whose outline has one spike (vertex 0 pushed out by 15 %): a smooth
    loop, so the corners must come from the equal-arc rule, started at the spike."""
    V, F = [[0.0, 0.0, 0.3]], []
    for r in range(1, rings + 1):
        radius = r / rings
        for k in range(spokes):
            angle = 2 * math.pi * k / spokes
            bulge = 1.15 if (r == rings and k == 0) else 1.0
            V.append([bulge * radius * math.cos(angle), bulge * radius * math.sin(angle),
                      0.3 * (1 - radius ** 2)])
    ring = lambda r, k: 1 + (r - 1) * spokes + k % spokes  # noqa: E731
    for k in range(spokes):
        F.append([0, ring(1, k), ring(1, k + 1)])
        for r in range(1, rings):
            a, b, c, d = ring(r, k), ring(r + 1, k), ring(r + 1, k + 1), ring(r, k + 1)
            F += [[a, b, c], [a, c, d]]
    with open(path, "w") as stream:
        stream.writelines(f"v {x:.12f} {y:.12f} {z:.12f}\n" for x, y, z in V)
        stream.writelines(f"f {i + 1} {j + 1} {k + 1}\n" for i, j, k in F)


def test_run_and_solve_cut_a_mesh_outline_at_the_same_corners(tmp_path):
    """One corner rule (core/mesh/loops.py) for `solve` and for the Remesh object of `run`: on a
    smooth outline both split it into the same four equal arcs, so the boundary members and
    the inner curves come out the same (to 1e-6: the document works in mm)."""
    write_round_mesh(tmp_path / "dome.obj")
    path = tmp_path / "dome.toml"
    path.write_text('name = "dome"\nunits = "m"\n[surface]\nfile = "dome.obj"\n[mesh]\n'
                    'divisions = [6, 6]\n[flow]\nmodel = "static"\ntime_step = 3.125e-3\n'
                    'steps = 30\n[redistribution]\nmode = "uniform"\nomega = 800\n')
    done = run_cli("run", str(path), "--out", str(tmp_path / "out"), "--quiet")
    assert done.returncode == 0, done.stderr
    document = json.loads((tmp_path / "out" / "dome-report.json").read_text())
    core = solve_spec(load_spec(str(path))).report
    rows = {row["name"]: row for row in document["families"]}
    # four equal arcs of the outline (length ~ 2 pi + the spike): 24 boundary members, equal
    # within each side
    assert rows["boundary"]["members"] == 24
    assert rows["boundary"]["max"] / rows["boundary"]["min"] < 1.2
    for a, b in zip(document["families"], core["families"]):
        assert (a["name"], a["members"]) == (b["name"], b["members"])
        for key in ("min", "max", "mean"):
            assert a[key] == pytest.approx(b[key], rel=1e-6), (a["name"], key)


def test_run_ctrl_c_exits_130(tmp_path):
    """Ctrl-C inside doc.recompute (FreeCAD would swallow a KeyboardInterrupt raised in an
    object's execute): the solver is asked to stop, exit 130, no traceback, no document."""
    import signal
    out = tmp_path / "out"
    process = subprocess.Popen([PYTHON, "-m", "TrussWorkbench", "run",
                                os.path.join(ROOT, "examples", "example2.toml"), "--out",
                                str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    assert "FormFinding: flow step" in process.stderr.readline()
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1] == "error: interrupted (Ctrl-C); stopped"
    assert not (out / "example2.FCStd").exists()


def test_demo_is_example2_at_10_m(tmp_path):
    """`make demo`: Example 2 scaled by 10 with 1 m members, every file written, the 200
    diagonal members at 1 m (two-phase: to round-off), the summary printed."""
    out = tmp_path / "demo"
    done = run_cli("demo", "--out", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    for suffix in (".FCStd", ".step", "-cutlist.csv", "-nodes.csv", "-report.json", ".png",
                   "-convergence.png"):
        assert (out / f"demo{suffix}").is_file(), suffix
    report = json.loads((out / "demo-report.json").read_text())
    assert report["units"] == "m" and report["members"]["count"] == 438
    rows = {row["name"]: row for row in report["families"]}
    assert rows["diagonals"]["members"] + rows["antidiagonals"]["members"] == 200
    for name in ("diagonals", "antidiagonals"):
        assert abs(rows[name]["min"] - 1.0) < 1e-9 and abs(rows[name]["max"] - 1.0) < 1e-9
    # 10 x Example 2's area (1.147 in the unit example, Coons start 1.1695): 100 x
    assert 114.0 < report["surface"]["area"] < 115.5
    assert "equal members:" in done.stdout and str(out / "demo.FCStd") in done.stdout
    assert "diagonals" in done.stdout and "target" in done.stdout


def test_run_remeshes_a_step_face(tmp_path):
    """surface.file = a STEP face: `solve` refuses it (it needs FreeCAD), `run` remeshes it.
    The face is a flat 1000 x 800 mm rectangle: uniform remeshing of an 8 x 4 grid gives
    members of exactly 100 and 250 mm and their diagonals."""
    import Part
    face = Part.makePlane(1000.0, 800.0)
    face.exportStep(str(tmp_path / "plate.step"))
    path = tmp_path / "plate.toml"
    path.write_text('name = "plate"\nunits = "mm"\n[surface]\nfile = "plate.step"\n[mesh]\n'
                    'divisions = [8, 4]\n[flow]\nmodel = "static"\ntime_step = 3.125e-3\n'
                    'steps = 20\n[redistribution]\nmode = "uniform"\nomega = 800\n')
    refused = run_cli("solve", str(path), "--quiet")
    assert refused.returncode == 2 and "use `python3 -m TrussWorkbench run`" in refused.stderr
    done = run_cli("run", str(path), "--out", str(tmp_path / "out"), "--quiet")
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "out" / "plate-report.json").read_text())
    assert report["mesh"]["vertices"] == 45 and report["surface"]["area"] == \
        pytest.approx(800000.0, rel=1e-9)
    # 8 divisions along the face's 800 mm side, 4 along its 1000 mm side, one diagonal each
    groups = [(g["length"], g["count"]) for g in report["members"]["groups"]]
    expected = [(100.0, 8 * 5), (250.0, 4 * 9), (math.hypot(100.0, 250.0), 8 * 4)]
    assert len(groups) == 3
    for (length, count), (want, want_count) in zip(groups, expected):
        assert length == pytest.approx(want, rel=1e-9) and count == want_count


@pytest.mark.parametrize("example", ["example1", "example2", "example2-0105", "example2-0088",
                                     "bezier-remesh", "demo"])
def test_run_on_every_shipped_example_writes_every_file_and_reopens_valid(example, tmp_path):
    # the shipped spec with fewer steps (the full solves are covered in tests/core)
    text = open(os.path.join(ROOT, "examples", f"{example}.toml")).read()
    text = text.replace("steps = 800", "steps = 30").replace("steps = 150", "steps = 30")
    spec_path = tmp_path / f"{example}.toml"
    spec_path.write_text(text)
    name = load_spec(str(spec_path)).name
    out = tmp_path / "out"
    done = run_cli("run", str(spec_path), "--out", str(out))
    assert done.returncode == 0, done.stderr[-2000:]
    for suffix in (".FCStd", ".step", "-cutlist.csv", "-nodes.csv", "-report.json", ".png",
                   "-convergence.png"):
        path = out / f"{name}{suffix}"
        assert path.is_file() and path.stat().st_size > 0, path.name
    report = json.loads((out / f"{name}-report.json").read_text())
    with open(out / f"{name}-cutlist.csv", newline="") as stream:
        counts = [int(row["count"]) for row in csv.DictReader(stream)]
    assert sum(counts) == report["members"]["count"] == report["mesh"]["edges"]
    doc = FreeCAD.openDocument(str(out / f"{name}.FCStd"))
    try:
        doc.recompute()
        invalid = [(o.Label, getattr(o, "Status", "")) for o in doc.Objects if not o.isValid()]
        assert not invalid, invalid
    finally:
        FreeCAD.closeDocument(doc.Name)
