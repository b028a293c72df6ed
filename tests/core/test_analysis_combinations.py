"""Load cases and EN 1990 combinations (issue 23 items 1 and 4) against independent truth:
superposition against a direct solve of each combination's factored loads; a tripod's forces
and factors by hand; a bar held at both ends against E A alpha dT; the half-span loads along x
and y on a mirror-symmetric vault (half the load each, an asymmetric deflection); snow on plan
and wind against closed forms; the serviceability warning at the limit; each combination's
critical load factor against a buckling model of its own."""

import dataclasses

import numpy as np
import pytest

from TrussWorkbench.analysis import combinations as combos
from TrussWorkbench.analysis.buckling import critical_load_factor
from TrussWorkbench.analysis.check import AnalysisSettings, settings_problem, structural_check, \
    support_mask
from TrussWorkbench.analysis.frame import FrameSolver
from TrussWorkbench.analysis.loads import GRAVITY, KG_PER_M3, normal_pressure
from TrussWorkbench.analysis.materials import material
from TrussWorkbench.analysis.outputs import reaction_rows, report_section
from TrussWorkbench.analysis.sections import Section
from TrussWorkbench.core.errors import TrussError

TUBE = Section(60.0, 4.0)
S355 = material("S355")
EN1990 = AnalysisSettings(combinations="EN1990")


def symmetric_vault(n=8, length=6000.0, width=3000.0, rise=900.0):
    """A barrel vault over [0, length] x [0, width] mm, z = rise sin(pi x / length), its grid
    split by diagonals mirrored about x = length / 2 (so that the mesh is mirror-symmetric):
    V (n+1)^2 x 3, E, F; n even."""
    x, y = np.meshgrid(np.linspace(0, length, n + 1), np.linspace(0, width, n + 1))
    V = np.column_stack([x.ravel(), y.ravel(), (rise * np.sin(np.pi * x / length)).ravel()])
    F = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 2, a + n + 1
            F += [[a, b, c], [a, c, d]] if i < n // 2 else [[a, b, d], [b, c, d]]
    F = np.array(F)
    E = np.unique(np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    return V, E, F


def mirror(V, length=6000.0):
    """(n,) the node at (length - x, y) of each node."""
    key = {(round(x, 6), round(y, 6)): k for k, (x, y, _) in enumerate(V)}
    return np.array([key[(round(length - x, 6), round(y, 6))] for x, y, _ in V])


def test_the_combinations_of_every_action():
    """EN 1990 6.10 with each variable action leading, psi_0 = 0.5 (snow), 0.6 (wind,
    temperature), 0 (imposed); G favourable (1.0) too where the wind, the temperature or a
    half-span load leads;
    the roof's imposed load not with snow or wind (A1.2.1(3)); then the SLS 6.14b."""
    class Case:
        def __init__(self, z):
            self.loads = np.array([[0.0, 0.0, z]])
    cases = {name: Case(-1.0) for name in ("G", "Q", "Q_half_x", "Q_half_y", "S", "S_half_x",
                                           "S_half_y", "W", "T")}
    names = [c.name for c in combos.combinations(cases, EN1990)]
    assert names == [
        "ULS: 1.35 G + 1.5 Q + 0.9 T", "ULS: 1.35 G + 1.5 Q_half_x + 0.9 T",
        "ULS: G + 1.5 Q_half_x + 0.9 T", "ULS: 1.35 G + 1.5 Q_half_y + 0.9 T",
        "ULS: G + 1.5 Q_half_y + 0.9 T", "ULS: 1.35 G + 1.5 S + 0.9 W + 0.9 T",
        "ULS: 1.35 G + 1.5 S_half_x + 0.9 W + 0.9 T", "ULS: G + 1.5 S_half_x + 0.9 W + 0.9 T",
        "ULS: 1.35 G + 1.5 S_half_y + 0.9 W + 0.9 T", "ULS: G + 1.5 S_half_y + 0.9 W + 0.9 T",
        "ULS: 1.35 G + 0.75 S + 1.5 W + 0.9 T", "ULS: G + 0.75 S + 1.5 W + 0.9 T",
        "ULS: 1.35 G + 0.75 S + 0.9 W + 1.5 T", "ULS: G + 0.75 S + 0.9 W + 1.5 T",
        "SLS: G + Q + 0.6 T", "SLS: G + Q_half_x + 0.6 T", "SLS: G + Q_half_y + 0.6 T",
        "SLS: G + S + 0.6 W + 0.6 T", "SLS: G + S_half_x + 0.6 W + 0.6 T",
        "SLS: G + S_half_y + 0.6 W + 0.6 T", "SLS: G + 0.5 S + W + 0.6 T",
        "SLS: G + 0.5 S + 0.6 W + T"]
    # an upward imposed load: G favourable too; nothing variable: G alone
    lifting = {"G": Case(-1.0), "Q": Case(+1.0)}
    assert [c.name for c in combos.combinations(lifting, EN1990)] == [
        "ULS: 1.35 G + 1.5 Q", "ULS: G + 1.5 Q", "SLS: G + Q"]
    assert [c.name for c in combos.combinations({"G": Case(-1.0)}, EN1990)] == [
        "ULS: 1.35 G", "SLS: G"]
    # as before issue 23: one combination, every load times load_factor
    legacy = AnalysisSettings(load_factor=1.5)
    assert [(c.name, c.factor_dict) for c in combos.combinations(cases, legacy)][0] == (
        "ULS: 1.5 G + 1.5 Q + 1.5 S + 1.5 W + 1.5 T",
        {"G": 1.5, "Q": 1.5, "S": 1.5, "W": 1.5, "T": 1.5})


def tripod(height=3000.0, radius=2000.0):
    """An apex over three feet 120 degrees apart: V (4, 3), E (3, 2), the feet supported."""
    angle = np.radians([90.0, 210.0, 330.0])
    V = np.vstack([np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                                    np.zeros(3)]), [0.0, 0.0, height]])
    return V, np.array([[0, 3], [1, 3], [2, 3]])


