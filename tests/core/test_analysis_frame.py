"""The frame and truss solver against hand and textbook values (N, mm, MPa)."""

import numpy as np
import pytest

from TrussWorkbench.analysis.check import AnalysisSettings, structural_check
from TrussWorkbench.analysis.design import buckling_reduction, member_checks
from TrussWorkbench.analysis.frame import FrameSolver
from TrussWorkbench.analysis.materials import PRESETS, material
from TrussWorkbench.analysis.sections import Section, section_of_profile
from TrussWorkbench.core.errors import TrussError

STEEL = PRESETS["S355"]
TUBE = Section(60.0, 4.0)


def fixed_at(n, nodes, dofs=6):
    fixed = np.zeros((n, 6), dtype=bool)
    fixed[list(nodes), :dofs] = True
    return fixed


def test_section_properties_by_hand():
    # D 60, t 4: A = pi (30^2 - 26^2) = 703.717 mm^2, I = pi/4 (30^4 - 26^4) = 276 892 mm^4
    assert TUBE.area == pytest.approx(np.pi * (900 - 676))
    assert TUBE.second_moment == pytest.approx(np.pi / 4 * (30 ** 4 - 26 ** 4))
    rod = section_of_profile("rod", 20.0, 0.0)
    assert rod.area == pytest.approx(np.pi * 100) and rod.second_moment == pytest.approx(
        np.pi * 10 ** 4 / 4)
    assert material("S235", fy=240).fy == 240 and material("aluminium").E == 70000


@pytest.mark.parametrize("direction", [(1, 0, 0), (0.3, -0.5, 0.8), (0, 0, 1)])
def test_cantilever_tip_deflection_is_PL3_over_3EI(direction):
    """A 3 m tube in four members along a skew axis, fixed at one end, a tip load across it."""
    axis = np.asarray(direction, float) / np.linalg.norm(direction)
    L, P = 3000.0, 1000.0
    V = np.outer(np.linspace(0, L, 5), axis)
    E = np.array([[0, 1], [1, 2], [2, 3], [3, 4]])
    across = np.cross(axis, [0, 1, 0] if abs(axis[1]) < 0.9 else [1, 0, 0])
    across /= np.linalg.norm(across)
    loads = np.zeros((5, 3))
    loads[4] = P * across
    result = FrameSolver(V, E, TUBE, STEEL, fixed_at(5, [0])).solve(loads)
    tip = result.displacement[4, :3]
    assert tip @ across == pytest.approx(P * L ** 3 / (3 * STEEL.E * TUBE.second_moment),
                                         rel=1e-9)
    assert abs(tip @ axis) < 1e-9 * np.linalg.norm(tip)
    # the fixed end's moment is P L; the tip rotation P L^2 / 2EI
    assert result.moment[0] == pytest.approx(P * L, rel=1e-9)
    assert np.linalg.norm(result.displacement[4, 3:]) == pytest.approx(
        P * L ** 2 / (2 * STEEL.E * TUBE.second_moment), rel=1e-9)
    assert np.allclose(result.reaction[0, :3], -loads[4], atol=1e-9 * P)
    # an axial tip load stretches it by P L / EA
    loads[4] = P * axis
    stretch = FrameSolver(V, E, TUBE, STEEL, fixed_at(5, [0])).solve(loads)
    assert stretch.displacement[4, :3] @ axis == pytest.approx(P * L / (STEEL.E * TUBE.area),
                                                              rel=1e-9)
    assert np.allclose(stretch.axial, P, rtol=1e-9)


def test_two_bar_truss_by_hand():
    """Two pinned bars at 30 degrees to the horizontal, a load P down at the apex:
    N = -P / (2 sin a) each, the apex sinks P L / (2 EA sin^2 a)."""
    a, L, P = np.radians(30.0), 2000.0, 10000.0
    V = np.array([[-L * np.cos(a), 0, 0], [L * np.cos(a), 0, 0], [0, 0, L * np.sin(a)]])
    E = np.array([[0, 2], [1, 2]])
    fixed = fixed_at(3, [0, 1], 3)
    fixed[2, 1] = True                 # the apex held out of the plane: a plane truss
    loads = np.array([[0, 0, 0], [0, 0, 0], [0, 0, -P]], float)
    result = FrameSolver(V, E, TUBE, STEEL, fixed, joints="pinned").solve(loads)
    assert np.allclose(result.axial, -P / (2 * np.sin(a)), rtol=1e-12)
    assert -result.displacement[2, 2] == pytest.approx(
        P * L / (2 * STEEL.E * TUBE.area * np.sin(a) ** 2), rel=1e-12)
    assert result.reaction[:, 2].sum() == pytest.approx(P, rel=1e-12)
    assert result.reaction[0, 0] == pytest.approx(P / (2 * np.tan(a)), rel=1e-12)


