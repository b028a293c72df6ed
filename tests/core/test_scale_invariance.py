"""The solver works on geometry scaled to unit size: the same problem in mm and in m gives the
same shape to round-off (time step and omega are dimensionless, lengths scale in and out)."""

import numpy as np

from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.layouts.patch import diamond_patch

GAMMA = [("0.05*(2*t-1)^2-0.05", "t", "0.25*sin(pi*t)"), ("t", "0", "0"),
         ("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)"), ("t", "1", "0")]


def solve(unit):
    """Example 2 drawn in metres scaled by `unit` (1: m, 1000: mm), shifted off the origin."""
    shift = np.array([3.0, -2.0, 0.5]) * unit
    sides = [formula_side(*[f"({xyz[i]})*{unit}+{shift[i]}" for i in range(3)], (0, 1),
                          f"gamma_{k + 1}") for k, xyz in enumerate(GAMMA)]
    patch = diamond_patch(chain_sides(sides), (11, 6))
    network = network_from_patch(patch, ["diagonals", "antidiagonals", "boundary"])
    result = FlowSolver(patch, network, FlowSettings(
        time_step=6.25e-3, steps=120, mode="length", omega=800.0, length=0.1 * unit)).run()
    return (result.V - shift) / unit, result


def test_mm_and_m_give_the_same_shape():
    V_m, result_m = solve(1.0)
    V_mm, result_mm = solve(1000.0)
    size = np.ptp(V_m, axis=0).max()
    difference = np.abs(V_mm - V_m).max() / size
    print(f"mm vs m: max relative difference {difference:.2e}")
    assert difference < 1e-10
    assert result_m.history["area"][-1] < 0.99 * result_m.history["area"][0]   # it evolved
    np.testing.assert_allclose(result_mm.history["area"], result_m.history["area"] * 1e6,
                               rtol=1e-10)
    np.testing.assert_allclose(result_mm.history["length_error"],
                               result_m.history["length_error"], rtol=1e-8, atol=1e-12)
