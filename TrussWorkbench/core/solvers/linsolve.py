"""The SPD linear solver behind the flow: one class, the method chosen by size.

The flow solves (M/tau + L) X = B every step with a fixed sparsity pattern and new values.
Measured on this machine (2 cores): a 100 x 100 system costs 0.8 ms with ``splu`` and 0.14 ms
with a dense LAPACK Cholesky (``dpotrf``/``dpotrs``) when the machine is idle, but the dense
path goes through the multithreaded OpenBLAS and took 7 ms per solve when the cores were
shared (Example 2: 5.5 s of 800 steps), while a block Jacobi-preconditioned CG over the three
coordinates needs no BLAS threads and costs about the same CPU time: started from the
previous step's implicit correction (``FreeBlockSystem``) it needs 3.4 iterations on average
on Example 2.  So ``auto`` picks CHOLMOD when scikit-sparse is importable (one csc object, its
symbolic analysis reused: 0.1 ms per solve on Example 2), otherwise CG (faster than ``splu``
from small sizes up to 8k unknowns and beyond, docs/numerics.md), falling back to ``splu``
if CG does not converge.  "dense" and "splu" remain selectable.
"""

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from ..errors import SolverError

DENSE_LIMIT = 0      # "auto" never picks dense: see the module docstring
CG_RTOL = 1e-12      # relative residual per column
CG_MAXITER = 2000
FACTOR_LIMIT = 10000  # ``factorize`` with method "cg": an LU up to this many unknowns

try:  # optional, never installed by us
    from sksparse.cholmod import analyze as _cholmod_analyze  # type: ignore
except Exception:  # pragma: no cover - depends on the machine
    _cholmod_analyze = None


def spmm(A, X):
    """A @ X for a csr matrix without scipy's operator dispatch (about 30 us per call, which
    is most of the cost for the small products of a time step)."""
    try:
        return A._mul_multivector(X) if X.ndim == 2 else A._mul_vector(X)
    except AttributeError:  # pragma: no cover - other scipy versions
        return A @ X


