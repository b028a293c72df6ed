"""A catenoid between two coaxial unit rings at z = -/+ 0.5: mean curvature flow with fixed
boundary from the ruled cylinder converges to the stable catenoid r(z) = c cosh(z / c), with
c cosh(0.5 / c) = 1 (the larger root, c = 0.848338) and area pi c (2 d + c sinh(2 d / c))
= 5.991797.  The discrete minimal surface's area error falls at second order.

Measured (around x across divisions, relative area error, EOC):
8 x 2: 2.000e-2; 16 x 4: 5.257e-3 (1.93); 32 x 8: 1.329e-3 (1.98); 64 x 16: 3.331e-4 (2.00).
"""

import numpy as np
from scipy.optimize import brentq

from TrussWorkbench.core.layouts.boundary import formula_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.mesh.operators import total_area
from TrussWorkbench.core.layouts.patch import annulus_patch

D = 0.5


def exact_catenoid():
    c = brentq(lambda c: c * np.cosh(D / c) - 1.0, 0.5, 1.0)
    return c, np.pi * c * (2 * D + c * np.sinh(2 * D / c))


def minimal_annulus(around):
    rings = [formula_side("cos(2*pi*t)", "sin(2*pi*t)", f"{-D}", (0, 1), "ring 1"),
             formula_side("cos(2*pi*t)", "sin(2*pi*t)", f"{D}", (0, 1), "ring 2")]
    patch = annulus_patch(rings, (around, around // 4))
    result = FlowSolver(patch, None, FlowSettings(time_step=0.01, steps=3000,
                                                  tolerance=1e-10)).run()
    assert result.converged
    return patch, result


def test_catenoid_area_second_order():
    c, area = exact_catenoid()
    assert abs(c - 0.848338) < 1e-6
    errors = []
    for around in (8, 16, 32):
        patch, result = minimal_annulus(around)
        discrete = total_area(result.V, result.F)
        assert discrete < area                  # inscribed polyhedra are smaller
        errors.append((area - discrete) / area)
        ring = np.abs(np.abs(result.V[:, 2]) - D) < 1e-12
        np.testing.assert_allclose(np.linalg.norm(result.V[ring, :2], axis=1), 1.0,
                                   atol=1e-12)
    eoc = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    print(f"catenoid area errors {errors}, EOC {eoc}")
    assert errors[-1] < 2e-3
    assert (eoc > 1.85).all()
    # the waist (z = 0, across = 8 is even) approaches c
    waist = np.abs(result.V[:, 2]) < 1e-9
    assert waist.sum() == 32
    np.testing.assert_allclose(np.linalg.norm(result.V[waist, :2], axis=1), c, rtol=3e-3)


def test_annulus_rings_glide_around_and_become_uniform():
    """Closed boundary rings glide in their arc length (modulo the ring's length): ring 2 is
    parametrised as t^2, so its vertices start bunched; uniform redistribution (eq. 6) on the
    rings, meridians and both boundary rings evens every curve out, and the ring vertices stay
    on their circles."""
    from TrussWorkbench.core.layouts.network import network_from_patch
    rings = [formula_side("cos(2*pi*t)", "sin(2*pi*t)", "-0.5", (0, 1), "ring 1"),
             formula_side("1.3*cos(2*pi*t^2)", "1.3*sin(2*pi*t^2)", "0.5", (0, 1), "ring 2")]
    patch = annulus_patch(rings, (24, 6), spacing="parameter")
    network = network_from_patch(patch, ["rings", "meridians", "boundary"])
    solver = FlowSolver(patch, network, FlowSettings(steps=400, mode="uniform", omega=800.0))
    result = solver.run()
    sweep = solver.sweep
    h = sweep.segment_lengths(result.V)
    mean = np.add.reduceat(h, sweep.first_seg_of_curve) / sweep.seg_count
    assert np.abs(h / mean[sweep.seg_curve] - 1).max() < 2e-3
    before = sweep.segment_lengths(patch.mesh.V)[sweep.side[sweep.seg_curve] == 1]
    assert before.max() / before.min() > 5                     # ring 2 started bunched
    for side, radius, z in ((0, 1.0, -0.5), (1, 1.3, 0.5)):
        on = patch.vertex_side == side
        np.testing.assert_allclose(np.linalg.norm(result.V[on, :2], axis=1), radius,
                                   atol=1e-12)
        np.testing.assert_allclose(result.V[on, 2], z, atol=1e-12)