def test_a_tripod_by_hand():
    """Pinned legs of length L = sqrt(r^2 + h^2): a vertical load V on the apex gives each leg
    N = -V L / (3 h).  G on the apex: half of each leg's weight, 3 w L / 2 with w = rho g A;
    Q: a 10 kN point load.  ULS 1.35 G + 1.5 Q and SLS G + Q by hand."""
    V, E = tripod()
    L = np.hypot(2000.0, 3000.0)
    settings = dataclasses.replace(EN1990, joints="pinned", supports="pinned",
                                   support_nodes=(0, 1, 2), point_loads=((3, 0.0, 0.0, -10.0),))
    result = structural_check(V, E, np.zeros((0, 3)), TUBE, settings)
    w = S355.density * KG_PER_M3 * GRAVITY * TUBE.area
    G, Q = 1.5 * w * L, 10000.0
    uls, sls = result.combinations
    assert uls.combination.name == "ULS: 1.35 G + 1.5 Q" and sls.combination.name == "SLS: G + Q"
    np.testing.assert_allclose(uls.axial, -(1.35 * G + 1.5 * Q) * L / (3 * 3000.0), rtol=1e-9)
    np.testing.assert_allclose(sls.axial, -(G + Q) * L / (3 * 3000.0), rtol=1e-9)
    # EN 1993-1-1 by hand (a pinned leg: no moment, L_cr = L, the global mode's length being
    # shorter): 60 x 4 class 1 (d/t 15 <= 50 x 235 / 355), cold-formed curve c (alpha 0.49),
    # 6.61 = |N| / (chi A fy): 0.170332 (an independent script gave 0.17033154069629336)
    N_Ed = (1.35 * G + 1.5 * Q) * L / (3 * 3000.0)
    slenderness = np.sqrt(TUBE.area * 355.0 / (np.pi ** 2 * 210000.0 * TUBE.second_moment
                                                / L ** 2))
    phi = 0.5 * (1 + 0.49 * (slenderness - 0.2) + slenderness ** 2)
    chi = 1 / (phi + np.sqrt(phi ** 2 - slenderness ** 2))
    np.testing.assert_allclose(result.utilisation, N_Ed / (chi * TUBE.area * 355.0), rtol=1e-12)
    assert result.utilisation[0] == pytest.approx(0.17033154069629336, rel=1e-12)
    assert list(result.governing) == ["6.61"] * 3 and result.summary["buckling_curve"] == "c"
    s = result.summary
    assert s["governing_combination"] == "ULS: 1.35 G + 1.5 Q"
    assert s["load_total"] == pytest.approx((1.35 * 3 * w * L + 1.5 * Q) / 1e3, rel=1e-9)
    entry = s["combinations"][0]
    assert entry["factors"] == {"G": 1.35, "Q": 1.5}
    assert entry["max_utilisation"] == pytest.approx(s["max_utilisation"], rel=1e-12)
    assert s["combinations"][1]["max_utilisation"] is None