class SPDSolver:
    """Solves A X = B for SPD matrices sharing one csr pattern.

    Args:
        indptr, indices: the csr pattern of A (n, n), sorted, without duplicates.
        method: "auto" | "dense" | "cholmod" | "cg" | "splu".
    """

    def __init__(self, indptr, indices, method="auto"):
        self.indptr = np.asarray(indptr, dtype=np.int64)
        self.indices = np.asarray(indices, dtype=np.int64)
        self.n = len(self.indptr) - 1
        if method == "auto":
            if self.n < DENSE_LIMIT:
                method = "dense"
            elif _cholmod_analyze is not None:
                method = "cholmod"
            else:
                method = "cg"
        if method == "cholmod" and _cholmod_analyze is None:
            raise SolverError("linear solver: method 'cholmod' needs scikit-sparse; "
                              "use method 'auto'")
        self.method = method
        self._previous = None
        self._symbolic = None
        if method == "dense":
            rows = np.repeat(np.arange(self.n), np.diff(self.indptr))
            self._flat = rows * self.n + self.indices

    def matrix(self, data):
        """The csr matrix for values `data` in the fixed pattern (one object, data replaced:
        building a csr_matrix checks its format, 0.3 ms at this size)."""
        if getattr(self, "_matrix", None) is None:
            self._matrix = sp.csr_matrix((np.array(data, dtype=np.float64), self.indices,
                                          self.indptr), shape=(self.n, self.n))
        else:
            self._matrix.data[:] = data
        return self._matrix

    def solve(self, data, B, guess=None):
        """X (n, k) with A(data) X = B (n, k); `guess` (n, k) starts an iterative method
        (default: the previous solution)."""
        B = np.asarray(B, dtype=np.float64)
        if self.n == 0:
            return np.zeros_like(B)
        self._guess = guess
        X = getattr(self, "_solve_" + self.method)(data, B)
        if not np.isfinite(X).all():
            raise SolverError("linear solve produced NaN: the mesh degenerated; "
                              "use a smaller time step")
        self._previous = X
        return X

    def factorize(self, data):
        """A solve(B) -> X for A(data), factorised once: several right-hand sides in turn
        (the flow's tangential sub-steps share one matrix)."""
        if self.n == 0:
            return np.zeros_like
        if self.method == "dense":
            solve = self._factor_dense(data)
        elif self.method == "cholmod":  # pragma: no cover - needs scikit-sparse
            solve = self._factor_cholmod(data)
        elif self.method == "splu" or self.n <= FACTOR_LIMIT:
            # several right-hand sides: one LU beats one warm CG per right-hand side up to
            # ~10k unknowns (Example 2 without CHOLMOD, 5 sub-steps: 0.98 s instead of 1.16 s)
            solve = self._lu(data).solve
        else:
            return lambda B: self.solve(data, B)

        def checked(B):
            X = solve(B)
            if not np.isfinite(X).all():
                raise SolverError("linear solve produced NaN: the mesh degenerated; "
                                  "use a smaller time step")
            self._previous = X
            return X
        return checked

    def _solve_dense(self, data, B):
        return self._factor_dense(data)(B)

    def _factor_dense(self, data):
        A = np.zeros(self.n * self.n)
        A[self._flat] = data
        # A is symmetric, so the transposed view is the same matrix in Fortran order
        factor, info = lapack.dpotrf(A.reshape(self.n, self.n).T, lower=0, overwrite_a=1)
        if info != 0:
            raise SolverError("linear solve: the system matrix is not positive definite "
                              "(a triangle flipped or collapsed); use a smaller time step")
        return lambda B: lapack.dpotrs(factor, B, lower=0)[0]

    def _solve_cholmod(self, data, B):  # pragma: no cover - needs scikit-sparse
        return self._factor_cholmod(data)(B)

    def _factor_cholmod(self, data):  # pragma: no cover - needs scikit-sparse
        # A is symmetric: its csr arrays are its csc arrays; keep one csc object and only
        # replace its values (a csr -> csc conversion per step cost a third of the step)
        if getattr(self, "_csc", None) is None:
            self._csc = sp.csc_matrix((np.array(data, dtype=np.float64), self.indices,
                                       self.indptr), shape=(self.n, self.n))
        else:
            self._csc.data[:] = data
        if self._symbolic is None:
            self._symbolic = _cholmod_analyze(self._csc)
        try:
            self._symbolic.cholesky_inplace(self._csc)
        except Exception as error:     # CholmodNotPositiveDefiniteError and kin
            raise SolverError("linear solve: the system matrix is not positive definite (a "
                              "triangle flipped or collapsed); use a smaller time step") \
                from error
        return self._symbolic

    def _solve_splu(self, data, B):
        return self._lu(data).solve(B)

    def _lu(self, data):
        # A is symmetric: a symmetric ordering on A + A^T and the diagonal as pivots, 1.4x
        # faster than the default COLAMD at 115 and at 8312 unknowns (24 vs 34 ms)
        return splu(self.matrix(data).tocsc(), permc_spec="MMD_AT_PLUS_A",
                    options=dict(SymmetricMode=True))

    def _solve_cg(self, data, B):
        """Jacobi-preconditioned CG on all columns at once, warm-started."""
        A = self.matrix(data)
        diagonal = A.diagonal()
        if (diagonal <= 0).any():
            raise SolverError("linear solve: a non-positive diagonal entry (a collapsed "
                              "triangle); use a smaller time step")
        inverse = (1.0 / diagonal)[:, None]
        start = self._guess if self._guess is not None else self._previous
        X = np.array(start, dtype=np.float64) if start is not None and \
            start.shape == B.shape else np.zeros_like(B)
        R = B - spmm(A, X)
        goal = (CG_RTOL ** 2) * np.einsum("ij,ij->j", B, B) + 1e-300
        Z = inverse * R
        D = Z.copy()
        rz = np.einsum("ij,ij->j", R, Z)
        for iteration in range(CG_MAXITER):
            if (np.einsum("ij,ij->j", R, R) <= goal).all():
                self.iterations = iteration
                return X
            AD = spmm(A, D)
            step = rz / np.maximum(np.einsum("ij,ij->j", D, AD), 1e-300)
            X += step * D
            R -= step * AD
            Z = inverse * R
            rz_new = np.einsum("ij,ij->j", R, Z)
            D = Z + (rz_new / np.maximum(rz, 1e-300)) * D
            rz = rz_new
        return self._solve_splu(data, B)


