"""The paper's Example 1 (section 4.3, Figures 6-8): the minimal surface on gamma_1..gamma_4
from the paper's S = 0 start, asymptotically uniform redistribution (eq. 6, 28) on the rows,
columns and boundary curves of a 10 x 10 grid, omega = 800, tau = 6.25e-3, 800 steps.  The
paper reports equal segments within about 1 % on every curve; here within 0.4 %."""

import numpy as np

from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.mesh.operators import mean_curvature_vector
from TrussWorkbench.core.layouts.patch import grid_patch

GAMMA = [("0.1*(2*t-1)^2-0.1", "t", "0.05*sin(2*pi*t)+0.1*pi*t"), ("t", "0", "0"),
         ("1", "t", "0.3*sin(pi*t)"), ("t", "1", "0.1*pi-0.1*pi*t")]
DIVISIONS = (10, 10)


def test_example1_uniform_curves():
    sides = chain_sides([formula_side(x, y, z, (0, 1), f"gamma_{k + 1}")
                         for k, (x, y, z) in enumerate(GAMMA)])
    patch = grid_patch(sides, DIVISIONS, initial="origin")
    network = network_from_patch(grid_patch(sides, DIVISIONS), ["rows", "columns", "boundary"])
    solver = FlowSolver(patch, network, FlowSettings(time_step=6.25e-3, steps=800,
                                                     mode="uniform", omega=800.0))
    result = solver.run()
    sweep = solver.sweep
    h = sweep.segment_lengths(result.V)
    mean = np.add.reduceat(h, sweep.first_seg_of_curve) / sweep.seg_count
    deviation = np.abs(h / mean[sweep.seg_curve] - 1)
    print(f"Example 1 {DIVISIONS}: max deviation from the curve's mean {deviation.max():.2e}, "
          f"{result.seconds:.2f} s")
    assert deviation.max() < 5e-3
    assert len(mean) == 9 + 9 + 4
    # a minimal surface: the mean curvature is small against the boundary's (~1 / size)
    H = np.linalg.norm(mean_curvature_vector(result.V, result.F), axis=1)
    assert np.median(H[~patch.mesh.boundary_mask]) < 0.05