@pytest.mark.parametrize("name, alpha", [("S355", 12e-6), ("aluminium", 23e-6)])
def test_a_bar_held_at_both_ends_is_pressed_by_E_A_alpha_dT(name, alpha):
    """Two members in a line, both ends fixed, 30 K warmer: N = -E A alpha dT in both, the
    supports push back with as much, the middle node stays; ULS 1.5 T, SLS T."""
    metal = material(name)
    V = np.array([[0.0, 0, 0], [1500.0, 0, 0], [3000.0, 0, 0]])
    E = np.array([[0, 1], [1, 2]])
    settings = dataclasses.replace(EN1990, material=name, self_weight=False, temperature=30.0,
                                   support_nodes=(0, 2), buckling=False)
    result = structural_check(V, E, np.zeros((0, 3)), TUBE, settings)
    N = -metal.E * TUBE.area * alpha * 30.0
    uls, sls = result.combinations
    assert (uls.combination.name, sls.combination.name) == ("ULS: 1.5 T", "SLS: T")
    np.testing.assert_allclose(sls.axial, [N, N], rtol=1e-12)
    np.testing.assert_allclose(uls.axial, [1.5 * N, 1.5 * N], rtol=1e-12)
    np.testing.assert_allclose(sls.reaction[[0, 2], 0], [-N, N], rtol=1e-12)
    assert np.abs(sls.displacement).max() < 1e-9 * 3000.0
    assert result.summary["load_total"] == 0.0


def test_a_cantilever_bar_heated_grows_alpha_dT_L_without_force():
    V = np.array([[0.0, 0, 0], [0, 0, 1000.0], [0, 0, 2000.0]])
    E = np.array([[0, 1], [1, 2]])
    settings = dataclasses.replace(EN1990, self_weight=False, temperature=-40.0,
                                   support_nodes=(0,), buckling=False)
    sls = structural_check(V, E, np.zeros((0, 3)), TUBE, settings).combinations[1]
    assert sls.displacement[2, 2] == pytest.approx(12e-6 * -40.0 * 2000.0, rel=1e-9)
    assert np.abs(sls.axial).max() < 1e-9 * S355.E * TUBE.area * 12e-6 * 40.0


def test_superposition_is_the_direct_solve_of_each_combination():
    """Each combination's displacements, reactions, axial forces and moments against one
    FrameSolver.solve of its factored loads (to 1e-10 of the largest)."""
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, area_load=0.6, snow=1.2, pressure=-0.4,
                                   point_loads=((40, 1.0, -2.0, -5.0),), buckling=False)
    result = structural_check(V, E, F, TUBE, settings)
    assert len(result.combinations) == 12 + 7   # W and the half spans lead with 1.35 and 1.0 G
    fixed = support_mask(len(V), F, settings, "vault")
    solver = FrameSolver(V, E, TUBE, S355, fixed)
    cases = combos.load_cases(V, E, F, TUBE, S355, settings)
    assert list(cases) == ["G", "Q", "Q_half_x", "Q_half_y", "S", "S_half_x", "S_half_y",
                           "W"]
    for combination in result.combinations:
        loads = sum(f * cases[c].loads for c, f in combination.combination.factors)
        direct = solver.solve(loads)
        for mine, theirs in ((combination.displacement, direct.displacement[:, :3]),
                             (combination.reaction, direct.reaction),
                             (combination.axial, direct.axial),
                             (combination.moment, direct.moment),
                             (combination.loads, loads)):
            assert np.abs(mine - theirs).max() <= 1e-10 * np.abs(theirs).max()


