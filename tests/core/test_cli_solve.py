"""`python3 -m TrussWorkbench solve`: the report file, exit codes, one-line errors, Ctrl-C, the
units, and the paper's Example 2 (Table 4) through the whole pipeline."""

import dataclasses
import json
import math
import os
import signal
import subprocess

import numpy as np
import pytest

from TrussWorkbench import cli
from TrussWorkbench.core import pipeline
from TrussWorkbench.core.errors import BoundaryError, SpecError
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"

# A saddle spanned by four polylines; `scale` multiplies every coordinate.
SMALL = """\
name = "{name}"
units = "{units}"
[boundary]
[[boundary.sides]]
points = [[0, 0, 0], [{s}, 0, {h}], [{d}, 0, 0]]
[[boundary.sides]]
points = [[{d}, 0, 0], [{d}, {s}, {mh}], [{d}, {d}, 0]]
[[boundary.sides]]
points = [[{d}, {d}, 0], [{s}, {d}, {h}], [0, {d}, 0]]
[[boundary.sides]]
points = [[0, {d}, 0], [0, {s}, {mh}], [0, 0, 0]]
[mesh]
divisions = [6, 6]
pattern = "grid"
[flow]
steps = {steps}
[redistribution]
mode = "{mode}"
omega = 200
{length}families = ["rows", "columns", "boundary"]
[truss]
diameter = {diameter}
wall = {wall}
node_diameter = {node}
group_tolerance = {tolerance}
"""


def small_spec(tmp_path, scale=1.0, units="m", name="small", steps=40, mode="uniform",
               length=None):
    text = SMALL.format(name=name, units=units, s=0.5 * scale, d=1.0 * scale, h=0.2 * scale,
                        mh=-0.2 * scale, steps=steps, mode=mode,
                        length="" if length is None else f"length = {length * scale!r}\n",
                        diameter=0.008 * scale, wall=0.001 * scale, node=0.02 * scale,
                        tolerance=0.0005 * scale)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return str(path)


