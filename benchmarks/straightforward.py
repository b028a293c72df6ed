"""The peer of the benchmarks: a straightforward numpy implementation of the same scheme.

What a first implementation of the paper looks like: the cotangent matrix assembled through a
coo matrix every step, the system ``(M/tau + L)`` refactorised with ``splu`` every step, and
the tangential velocity computed curve by curve (eq. 17-29, 31).
The curves are looped over in Python (numpy along each curve), the boundary vertices one by
one.  It follows TrussWorkbench/core/solvers/flow.py step for step (same normalisation, same
explicit sub-steps, boundary vertices gliding in arc length on their sides), so the two must
agree to round-off and the timing compares implementations, not algorithms.  Not used by the
workbench; it is also an independent check of the solver's result.
"""

import math
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu


def cotangent_matrix(X, F):
    """(n, n) PSD cotangent stiffness, assembled face corner by face corner through coo."""
    rows, cols, vals = [], [], []
    for corner in range(3):
        i, j, k = F[:, corner], F[:, (corner + 1) % 3], F[:, (corner + 2) % 3]
        u, w = X[j] - X[i], X[k] - X[i]
        cot = np.einsum("ij,ij->i", u, w) / np.linalg.norm(np.cross(u, w), axis=1)
        half = 0.5 * cot                       # weight of the edge (j, k) opposite corner i
        rows += [j, k, j, k]
        cols += [k, j, j, k]
        vals += [-half, -half, half, half]
    n = len(X)
    return sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(n, n)).tocsr()


def lumped_areas(X, F):
    area = 0.5 * np.linalg.norm(np.cross(X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 0]]),
                                axis=1)
    return np.bincount(F.ravel(), weights=np.repeat(area / 3.0, 3), minlength=len(X))


def vertex_normals(X, F):
    n = np.cross(X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 0]])
    n /= np.linalg.norm(n, axis=1)[:, None]
    N = np.zeros_like(X)
    for corner in range(3):
        np.add.at(N, F[:, corner], n)
    length = np.linalg.norm(N, axis=1)
    return N / np.where(length > 0, length, 1.0)[:, None]


def curve_alpha(P, N1, DS, closed, prescribed, omega, target):
    """alpha_w (k,) and unit tangents (k, 3) of one curve (eq. 18-29, 31), numpy along the
    curve; the caller loops over the curves."""
    Q = np.vstack([P, P[:1]]) if closed else P
    D = np.diff(Q, axis=0)
    h = np.linalg.norm(D, axis=1)
    t = D / h[:, None]
    zero = np.zeros((1, 3))
    if closed:
        behind, ahead = np.roll(t, 1, axis=0), t
    else:
        behind, ahead = np.vstack([zero, t]), np.vstack([t, zero])
    T = behind + ahead
    T /= np.linalg.norm(T, axis=1)[:, None]
    if DS is None:
        beta = np.zeros(len(P))
    else:
        kappa = np.empty_like(T)
        if closed:
            h_behind = np.roll(h, 1)
            kappa = (ahead - behind) / (0.5 * (h + h_behind))[:, None]
        else:
            kappa[1:-1] = (t[1:] - t[:-1]) / (0.5 * (h[1:] + h[:-1]))[:, None]
            kappa[0] = (T[1] - t[0]) / h[0]
            kappa[-1] = (t[-1] - T[-2]) / h[-1]
        N2 = np.cross(T, N1)
        beta = (np.einsum("ij,ij->i", DS, N1) * np.einsum("ij,ij->i", kappa, N1)
                + np.einsum("ij,ij->i", DS, N2) * np.einsum("ij,ij->i", kappa, N2))
    beta_next = np.roll(beta, -1) if closed else beta[1:]
    beta_here = beta if closed else beta[:-1]
    increments = 0.5 * h * (beta_here + beta_next)
    if prescribed:
        extra = omega * (target - h)
        if len(h) > 1:
            extra[0] = omega * (h[-1] - h[0])
            extra[-1] = omega * (h[0] - h[-1])
        else:
            extra[:] = 0.0
        increments = increments + extra
    else:
        total = h.sum()
        increments = increments - h * increments.sum() / total + omega * (total / len(h) - h)
    alpha = np.concatenate([[0.0], np.cumsum(increments)[:len(P) - 1]])
    if not closed and not prescribed:
        alpha[-1] = 0.0
    return alpha, T


