"""The paper's Example 2 (section 4.3, Table 4): the diamond lattice of 11 x 6 diamonds on the
boundary gamma_1..gamma_4, prescribed member length (eq. 7, 29, 31) on the diagonal curves,
uniform redistribution on the boundary curves, omega = 800, tau = 6.25e-3, 800 steps.

Table 4 (prescribed / maximal / minimal / average of the 200 equal members):
0.105 / 0.105079 / 0.104889 / 0.105001; 0.1 / 0.100124 / 0.099969 / 0.100010;
0.088 / 0.088266 / 0.087968 / 0.088023.  The averages are reproduced to 2e-5; the spread of
the coupled scheme here is wider than the paper's (see MEASURED), the two-phase method
(core/two_phase.py) is the one that makes the members equal to round-off.
"""

import numpy as np
import pytest

from TrussWorkbench.core.boundary import chain_sides, formula_side
from TrussWorkbench.core.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.network import network_from_patch
from TrussWorkbench.core.patch import diamond_patch

GAMMA = [("0.05*(2*t-1)^2-0.05", "t", "0.25*sin(pi*t)"), ("t", "0", "0"),
         ("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)"), ("t", "1", "0")]
FAMILIES = ["diagonals", "antidiagonals", "boundary"]
TABLE4 = {0.105: (0.105079, 0.104889, 0.105001), 0.1: (0.100124, 0.099969, 0.100010),
          0.088: (0.088266, 0.087968, 0.088023)}
# measured here (max, min, avg, max relative deviation) with the default normalisation
MEASURED = {0.105: (0.106161, 0.104267, 0.105002, 1.11e-2),
            0.1: (0.100639, 0.099767, 0.100010, 6.39e-3),
            0.088: (0.088504, 0.087619, 0.088038, 5.72e-3)}


def sides():
    return chain_sides([formula_side(x, y, z, (0, 1), f"gamma_{k + 1}")
                        for k, (x, y, z) in enumerate(GAMMA)])


def run(target, initial="coons"):
    patch = diamond_patch(sides(), (11, 6), initial=initial)
    # the network's tangent check needs a real surface: take the curves from the Coons patch
    # (same vertex ids) when starting from the paper's S = 0
    network = network_from_patch(diamond_patch(sides(), (11, 6)), FAMILIES)
    solver = FlowSolver(patch, network, FlowSettings(
        time_step=6.25e-3, steps=800, mode="length", omega=800.0, length=target))
    result = solver.run()
    return patch, solver, result


@pytest.mark.parametrize("target, initial", [(0.105, "coons"), (0.1, "origin"),
                                             (0.088, "coons")])
def test_table4_lengths(target, initial):
    patch, solver, result = run(target, initial)
    assert (patch.mesh.vertex_count, len(patch.mesh.edges)) == (163, 438)
    sweep = solver.sweep
    h = sweep.segment_lengths(result.V)
    inner = sweep.seg_inner_prescribed
    assert inner.sum() == 200
    names = np.array([sweep.curve_name(c).split("[")[0] for c in sweep.seg_curve])
    for family in ("diagonals", "antidiagonals"):
        members = h[inner & (names == family)]
        assert members.size == 100
        assert abs(members.mean() - target) < 5e-5, (family, members.mean())
    members = h[inner]
    paper_max, paper_min, paper_avg = TABLE4[target]
    assert abs(members.mean() - paper_avg) < 2e-5
    deviation = np.abs(members - target).max() / target
    print(f"target {target}: max {members.max():.6f} min {members.min():.6f} "
          f"avg {members.mean():.6f} rel {deviation:.2e} ({result.seconds:.2f} s)")
    assert deviation < 1.1 * MEASURED[target][3]
    assert result.converged is False and result.steps == 800
    assert result.history["length_change"][-1] < 1e-8     # a steady state
    assert np.isfinite(result.V).all()
    # a run that misses the length by more than 1 % says so
    assert bool(result.warnings) == (deviation > 0.01)


def test_faster_redistribution_tightens_the_spread():
    """Ten times the paper's omega (8000: 50 sub-steps of the segment lengths per step) brings
    the worst case, 0.105, within 6e-3 (measured 5.10e-3; 0.1: 4.14e-3, 0.088: 4.05e-3): the
    spread is what the tangential part of the discrete Laplacian leaves against omega."""
    patch = diamond_patch(sides(), (11, 6))
    network = network_from_patch(patch, FAMILIES)
    solver = FlowSolver(patch, network, FlowSettings(
        time_step=6.25e-3, steps=800, mode="length", omega=8000.0, length=0.105))
    result = solver.run()
    h = solver.sweep.segment_lengths(result.V)[solver.sweep.seg_inner_prescribed]
    assert set(result.history["substeps"][10:]) == {50}
    assert abs(h.mean() - 0.105) < 5e-5
    assert np.abs(h - 0.105).max() / 0.105 < 6e-3