def run_cli(*args, cwd=ROOT):
    return subprocess.run([PYTHON, "-m", "TrussWorkbench", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def all_numbers(value):
    if isinstance(value, dict):
        for item in value.values():
            yield from all_numbers(item)
    elif isinstance(value, list):
        for item in value:
            yield from all_numbers(item)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield value


def test_solve_writes_the_report(tmp_path):
    spec = small_spec(tmp_path)
    report_path = tmp_path / "out" / "small-report.json"
    done = run_cli("solve", spec, "--report", str(report_path))
    assert done.returncode == 0, done.stderr
    report = json.loads(report_path.read_text())
    assert set(report) >= {"mesh", "members", "families", "surface", "solver", "warnings",
                           "units"}
    assert report["mesh"] == {"vertices": 49, "faces": 72, "edges": 120}
    assert set(report["members"]) >= {"count", "distinct_lengths", "equal_fraction", "groups"}
    assert report["members"]["count"] == 120
    assert sum(g["count"] for g in report["members"]["groups"]) == 120
    assert {f["name"] for f in report["families"]} == {"rows", "columns", "boundary"}
    for row in report["families"]:
        assert set(row) == {"name", "members", "target", "min", "max", "mean", "max_rel_dev"}
        assert row["target"] is None and row["min"] <= row["mean"] <= row["max"]
    # rows and columns of a 6 x 6 grid: 5 inner curves of 6 members each
    assert [f["members"] for f in report["families"] if f["name"] != "boundary"] == [30, 30]
    assert set(report["surface"]) >= {"area", "max_abs_mean_curvature",
                                      "max_distance_to_reference"}
    assert report["solver"]["steps"] == 40 and report["units"] == "m"
    assert all(math.isfinite(x) for x in all_numbers(report))
    # progress: one stderr line per 10 %, the last at 100 %
    lines = done.stderr.strip().splitlines()
    assert 10 <= len(lines) <= 12 and "100 %" in lines[-1]
    assert "equal members" in done.stdout


def test_bad_spec_exits_2_with_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(open(small_spec(tmp_path)).read().replace("[6, 6]", "[0, 6]"))
    done = run_cli("solve", str(path), "--report", str(tmp_path / "r.json"))
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        "error: bad.toml: mesh.divisions must be two positive integers, got [0, 6]"]
    assert not (tmp_path / "r.json").exists()
    missing = run_cli("solve", str(tmp_path / "nothere.toml"))
    assert missing.returncode == 2 and len(missing.stderr.splitlines()) == 1
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    unwritable = run_cli("solve", small_spec(tmp_path, steps=2), "--quiet", "--report",
                         str(blocked / "r.json"))
    assert unwritable.returncode == 2
    assert unwritable.stderr.splitlines() == [
        f"error: --report {blocked / 'r.json'}: cannot write in {blocked} (File exists); "
        "choose a writable path"]


def test_output_paths_are_checked_before_the_solve(tmp_path):
    """A folder given as --report or a file as --out stops at once (exit 2, one line naming
    the path and the fix), before a solve that would then fail to write."""
    spec = small_spec(tmp_path, steps=400)
    folder = tmp_path / "reports"
    folder.mkdir()
    done = run_cli("solve", spec, "--quiet", "--report", str(folder))
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        f"error: --report {folder} is a folder; give a file name such as "
        f"{folder / 'report.json'}"]
    assert list(folder.iterdir()) == []
    a_file = tmp_path / "taken"
    a_file.write_text("keep me")
    for command in ("solve", "run"):
        done = run_cli(command, spec, "--quiet", "--out", str(a_file))
        assert done.returncode == 2, done.stderr
        assert done.stderr.splitlines() == [
            f"error: --out {a_file} is a file, not a folder; give a folder name (it is "
            "created if missing)"]
    assert a_file.read_text() == "keep me"


def test_unreachable_length_is_refused_before_the_solve(tmp_path):
    example = os.path.join(ROOT, "examples", "example2.toml")
    for length, words in ((0.2, 'curve "diagonals[6]"'), (0.01, "its members are about")):
        path = tmp_path / f"example2-{length}.toml"
        path.write_text(open(example).read().replace("length = 0.1\n", f"length = {length}\n"))
        done = run_cli("solve", str(path), "--quiet")
        assert done.returncode == 2, done.stderr
        (line,) = done.stderr.splitlines()
        assert line.startswith("error: redistribution.length = ") and "cannot be reached" in line
        assert words in line


