"""A Levenberg-Marquardt loop on sparse normal equations (the economy step's solver).

scipy's ``least_squares`` with a sparse Jacobian solves each step by LSMR; the economy's
problems are small and well scaled (a few hundred to a few thousand unknowns) and a sparse LU
of J^T J + lambda diag(J^T J) is faster and exact.
"""

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu


def levenberg_marquardt(evaluate, y, iterations=30, relative_decrease=1e-8):
    """Minimise |r(y)|^2.

    Args:
        evaluate: callable(y, jacobian: bool) -> (r (m,), J (m, p) sparse or None).
        y: (p,) start.
        iterations: accepted steps at most.
        relative_decrease: stop when a step lowers the cost by less than this fraction.

    Returns:
        (p,) the last accepted point (never worse than the start).
    """
    r, J = evaluate(y, True)
    cost = float(r @ r)
    damping = 1e-3
    for _ in range(iterations):
        JT = J.T.tocsr()
        A = (JT @ J).tocsc()
        g = JT @ r
        diagonal = A.diagonal()
        scaling = sp.diags(diagonal + 1e-12 * (diagonal.max() + 1.0))
        while True:
            step = splu((A + damping * scaling).tocsc()).solve(-g)
            r_new, _ = evaluate(y + step, False)
            cost_new = float(r_new @ r_new)
            if cost_new < cost or damping > 1e12:
                break
            damping *= 4.0
        if not cost_new < cost:
            break
        y = y + step
        decrease = (cost - cost_new) / max(cost, 1e-300)
        r, J = evaluate(y, True)
        cost = float(r @ r)
        damping = max(damping / 3.0, 1e-9)
        if decrease < relative_decrease or cost < 1e-24:
            break
    return y
