"""The SPD system of one flow step, (M/tau + L) X = M/tau S~ on the free vertices, solved by
the candidates behind core/solvers/linsolve.py: splu (factorised every step), conjugate gradients
warm-started from the previous step's solution (Jacobi preconditioner), CHOLMOD through
scikit-sparse (symbolic analysis once, numeric factorisation every step) where it is
installed, and the project's SPDSolver("auto").  The system is taken from Example 2's lattice
refined 8 and 32 times (8.7k and 136k vertices) after a few flow steps."""

import sys

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import cg, splu

import common
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.solvers.linsolve import SPDSolver
from TrussWorkbench.core.mesh.operators import barycentric_areas, cotangent_laplacian

try:
    from sksparse.cholmod import analyze as cholmod_analyze
except Exception:  # scikit-sparse is optional
    cholmod_analyze = None


def systems(refine, warm_steps=3):
    """Two consecutive systems (A_prev, b_prev), (A, b) of the plain flow (csr, (nf, 3))."""
    patch = common.example2_patch(refine)
    solver = FlowSolver(patch, None, FlowSettings(time_step=common.TIME_STEP))
    for _ in range(warm_steps):
        solver.step()
    out = []
    for _ in range(2):
        V, F = solver.V, patch.mesh.F
        X = (V - solver.center) / solver.scale
        L = cotangent_laplacian(X, F)
        M = barycentric_areas(X, F)
        free = solver.free_ids
        fixed = solver.fixed_ids
        A = (sp.diags(M / common.TIME_STEP) + L).tocsr()
        A_ff = A[free][:, free].tocsr()
        b = M[free, None] / common.TIME_STEP * X[free] - A[free][:, fixed] @ X[fixed]
        out.append((A_ff, b))
        solver.step()
    return out


def residual(A, X, b):
    return float(np.linalg.norm(A @ X - b) / np.linalg.norm(b))


def run_splu(A, b, previous):
    return splu(A.tocsc()).solve(b)


def run_cg(A, b, previous):
    M = sp.diags(1.0 / A.diagonal())
    X = np.empty_like(b)
    for k in range(b.shape[1]):
        X[:, k], info = cg(A, b[:, k], x0=previous[:, k], tol=1e-12,
                           atol=1e-13 * np.linalg.norm(b[:, k]), M=M, maxiter=5000)
    return X


def main(refines=(8, 32), repeat=3):
    print(f"# linear solvers for one step's system ({common.machine()})")
    print(f"scikit-sparse CHOLMOD: {'available' if cholmod_analyze else 'not installed'}")
    rows = []
    for refine in refines:
        (A0, b0), (A, b) = systems(refine)
        previous = splu(A0.tocsc()).solve(b0)
        n = A.shape[0]
        candidates = [("splu (factor + solve)", run_splu), ("CG warm-started, Jacobi", run_cg)]
        if cholmod_analyze is not None:
            symbolic = cholmod_analyze(A0.tocsc())
            candidates.append(("CHOLMOD (numeric factor + solve)",
                               lambda A, b, p: symbolic.cholesky(A.tocsc())(b)))
        project = SPDSolver(A.indptr, A.indices)
        project.solve(A0.data, b0)            # as in the flow: the previous step came first
        candidates.append((f"SPDSolver auto -> {project.method}",
                           lambda A, b, p: project.solve(A.data, b)))
        for name, function in candidates:
            wall, cpu, X = common.timed(function, A, b, previous, repeat=repeat)
            rows.append([refine, n, name, f"{1e3 * wall:.1f}", f"{1e3 * cpu:.1f}",
                         f"{residual(A, X, b):.1e}"])
    common.table(["refine", "unknowns", "method", "ms per solve, 3 rhs (wall)", "(cpu)",
                  "relative residual"], rows)
    if cholmod_analyze is not None:
        floor(refines, repeat)


def floor(refines, repeat, substeps=5):
    """What one step of the printed settings costs in linear algebra alone: one CHOLMOD
    numeric factorisation and `substeps` solves (ceil(omega tau) = 5 sub-steps of eq. 13 share
    the factor), measured apart from the rest of the step."""
    print(f"\n# linear algebra of one step: CHOLMOD factorisation + {substeps} solves "
          f"({common.machine()})")
    rows = []
    for refine in refines:
        (A0, _), (A, b) = systems(refine)
        csc = A.tocsc()
        symbolic = cholmod_analyze(A0.tocsc())
        factor_wall = common.timed(symbolic.cholesky_inplace, csc, repeat=repeat)[0]
        solve_wall = common.timed(symbolic, b, repeat=repeat)[0]
        total = factor_wall + substeps * solve_wall
        rows.append([refine, A.shape[0], f"{symbolic.L().nnz / 1e6:.2f}",
                     f"{1e3 * factor_wall:.1f}", f"{1e3 * solve_wall:.1f}",
                     f"{1e3 * total:.1f}"])
    common.table(["refine", "unknowns", "nnz(L) millions", "factorisation ms",
                  "one solve, 3 rhs, ms", f"factorisation + {substeps} solves ms"], rows)


if __name__ == "__main__":
    main(tuple(int(a) for a in sys.argv[1:]) or (8, 32))