class FreeBlockSystem:
    """The flow's linear system on the free vertices of a fixed triangulation:
    (M/tau + L_ff) X_f = M_f/tau B_f - L_fb B_b, with L the cotangent stiffness.

    Index maps from the 12 m per-face stiffness entries (the weights w (3m,) of the edges
    (F1,F2), (F2,F0), (F0,F1) stacked) to the csr data of the free block are built once, so a
    step assembles with one sparse product (``stiffness``).

    Args:
        F: (m, 3) faces; n: vertex count; free_ids: (f,) the unknown vertices.
    """

    def __init__(self, F, n, free_ids):
        m = len(F)
        self.free_ids = free_ids
        i = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
        j = np.concatenate([F[:, 2], F[:, 0], F[:, 1]])
        local = -np.ones(n, dtype=np.int64)
        local[free_ids] = np.arange(len(free_ids))
        rows = np.concatenate([i, j, i, j])
        cols = np.concatenate([j, i, i, j])
        src = np.tile(np.arange(3 * m), 4)
        sgn = np.repeat([-1.0, -1.0, 1.0, 1.0], 3 * m)
        keep = (local[rows] >= 0) & (local[cols] >= 0)
        r, c = local[rows[keep]], local[cols[keep]]
        self.entry_src, self.entry_sgn = src[keep], sgn[keep]
        nf = len(free_ids)
        diag = np.arange(nf)
        r_all, c_all = np.concatenate([r, diag]), np.concatenate([c, diag])
        pattern = sp.coo_matrix((np.ones(len(r_all)), (r_all, c_all)), shape=(nf, nf)).tocsr()
        pattern.sort_indices()
        keys = np.repeat(np.arange(nf), np.diff(pattern.indptr)) * nf + pattern.indices
        self.entry_pos = np.searchsorted(keys, r * nf + c)
        self.diag_pos = np.searchsorted(keys, diag * nf + diag)
        self.nnz = len(keys)
        # (nnz, 3m): +-1 where an edge weight enters an entry (a product, 6x faster than a
        # bincount at 136k vertices)
        self._assembly = sp.csr_matrix((self.entry_sgn, (self.entry_pos, self.entry_src)),
                                       shape=(self.nnz, 3 * m))
        self.solver = SPDSolver(pattern.indptr, pattern.indices) if nf else None
        # L_ff in the same pattern, its values replaced per step (free_laplacian_times)
        self._L = sp.csr_matrix((np.zeros(self.nnz), pattern.indices, pattern.indptr),
                                shape=(nf, nf))
        # edges between a free vertex (row) and a fixed one: - L_fb X_b = sum_e w_e X_b
        edge = np.arange(3 * m)
        fb = [(edge[(local[a] >= 0) & (local[b] < 0)], a, b) for a, b in ((i, j), (j, i))]
        self.fb_src = np.concatenate([e for e, _, _ in fb])
        self.fb_vertex = np.concatenate([b[e] for e, _, b in fb])
        fb_row = np.concatenate([local[a[e]] for e, a, _ in fb])
        self.fb_map = sp.csr_matrix((np.ones(len(fb_row)), (fb_row, np.arange(len(fb_row)))),
                                    shape=(nf, len(fb_row)))
        if len(fb_row) == 0:
            self.fb_src = None
        # the sub-steps keep positions in this order, free vertices first (slices, not
        # index arrays, for the unknowns): Xp = X[order], X = Xp[rank]
        self.order = np.concatenate([free_ids, np.flatnonzero(local < 0)])
        self.rank = np.empty(n, dtype=np.int64)
        self.rank[self.order] = np.arange(n)
        self.fb_rows = self.rank[self.fb_vertex] if self.fb_src is not None else None
        self._correction = None

    def stiffness(self, w):
        """(nnz,) the values of L_ff (the free block of the stiffness) for edge weights w."""
        return spmm(self._assembly, w)

    def free_laplacian_times(self, w, stiffness, Xp):
        """(f, 3) the free rows of L X, Xp (n, 3) in ``order`` (free vertices first):
        L_ff X_f + L_fb X_b with the L_ff values ``stiffness`` (one product, no edge loop)."""
        nf = len(self.free_ids)
        self._L.data = stiffness
        LX = spmm(self._L, Xp[:nf])
        if self.fb_src is not None:
            LX -= spmm(self.fb_map, w[self.fb_src][:, None] * Xp.take(self.fb_rows, axis=0))
        return LX

    def factorize(self, w, M, tau, stiffness=None):
        """solve(Bp) -> Bp for positions Bp (n, 3) in ``order`` (free vertices first): its
        free rows replaced by the solution of the system, in place, the matrix factorised
        once for several Bp (the flow's sub-steps).  `stiffness`: ``stiffness(w)`` if known."""
        if self.solver is None:
            return lambda B: B
        data = self.stiffness(w) if stiffness is None else stiffness.copy()
        free = self.free_ids
        nf = len(free)
        mass = (M[free] / tau)[:, None]
        data[self.diag_pos] += mass[:, 0]
        factor = self.solver.factorize(data)
        w_fb = w[self.fb_src][:, None] if self.fb_src is not None else None
        fb_rows = self.fb_rows

        def solve(Bp):
            rhs = mass * Bp[:nf]
            if w_fb is not None:
                rhs += spmm(self.fb_map, w_fb * Bp.take(fb_rows, axis=0))
            Bp[:nf] = factor(rhs)
            return Bp
        return solve

    def solve(self, w, M, tau, B, stiffness=None):
        """(n, 3): B with its free rows replaced by the solution (fixed rows kept);
        `stiffness`: ``stiffness(w)`` if known."""
        if self.solver is None:
            return B.copy()
        data = self.stiffness(w) if stiffness is None else stiffness.copy()
        free = self.free_ids
        Mf = M[free]
        data[self.diag_pos] += Mf / tau
        rhs = Mf[:, None] / tau * B[free]
        if self.fb_src is not None:
            rhs += spmm(self.fb_map, w[self.fb_src][:, None] * B[self.fb_vertex])
        # the implicit correction S^n - S~ changes slowly from step to step: start CG from it
        start = B[free]
        guess = start + self._correction if self._correction is not None else None
        X = B.copy()
        X[free] = solution = self.solver.solve(data, rhs, guess)
        self._correction = solution - start
        return X
