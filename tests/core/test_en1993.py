"""EN 1993-1-1 member design (analysis/design.py) against hand computations: the section
classes at their limits (Table 5.2), the buckling curves (Table 6.2), a beam-column's 6.61 and
6.62 with the Annex B factors, C_my from the frame's end moments (Table B.3), the cantilever
strut's buckling length from the global mode, the partial factors, the node spheres' weight."""

import math
import os

import numpy as np
import pytest

from TrussWorkbench.analysis.check import AnalysisSettings, structural_check
from TrussWorkbench.analysis.design import (class_problem, design_members, end_moments,
                                            equivalent_moment_factor, member_checks,
                                            section_class)
from TrussWorkbench.analysis.frame import FrameSolver
from TrussWorkbench.analysis.materials import PRESETS, material
from TrussWorkbench.analysis.sections import Section
from TrussWorkbench.core.errors import TrussError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
S355 = PRESETS["S355"]
TUBE = Section(60.0, 4.0)


def by_hand_tube(D, t, L, fy, alpha, N, M, C, plastic=True, E=210000.0):
    """Every step of 6.3.3 / Annex B written out with math (no numpy, no project code)."""
    A = math.pi * ((D / 2) ** 2 - (D / 2 - t) ** 2)
    I = math.pi / 4 * ((D / 2) ** 4 - (D / 2 - t) ** 4)
    W = (D ** 3 - (D - 2 * t) ** 3) / 6 if plastic else I / (D / 2)
    N_cr = math.pi ** 2 * E * I / L ** 2
    lam = math.sqrt(A * fy / N_cr)
    phi = 0.5 * (1 + alpha * (lam - 0.2) + lam ** 2)
    chi = min(1.0, 1 / (phi + math.sqrt(phi ** 2 - lam ** 2)))
    n = N / (chi * A * fy)
    if plastic:
        k_yy = C * min(1 + (lam - 0.2) * n, 1 + 0.8 * n)
        k_zy = 0.6 * k_yy
    else:
        k_yy = C * min(1 + 0.6 * lam * n, 1 + 0.6 * n)
        k_zy = 0.8 * k_yy
    return {"A": A, "I": I, "W": W, "N_cr": N_cr, "lambda": lam, "chi": chi, "k_yy": k_yy,
            "6.61": n + k_yy * M / (W * fy), "6.62": n + k_zy * M / (W * fy)}


def test_beam_column_by_hand_class_1():
    """D60x4 S355 (d/t 15 <= 50 eps^2 = 33.1: class 1), L = 1500 mm, cold-formed (curve c,
    alpha 0.49), N_Ed = 100 kN compression, end moments 2 and 1 kNm bending it in single
    curvature: psi = 0.5, C_my = 0.6 + 0.4 psi = 0.8.
    A = 703.717 mm^2, I = 277264 mm^4, W_pl = 12565.3 mm^3, N_cr = 255.406 kN,
    lambda = sqrt(A fy / N_cr) = 0.98900, phi = 0.5 (1 + 0.49 x 0.78900 + 0.97813) = 1.18237,
    chi = 1 / (1.18237 + sqrt(1.39800 - 0.97813)) = 0.54635, n = 100 / (chi A fy) = 0.73267,
    k_yy = 0.8 min(1 + 0.789 n, 1 + 0.8 n) = 1.26246, M / (W_pl fy) = 0.448361,
    6.61 = 0.73267 + 1.26246 x 0.448361 = 1.29871, 6.62 = 0.73267 + 0.6 x 0.56604 = 1.07229."""
    hand = by_hand_tube(60.0, 4.0, 1500.0, 355.0, 0.49, 100e3, 2e6, 0.8)
    for key, value in {"A": 703.717, "I": 277264.4, "W": 12565.33, "N_cr": 255405.7,
                       "lambda": 0.98900, "chi": 0.54635, "k_yy": 1.26246, "6.61": 1.29871,
                       "6.62": 1.07229}.items():
        assert hand[key] == pytest.approx(value, rel=2e-5), key
    ends = np.array([[[2e6, 0.0], [1e6, 0.0]]])            # the internal moment at a and b
    C = equivalent_moment_factor(ends)
    assert C[0] == pytest.approx(0.8, rel=1e-12)
    checks = member_checks(np.array([-100e3]), np.array([2e6]), np.array([1500.0]), TUBE,
                           S355, moment_factor=C)
    assert checks.section_class == 1 and checks.curve == "c"
    assert checks.slenderness[0] == pytest.approx(hand["lambda"], rel=1e-9)
    assert checks.chi[0] == pytest.approx(hand["chi"], rel=1e-9)
    assert checks.k_yy[0] == pytest.approx(hand["k_yy"], rel=1e-9)
    assert checks.eq_6_61[0] == pytest.approx(hand["6.61"], rel=1e-9)
    assert checks.eq_6_62[0] == pytest.approx(hand["6.62"], rel=1e-9)
    assert checks.utilisation[0] == pytest.approx(hand["6.61"], rel=1e-9)
    assert checks.governing[0] == 1                                     # "6.61"


