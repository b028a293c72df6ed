"""Tangential redistribution along all curves of a network at once (paper eq. 8, 17-29, 31-33).

All curves are concatenated into flat arrays (``nodes``, ``offsets``); a curve's segments are
numbered in the same order, so the recursion for alpha_w (eq. 28/29) is one ``np.cumsum`` over
all segments minus each curve's value at its start, and the per-curve sums of eq. 24/25 are one
``np.add.reduceat``.

The formulas as implemented (docs/numerics.md, checked here):
- beta~ = beta_1 k_1 + beta_2 k_2 is built from v = +Delta_S S = H N (the paper's I_j is
  written with S_i - S_ip, i.e. -Delta S).
- The recursion uses h_(j-1), the segment *behind* node j: alpha_j - alpha_(j-1) is the rate at
  which segment j-1 grows, so omega (target - h_(j-1)) relaxes that segment (the printed h_j
  diverges).  The beta~ term is integrated over the same segment by the trapezoid rule, the
  rule of eq. 25, so that on an open uniform curve alpha returns to 0 at the far end exactly.
- Averaged tangents (eq. 18) and normals (eq. 21) are normalised; eq. 20 is
  (t_j - t_(j-1)) / ((h_j + h_(j-1)) / 2) with unit segment tangents t.
- Closed curves pin alpha = 0 at their first node (it fixes the free rotation).
- mode "length" (eq. 29/31): the first segment relaxes towards the last one (eq. 31), the inner
  segments h_1..h_(np-2) towards the target; boundary curves and closed curves keep the uniform
  rule (a boundary side's length is fixed, so only uniform spacing is reachable there).
- Static surfaces (eq. 32/33): pass DS = None, then beta~ = 0.
"""

import numpy as np
import scipy.sparse as sp

from ..catalog import MODES
from ..errors import NetworkError
from .linsolve import spmm
from ..mesh.operators import cross


class FlatCurves:
    """The contract's flat arrays built from a list of ``Curve`` (used before or instead of
    ``CurveNetwork``): ``nodes`` (N,), ``offsets`` (c+1,), ``closed`` (c,), ``side`` (c,),
    ``names`` (c,)."""

    def __init__(self, curves):
        if not curves:
            raise NetworkError("curve network: no curves; choose at least one family")
        self.nodes = np.concatenate([np.asarray(c.vertices, dtype=np.int64) for c in curves])
        counts = np.array([len(c.vertices) for c in curves], dtype=np.int64)
        self.offsets = np.concatenate([[0], np.cumsum(counts)])
        self.closed = np.array([bool(c.closed) for c in curves])
        self.side = np.array([int(c.side) for c in curves], dtype=np.int64)
        self.end_ratio = np.array([float(getattr(c, "end_ratio", 1.0)) for c in curves])
        self.names = [f"{c.family}[{k}]" for k, c in enumerate(curves)]


def segment_vectors(S, a, b):
    """(s, 3) S[b] - S[a] for positions S (n, 3) and end rows a, b (s,)."""
    # take(axis=0) is 2.5x faster than S[index] for (n, 3) rows
    D = S.take(b, axis=0)
    D -= S.take(a, axis=0)
    return D


def segment_lengths(S, a, b):
    """(s,) |S[b] - S[a]| for positions S (n, 3) and end rows a, b (s,)."""
    D = segment_vectors(S, a, b)
    return np.sqrt(np.einsum("ij,ij->i", D, D))


def as_flat(network):
    """Accept a CurveNetwork (flat arrays) or a list of Curves."""
    if isinstance(network, (list, tuple)):
        return FlatCurves(list(network))
    return network