def test_fixed_portal_frame_under_a_sway_load():
    """A fixed-base portal (columns h, beam l, one section) with H at the beam: the textbook
    (Kleinlogel) moments Hh/2 (3k+1)/(6k+1) at the bases and Hh/2 3k/(6k+1) at the corners,
    sway H h^3 / 12EI (3k+2)/(6k+1), k = (I/l) / (I/h) = h/l (axial strain neglected there)."""
    h, l, H = 4000.0, 6000.0, 5000.0
    section = Section(40.0, 3.0)       # slender: axial strain is 1e-5 of bending here
    V = np.array([[0, 0, 0], [0, 0, h], [l, 0, h], [l, 0, 0]], float)
    E = np.array([[0, 1], [1, 2], [2, 3]])
    loads = np.zeros((4, 3))
    loads[1, 0] = H
    result = FrameSolver(V, E, section, STEEL, fixed_at(4, [0, 3])).solve(loads)
    k = h / l
    base = H * h / 2 * (3 * k + 1) / (6 * k + 1)
    corner = H * h / 2 * 3 * k / (6 * k + 1)
    ends = result.end_forces
    assert np.hypot(ends[0, 4], ends[0, 5]) == pytest.approx(base, rel=1e-4)
    assert np.hypot(ends[2, 10], ends[2, 11]) == pytest.approx(base, rel=1e-4)
    assert np.hypot(ends[1, 4], ends[1, 5]) == pytest.approx(corner, rel=1e-4)
    sway = H * h ** 3 / (12 * STEEL.E * section.second_moment) * (3 * k + 2) / (6 * k + 1)
    assert result.displacement[1, 0] == pytest.approx(sway, rel=1e-4)
    assert result.displacement[2, 0] == pytest.approx(sway, rel=1e-4)


def test_buckling_reduction_of_curve_a():
    """EN 1993-1-1 Table 6.2 / Figure 6.4, curve a: chi(0.2) = 1, chi(1.0) = 0.6656,
    chi(2.0) = 0.2229 (the published table values to 4 digits)."""
    chi = buckling_reduction(np.array([0.1, 0.2, 1.0, 2.0]))
    assert chi[0] == 1.0 and chi[1] == pytest.approx(1.0)
    assert chi[2] == pytest.approx(0.6656, abs=1e-4)
    assert chi[3] == pytest.approx(0.2229, abs=1e-4)


def test_member_checks_by_hand():
    """A 1 m tube D60x4 in S355: N_cr = pi^2 E I / L^2 = 573.86 kN, lambda = sqrt(A fy / N_cr)
    = 0.6593; 100 kN compression: chi = 0.866 (hot-finished, curve a), utilisation
    100 / (chi A fy) (6.61 without moment); 100 kN tension and 2 kNm: the class 1 tube's plastic
    section, 2 kNm / u = M_pl (1 - (100 kN / (u N_pl))^1.7)."""
    length = np.array([1000.0, 1000.0])
    axial = np.array([-100e3, 100e3])
    checks = member_checks(axial, np.array([0.0, 2e6]), length, TUBE, STEEL,
                           manufacture="hot-finished")
    ncr = np.pi ** 2 * STEEL.E * TUBE.second_moment / 1000.0 ** 2
    lam = np.sqrt(TUBE.area * 355 / ncr)
    phi = 0.5 * (1 + 0.21 * (lam - 0.2) + lam ** 2)
    chi = 1 / (phi + np.sqrt(phi ** 2 - lam ** 2))
    assert checks.slenderness[0] == pytest.approx(lam)
    assert checks.utilisation[0] == pytest.approx(100e3 / (chi * TUBE.area * 355))
    stress = 100e3 / TUBE.area + 2e6 / (TUBE.second_moment / 30.0)
    assert checks.stress[1] == pytest.approx(stress)
    u, plastic = checks.utilisation[1], (60.0 ** 3 - 52.0 ** 3) / 6 * 355
    assert 2e6 / u == pytest.approx(plastic * (1 - (100e3 / (u * TUBE.area * 355)) ** 1.7))