def test_beam_column_by_hand_class_3():
    """D60x1.2 S355: d/t 50 between 70 eps^2 = 46.3 and 90 eps^2 = 59.6: class 3, elastic
    W and k_yy = C_my (1 + 0.6 lambda n) <= C_my (1 + 0.6 n), k_zy = 0.8 k_yy; L = 1000 mm,
    hot-finished (curve a), 20 kN, 0.5 kNm, C_my 1 (no factor given: uniform moment)."""
    tube = Section(60.0, 1.2)
    assert section_class(tube, S355)[0] == 3
    hand = by_hand_tube(60.0, 1.2, 1000.0, 355.0, 0.21, 20e3, 0.5e6, 1.0, plastic=False)
    checks = member_checks(np.array([-20e3]), np.array([0.5e6]), np.array([1000.0]), tube,
                           S355, manufacture="hot-finished")
    assert checks.curve == "a"
    assert checks.eq_6_61[0] == pytest.approx(hand["6.61"], rel=1e-9)
    assert checks.eq_6_62[0] == pytest.approx(hand["6.62"], rel=1e-9)
    # the cross-section: the linear elastic sum N / (A fy) + M / (W_el fy)
    assert checks.section[0] == pytest.approx(20e3 / (tube.area * 355)
                                              + 0.5e6 / (tube.elastic_modulus * 355), rel=1e-12)


def test_plastic_cross_section_of_a_tube():
    """Class 1 tube in tension and bending: M_N,Rd = M_pl,Rd (1 - n^1.7); the utilisation is
    the load factor u to that surface: M / u = M_pl (1 - (N / (u N_pl))^1.7)."""
    N, M = 100e3, 2e6
    checks = member_checks(np.array([N]), np.array([M]), np.array([1000.0]), TUBE, S355)
    u = checks.utilisation[0]
    N_pl, M_pl = TUBE.area * 355, 12565.333333333334 * 355
    assert M / u == pytest.approx(M_pl * (1 - (N / (u * N_pl)) ** 1.7), rel=1e-12)
    assert checks.eq_6_61[0] == 0 and checks.governing[0] == 0      # tension: "6.2"
    pure = member_checks(np.array([N, 0.0]), np.array([0.0, M]), np.array([1000.0] * 2), TUBE,
                         S355)
    assert pure.utilisation == pytest.approx([N / N_pl, M / M_pl], rel=1e-12)


@pytest.mark.parametrize("fy", [235.0, 355.0])
@pytest.mark.parametrize("limit, cls", [(50.0, 1), (70.0, 2), (90.0, 3)])
def test_class_limits(fy, limit, cls):
    """d/t just below and above 50, 70, 90 eps^2 (Table 5.2, eps^2 = 235 / fy)."""
    steel = material("custom", 210000.0, 81000.0, 7850.0, fy)
    ratio = limit * 235.0 / fy
    below, above = Section(ratio * 2.0 * (1 - 1e-9), 2.0), Section(ratio * 2.0 * (1 + 1e-9), 2.0)
    assert section_class(below, steel)[0] == cls
    assert section_class(above, steel)[0] == cls + 1
    assert class_problem(below, steel) == ""
    assert (class_problem(above, steel) != "") == (cls == 3)


def test_class_4_refused_before_the_solve():
    """The review's 100 x 1 tube (d/t 100 > 90 eps^2 = 59.6 in S355) was passed; now one line
    names the diameter, wall and limit and the wall that would do."""
    V = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1000.0]])
    settings = AnalysisSettings(support_nodes=(0,), self_weight=False,
                                point_loads=((1, 1.0, 0.0, -10.0),))
    with pytest.raises(TrussError) as error:
        structural_check(V, [[0, 1]], np.zeros((0, 3)), Section(100.0, 1.0), settings,
                         name="strut")
    message = str(error.value)
    assert message == ("strut: truss diameter 100 mm and wall 1 mm make a class 4 tube (EN "
                       "1993-1-1 Table 5.2: d/t = 100 > 90 eps^2 = 59.6 for fy 355 MPa); the "
                       "check has no effective section for its local buckling: give a wall of "
                       "at least 1.68 mm or a smaller truss diameter")
    assert section_class(Section(100.0), S355)[0] == 1                  # a rod