class CurveSweep:
    """Precomputed index arrays for evaluating alpha_w and v_T on all curves at once.

    Args:
        network: flat arrays (``nodes``, ``offsets``, ``closed``, ``side``) or a list of Curve.
        vertex_count: n, the number of mesh vertices.
        mode: "uniform" (eq. 28 / 32) or "length" (eq. 29, 31 / 33).
        omega: redistribution speed.
        target: prescribed segment length (mode "length"), in the solver's units.
    """

    def __init__(self, network, vertex_count, mode, omega, target=None):
        net = as_flat(network)
        self.names = list(getattr(net, "names", [])) or None
        nodes = np.asarray(net.nodes, dtype=np.int64)
        offsets = np.asarray(net.offsets, dtype=np.int64)
        closed = np.asarray(net.closed, dtype=bool)
        side = np.asarray(net.side, dtype=np.int64)
        count = np.diff(offsets)
        if (count < 2).any():
            k = int(np.flatnonzero(count < 2)[0])
            raise NetworkError(f"curve {self.curve_name(k)}: fewer than two vertices; "
                               "remove it from the network")
        c = len(count)
        self.nodes, self.offsets, self.closed, self.side = nodes, offsets, closed, side
        self.vertex_count = vertex_count
        self.mode, self.omega = mode, float(omega)
        self.target = None if target is None else float(target)
        curve_of_node = np.repeat(np.arange(c), count)
        position = np.arange(len(nodes)) - offsets[curve_of_node]
        k_of_node = count[curve_of_node]
        seg_count = count - 1 + closed
        seg_offsets = np.concatenate([[0], np.cumsum(seg_count)])
        self.seg_offsets = seg_offsets
        seg_curve = np.repeat(np.arange(c), seg_count)
        seg_pos = np.arange(seg_offsets[-1]) - seg_offsets[seg_curve]
        self.seg_a = offsets[seg_curve] + seg_pos
        self.seg_b = offsets[seg_curve] + (seg_pos + 1) % count[seg_curve]
        self.seg_curve, self.seg_count = seg_curve, seg_count
        self._inverse_count = 1.0 / seg_count
        self.seg_va, self.seg_vb = nodes[self.seg_a], nodes[self.seg_b]
        self._t_ext = np.zeros((len(self.seg_a) + 1, 3))     # last row: "no segment"
        is_closed = closed[curve_of_node]
        last = position == k_of_node - 1
        first = position == 0
        self.next_seg = np.where(last & ~is_closed, -1, seg_offsets[curve_of_node] + position)
        self.prev_seg = np.where(first, np.where(is_closed, seg_offsets[curve_of_node]
                                                 + k_of_node - 1, -1),
                                 seg_offsets[curve_of_node] + position - 1)
        self.open_first = first & ~is_closed
        self.open_last = last & ~is_closed
        self.inner = ~(self.open_first | self.open_last)
        # eq. 28/29 recursion: alpha at node p = sum of the increments of segments 0..p-1
        self.alpha_hi = seg_offsets[curve_of_node] + position
        self.alpha_lo = seg_offsets[curve_of_node]
        prescribed = MODES[mode].length & ~closed & (side < 0)
        self.prescribed = prescribed
        self.uniform_curve = ~prescribed
        seg_prescribed = prescribed[seg_curve]
        self.seg_first = seg_prescribed & (seg_pos == 0)
        self.seg_last = seg_prescribed & (seg_pos == seg_count[seg_curve] - 1)
        self.seg_inner_prescribed = seg_prescribed & ~self.seg_first & ~self.seg_last
        self.seg_uniform = ~seg_prescribed
        self.first_seg_of_curve = seg_offsets[:-1]
        self.last_seg_of_curve = seg_offsets[1:] - 1
        # eq. 31: a prescribed curve's first segment relaxes towards its last (and, for the
        # node after the last inner one, the last towards the first)
        pair = prescribed & (seg_count > 1)
        self._first = self.first_seg_of_curve[pair]
        self._last = self.last_seg_of_curve[pair]
        # a curve may keep its ends in a ratio other than 1 (Curve.end_ratio); None: all 1
        ratio = np.asarray(getattr(net, "end_ratio", np.ones(c)), dtype=np.float64)[pair]
        self._end_ratio = ratio if (ratio != 1.0).any() else None
        # uniform open curves end with alpha = 0 (alpha(0) = alpha(L) = 0, eq. 6)
        self.zero_alpha = self.open_last & ~prescribed[curve_of_node]
        self.curve_of_node = curve_of_node
        self.on_side = side[curve_of_node] >= 0
        self._build_vertex_map()
        self._build_recursion_indices(c)

    def _build_recursion_indices(self, c):
        """Index arrays that make ``alpha_from`` a handful of whole-array calls.

        The goal of each segment is one entry of [h (S,); curve means (c,); target]: a uniform
        curve's mean, the target on prescribed inner segments, the partner end segment on a
        prescribed curve's first and last (eq. 31).  A uniform open curve's last node reads
        its alpha as csum[lo] - csum[lo] = 0 (alpha(L) = 0, eq. 6)."""
        S = len(self.seg_a)
        goal_index = S + self.seg_curve
        goal_index[self.seg_inner_prescribed] = S + c
        goal_index[self._first] = self._last
        goal_index[self._last] = self._first
        self._goal_index = goal_index
        self._goal_pool = np.empty(S + c + 1)
        self._goal_pool[-1] = self.target if self.target is not None else 0.0
        self._csum = np.zeros(S + 1)
        self._alpha_hi = np.where(self.zero_alpha, self.alpha_lo, self.alpha_hi)

    def curve_name(self, k):
        return self.names[k] if self.names else str(k)

    def _build_vertex_map(self):
        """Sparse (n, N) averaging of curve velocities per vertex (eq. 8)."""
        n, nodes = self.vertex_count, self.nodes
        on_side_vertex = np.zeros(n, dtype=bool)
        on_side_vertex[nodes[self.on_side]] = True
        # a boundary vertex takes its boundary curve's velocity alone
        use = ~on_side_vertex[nodes] | self.on_side
        per_vertex = np.bincount(nodes[use], minlength=n).astype(float)
        weight = np.where(use, 1.0 / np.maximum(per_vertex[nodes], 1.0), 0.0)
        self.vertex_map = sp.csr_matrix((weight, (nodes, np.arange(len(nodes)))),
                                        shape=(n, len(nodes)))
        self.node_weight = weight
        self.on_side_vertex = on_side_vertex

    def velocity_map(self, vertex_ids):
        """A ``VelocityGather``: v_T (eq. 8) on the given vertices only."""
        local = -np.ones(self.vertex_count, dtype=np.int64)
        local[vertex_ids] = np.arange(len(vertex_ids))
        sel = np.flatnonzero((local[self.nodes] >= 0) & (self.node_weight > 0))
        return VelocityGather(sel, local[self.nodes[sel]], self.node_weight[sel],
                              len(vertex_ids), len(self.nodes))

    def rate_model(self, S, moving, normals=None, DS=None):
        """Frozen-geometry model of one time step: (h (S,), T (N, 3), R, beta_mid (S,) or
        None), beta_mid as ``beta_segments`` when the flow velocity DS is given.

        With the node tangents T held fixed, the vertices move by dt * v_T (eq. 8) and the
        segments change at dh/dt = R @ alpha, R (S, N) sparse with
        R[s, node] = (W[b, node] - W[a, node]) (t_s . T_node), W the per-vertex weights of
        eq. 8 restricted to the moving vertices (`moving`, (n,) bool).  The sub-steps then
        iterate on h alone, which is exact to first order in the step.
        """
        if getattr(self, "_rate_moving", None) is None or \
                not np.array_equal(self._rate_moving, moving):
            W = self.vertex_map.multiply(moving[:, None].astype(float)).tocsr()
            S_count = len(self.seg_a)
            rows = np.arange(S_count)
            D = sp.csr_matrix((np.concatenate([np.ones(S_count), -np.ones(S_count)]),
                               (np.concatenate([rows, rows]),
                                np.concatenate([self.seg_vb, self.seg_va]))),
                              shape=(S_count, self.vertex_count))
            E = (D @ W).tocsr()
            E.sort_indices()
            self._rate = E
            self._rate_coef = E.data.copy()
            self._rate_row = np.repeat(np.arange(S_count), np.diff(E.indptr))
            self._rate_col = E.indices.copy()
            self._rate_moving = moving.copy()
        P, h, t_ext, T = self.geometry(S)
        beta_mid = None
        if DS is not None:
            beta = self.beta_tilde(P, t_ext, T, h, normals[self.nodes], DS[self.nodes])
            beta_mid = 0.5 * (beta[self.seg_a] + beta[self.seg_b])
        t = t_ext[:-1]
        self._rate.data[:] = self._rate_coef * np.einsum(
            "ij,ij->i", t[self._rate_row], T[self._rate_col])
        return h, T, self._rate, beta_mid

    def length_error(self, h):
        """(max relative deviation, short curve or None) for segment lengths h: from the
        target on prescribed inner segments, from the curve's mean on uniform curves; `short`
        is a prescribed curve whose end segments fell below a tenth of the target."""
        error, short = 0.0, None
        if self.target is not None and self.seg_inner_prescribed.any():
            error = float(np.max(np.abs(h[self.seg_inner_prescribed] - self.target))
                          / self.target)
            ends = self.seg_first | self.seg_last
            small = h[ends] < 0.1 * self.target
            if small.any():
                short = int(self.seg_curve[ends][np.argmax(small)])
        if self.seg_uniform.any():
            mean = np.add.reduceat(h, self.first_seg_of_curve) / self.seg_count
            dev = np.abs(h - mean[self.seg_curve]) / mean[self.seg_curve]
            error = max(error, float(dev[self.seg_uniform].max()))
        return error, short

    def segment_lengths(self, S):
        """(segments,) h for positions S (n, 3)."""
        return segment_lengths(S, self.seg_va, self.seg_vb)

    def geometry(self, S):
        P = None
        D = segment_vectors(S, self.seg_va, self.seg_vb)
        h = np.sqrt(np.einsum("ij,ij->i", D, D))
        if not h.min() > 0:
            s = int(np.flatnonzero(~(h > 0))[0])
            raise NetworkError(f"curve {self.curve_name(int(self.seg_curve[s]))}: two "
                               "consecutive vertices coincide (the mesh folded)")
        t_ext = self._t_ext
        np.divide(D, h[:, None], out=t_ext[:-1])
        T = t_ext.take(self.prev_seg, axis=0)
        T += t_ext.take(self.next_seg, axis=0)
        T /= np.sqrt(np.einsum("ij,ij->i", T, T))[:, None]
        return P, h, t_ext, T

    def beta_segments(self, S, normals, DS):
        """(segments,) the mean of beta~ over each segment (trapezoid of the node values).

        beta~ changes with the surface's shape, not with the tangential sliding, so the flow
        evaluates it once per time step and keeps it over the tangential sub-steps.
        """
        P, h, t_ext, T = self.geometry(S)
        beta = self.beta_tilde(P, t_ext, T, h, normals[self.nodes], DS[self.nodes])
        return 0.5 * (beta[self.seg_a] + beta[self.seg_b])

    def alpha(self, S, normals=None, DS=None, beta_mid=None, max_move=None):
        """alpha_w (N,) and the unit node tangents T (N, 3) for positions S (n, 3).

        Args:
            S: (n, 3) vertex positions.
            normals: (n, 3) unit vertex normals (needed only with DS).
            DS: (n, 3) the flow velocity Delta_S S (zero on fixed vertices), or None (static).
            beta_mid: (segments,) precomputed ``beta_segments`` (instead of normals and DS).
            max_move: if given, |alpha| is capped at max_move times the shorter segment at
                each node, so that a large initial mismatch (a prescribed length far from the
                natural one) is worked off over several steps instead of folding the mesh.
        """
        P, h, t_ext, T = self.geometry(S)
        if beta_mid is None and DS is not None:
            beta = self.beta_tilde(P, t_ext, T, h, normals[self.nodes], DS[self.nodes])
            beta_mid = 0.5 * (beta[self.seg_a] + beta[self.seg_b])
        alpha = self.alpha_from(h, beta_mid)
        if max_move is not None:
            h_ext = np.concatenate([h, [np.inf]])
            cap = max_move * np.minimum(h_ext[self.prev_seg], h_ext[self.next_seg])
            alpha = np.minimum(np.maximum(alpha, -cap), cap)
        return alpha, T

    def beta_increments(self, h, beta_mid):
        """(S,) the beta~ part of the recursion increments: h_j beta~_j minus, on uniform
        curves, h_j times the curve's mean beta~ (eq. 25, 28); zeros if beta_mid is None."""
        if beta_mid is None:
            return None
        beta_seg = h * beta_mid
        total = np.add.reduceat(h, self.first_seg_of_curve)
        mean = np.add.reduceat(beta_seg, self.first_seg_of_curve) / total
        return beta_seg - h * (mean * self.uniform_curve)[self.seg_curve]

    def alpha_from(self, h, beta_mid=None, beta_inc=None):
        """alpha (N,) from segment lengths h (S,): the recursion as one cumulative sum.

        beta_inc (from ``beta_increments``) may be given instead of beta_mid (the flow keeps
        it over the sub-steps of one time step)."""
        S = len(h)
        pool = self._goal_pool
        pool[:S] = h
        np.multiply(np.add.reduceat(h, self.first_seg_of_curve), self._inverse_count,
                    out=pool[S:-1])
        inc = pool.take(self._goal_index)
        if self._end_ratio is not None:
            inc[self._first] *= self._end_ratio
            inc[self._last] /= self._end_ratio
        inc -= h
        inc *= self.omega
        if beta_inc is None and beta_mid is not None:
            beta_inc = self.beta_increments(h, beta_mid)
        if beta_inc is not None:
            inc += beta_inc
        csum = self._csum
        np.cumsum(inc, out=csum[1:])
        alpha = csum.take(self._alpha_hi)
        alpha -= csum.take(self.alpha_lo)
        return alpha

    def beta_tilde(self, P, t_ext, T, h, N1, V):
        """(N,) beta_1 k_1 + beta_2 k_2 (eq. 20-23, 26) at every node.

        kappa_j = (A_j - B_j) / d_j from one pool of tangents [segment t; node T]: inner nodes
        (t_j - t_(j-1)) / ((h_j + h_(j-1)) / 2) (eq. 20), first node (T_1 - t_0) / h_0, last
        (t_last - T_(np-1)) / h_last; the index arrays are built once (``_kappa_indices``).
        """
        if not hasattr(self, "_kappa_a"):
            self._kappa_indices()
        pool = np.concatenate([t_ext, T])
        h_ext = np.concatenate([h, [0.0]])
        d = self._kappa_cp * h_ext.take(self.prev_seg)
        d += self._kappa_cn * h_ext.take(self.next_seg)
        kappa = pool.take(self._kappa_a, axis=0)
        kappa -= pool.take(self._kappa_b, axis=0)
        kappa /= d[:, None]
        N2 = cross(T, N1)
        return np.einsum("ij,ij->i", V, N1) * np.einsum("ij,ij->i", kappa, N1) + \
            np.einsum("ij,ij->i", V, N2) * np.einsum("ij,ij->i", kappa, N2)

    def _kappa_indices(self):
        offset = len(self.seg_a) + 1             # node tangents follow the segment tangents
        node = np.arange(len(self.nodes))
        first, last = self.open_first, self.open_last
        self._kappa_a = np.where(first, offset + node + 1, np.where(
            last, self.prev_seg, self.next_seg))
        self._kappa_b = np.where(first, self.next_seg, np.where(
            last, offset + node - 1, self.prev_seg))
        self._kappa_cp = np.where(first, 0.0, np.where(last, 1.0, 0.5))
        self._kappa_cn = np.where(first, 1.0, np.where(last, 0.0, 0.5))

    def velocity(self, alpha, T):
        """(n, 3) v_T per vertex by eq. 8 (vertices on no curve get 0)."""
        return self.vertex_map @ (alpha[:, None] * T)


