"""The least-squares solve of the economy step: scipy's trust-region reflective method with the
analytic sparse Jacobian (LSMR for the trust-region subproblems).

Measured against a Levenberg-Marquardt loop on sparse normal equations written for this
package (benchmarks/bench_economy.py, docs/benchmarks.md): with the same evaluations the trust
region took the demo to 19 groups (20) and Example 1 at 10 m to 30 (40) in about the same
time, so the step uses it and the loop is gone.
"""

import numpy as np
from scipy.optimize import least_squares

# LSMR iterations per trust-region subproblem (scipy's default: up to the number of unknowns).
# Measured on the 6501-member case: 45 s CPU for 28 groups with 50, 58 s for 27 without a
# limit; the demo (19) and Example 1 (29) reach the same groups either way.
LSMR_ITERATIONS = 50


def solve_least_squares(evaluate, y, evaluations=30, relative_decrease=1e-8):
    """Minimise |r(y)|^2 from y.

    Args:
        evaluate: callable(y, jacobian: bool) -> (r (m,), J (m, p) sparse or None).
        y: (p,) start.
        evaluations: residual evaluations at most (scipy's max_nfev).
        relative_decrease: scipy's ftol.

    Returns:
        (p,) the solution.
    """
    cache = {}

    def residuals(v):
        r, J = evaluate(v, True)
        cache["at"], cache["J"] = v.copy(), J
        return r

    def jacobian(v):
        if "at" in cache and np.array_equal(cache["at"], v):
            return cache["J"]
        return evaluate(v, True)[1]

    return least_squares(residuals, y, jac=jacobian, method="trf", tr_solver="lsmr",
                         tr_options={"maxiter": LSMR_ITERATIONS}, max_nfev=evaluations,
                         ftol=relative_decrease).x
