"""Issue 13's last item: Example 2 (length 0.1, omega 800, tau 6.25e-3, 800 steps) from the
paper's S = 0 start ended at 99.832..100.380 (a 100 mm spec), +3.8e-3 / -1.7e-3 against the
paper's +1.24e-3 / -3.1e-4.  The start is not where that is lost: the coupled flow from S = 0
and from the Coons patch reach the same steady state (L S = M v_T(S)) to 1e-9, in either
reading of the lattice.  The spread belongs to the reading with the lattice's extra nodes on
the curved sides gamma_1, gamma_3 (side 1 = gamma_1: +3.80e-3 / -1.68e-3, from both starts);
with them on the straight sides (side 1 = gamma_2, examples/example2.toml) both starts give
99.9554..100.1111 (+1.11e-3 / -4.5e-4), inside the paper's maximum.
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


def members(order, initial):
    sides = chain_sides([formula_side(*GAMMA[k], (0, 1), f"gamma_{k + 1}") for k in order])
    patch = diamond_patch(sides, (11, 6), initial=initial)
    network = network_from_patch(diamond_patch(sides, (11, 6)), FAMILIES)
    solver = FlowSolver(patch, network, FlowSettings(time_step=6.25e-3, steps=800,
                                                     mode="length", omega=800.0, length=0.1))
    result = solver.run()
    h = solver.sweep.segment_lengths(result.V)
    return h[solver.sweep.seg_inner_prescribed]


@pytest.mark.parametrize("order, high, low", [((0, 1, 2, 3), 3.80e-3, -1.68e-3),
                                              ((1, 2, 3, 0), 1.11e-3, -4.46e-4)])
def test_the_s0_start_reaches_the_coons_start_s_state(order, high, low):
    origin, coons = members(order, "origin"), members(order, "coons")
    assert origin.size == coons.size == 200
    np.testing.assert_allclose(origin, coons, rtol=1e-9)
    assert origin.max() / 0.1 - 1 == pytest.approx(high, abs=1e-5)
    assert origin.min() / 0.1 - 1 == pytest.approx(low, abs=1e-5)