def test_aluminium_classes_after_en_1999():
    """EN 1999-1-1 Table 6.2 (class A, no welds): beta = 3 sqrt(D/t) <= 11, 16, 22 eps,
    eps = sqrt(250 / 240): D/t 15 -> beta 11.6 class 2; D/t 60 -> beta 23.2 > 22.45 class 4."""
    alu = PRESETS["aluminium"]
    assert section_class(Section(60.0, 4.0), alu)[0] == 2
    assert section_class(Section(60.0, 1.0), alu)[0] == 4
    assert "EN 1999-1-1 Table 6.2" in class_problem(Section(60.0, 1.0), alu)


def test_buckling_curves_on_the_demo_member():
    """The demo's D60x4 of about 1 m: lambda 0.6593; curve a chi 0.866, curve c 0.750 (the
    review's numbers): chi = 1 / (phi + sqrt(phi^2 - lambda^2)), phi = 0.5 (1 + alpha
    (lambda - 0.2) + lambda^2)."""
    length, axial, moment = np.array([1000.0]), np.array([-100e3]), np.array([0.0])
    hot = member_checks(axial, moment, length, TUBE, S355, manufacture="hot-finished")
    cold = member_checks(axial, moment, length, TUBE, S355, manufacture="cold-formed")
    assert hot.slenderness[0] == pytest.approx(0.6593, abs=1e-4)
    assert hot.chi[0] == pytest.approx(0.866, abs=1e-3) and hot.curve == "a"
    assert cold.chi[0] == pytest.approx(0.750, abs=1e-3) and cold.curve == "c"
    # S460 hot-finished: curve a0 (alpha 0.13); a rod: curve c whatever its manufacture
    s460 = material("custom", 210000.0, 81000.0, 7850.0, 460.0)
    assert member_checks(axial, moment, length, TUBE, s460,
                         manufacture="hot-finished").curve == "a0"
    assert member_checks(axial, moment, length, Section(40.0), S355,
                         manufacture="hot-finished").curve == "c"


def test_partial_factors_scale_the_utilisation():
    """N / (N_Rk / gamma_M0) in tension and N / (chi N_Rk / gamma_M1) in compression without
    moment scale exactly with their factor; the plastic cross-section ratio with moment too."""
    axial, moment = np.array([50e3, -50e3, 30e3]), np.array([0.0, 0.0, 1e6])
    length = np.array([1000.0] * 3)
    one = member_checks(axial, moment, length, TUBE, S355)
    m0 = member_checks(axial, moment, length, TUBE, S355, gamma_M0=1.25)
    m1 = member_checks(axial, moment, length, TUBE, S355, gamma_M1=1.1)
    assert m0.utilisation[[0, 2]] == pytest.approx(1.25 * one.utilisation[[0, 2]], rel=1e-12)
    assert m0.eq_6_61[1] == one.eq_6_61[1]
    assert m1.utilisation[1] == pytest.approx(1.1 * one.utilisation[1], rel=1e-12)
    assert m1.utilisation[0] == one.utilisation[0]


def beam(points, fixed_nodes, loads):
    """A straight line of members along x (points in mm), fixed at ``fixed_nodes``."""
    V = np.column_stack([points, np.zeros(len(points)), np.zeros(len(points))])
    E = np.column_stack([np.arange(len(points) - 1), np.arange(1, len(points))])
    settings = AnalysisSettings(support_nodes=tuple(fixed_nodes), self_weight=False,
                                point_loads=tuple(loads), buckling=False)
    return structural_check(V, E, np.zeros((0, 3)), TUBE, settings, name="beam")


