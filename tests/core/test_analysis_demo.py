"""The demo roof (163 nodes, 438 members, D60x4 tubes, 1 kN/m^2 plus self weight): equilibrium
and the frame against CalculiX, a second program."""

import os

import numpy as np
import pytest

from TrussWorkbench.analysis import calculix
from TrussWorkbench.analysis.check import AnalysisSettings, structural_check, support_mask
from TrussWorkbench.analysis.frame import FrameSolver
from TrussWorkbench.analysis.sections import Section
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TUBE = Section(60.0, 4.0)
SETTINGS = AnalysisSettings(material="S355", area_load=1.0)


@pytest.fixture(scope="module")
def demo():
    solution = solve_spec(load_spec(os.path.join(ROOT, "examples", "demo.toml")))
    return np.asarray(solution.V) * 1000.0, solution.edges, solution.F


def test_demo_reactions_balance_the_loads(demo):
    V, E, F = demo
    assert (len(V), len(E)) == (163, 438)
    result = structural_check(V, E, F, TUBE, SETTINGS, name="demo")
    s = result.summary
    # 1 kN/m^2 on the surface's area plus 7850 kg/m^3 * 9.81 * A * total member length
    length = np.linalg.norm(V[E[:, 1]] - V[E[:, 0]], axis=1).sum()
    assert s["loads"]["self_weight"] == pytest.approx(7850 * 9.81 * TUBE.area * length * 1e-12)
    assert s["loads"]["area_load"] == pytest.approx(s["loads"]["loaded_area"])
    assert s["load_total"] == pytest.approx(138.33, abs=0.01)
    total = result.loads.sum(axis=0) + result.reaction.sum(axis=0)
    assert np.all(np.abs(total) <= 1e-9 * np.abs(result.loads).sum())
    assert s["reaction_total"] == pytest.approx(s["load_total"], rel=1e-9)
    # moments balance too: the sum of r x (load + reaction) about the origin
    torque = np.cross(V, result.loads + result.reaction).sum(axis=0)
    frame = FrameSolver(V, E, TUBE, SETTINGS.material_object(),
                        support_mask(len(V), F, SETTINGS, "demo")).solve(result.loads)
    torque += frame.reaction[:, 3:].sum(axis=0)
    assert np.all(np.abs(torque) <= 1e-9 * np.abs(np.cross(V, result.loads)).sum())
    assert s["members_over_1"] == 0 and 0 < s["max_utilisation"] < 1


def test_load_factor_scales_everything(demo):
    V, E, F = demo
    one = structural_check(V, E, F, TUBE, SETTINGS, name="demo")
    factored = structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0, load_factor=1.5),
                                name="demo")
    assert np.allclose(factored.axial, 1.5 * one.axial, rtol=1e-9, atol=1e-9)
    assert factored.summary["max_deflection"] == pytest.approx(
        1.5 * one.summary["max_deflection"])


@pytest.mark.skipif(calculix.ccx_path() is None,
                    reason="CalculiX (ccx) is not installed: apt-get install calculix-ccx")
def test_demo_frame_matches_calculix(demo):
    V, E, F = demo
    frame = structural_check(V, E, F, TUBE, SETTINGS, name="demo")
    ccx = structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0, solver="calculix"),
                           name="demo")
    agreement = ccx.summary["calculix"]
    largest = np.abs(frame.axial).max()
    assert np.abs(ccx.axial - frame.axial).max() <= 0.03 * largest
    assert agreement["axial_max_difference"] <= 0.03
    assert agreement["max_deflection_calculix"] == pytest.approx(
        frame.summary["max_deflection"], rel=0.05)
    assert ccx.summary["reaction_total"] == pytest.approx(frame.summary["load_total"], rel=1e-6)
    assert np.corrcoef(ccx.axial, frame.axial)[0, 1] > 0.999


def test_missing_ccx_is_one_clear_error(demo, monkeypatch):
    V, E, F = demo
    monkeypatch.setattr(calculix.shutil, "which", lambda name: None)
    with pytest.raises(calculix.TrussError, match="demo: solver calculix needs the CalculiX "
                       "program `ccx`, which is not installed"):
        structural_check(V, E, F, TUBE, AnalysisSettings(solver="calculix"), name="demo")