def test_half_the_span_carries_half_the_load_and_deflects_asymmetrically():
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, self_weight=False, area_load=1.0, snow=1.0,
                                   buckling=False)
    cases = combos.load_cases(V, E, F, TUBE, S355, settings)
    for uniform in ("Q", "S"):
        whole = cases[uniform].loads[:, 2].sum()
        for axis, middle in ((0, 3000.0), (1, 1500.0)):
            half = cases[f"{uniform}_half_{'xy'[axis]}"].loads[:, 2]
            assert half.sum() == pytest.approx(0.5 * whole, rel=1e-12)
            assert V[half != 0, axis].max() <= middle + 1e-9     # the low side of the middle
    by_name = {r.combination.name: r for r in structural_check(V, E, F, TUBE,
                                                                 settings).combinations}
    other = mirror(V)
    uniform = by_name["SLS: S"].displacement[:, 2]
    half = by_name["SLS: S_half_x"].displacement[:, 2]
    assert np.abs(uniform - uniform[other]).max() < 1e-9 * np.abs(uniform).max()
    assert np.abs(half - half[other]).max() > 0.3 * np.abs(half).max()


def test_snow_is_on_plan_and_wind_normal_to_the_surface():
    """Snow s on the vault's plan, 6 m x 3 m: 18 s kN down whatever its curvature (the area
    load on the larger surface is more); a wind pressure p normal to it: the area vectors of
    a surface over a plane outline sum to the outline's, so 18 p kN down, nothing sideways."""
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, self_weight=False, area_load=1.0, snow=0.8,
                                   pressure=-0.5, half_span=False)
    cases = combos.load_cases(V, E, F, TUBE, S355, settings)
    assert cases["S"].loads.sum(axis=0) == pytest.approx([0, 0, -18.0 * 0.8 * 1e3], abs=1e-6)
    assert -cases["Q"].loads[:, 2].sum() > 1.05 * 18.0e3
    np.testing.assert_allclose(cases["W"].loads, normal_pressure(V, F, -0.5))
    assert cases["W"].loads.sum(axis=0) == pytest.approx([0, 0, +18.0 * 0.5 * 1e3], abs=1e-6)


def test_the_deflection_limit_warns_exactly_past_span_over_limit():
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, snow=2.0, buckling=False)
    first = structural_check(V, E, F, TUBE, settings).summary
    assert first["span"] == pytest.approx(6000.0)
    assert first["max_deflection_sls"] == pytest.approx(max(
        c["max_deflection"] for c in first["combinations"] if c["kind"] == "SLS"))
    ratio = first["span"] / first["max_deflection_sls"]      # the limit the deflection meets
    for limit, warned in ((ratio * 0.999, False), (ratio * 1.001, True)):
        result = structural_check(V, E, F, TUBE,
                                  dataclasses.replace(settings, deflection_limit=limit))
        assert any("exceeds span /" in w for w in result.warnings) is warned
        assert result.summary["deflection_allowed"] == pytest.approx(6000.0 / limit)


def test_each_combination_has_its_own_critical_load_factor():
    """alpha_cr of every ULS combination against a buckling model built for its forces alone
    (the shared one condenses the members' middle nodes onto the frame's factors); the
    top-level factor is the smallest, the top-level utilisation the largest."""
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, snow=1.5, pressure=-0.6, temperature=25.0)
    result = structural_check(V, E, F, TUBE, settings)
    fixed = support_mask(len(V), F, settings, "vault")
    ultimate = [r for r in result.combinations if r.combination.kind == "ULS"]
    for r in ultimate:
        alone, _ = critical_load_factor(V, E, TUBE, S355, fixed, r.axial)
        assert r.critical_load_factor == pytest.approx(alone, rel=1e-8)
    s = result.summary
    assert s["critical_load_factor"] == min(r.critical_load_factor for r in ultimate)
    assert s["max_utilisation"] == pytest.approx(max(r.max_utilisation for r in ultimate))
    assert s["max_deflection"] == pytest.approx(max(r.max_deflection for r in ultimate))
    governing = next(r for r in ultimate if r.combination.name == s["governing_combination"])
    assert governing.max_utilisation == pytest.approx(s["max_utilisation"])
    # each combination's member design takes its own alpha_cr into the global buckling
    # lengths: L_cr = max(L, pi sqrt(E I / (alpha_cr |N|))) of its compressed members
    EI = S355.E * TUBE.second_moment
    for r in ultimate:
        pressed = r.axial < 0
        own = np.pi * np.sqrt(EI / (r.critical_load_factor * -r.axial[pressed]))
        length = np.linalg.norm(V[E[pressed, 1]] - V[E[pressed, 0]], axis=1)
        np.testing.assert_allclose(r.checks.buckling_length[pressed], np.maximum(length, own),
                                   rtol=1e-12)
    assert len({r.critical_load_factor for r in ultimate}) > 1
    # the envelope: each member's utilisation is its largest over the ULS combinations
    np.testing.assert_allclose(result.utilisation, np.max([r.checks.utilisation
                                                           for r in ultimate], axis=0))


