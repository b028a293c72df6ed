"""A catenoid between two coaxial unit rings at z = -/+ 0.5: mean curvature flow with fixed
boundary from the ruled cylinder converges to the stable catenoid r(z) = c cosh(z / c), with
c cosh(0.5 / c) = 1 (the larger root, c = 0.848338) and area pi c (2 d + c sinh(2 d / c))
= 5.991797.  The discrete minimal surface's area error falls at second order.

Measured (around x across divisions, relative area error, EOC):
8 x 2: 2.000e-2; 16 x 4: 5.257e-3 (1.93); 32 x 8: 1.329e-3 (1.98); 64 x 16: 3.331e-4 (2.00).
"""

import numpy as np
from scipy.optimize import brentq

from TrussWorkbench.core.boundary import formula_side
from TrussWorkbench.core.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.operators import total_area
from TrussWorkbench.core.patch import annulus_patch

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