def test_deck_is_the_same_model(tmp_path):
    """A two-member cantilever: the deck's nodes, B32R pieces, supports and loads."""
    V = np.array([[0, 0, 0], [1000, 0, 0], [2000, 0, 0]], float)
    E = np.array([[0, 1], [1, 2]])
    fixed = np.zeros((3, 6), bool)
    fixed[0] = True
    P = np.zeros((3, 3))
    P[2, 2] = -1000.0
    material = SETTINGS.material_object()
    text = open(calculix.write_deck(tmp_path / "t.inp", V, E, TUBE, material, fixed, P)).read()
    assert "TYPE=B32R" in text and "SECTION=PIPE\n30, 4\n0, 1, 0" in text
    # member k is elements 2k+1, 2k+2: end, quarter, middle | middle, three quarters, end
    assert "\n1, 1, 4, 5\n2, 5, 6, 2\n3, 2, 7, 8\n4, 8, 9, 3\n" in text
    assert "\n5, 500, 0, 0\n" in text
    assert "1, 1, 1\n1, 2, 2\n1, 3, 3\n1, 4, 4\n1, 5, 5\n1, 6, 6\n" in text
    assert "*CLOAD\n3, 3, -1000\n" in text


@pytest.mark.skipif(calculix.ccx_path() is None, reason="CalculiX (ccx) is not installed")
def test_calculix_reports_progress_and_stops_on_cancel(demo):
    V, E, F = demo
    seen = []
    settings = AnalysisSettings(area_load=1.0, solver="calculix")
    structural_check(V, E, F, TUBE, settings, name="demo",
                     progress=lambda fraction, message: seen.append((fraction, message)))
    # the frame's five stages in the first tenth (its size first), then CalculiX's from 0.1
    assert seen[0][1].startswith("frame: 163 nodes, 978 unknowns") and seen[0][0] < 0.1
    ccx = [fraction for fraction, message in seen if message.startswith("CalculiX")]
    assert ccx[0] == pytest.approx(0.1) and seen[-1][0] == 1.0
    assert seen[-1][1].startswith("CalculiX done in")
    assert all(a <= b for (a, _), (b, _) in zip(seen, seen[1:]))
    from TrussWorkbench.core.errors import SolveCancelled
    with pytest.raises(SolveCancelled, match="structural check cancelled"):
        structural_check(V, E, F, TUBE, settings, name="demo", cancel=lambda: True)
    asked = []

    def after_the_frame():          # the frame's five stages pass, then ccx is stopped
        asked.append(1)
        return len(asked) > 5
    with pytest.raises(SolveCancelled, match="CalculiX stopped"):
        structural_check(V, E, F, TUBE, settings, name="demo", cancel=after_the_frame)


@pytest.mark.skipif(calculix.ccx_path() is None, reason="CalculiX (ccx) is not installed")
def test_pinned_demo_in_calculix_is_the_same_truss(demo):
    """Bars are exact in both programs: T3D2 and the pinned frame agree to round-off, also on
    a model near a mechanism (and the frame warns about it)."""
    V, E, F = demo
    settings = AnalysisSettings(area_load=1.0, joints="pinned", solver="calculix")
    result = structural_check(V, E, F, TUBE, settings, name="demo")
    assert result.summary["calculix"]["axial_max_difference"] < 1e-5
    assert result.summary["calculix"]["max_deflection_calculix"] == pytest.approx(
        result.summary["calculix"]["max_deflection_frame"], rel=1e-5)
    assert any("nearly a mechanism" in w for w in result.warnings)


@pytest.mark.skipif(calculix.ccx_path() is None, reason="CalculiX (ccx) is not installed")
@pytest.mark.parametrize("section", [TUBE, Section(40.0)])
def test_calculix_cantilever_tip_deflection(section):
    """ccx's PIPE and CIRC sections against PL^3/3EI (its quadratic beams: within 2 %)."""
    L, n, P = 3000.0, 7, 1000.0
    V = np.outer(np.linspace(0, L, n), np.array([1.0, 0.3, 0.2]) / np.linalg.norm([1, 0.3, 0.2]))
    E = np.c_[np.arange(n - 1), np.arange(1, n)]
    fixed = np.zeros((n, 6), bool)
    fixed[0] = True
    loads = np.zeros((n, 3))
    loads[-1, 2] = -P
    material = SETTINGS.material_object()
    ccx = calculix.run_ccx(V, E, section, material, fixed, loads)
    axis = V[-1] / L
    across = np.array([0, 0, -1.0]) - axis * -axis[2]       # the load's part across the axis
    exact = P * np.linalg.norm(across) * L ** 3 / (3 * material.E * section.second_moment)
    tip = ccx.displacement[-1] - (ccx.displacement[-1] @ axis) * axis
    assert np.linalg.norm(tip) == pytest.approx(exact, rel=0.02)