def test_ctrl_c_exits_130_without_traceback():
    example = os.path.join(ROOT, "examples", "example2.toml")
    process = subprocess.Popen([PYTHON, "-m", "TrussWorkbench", "solve", example], cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = process.stderr.readline()          # the first progress line: the solve is running
    assert "example2:" in first
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 130
    assert "Traceback" not in err and err.strip().splitlines()[-1] == \
        "error: interrupted (Ctrl-C); stopped"


def test_internal_error_exits_1_with_a_short_message(tmp_path, monkeypatch, capsys):
    spec = small_spec(tmp_path)

    def broken(*args, **kwargs):
        raise RuntimeError("boom")
    monkeypatch.setattr(pipeline, "solve_spec", broken)
    assert cli.main(["solve", spec, "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err.splitlines() == ["error: internal error: RuntimeError: boom (rerun with --debug "
                                "for the traceback)"]
    assert cli.main(["solve", spec, "--quiet", "--debug"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_mm_and_m_give_the_same_structure(tmp_path):
    """The solver is scale invariant: the spec in mm is the spec in m times 1000."""
    in_m = pipeline.solve_spec(load_spec(small_spec(tmp_path, 1.0, "m", "in-m", 30, "length",
                                                    0.17)))
    in_mm = pipeline.solve_spec(load_spec(small_spec(tmp_path, 1000.0, "mm", "in-mm", 30,
                                                     "length", 0.17)))
    np.testing.assert_allclose(in_mm.V, 1000.0 * in_m.V, rtol=1e-9, atol=1e-9 * 1000.0)
    a, b = in_m.report, in_mm.report
    assert b["units"] == "mm" and a["units"] == "m"
    assert b["members"]["distinct_lengths"] == a["members"]["distinct_lengths"]
    for ga, gb in zip(a["members"]["groups"], b["members"]["groups"]):
        for key in ("length", "min", "max"):
            assert gb[key] == pytest.approx(1000.0 * ga[key], rel=1e-9)
    for fa, fb in zip(a["families"], b["families"]):
        for key in ("min", "max", "mean"):
            assert fb[key] == pytest.approx(1000.0 * fa[key], rel=1e-9)
        assert fb["max_rel_dev"] == pytest.approx(fa["max_rel_dev"], rel=1e-6, abs=1e-12)
    assert b["surface"]["area"] == pytest.approx(1e6 * a["surface"]["area"], rel=1e-9)
    assert b["surface"]["max_abs_mean_curvature"] == pytest.approx(
        a["surface"]["max_abs_mean_curvature"] / 1000.0, rel=1e-6)


def test_example2_matches_table4():
    """The paper's Example 2, structure 2: 438 members, 200 on the diagonal curves with the
    prescribed length 0.1; Table 4: max 0.100124, min 0.099969, mean 0.100010."""
    spec = load_spec(os.path.join(ROOT, "examples", "example2.toml"))
    solution = pipeline.solve_spec(spec)
    report = solution.report
    assert report["mesh"] == {"vertices": 163, "faces": 276, "edges": 438}
    rows = {row["name"]: row for row in report["families"]}
    diagonal = [rows["diagonals"], rows["antidiagonals"]]
    assert sum(row["members"] for row in diagonal) == 200
    for row in diagonal:
        assert row["target"] == 0.1
        assert abs(row["mean"] - 0.100010) < 2e-5
        # the paper's admissible tolerance (Example 1): about 1 % of the member length
        assert row["max_rel_dev"] < 0.01
        assert 0.099 < row["min"] <= row["max"] < 0.101
    assert rows["boundary"]["target"] is None and rows["boundary"]["max_rel_dev"] < 1e-3
    assert report["solver"]["steps"] == 800
    assert report["members"]["count"] == 438


def test_example1_members_uniform_within_the_papers_tolerance():
    """Example 1: from S = 0, 800 steps, omega 800, uniform redistribution (eq. 6): the paper
    reports every curve's members equal up to about 1 % of the member length."""
    report = pipeline.solve_spec(load_spec(os.path.join(ROOT, "examples",
                                                        "example1.toml"))).report
    assert report["mesh"]["vertices"] == 17 * 17 and report["solver"]["steps"] == 800
    rows = {row["name"]: row for row in report["families"]}
    assert rows["rows"]["members"] == rows["columns"]["members"] == 15 * 16
    for row in rows.values():
        assert row["target"] is None and row["max_rel_dev"] < 0.01
    assert report["warnings"] == []


def test_bezier_spec_solves_briefly():
    bezier = load_spec(os.path.join(ROOT, "examples", "bezier-remesh.toml"))
    bezier = dataclasses.replace(bezier, flow=dataclasses.replace(bezier.flow, steps=20))
    report = pipeline.solve_spec(bezier).report
    assert report["model"] == "static" and report["surface"]["max_distance_to_reference"] < 1e-9
    assert report["mesh"]["vertices"] == 17 * 9


def test_step_surface_needs_run(tmp_path):
    (tmp_path / "shell.step").write_text("ISO-10303-21;\n")
    path = tmp_path / "shell.toml"
    path.write_text('[surface]\nfile = "shell.step"\n[mesh]\ndivisions = [4, 4]\n[flow]\n'
                    'model = "static"\n[redistribution]\nmode = "uniform"\nomega = 100\n')
    with pytest.raises(SpecError, match="use `python3 -m TrussWorkbench run`"):
        pipeline.solve_spec(load_spec(str(path)))


def test_boundary_tolerance_closes_small_gaps(tmp_path):
    """gamma_4 (side 3 of examples/example2.toml) moved 1e-4 off its neighbours: an error
    naming the ends by default, closed (the joint at the midpoint) with tolerance = 1e-3."""
    text = open(os.path.join(ROOT, "examples", "example2.toml")).read() \
        .replace('y = "1"\n', 'y = "1.0001"\n').replace("steps = 800", "steps = 5")
    strict = tmp_path / "strict.toml"
    strict.write_text(text)
    with pytest.raises(BoundaryError) as info:
        pipeline.solve_spec(load_spec(str(strict)))
    assert "are 0.0001 apart" in str(info.value) and "side 3" in str(info.value)
    loose = tmp_path / "loose.toml"
    loose.write_text(text.replace("[boundary]\n", "[boundary]\ntolerance = 0.001\n"))
    solution = pipeline.solve_spec(load_spec(str(loose)))
    # side 3 (gamma_4, reversed in the loop) ends where side 4 (gamma_1) starts
    corner = solution.patch.sides[2].end
    np.testing.assert_allclose(corner, [0.0, 1.00005, 0.0], atol=1e-12)
    np.testing.assert_allclose(solution.patch.sides[3].start, corner, atol=1e-15)


def test_two_phase_makes_the_diagonal_members_equal_to_round_off(tmp_path):
    """docs/numerics.md, "Coupled flow against two-phase": the flow first (refined twice), then
    the static remeshing onto it, gives the 200 diagonal members of Example 2 equal to round-off
    (coupled: about 0.1 %)."""
    text = open(os.path.join(ROOT, "examples", "example2.toml")).read() \
        .replace('method = "coupled"', 'method = "two-phase"\nrefine = 2') \
        .replace("steps = 800", "steps = 200\ntolerance = 1e-12")
    path = tmp_path / "two-phase.toml"
    path.write_text(text)
    report = pipeline.solve_spec(load_spec(str(path))).report
    rows = {row["name"]: row for row in report["families"]}
    for name in ("diagonals", "antidiagonals"):
        assert rows[name]["members"] == 100 and rows[name]["max_rel_dev"] < 1e-9
    fine, remesh = report["phases"]
    # both phases stop on their tolerances: the fine flow on its normal speed, the remeshing
    # once lengths and area change by less than 1e-12 per step
    assert fine["converged"] and fine["vertices"] > 163
    assert remesh["converged"] and remesh["steps"] < 200
    assert report["solver"]["steps"] == fine["steps"] + remesh["steps"]
    assert report["surface"]["max_distance_to_reference"] < 1e-3


def test_solve_imports_neither_freecad_nor_openmesh(tmp_path):
    spec = small_spec(tmp_path, steps=3)
    code = ("import sys; from TrussWorkbench import cli; "
            f"rc = cli.main(['solve', {spec!r}, '--quiet', '--out', {str(tmp_path / 'out')!r}]); "
            "bad = [m for m in ('FreeCAD', 'Part', 'openmesh', 'PySide') if m in sys.modules]; "
            "print(rc, bad)")
    done = subprocess.run([PYTHON, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          timeout=60)
    assert done.stdout.strip().splitlines()[-1] == "0 []", done.stderr
    # --out writes the FreeCAD-free outputs of `run` next to the report
    for suffix in ("-report.json", "-cutlist.csv", "-nodes.csv", ".png", "-convergence.png"):
        assert (tmp_path / "out" / f"small{suffix}").is_file(), suffix


def test_the_report_has_truss_and_files_only_with_out(tmp_path, capsys):
    """`solve --out` reports the fabricated truss and exactly the files it wrote (as `run`);
    `solve --report` alone fabricates nothing and has neither (docs/spec.md, "The report")."""
    spec = small_spec(tmp_path, steps=3)
    alone, out, both = tmp_path / "alone.json", tmp_path / "out", tmp_path / "both"
    assert cli.main(["solve", spec, "--quiet", "--report", str(alone)]) == 0
    assert not {"truss", "files"} & set(json.loads(alone.read_text()))
    assert cli.main(["solve", spec, "--quiet", "--out", str(out)]) == 0
    report = json.loads((out / "small-report.json").read_text())
    cutlist = (out / "small-cutlist.csv").read_text().strip().splitlines()
    assert report["truss"] == {"members": 120, "nodes": 49, "groups": len(cutlist) - 1,
                               "profile": "tube", "setback": pytest.approx(0.01 * math.sqrt(0.84))}
    assert report["files"] == {label: str(out / f"small{suffix}") for label, suffix in (
        ("ifc", ".ifc"), ("cutlist", "-cutlist.csv"), ("nodes", "-nodes.csv"), ("picture", ".png"),
        ("convergence", "-convergence.png"), ("report", "-report.json"))}
    assert sorted(report["files"].values()) == sorted(str(p) for p in out.iterdir())
    # --out with --report: the report is where --report says, and `files` says so
    assert cli.main(["solve", spec, "--quiet", "--out", str(both), "--report", str(alone)]) == 0
    report = json.loads(alone.read_text())
    assert report["files"]["report"] == str(alone) and not (both / "small-report.json").exists()
    assert sorted(report["files"].values()) == sorted([str(alone)] + [str(p) for p in
                                                                      both.iterdir()])
    assert f"report: {alone}" in capsys.readouterr().out


def write_bump_obj(path, n=12):
    """A unit square, z = 0.2 sin(pi x) sin(pi y), as an (n x n x 2)-triangle OBJ."""
    u, v = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1), indexing="ij")
    V = np.column_stack([u.ravel(), v.ravel(), (0.2 * np.sin(np.pi * u) *
                                                np.sin(np.pi * v)).ravel()])
    ids = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), \
        ids[:-1, 1:].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    with open(path, "w") as stream:
        stream.writelines(f"v {x:.12f} {y:.12f} {z:.12f}\n" for x, y, z in V)
        stream.writelines(f"f {i + 1} {j + 1} {k + 1}\n" for i, j, k in F)


def test_static_remeshing_of_a_mesh_file(tmp_path):
    """A triangle mesh file as the static surface: split at its four corners into sides (the
    straight edges of the unit square), remeshed uniformly, every node on the mesh."""
    write_bump_obj(tmp_path / "bump.obj")
    path = tmp_path / "bump.toml"
    path.write_text('name = "bump"\nunits = "m"\n[surface]\nfile = "bump.obj"\n[mesh]\n'
                    'divisions = [6, 6]\n[flow]\nmodel = "static"\ntime_step = 3.125e-3\n'
                    'steps = 50\n[redistribution]\nmode = "uniform"\nomega = 800\n')
    done = run_cli("solve", str(path), "--quiet", "--report", str(tmp_path / "r.json"))
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["mesh"] == {"vertices": 49, "faces": 72, "edges": 120}
    rows = {row["name"]: row for row in report["families"]}
    # the four sides are the square's straight edges: 24 boundary members of exactly 1/6
    assert rows["boundary"]["members"] == 24
    assert rows["boundary"]["min"] == pytest.approx(1 / 6, rel=1e-12)
    assert rows["boundary"]["max"] == pytest.approx(1 / 6, rel=1e-12)
    for name in ("rows", "columns"):
        assert rows[name]["members"] == 30 and rows[name]["max_rel_dev"] < 1e-9
    assert report["surface"]["max_distance_to_reference"] < 1e-12
    assert report["surface"]["reference"] == "projection"