def test_moment_factor_from_the_frame():
    """Table B.3 from the frame's end moments: a cantilever under a tip load (psi = 0): 0.6;
    a fixed-fixed beam under a middle load, each half from -PL/8 to +PL/8 (psi = -1): 0.4; the
    middle third of a fixed-fixed beam under two equal loads at its thirds, uniform moment
    (psi = +1): 1.0 (the sign of the frame's end moments read right)."""
    cases = [([0.0, 2000.0], [0], [(1, 0.0, 0.0, -1.0)], [0.6]),
             ([0.0, 1000.0, 2000.0], [0, 2], [(1, 0.0, 0.0, -1.0)], [0.4, 0.4]),
             ([0.0, 1000.0, 2000.0, 3000.0], [0, 3], [(1, 0.0, 0.0, -1.0), (2, 0.0, 0.0, -1.0)],
              [None, 1.0, None])]
    for points, supports, loads, expected in cases:
        result = beam(points, supports, loads)
        n = len(points)
        fixed = np.zeros((n, 6), bool)
        fixed[supports] = True
        P = np.zeros((n, 3))
        for node, fx, fy, fz in loads:
            P[node] = (fx * 1e3, fy * 1e3, fz * 1e3)
        V = np.column_stack([points, np.zeros(n), np.zeros(n)])
        frame = FrameSolver(V, result.E, TUBE, S355, fixed).solve(P)
        C = equivalent_moment_factor(end_moments(frame.end_forces))
        for k, value in enumerate(expected):
            if value is not None:
                assert C[k] == pytest.approx(value, abs=1e-9), (points, k)


def test_biaxial_moments_combine_on_a_round_section():
    """End moments at right angles: psi = 0 along the larger, the other 0.6 of its own:
    C_my |M_1| = sqrt((0.6 |M_1|)^2 + (0.6 |M_2|)^2)."""
    C = equivalent_moment_factor(np.array([[[3.0, 0.0], [0.0, 4.0]]]))
    assert C[0] == pytest.approx(math.hypot(0.6 * 4, 0.6 * 3) / 4, rel=1e-12)


def strut(members, height=3000.0, settings=None):
    """A vertical tube of ``members`` members, fixed at its foot, free at its top, 10 kN down
    on the top."""
    V = np.column_stack([np.zeros(members + 1), np.zeros(members + 1),
                         np.linspace(0.0, height, members + 1)])
    E = np.column_stack([np.arange(members), np.arange(1, members + 1)])
    given = {"support_nodes": (0,), "self_weight": False,
             "point_loads": ((members, 0.0, 0.0, -10.0),), **(settings or {})}
    return structural_check(V, E, np.zeros((0, 3)), TUBE, AnalysisSettings(**given),
                            name="strut")


@pytest.mark.parametrize("members", [1, 3])
def test_cantilever_strut_buckles_over_twice_its_length(members):
    """Fixed at the foot, free at the top: the global mode's L_cr = pi sqrt(E I / (alpha_cr
    N)) is 2 H (k = 2) within 2 %, for each of its members; buckling_length member gives k L
    with k = buckling_factor 1 (H / members: unconservative) and its utilisation is lower."""
    result = strut(members)
    assert result.buckling_length == pytest.approx(np.full(members, 6000.0), rel=0.02)
    member = strut(members, settings={"buckling_length": "member"})
    assert member.buckling_length == pytest.approx(np.full(members, 3000.0 / members))
    assert member.summary["max_utilisation"] < result.summary["max_utilisation"]
    # the global utilisation is the member checks' of L_cr = 2 H
    by_length = member_checks(result.axial, result.moment, result.length, TUBE, S355,
                              buckling_length=result.buckling_length)
    assert result.utilisation == pytest.approx(by_length.utilisation, rel=1e-12)
    assert strut(members, settings={"buckling_factor": 2.0, "buckling_length": "member"}
                 ).buckling_length == pytest.approx(np.full(members, 6000.0 / members))


def test_no_buckling_analysis_warns_about_the_length():
    result = strut(1, settings={"buckling": False})
    assert result.buckling_length == pytest.approx([3000.0])
    assert any("buckling_length global without the buckling analysis" in w
               for w in result.warnings)
    assert not any("buckling_length" in w for w in strut(1).warnings)


def test_design_members_on_a_pinned_truss_has_no_moments():
    settings = AnalysisSettings()
    checks, warnings = design_members(np.array([-1e3, 2e3]), np.zeros((2, 6)),
                                      np.array([1000.0, 1000.0]), TUBE, S355, settings, 5.0,
                                      True)
    assert np.all(checks.moment_factor == 1.0) and warnings == []
    # alpha_cr 5: member 0's N_cr = 5 kN, L_cr = pi sqrt(E I / 5000 N)
    assert checks.buckling_length[0] == pytest.approx(
        math.pi * math.sqrt(210000.0 * TUBE.second_moment / 5e3), rel=1e-12)
    assert checks.buckling_length[1] == 1000.0


