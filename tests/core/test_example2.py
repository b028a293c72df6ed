"""The paper's Example 2 (section 4.3, Table 4): the diamond lattice of 11 x 6 diamonds on the
boundary gamma_1..gamma_4, prescribed member length (eq. 7, 29, 31) on the diagonal curves,
uniform redistribution on the boundary curves, omega = 800, tau = 6.25e-3, 800 steps.

Table 4 (prescribed / maximal / minimal / average of the 200 equal members):
0.105 / 0.105079 / 0.104889 / 0.105001; 0.1 / 0.100124 / 0.099969 / 0.100010;
0.088 / 0.088266 / 0.087968 / 0.088023.

Two readings the text leaves open, both with the paper's counts (163 vertices, 438 members,
276 triangles, 200 equal members):
- which pair of sides carries the lattice's extra nodes.  With them on the straight sides
  gamma_2 and gamma_4 (side 1 = gamma_2 below) the run reproduces Table 4: max / min within
  6e-5 and the averages within 2e-6 of the printed ones.  With them on the curved sides the
  corners' distorted triangles leave a wider spread (measured 7.9e-3 for 0.105, 3.8e-3 for
  0.1, 3.4e-3 for 0.088 with the default normalisation);
- the unit: the paper's coordinates are its units (reference_length = 1); the default
  normalisation (largest bounding-box extent, 1.1 here) makes the Laplacian 1.21 times stronger
  against omega: 8.3e-4 / 1.1e-3 / 2.9e-3 instead of 6.9e-4 / 9.2e-4 / 2.4e-3.
"""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.layouts.patch import diamond_patch

GAMMA = [("0.05*(2*t-1)^2-0.05", "t", "0.25*sin(pi*t)"), ("t", "0", "0"),
         ("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)"), ("t", "1", "0")]
FAMILIES = ["diagonals", "antidiagonals", "boundary"]
TABLE4 = {0.105: (0.105079, 0.104889, 0.105001), 0.1: (0.100124, 0.099969, 0.100010),
          0.088: (0.088266, 0.087968, 0.088023)}
# measured here: (max, min, average, max relative deviation of the 200 members)
MEASURED = {0.105: (0.105073, 0.104944, 0.105002, 6.91e-4),
            0.1: (0.100092, 0.099963, 0.100009, 9.19e-4),
            0.088: (0.088209, 0.087967, 0.088023, 2.38e-3)}
STRAIGHT_FIRST = (1, 2, 3, 0)     # side 1 = gamma_2: the extra nodes on gamma_2 and gamma_4
CURVED_FIRST = (0, 1, 2, 3)       # side 1 = gamma_1: the extra nodes on gamma_1 and gamma_3


def sides(order):
    return chain_sides([formula_side(*GAMMA[k], (0, 1), f"gamma_{k + 1}") for k in order])


def run(target, order=STRAIGHT_FIRST, initial="coons", reference_length=1.0):
    patch = diamond_patch(sides(order), (11, 6), initial=initial)
    # the network's tangent check needs a real surface: take the curves from the Coons patch
    # (same vertex ids) when starting from the paper's S = 0
    network = network_from_patch(diamond_patch(sides(order), (11, 6)), FAMILIES)
    solver = FlowSolver(patch, network, FlowSettings(
        time_step=6.25e-3, steps=800, mode="length", omega=800.0, length=target,
        reference_length=reference_length))
    return patch, solver, solver.run()


def members_by_family(solver, V):
    sweep = solver.sweep
    h = sweep.segment_lengths(V)
    inner = sweep.seg_inner_prescribed
    names = np.array([sweep.curve_name(c).split("[")[0] for c in sweep.seg_curve])
    return h[inner], {f: h[inner & (names == f)] for f in ("diagonals", "antidiagonals")}


@pytest.mark.parametrize("target, initial", [(0.105, "coons"), (0.1, "origin"),
                                             (0.088, "coons")])
def test_table4_lengths(target, initial):
    patch, solver, result = run(target, initial=initial)
    mesh = patch.mesh
    assert (mesh.vertex_count, len(mesh.edges), len(mesh.F)) == (163, 438, 276)
    members, families = members_by_family(solver, result.V)
    assert members.size == 200
    for family, h in families.items():
        assert h.size == 100
        assert abs(h.mean() - target) < 5e-5, (family, h.mean())
    deviation = np.abs(members - target).max() / target
    print(f"target {target}: max {members.max():.6f} min {members.min():.6f} "
          f"avg {members.mean():.6f} rel {deviation:.2e} ({result.seconds:.2f} s)")
    assert deviation <= 6e-3
    assert deviation < 1.1 * MEASURED[target][3]
    paper_max, paper_min, paper_avg = TABLE4[target]
    assert abs(members.max() - paper_max) < 1e-4 and abs(members.min() - paper_min) < 1e-4
    assert abs(members.mean() - paper_avg) < 5e-6
    assert result.converged is False and result.steps == 800
    assert result.history["length_change"][-1] < 1e-8     # a steady state
    assert set(result.history["substeps"][10:]) == {5}   # ceil(omega tau)
    assert np.isfinite(result.V).all() and not result.warnings


def test_extra_nodes_on_the_curved_sides_leave_a_wider_spread():
    """The other orientation (same counts) with the default normalisation: measured max
    0.105833, min 0.104529, relative deviation 7.93e-3 (the corners' short curves)."""
    patch, solver, result = run(0.105, order=CURVED_FIRST, reference_length=None)
    assert (patch.mesh.vertex_count, len(patch.mesh.edges)) == (163, 438)
    members, families = members_by_family(solver, result.V)
    for h in families.values():
        assert abs(h.mean() - 0.105) < 5e-5
    deviation = np.abs(members - 0.105).max() / 0.105
    assert 6e-3 < deviation < 8.5e-3
    assert not result.warnings          # within 1 %