def test_the_report_and_the_reactions_of_every_combination():
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, snow=1.0, buckling=False)
    result = structural_check(V, E, F, TUBE, settings)
    section = report_section(result, 1000.0)            # a spec in m
    assert section["span"] == pytest.approx(6.0)
    assert [c["max_deflection"] * 1000 for c in section["combinations"]] == pytest.approx(
        [r.max_deflection for r in result.combinations])
    rows = reaction_rows(result, V / 1000.0)
    supported = int(result.supported.sum())
    assert len(rows) == supported * len(result.combinations)
    governing = [row for row in rows if row[4] == result.summary["governing_combination"]]
    force = np.array([row[5:8] for row in governing], dtype=float)
    np.testing.assert_allclose(force.sum(axis=0), result.summary["reaction_sum"], atol=1e-4)


def test_the_settings_that_do_not_go_together_are_refused():
    names = {key: f"analysis.{key}" for key in ("load_factor", "combinations", "temperature",
                                                 "solver", "material")}
    assert settings_problem(dataclasses.replace(EN1990, load_factor=1.5), names) == (
        'analysis.load_factor applies with analysis.combinations = "load_factor" only '
        '("EN1990" takes gamma_G and gamma_Q); leave it at 1')
    assert settings_problem(AnalysisSettings(temperature=10.0, solver="calculix"), names) \
        .startswith('analysis.temperature needs analysis.solver = "frame"')
    V, E = tripod()
    with pytest.raises(TrussError, match="no load; set self_weight, an area_load, snow"):
        structural_check(V, E, np.zeros((0, 3)), TUBE, dataclasses.replace(
            EN1990, self_weight=False, support_nodes=(0, 1, 2)))


def test_partial_factors_of_zero_leave_no_empty_combination():
    """gamma_Q = 0 drops the variable actions: the combinations left are G's alone, once;
    without G nothing is left, which is refused in one line."""
    V, E = tripod()
    settings = dataclasses.replace(EN1990, gamma_Q=0.0, support_nodes=(0, 1, 2),
                                   point_loads=((3, 0.0, 0.0, -10.0),))
    result = structural_check(V, E, np.zeros((0, 3)), TUBE, settings)
    assert [r.combination.name for r in result.combinations] == ["ULS: 1.35 G", "SLS: G + Q"]
    with pytest.raises(TrussError, match="every ULS combination is empty"):
        structural_check(V, E, np.zeros((0, 3)), TUBE,
                         dataclasses.replace(settings, self_weight=False))


def test_the_progress_names_each_combination_and_a_cancel_stops_between_them():
    from TrussWorkbench.core.errors import SolveCancelled
    V, E, F = symmetric_vault()
    settings = dataclasses.replace(EN1990, snow=1.0, half_span=False)   # one ULS: G + S
    seen = []
    structural_check(V, E, F, TUBE, settings, progress=lambda f, m: seen.append(m))
    assert [m for m in seen if "buckling" in m] == ["frame: linear buckling"]
    settings = dataclasses.replace(settings, pressure=-0.5)              # S; W twice: 3 ULS
    seen.clear()
    with pytest.raises(SolveCancelled):
        structural_check(V, E, F, TUBE, settings, progress=lambda f, m: seen.append(m),
                         cancel=lambda: "combination 2 of 3" in (seen[-1] if seen else ""))
    assert seen[-1] == "frame: linear buckling, combination 2 of 3"