def test_node_spheres_weight():
    """Solid spheres of 160 mm (the demo's node_diameter), steel: 7850 x 9.81 x pi 0.16^3 / 6
    = 165.2 N each, in the loads and the summary's loads.node_weight (kN, unfactored)."""
    one = strut(1, settings={"self_weight": True, "load_factor": 1.5})
    V = np.array([[0, 0, 0], [0, 0, 3000.0]])
    spheres = structural_check(V, one.E, np.zeros((0, 3)), TUBE, AnalysisSettings(
        support_nodes=(0,), point_loads=((1, 0.0, 0.0, -10.0),), load_factor=1.5),
        name="strut", node_diameter=160.0)
    each = 7850 * 9.81 * math.pi * 0.16 ** 3 / 6
    assert each == pytest.approx(165.2, abs=0.1)
    assert spheres.summary["loads"]["node_weight"] == pytest.approx(2 * each / 1e3, rel=1e-12)
    assert spheres.summary["load_total"] - one.summary["load_total"] == pytest.approx(
        1.5 * 2 * each / 1e3, rel=1e-9)
    off = structural_check(V, one.E, np.zeros((0, 3)), TUBE,
                           AnalysisSettings(support_nodes=(0,), self_weight=False,
                                            point_loads=((1, 0.0, 0.0, -10.0),)),
                           name="strut", node_diameter=160.0)
    assert off.summary["loads"]["node_weight"] == 0.0


def test_class_4_spec_is_refused_before_the_form_finding():
    """`solve` and `run` call check_before_solve before any flow step: a d/t 100 tube is one
    line naming truss.diameter and truss.wall (in mm, whatever the spec's units)."""
    import tomllib
    from TrussWorkbench.analysis.spec_table import check_before_solve
    from TrussWorkbench.core.errors import SpecError
    from TrussWorkbench.spec import parse_spec
    with open(os.path.join(ROOT, "examples", "demo.toml"), "rb") as stream:
        data = tomllib.load(stream)
    data["truss"]["diameter"], data["truss"]["wall"] = 0.1, 0.001
    data["truss"]["node_diameter"] = 0.25
    with pytest.raises(SpecError, match=r"^demo: truss.diameter 100 mm and truss.wall 1 mm make "
                       r"a class 4 tube \(EN 1993-1-1 Table 5.2: d/t = 100 > 90 eps\^2 = 59.6"):
        check_before_solve(parse_spec(data, where="demo.toml"))
    data["truss"]["wall"] = 0.002                    # d/t 50: class 3, checked elastically
    check_before_solve(parse_spec(data, where="demo.toml"))


def test_shallow_dome_global_mode_governs():
    """The review's concern: a 20 m shallow grid (rise 1 m, D60x4, pinned supports, 1.5 x
    1 kN/m^2) whose critical load factor is below 1 (0.48: it buckles under its design load)
    passes with node-to-node lengths (max 0.61) and fails with the global mode's (max 2.8, its
    members' L_cr about 3.4 L).  With L_cr from the mode, N_cr = alpha_cr |N_Ed| and chi N_Rk <=
    N_cr (chi <= 1 / lambda^2), so every such member's 6.61 is at least 1 / alpha_cr."""
    import sys
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    try:
        from test_analysis_frame import grid
    finally:
        sys.path.pop(0)
    V, E, F = grid(16, 20000.0, 1000.0)

    def check(length):
        return structural_check(V, E, F, TUBE, AnalysisSettings(
            area_load=1.0, load_factor=1.5, supports="pinned", buckling_length=length),
            name="dome")
    member, whole = check("member"), check("global")
    alpha_cr = whole.summary["critical_load_factor"]
    assert 0.3 < alpha_cr < 1.0
    assert member.summary["max_utilisation"] < 1.0 < whole.summary["max_utilisation"]
    by_mode = (whole.axial < 0) & (whole.buckling_length > whole.length)
    assert by_mode.sum() > 0.5 * (whole.axial < 0).sum()
    by_hand = member_checks(whole.axial, whole.moment, whole.length, TUBE, S355,
                            buckling_length=whole.buckling_length)
    assert np.all(by_hand.eq_6_61[by_mode] >= 1.0 / alpha_cr * (1 - 1e-12))