class VelocityGather:
    """v_T (eq. 8) on k vertices from the node speeds alpha (N,): a csr matrix (3k, N) whose
    values (node weight x tangent component x scale) are set once per step (``set``), so a
    sub-step costs one sparse product.

    Args:
        sel: (q,) the nodes that move these vertices; rows: (q,) their vertex in 0..k-1;
        weight: (q,) their eq. 8 weights; count: k; nodes: N.
    """

    def __init__(self, sel, rows, weight, count, nodes):
        self.sel, self.weight, self.count = sel, weight, count
        row3 = (3 * rows[:, None] + np.arange(3)).ravel()
        col3 = np.repeat(sel, 3)
        self._order = np.lexsort((col3, row3))          # csr order: by row, then column
        indptr = np.concatenate([[0], np.cumsum(np.bincount(row3, minlength=3 * count))])
        self.matrix = sp.csr_matrix((np.zeros(len(row3)), col3[self._order], indptr),
                                    shape=(3 * count, nodes))

    def set(self, T, scale=1.0):
        """Tangents T (N, 3) of this step; the result is multiplied by `scale`."""
        values = (self.weight * scale)[:, None] * T.take(self.sel, axis=0)
        self.matrix.data[:] = values.ravel()[self._order]
        return self

    def __call__(self, alpha):
        """(k, 3) v_T for node speeds alpha (N,)."""
        return spmm(self.matrix, alpha).reshape(-1, 3)