def grid(n=6, size=5000.0, rise=0.0):
    """An n x n grid of squares split by diagonals on z = rise (1 - r^2) (a flat one by
    default): V (n+1)^2 x 3, E, F."""
    x = np.linspace(-0.5, 0.5, n + 1)
    X, Y = np.meshgrid(x, x, indexing="ij")
    V = np.column_stack([X.ravel() * size, Y.ravel() * size,
                         rise * (1 - 2 * (X.ravel() ** 2 + Y.ravel() ** 2))])
    ids = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), \
        ids[:-1, 1:].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), 1), axis=0)
    return V, E, F


def test_pinned_curved_grid_warns_of_a_near_mechanism():
    V, E, F = grid(rise=5.0)          # 5 mm on 5 m: nearly flat
    settings = AnalysisSettings(joints="pinned", supports="pinned", area_load=1.0)
    result = structural_check(V, E, F, TUBE, settings, name="grid")
    assert any("nearly a mechanism with pinned joints" in w for w in result.warnings)
    rigid = structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0), name="grid")
    assert not rigid.warnings
    assert result.summary["max_deflection"] > 5 * rigid.summary["max_deflection"]


def test_pinned_flat_grid_is_a_mechanism():
    V, E, F = grid()
    with pytest.raises(TrussError, match="grid is a mechanism with pinned joints.*joints = rigid"):
        structural_check(V, E, F, TUBE, AnalysisSettings(joints="pinned", area_load=1.0),
                         name="grid")
    # rigid joints carry the same flat grid in bending
    result = structural_check(V, E, F, TUBE, AnalysisSettings(area_load=1.0), name="grid")
    assert result.summary["reaction_total"] == pytest.approx(result.summary["load_total"],
                                                             rel=1e-9)


def test_bad_inputs_get_one_line():
    V, E, F = grid(n=2)
    # a closed surface (a tetrahedron) has no boundary nodes to support
    tet_V = np.array([[0, 0, 0], [1000, 0, 0], [0, 1000, 0], [0, 0, 1000]], float)
    tet_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    tet_E = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
    with pytest.raises(TrussError, match="tet: no supports; fix some nodes"):
        structural_check(tet_V, tet_E, tet_F, TUBE, AnalysisSettings(), name="tet")
    only_support = AnalysisSettings(self_weight=False, point_loads=((0, 0, 0, -5),))
    with pytest.raises(TrussError, match="every load acts on a supported node"):
        structural_check(V, E, F, TUBE, only_support, name="grid")
    with pytest.raises(TrussError, match="zero-area section"):
        Section(0.0)
    with pytest.raises(TrussError, match="zero-area section"):
        section_of_profile("tube", 60.0, 0.0)
    with pytest.raises(TrussError, match="node 99 does not exist"):
        structural_check(V, E, F, TUBE, AnalysisSettings(point_loads=((99, 0, 0, -1),)))
    with pytest.raises(TrussError, match="material 'S999' is unknown"):
        structural_check(V, E, F, TUBE, AnalysisSettings(material="S999"))


def test_rigid_frame_on_supports_that_let_it_turn_is_a_mechanism():
    """Rigid joints: the grid held in translation at two nodes (a hinge line) or at one node
    turns as a rigid body; held at the same two nodes fully (or at three not in a line in
    translation) it stands, even as a cantilever 5 m long."""
    V, E, F = grid(n=4, rise=300.0)
    for nodes in ([0], [0, 24]):
        settings = AnalysisSettings(supports="pinned", support_nodes=tuple(nodes), area_load=1.0)
        with pytest.raises(TrussError, match="is a mechanism: it can move as a rigid body on "
                           "its supports"):
            structural_check(V, E, F, TUBE, settings, name="grid")
    for supports, nodes in (("fixed", (0, 1)), ("fixed", (0,)), ("pinned", (0, 1, 5))):
        result = structural_check(V, E, F, TUBE, AnalysisSettings(
            supports=supports, support_nodes=nodes, area_load=1.0), name="grid")
        assert result.summary["reaction_total"] == pytest.approx(result.summary["load_total"],
                                                                 rel=1e-9)
