"""The StructuralCheck object and `run` with [analysis]: the same numbers as `solve` (the
core) and as the analysis package alone, the files, the members Spreadsheet, bad input in
Status, and a saved document that reopens valid."""

import csv
import json
import os
import re

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench import cli  # noqa: E402
from TrussWorkbench.document import run as run_document  # noqa: E402
from TrussWorkbench.analysis import calculix  # noqa: E402
from TrussWorkbench.core.errors import TrussError  # noqa: E402
from TrussWorkbench.spec import load_spec  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SUMMARY_KEYS = ("max_deflection", "max_utilisation", "load_total", "reaction_total",
                "critical_load_factor",
                "members_over_1", "max_axial_force")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The demo with [analysis] through `solve --out` and through `run`."""
    folder = tmp_path_factory.mktemp("analysis")
    spec_path = folder / "demo.toml"
    with open(os.path.join(ROOT, "examples", "demo.toml")) as stream:
        spec_path.write_text(stream.read())   # it has [analysis]
    assert cli.main(["solve", str(spec_path), "--out", str(folder / "solve"), "--quiet"]) == 0
    files, report = run_document.run_spec(load_spec(str(spec_path)), str(folder / "run"))
    solved = json.loads((folder / "solve" / "demo-report.json").read_text())
    return {"folder": folder, "files": files, "run": report, "solve": solved}


def test_run_and_solve_give_the_same_analysis(runs):
    run, solve = runs["run"]["analysis"], runs["solve"]["analysis"]
    for key in SUMMARY_KEYS:
        assert run[key] == pytest.approx(solve[key], rel=1e-9, abs=1e-12), key
    assert run["load_factor"] == 1.5 and run["members_over_1"] == 0
    # 1.5 x (114.70 kN of area load + 23.63 kN of self weight + 163 solid steel spheres of
    # 160 mm: 7850 x 9.81 x pi 0.16^3 / 6 = 165.16 N each, 26.92 kN), spec units (m) for
    # deflection
    sphere = 7850 * 9.81 * np.pi * 0.16 ** 3 / 6 / 1e3
    assert run["loads"]["node_weight"] == pytest.approx(163 * sphere, rel=1e-9)
    assert run["load_total"] == pytest.approx(1.5 * (138.33 + 163 * sphere), abs=0.02)
    assert run["reaction_total"] == pytest.approx(run["load_total"], rel=1e-9)
    assert 1e-3 < run["max_deflection"] < 1e-2
    # linear buckling: CalculiX's *BUCKLE gives 31.67 for the same model (tests/core)
    assert run["critical_load_factor"] == pytest.approx(31.67, rel=0.05)
    saved = json.loads(open(runs["files"]["report"]).read())
    assert saved["analysis"]["max_utilisation"] == run["max_utilisation"]


def test_run_writes_the_analysis_files(runs):
    folder = runs["folder"]
    run_csv = (folder / "run" / "demo-analysis.csv").read_text()
    assert run_csv == (folder / "solve" / "demo-analysis.csv").read_text()
    rows = list(csv.reader(run_csv.splitlines()))
    assert rows[0] == ["member", "node_a", "node_b", "length", "axial_force", "moment",
                       "stress", "utilisation", "check", "buckling_length"]
    assert {r[8] for r in rows[1:]} <= {"6.2", "6.61", "6.62"}
    assert len(rows) == 439 and rows[1][:3] == ["M0000", "N0000", "N0001"]
    utilisation = np.array([float(r[7]) for r in rows[1:]])
    assert utilisation.max() == pytest.approx(runs["run"]["analysis"]["max_utilisation"],
                                              abs=1e-6)
    lengths = np.array([float(r[3]) for r in rows[1:]])
    assert 0.5 < np.median(lengths) < 1.5            # metres, the spec's units
    nodes = list(csv.reader((folder / "run" / "demo-nodes.csv").read_text().splitlines()))
    assert {r[1] for r in rows[1:]} <= {r[0] for r in nodes[1:]}
    png = folder / "run" / "demo-analysis.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
    assert runs["files"]["analysis_picture"] == str(png)


def test_the_reactions_balance_the_loads_and_both_commands_write_them(runs):
    """<name>-reactions.csv (issue 23 item 5, the output that measured issue 21 item 2): one
    row per supported node and combination (the demo's: "ULS: 1.5 G + 1.5 Q", then "SLS:
    G + Q"); with the loads of the member table's check the governing combination's satisfy
    both equilibria, sum F = 0 and sum (r x F + M) = 0 about the origin, and `run` writes what
    `solve --out` writes."""
    from TrussWorkbench.analysis.outputs import check_spec_truss
    folder = runs["folder"]
    text = (folder / "run" / "demo-reactions.csv").read_text()
    assert text == (folder / "solve" / "demo-reactions.csv").read_text()
    rows = list(csv.reader(text.splitlines()))
    assert rows[0] == ["node", "x", "y", "z", "combination", "fx", "fy", "fz", "mx", "my", "mz"]
    analysis = runs["run"]["analysis"]
    assert [c["name"] for c in analysis["combinations"]] == ["ULS: 1.5 G + 1.5 Q", "SLS: G + Q"]
    assert analysis["governing_combination"] == "ULS: 1.5 G + 1.5 Q"
    assert [row[4] for row in rows[1:]] == ["ULS: 1.5 G + 1.5 Q"] * 48 + ["SLS: G + Q"] * 48
    rows = [row[:4] + row[5:] for row in rows[1:49]]
    assert len(rows) == analysis["support_nodes"] == 48
    table = np.array([[float(v) for v in row[1:]] for row in rows])
    r, force, moment = table[:, :3], table[:, 3:6], table[:, 6:]
    assert force.sum(axis=0) == pytest.approx(analysis["reaction_sum"], abs=1e-5)
    assert force[:, 2].sum() == pytest.approx(analysis["load_total"], rel=1e-6)
    # the loads: the same check in the core, node positions in m, forces in N -> kN
    spec = load_spec(str(folder / "demo.toml"))
    report = runs["solve"]
    from TrussWorkbench.headless.run import form_finding
    solution = form_finding(spec)
    result = check_spec_truss(spec, solution.V, solution.edges, solution.F)
    loads = result.loads / 1e3
    assert np.abs(force.sum(axis=0) + loads.sum(axis=0)).max() < 1e-4
    turning = np.cross(r, force).sum(axis=0) + moment.sum(axis=0) + \
        np.cross(solution.V, loads).sum(axis=0)
    assert np.abs(turning).max() < 1e-3 * np.abs(np.cross(solution.V, loads)).sum()
    horizontal = np.hypot(force[:, 0], force[:, 1])
    assert analysis["max_horizontal_reaction"] == pytest.approx(horizontal.max(), abs=1e-5)
    assert report["analysis"]["max_horizontal_reaction"] == pytest.approx(
        analysis["max_horizontal_reaction"], rel=1e-9)
    assert runs["files"]["reactions"] == str(folder / "run" / "demo-reactions.csv")


def test_the_saved_document_reopens_with_a_valid_check(runs):
    doc = FreeCAD.openDocument(runs["files"]["document"])
    try:
        check = doc.getObject("StructuralCheck")
        assert check.MaxUtilisation == pytest.approx(runs["run"]["analysis"]["max_utilisation"])
        assert check.CriticalLoadFactor == pytest.approx(
            runs["run"]["analysis"]["critical_load_factor"], rel=1e-9)
        check.touch()
        doc.recompute()
        assert check.isValid(), check.Status
        # 0.186 before the EN 1993-1-1 member design: now the class 1 tubes' plastic section
        # (M_N,Rd = M_pl,Rd (1 - n^1.7)) governs, 0.14476 (an independent recomputation of its
        # member M0213 in docs/structural-check.md)
        assert check.Status.startswith("OK: max utilisation 0.145 (M0213, EN 1993-1-1 6.2)")
        assert check.GoverningCombination == "ULS: 1.5 G + 1.5 Q"
        assert len(check.CombinationResults) == 2
        assert check.CombinationResults[0].startswith("ULS: 1.5 G + 1.5 Q: utilisation 0.145, ")
        assert check.CombinationResults[1].startswith("SLS: G + Q: deflection ")
        assert len(check.Utilisations) == 438 and len(check.Shape.Edges) == 438
        assert check.Table.get("A2") == "M0000"
        assert check.Table.get("H1") == "utilisation"
        assert float(check.Table.get(f"H{2 + int(np.argmax(check.Utilisations))}")) == \
            pytest.approx(check.MaxUtilisation, abs=1e-6)
        assert "Touched" not in check.Table.State
    finally:
        FreeCAD.closeDocument(doc.Name)


@pytest.fixture
def demo_check(runs):
    doc = FreeCAD.openDocument(runs["files"]["document"])
    yield doc, doc.getObject("StructuralCheck")
    FreeCAD.closeDocument(doc.Name)


def test_bad_input_is_one_line_in_status(demo_check):
    doc, check = demo_check
    check.SelfWeight, check.AreaLoad = False, 0.0
    check.PointLoadNodes = [0]
    check.PointLoadForces = [FreeCAD.Vector(0, 0, -5)]
    doc.recompute()
    assert not check.isValid()
    assert check.Status.startswith("Error: StructuralCheck: every load acts on a supported node")
    check.PointLoadNodes = [77, 3]
    doc.recompute()
    assert check.Status.startswith("Error: StructuralCheck: 2 PointLoadNodes but 1 "
                                   "PointLoadForces")
    check.PointLoadNodes = [77]
    check.SupportNodes = [500]
    doc.recompute()
    assert "support node 500 does not exist" in check.Status
    check.SupportNodes = []
    check.Joints = "pinned"
    doc.recompute()
    assert check.isValid(), check.Status
    assert "nearly a mechanism with pinned joints" in check.Status
    # the softest mode is ~1e6 times softer than the stiffest (6.3e5 with the flow's surface,
    # 7e5 with Newton's): far past the warning's 1e5, far from a singular 1e12
    ratios = [float(r) for w in check.Warnings
              for r in re.findall(r"stiffness ratio ([0-9.e+]+);", w)]
    assert len(ratios) == 1 and 1e5 < ratios[0] < 1e7, list(check.Warnings)


def test_make_structural_check_refuses_bad_arguments(demo_check):
    doc, _ = demo_check
    truss = doc.getObject("Truss")
    count = len(doc.Objects)
    with pytest.raises(TrussError, match="make_structural_check: material must be one of "
                       "S235, S275, S355, aluminium, custom, got 'S999'"):
        tw.make_structural_check(truss, material="S999")
    with pytest.raises(TrussError, match="make_structural_check: load_factor must be from "
                       "0.001 to 1000, got -1"):
        tw.make_structural_check(truss, load_factor=-1)
    assert len(doc.Objects) == count


@pytest.mark.skipif(calculix.ccx_path() is None, reason="CalculiX (ccx) is not installed")
def test_calculix_solver_in_the_document(demo_check):
    doc, check = demo_check
    frame_axial = np.array(check.AxialForces)
    check.Solver = "calculix"
    doc.recompute()
    assert check.isValid(), check.Status
    assert check.Status.endswith("(calculix, rigid joints)")
    assert 0 < check.CalculixDifference <= 0.03
    difference = np.abs(np.array(check.AxialForces) - frame_axial).max()
    assert difference <= 0.03 * np.abs(frame_axial).max()
    assert check.ReactionTotal == pytest.approx(check.LoadTotal, rel=1e-6)