class StraightforwardSolver:
    """The same scheme as core/solvers/flow.py for a disk Patch, written the direct way."""

    def __init__(self, patch, curves, time_step, omega, target, substep_limit=1.0):
        V = patch.mesh.V
        boundary = patch.mesh.boundary_mask
        low, high = V[boundary].min(axis=0), V[boundary].max(axis=0)
        self.center, self.scale = 0.5 * (low + high), float((high - low).max())
        self.X = (V - self.center) / self.scale
        self.F = patch.mesh.F
        self.patch, self.curves = patch, curves
        self.tau, self.omega = time_step, omega
        self.target = target / self.scale
        self.substeps = max(1, math.ceil(omega * time_step / substep_limit - 1e-12))
        self.on_side = np.zeros(len(V), dtype=bool)
        for curve in curves:
            if curve.side >= 0:
                self.on_side[curve.vertices] = True
        self.free = np.flatnonzero(~boundary)
        self.fixed = np.flatnonzero(boundary)
        self.sides = patch.sides
        # boundary vertices gliding on their side: arc length along it (solver units)
        glide = []
        for c, curve in enumerate(curves):
            if curve.side < 0:
                continue
            side = self.sides[curve.side]
            t = patch.side_parameter[curve.vertices]
            sign = -1.0 if np.nansum(np.sign(np.diff(t))) < 0 else 1.0
            positions = np.flatnonzero(patch.vertex_side[curve.vertices] == curve.side)
            vertices = curve.vertices[positions]
            s = side.arclength(patch.side_parameter[vertices]) / self.scale
            glide.append([c, positions, vertices, side, s, sign])
        self.glide = glide

    def tangential_velocity(self, X, DS):
        """(n, 3) v_T per vertex (eq. 8) and each curve's alpha, curve by curve."""
        normals = vertex_normals(X, self.F) if DS is not None else None
        sums = np.zeros_like(X)
        counts = np.zeros(len(X))
        alphas = []
        for curve in self.curves:
            ids = curve.vertices
            prescribed = curve.side < 0 and not curve.closed
            alpha, T = curve_alpha(X[ids], None if DS is None else normals[ids],
                                   None if DS is None else DS[ids], curve.closed, prescribed,
                                   self.omega, self.target)
            alphas.append(alpha)
            # a vertex on a boundary side follows its boundary curve alone
            use = np.ones(len(ids), dtype=bool) if curve.side >= 0 else ~self.on_side[ids]
            np.add.at(sums, ids[use], alpha[use, None] * T[use])
            np.add.at(counts, ids[use], 1.0)
        return sums / np.maximum(counts, 1.0)[:, None], alphas

    def step(self):
        X, F = self.X, self.F
        L = cotangent_matrix(X, F)
        M = lumped_areas(X, F)
        DS = np.zeros_like(X)
        DS[self.free] = -(L @ X)[self.free] / M[self.free, None]
        # eq. 13 in k sub-steps of tau/k, the operator from S^(n-1) (as core/solvers/flow.py)
        dt = self.tau / self.substeps
        A = (sp.diags(M / dt) + L).tocsr()
        A_free = A[self.free]
        lu = splu(A_free[:, self.free].tocsc())
        A_fixed = A_free[:, self.fixed]
        Xt = X.copy()
        for _ in range(self.substeps):
            vT, alphas = self.tangential_velocity(Xt, DS)
            Xt[self.free] += dt * vT[self.free]
            for state in self.glide:               # one boundary curve (side) at a time
                c, positions, vertices, side, s, sign = state
                s = np.clip(s + dt * alphas[c][positions] * sign, 0.0, side.length / self.scale)
                state[4] = s
                Xt[vertices] = (side.evaluate(side.parameter_at(s * self.scale))
                                - self.center) / self.scale
            rhs = M[self.free, None] / dt * Xt[self.free] - A_fixed @ Xt[self.fixed]
            Xt[self.free] = lu.solve(rhs)
        self.X = Xt

    def run(self, steps):
        started = time.perf_counter()
        for _ in range(steps):
            self.step()
        return time.perf_counter() - started

    @property
    def V(self):
        return self.X * self.scale + self.center