class SideGlide:
    """Boundary vertices that glide along their boundary side (paper: v_T on the boundary is
    tangent to it), driven by the alpha of the network curve lying on that side.

    A vertex is kept as its arc length s along its side (solver units).  Inside the sub-steps
    points come from a fine arc-length table of each side (linear interpolation, error ~1e-8
    of the size); after the last sub-step they are evaluated exactly on the side, so a
    boundary vertex never leaves its curve.  Corners (vertex_side == -2) stay fixed.

    Args:
        sweep: CurveSweep of the network.
        sides: list of Side (``evaluate``, ``arclength``, ``parameter_at``, ``length``).
        patch: the Patch (``vertex_side``, ``side_parameter``).
        center, scale: the solver's normalisation X = (V - center) / scale.
    """

    TABLE = 4097

    def __init__(self, sweep, sides, patch, center, scale):
        self.sides, self.center, self.scale = sides, center, scale
        vertex_side = np.asarray(patch.vertex_side)
        t_side = np.asarray(patch.side_parameter, dtype=float)
        nodes = sweep.nodes
        node_side = sweep.side[sweep.curve_of_node]
        use = (node_side >= 0) & (vertex_side[nodes] >= 0) & (vertex_side[nodes] == node_side)
        self.node = np.flatnonzero(use)
        self.vertices = nodes[self.node]
        self.count = len(self.vertices)
        self.side_of = vertex_side[self.vertices]
        sign = np.ones(len(sweep.side))
        for c in np.flatnonzero(sweep.side >= 0):
            t = t_side[nodes[sweep.offsets[c]:sweep.offsets[c + 1]]]
            d = np.diff(t[np.isfinite(t)])
            sign[c] = -1.0 if np.sum(np.sign(d)) < 0 else 1.0
        self.sign = sign[sweep.curve_of_node[self.node]]
        self.length = np.array([float(side.length) for side in sides]) / scale
        self.closed = np.array([bool(getattr(side, "closed", False)) for side in sides])
        s = np.empty(self.count)
        K = self.TABLE
        tables = []
        for k, side in enumerate(sides):
            mine = self.side_of == k
            if mine.any():
                s[mine] = np.asarray(side.arclength(t_side[self.vertices[mine]])) / scale
            arc = np.linspace(0.0, float(side.length), K)
            tables.append((np.asarray(side.evaluate(side.parameter_at(arc))) - center) / scale)
        self.s = s
        self.table = np.concatenate(tables)
        self.inverse_step = ((K - 1) / self.length)[self.side_of]
        self.base = (K * np.arange(len(sides)))[self.side_of]
        self.vertex_length = self.length[self.side_of]
        self.vertex_closed = self.closed[self.side_of]

    def start(self):
        return self.s.copy()

    def commit(self, s):
        self.s = s

    def advance(self, s, alpha, dt):
        """New arc lengths after dt with the curve speeds alpha (N,)."""
        s = s + dt * alpha[self.node] * self.sign
        length = self.vertex_length
        if self.vertex_closed.any():
            return np.where(self.vertex_closed, np.mod(s, length),
                            np.minimum(np.maximum(s, 0.0), length))
        return np.minimum(np.maximum(s, 0.0), length)

    def points(self, s, exact=False, caller=False):
        """(count, 3) positions in solver units for arc lengths s (exact: evaluated on the
        sides; caller: exact and in the caller's units)."""
        if not exact:
            g = s * self.inverse_step
            i = np.minimum(g.astype(np.int64), self.TABLE - 2)
            f = (g - i)[:, None]
            lower = self.table[self.base + i]
            return lower + f * (self.table[self.base + i + 1] - lower)
        P = np.empty((self.count, 3))
        for k, side in enumerate(self.sides):
            mine = self.side_of == k
            if mine.any():
                t = side.parameter_at(s[mine] * self.scale)
                P[mine] = np.asarray(side.evaluate(t))
        return P if caller else (P - self.center) / self.scale
