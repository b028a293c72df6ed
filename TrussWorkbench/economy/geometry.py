"""How truss nodes may move, and the member lengths with their sparse Jacobian.

Nodes: inner nodes move freely in 3-D, boundary nodes slide along their side curve (exactly:
a displacement ``s`` along the unit tangent at the start changes the curve parameter by
``s / |c'(t0)|``), corners stay.  A node's displacement ``u`` (3,) lies in its allowed space
(all of R^3, the tangent line, or nothing); ``projectors`` gives the orthogonal projector onto
it, which the symmetric basis (symmetry.py) intersects with the symmetry's fixed space.

Shapes: V (n, 3) float64, edges (e, 2) int64, u (n, 3) displacements.
"""

import numpy as np
import scipy.sparse as sp

INNER, SLIDER, FIXED = 0, 1, 2
_PARAMETER_SAMPLES = 4097
# The canonical grids (economy in units of the tolerance, see optimise.py): positions to
# 2^-20 of the tolerance (2.4 nm at 2.5 mm), curve parameters to 2^-30 of their range unit.
# The same truss given in m or in mm differs in the last digits (about 1e-12 of the
# tolerance at 10 m span); rounded to these grids both give the same numbers, and the
# search, which amplifies last digits, takes the same path.
POSITION_GRID = 2.0 ** -20
PARAMETER_GRID = 2.0 ** -30


def snapped(values, grid=POSITION_GRID):
    """``values`` rounded to multiples of ``grid`` (a power of two: exact in binary)."""
    return np.round(np.asarray(values, dtype=np.float64) / grid) * grid


def side_parameters(sides, vertex_side, V):
    """(n,) parameter of every boundary node on its side (nan elsewhere): the closest of
    ``_PARAMETER_SAMPLES`` arclength samples, refined by Newton steps on |c(t) - p|^2."""
    vertex_side = np.asarray(vertex_side, dtype=np.int64)
    t = np.full(len(V), np.nan)
    fractions = np.linspace(0.0, 1.0, _PARAMETER_SAMPLES)
    for index, side in enumerate(sides):
        mine = np.flatnonzero(vertex_side == index)
        if not mine.size:
            continue
        samples, t_samples = side.points_at_fractions(fractions)
        nearest = np.argmin(((V[mine, None, :] - samples[None]) ** 2).sum(axis=2), axis=1)
        ti = t_samples[nearest]
        for _ in range(4):
            d = side.derivative(ti)
            step = np.einsum("ij,ij->i", side.evaluate(ti) - V[mine], d) / \
                np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
            ti = np.clip(ti - step, side.t0, side.t1)
        t[mine] = ti
    return t


class NodeMotion:
    """The allowed motion of every node.

    Args:
        V: (n, 3) start positions.
        vertex_side: (n,) side index of a boundary node, -1 inside, -2 on a corner (or None:
            every node free).
        sides: list of core ``Side`` objects the boundary nodes slide on.

    Attributes:
        kind: (n,) INNER, SLIDER or FIXED.
        t0: (n,) start parameter of a slider (nan elsewhere).
        tangent: (n, 3) unit tangent of a slider at t0 (zeros elsewhere).
        speed: (n,) |c'(t0)| of a slider (ones elsewhere).
    """

    def __init__(self, V, vertex_side=None, sides=(), canonical=False):
        self.canonical = bool(canonical)
        self.V0 = np.asarray(V, dtype=np.float64).copy()
        n = len(self.V0)
        self.sides = list(sides)
        side_of = np.full(n, -1, np.int64) if vertex_side is None else \
            np.asarray(vertex_side, dtype=np.int64).copy()
        side_of[(side_of >= len(self.sides))] = -2   # a side we cannot slide on: keep the node
        self.side_of = side_of
        self.kind = np.where(side_of == -1, INNER, np.where(side_of >= 0, SLIDER, FIXED))
        self.t0 = side_parameters(self.sides, side_of, self.V0)
        if self.canonical:
            self.V0 = snapped(self.V0)
            self.t0 = snapped(self.t0, PARAMETER_GRID)
        self.tangent = np.zeros((n, 3))
        self.speed = np.ones(n)
        for index, side in enumerate(self.sides):
            mine = np.flatnonzero(side_of == index)
            if mine.size:
                # the slider starts on its curve (to the position grid when canonical)
                self.V0[mine] = self._snap(side.evaluate(self.t0[mine]))
        self._closed = [side.closed for side in self.sides]
        self._sliders = np.flatnonzero(self.kind == SLIDER)
        self._taylor, self._smooth = self._prepare_taylor()
        # the tangent from the Taylor coefficients, which are exact functions of snapped
        # points when canonical (a finite difference at a tiny step would amplify last digits)
        c1 = self._taylor[0]
        if self._sliders.size:
            self.speed[self._sliders] = np.linalg.norm(c1, axis=1)
            self.tangent[self._sliders] = c1 / self.speed[self._sliders][:, None]

    def _snap(self, points):
        return snapped(points) if self.canonical else points

    @property
    def count(self):
        return len(self.V0)

    def projectors(self):
        """(n, 3, 3) orthogonal projectors onto each node's allowed displacements."""
        P = np.zeros((self.count, 3, 3))
        P[self.kind == INNER] = np.eye(3)
        sliders = self.kind == SLIDER
        P[sliders] = np.einsum("ni,nj->nij", self.tangent[sliders], self.tangent[sliders])
        return P

    def positions(self, u, exact=False, derivatives=True):
        """Positions and their derivative for displacements ``u`` (n, 3).

        A slider's parameter moves by dt = (tangent . u) / |c'(t0)|.  On a smooth side its
        point is the cubic Taylor polynomial of the curve about t0 (derivatives by central
        differences, taken once, and checked against the curve: within 1e-10 of the side's
        size at dt = 1e-3 of the range); on another side (a polyline) and with ``exact=True``
        the curve itself is evaluated.

        Returns:
            X: (n, 3) node positions.
            W: (n, 3, 3) dX/du (identity inside, c'(t)/|c'(t0)| tangent^T on a slider, zero
               on a corner); None unless ``derivatives``.
        """
        u = np.asarray(u, dtype=np.float64).reshape(self.count, 3)
        X = self.V0.copy()
        W = np.zeros((self.count, 3, 3)) if derivatives else None
        inner = self.kind == INNER
        X[inner] += u[inner]
        if derivatives:
            W[inner] = np.eye(3)
        mine = self._sliders
        if not mine.size:
            return X, W
        dt = np.einsum("ij,ij->i", u[mine], self.tangent[mine]) / self.speed[mine]
        c1, c2, c3 = self._taylor
        step = dt[:, None]
        X[mine] += (c1 + (c2 / 2 + c3 * step / 6) * step) * step
        d = c1 + (c2 + c3 * step / 2) * step
        for index, side in enumerate(self.sides):
            if self._smooth[index] and not exact:
                continue
            on = np.flatnonzero(self.side_of[mine] == index)
            if not on.size:
                continue
            t = self.t0[mine[on]] + dt[on]
            if self._closed[index]:
                t = side.t0 + np.mod(t - side.t0, side.t1 - side.t0)
            X[mine[on]] = self._snap(side.evaluate(t))
            if derivatives and not self._smooth[index]:
                d[on] = side.derivative(t)
                if self.canonical:       # O(speed): a grid of 2^-30 of its power of two
                    scale = 2.0 ** np.ceil(np.log2(max(self.speed[mine].max(), 1.0)))
                    d[on] = snapped(d[on], PARAMETER_GRID * scale)
        if derivatives:
            d /= self.speed[mine][:, None]
            W[mine] = np.einsum("ni,nj->nij", d, self.tangent[mine])
        return X, W

    def slider_parameters(self, u):
        """(sliders (s,) node ids, t (s,)): the curve parameter of every slider at
        displacements ``u`` (n, 3), as ``positions`` moves it."""
        u = np.asarray(u, dtype=np.float64).reshape(self.count, 3)
        mine = self._sliders
        t = self.t0[mine] + np.einsum("ij,ij->i", u[mine], self.tangent[mine]) / \
            self.speed[mine]
        for index, side in enumerate(self.sides):
            if self._closed[index]:
                on = self.side_of[mine] == index
                t[on] = side.t0 + np.mod(t[on] - side.t0, side.t1 - side.t0)
        return mine, t

    def _prepare_taylor(self):
        """First three derivatives of every slider's curve at t0 (central differences of
        the curve's function at t0 +- h, +- 2h) and, per side, whether the cubic matches."""
        mine = self._sliders
        c1, c2, c3 = (np.zeros((len(mine), 3)) for _ in range(3))
        smooth = []
        for index, side in enumerate(self.sides):
            on = np.flatnonzero(self.side_of[mine] == index)
            h = 1e-3 * (side.t1 - side.t0)
            if not on.size:
                smooth.append(False)
                continue
            t = self.t0[mine[on]]
            raw = [side.evaluate_unclipped(t + j * h) for j in (-2, -1, 0, 1, 2)]
            p = [self._snap(q) for q in raw]
            c1[on], c2[on], c3[on] = _central_differences(p, h)
            probe = 0.7 * h
            # whether the cubic matches is judged on the unrounded points: the grid's own
            # error (2^-20 of the tolerance, amplified by 1/h^3 in c3) is not the curve's
            r1, r2, r3 = _central_differences(raw, h)
            taylor = raw[2] + (r1 + (r2 / 2 + r3 * probe / 6) * probe) * probe
            exact = side.evaluate_unclipped(t + probe)
            smooth.append(bool(np.isfinite(taylor).all() and
                               np.abs(taylor - exact).max() <= 1e-10 * side.size))
        return (c1, c2, c3), smooth


def _central_differences(p, h):
    """First, second and third derivative at the middle of the five points ``p`` (each
    (k, 3)) of parameters t - 2h .. t + 2h (fourth-order first and second, second-order third)."""
    return ((p[0] - 8 * p[1] + 8 * p[3] - p[4]) / (12 * h),
            (-p[0] + 16 * p[1] - 30 * p[2] + 16 * p[3] - p[4]) / (12 * h * h),
            (-p[0] + 2 * p[1] - 2 * p[3] + p[4]) / (2 * h ** 3))


def length_jacobian(X, W, edges, scale):
    """Sparse (e, 3n) d(length / scale)/du through the motion derivative ``W`` (n, 3, 3).

    d|X_b - X_a| = g . (dX_b - dX_a) with g the unit member direction; per end node the row
    block is +-g^T W_node / scale.
    """
    a, b = edges[:, 0], edges[:, 1]
    g = X[b] - X[a]
    g /= np.linalg.norm(g, axis=1)[:, None]
    gb = np.einsum("ei,eij->ej", g, W[b]) / scale
    ga = -np.einsum("ei,eij->ej", g, W[a]) / scale
    rows = np.repeat(np.arange(len(edges)), 6)
    cols = np.concatenate([3 * a[:, None] + np.arange(3), 3 * b[:, None] + np.arange(3)],
                          axis=1).ravel()
    values = np.concatenate([ga, gb], axis=1).ravel()
    return sp.csr_matrix((values, (rows, cols)), shape=(len(edges), 3 * len(X)))


def normal_jacobian(normals, W, scale):
    """Sparse (n, 3n) d(n_i . X_i / scale)/du: the point-to-plane distance of each node."""
    n = len(normals)
    values = np.einsum("ni,nij->nj", normals, W) / scale
    rows = np.repeat(np.arange(n), 3)
    cols = (3 * np.arange(n)[:, None] + np.arange(3)).ravel()
    return sp.csr_matrix((values.ravel(), (rows, cols)), shape=(n, 3 * n))


def face_normals(X, F):
    """(m, 3) unit normals of triangles F (m, 3) (zero for a degenerate one)."""
    N = np.cross(X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 0]])
    norm = np.linalg.norm(N, axis=1)
    return N / np.where(norm > 0, norm, 1.0)[:, None]


def smallest_angle(X, F):
    """The smallest interior angle (degrees) of the triangles F of X."""
    angles = []
    for k in range(3):
        p, q, r = X[F[:, k]], X[F[:, (k + 1) % 3]], X[F[:, (k + 2) % 3]]
        u, v = q - p, r - p
        cos = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        angles.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return float(np.min(angles))


def node_blocks(B, count):
    """The symmetric basis B (3n, p) as per-node dense blocks.

    Every node's three rows of B touch at most three columns (the basis of its orbit's
    representative), so B = blocks[i] at rows 3i..3i+2, columns columns[i].

    Returns:
        columns: (n, 3) int64 column of each block column (0 with a zero block column).
        blocks: (n, 3, 3) the values.
    """
    coo = B.tocoo()
    node, row = coo.row // 3, coo.row % 3
    columns = np.zeros((count, 3), dtype=np.int64)
    blocks = np.zeros((count, 3, 3))
    used = np.zeros(count, dtype=np.int64)
    slot = {}
    for i, r, c, v in zip(node.tolist(), row.tolist(), coo.col.tolist(), coo.data.tolist()):
        key = (i, c)
        if key not in slot:
            slot[key] = used[i]
            columns[i, used[i]] = c
            used[i] += 1
        blocks[i, r, slot[key]] = v
    return columns, blocks


def reduced_length_rows(X, M, columns, edges, scale):
    """Triplets (rows, cols, values) of d(length / scale)/dz, M (n, 3, 3) = dX/du @ block."""
    a, b = edges[:, 0], edges[:, 1]
    g = X[b] - X[a]
    g /= np.linalg.norm(g, axis=1)[:, None]
    values = np.concatenate([-np.einsum("ei,eij->ej", g, M[a]),
                             np.einsum("ei,eij->ej", g, M[b])], axis=1) / scale
    rows = np.repeat(np.arange(len(edges)), 6)
    cols = np.concatenate([columns[a], columns[b]], axis=1)
    return rows, cols.ravel(), values.ravel()


def reduced_normal_rows(normals, M, columns, scale):
    """Triplets of d(n_i . X_i / scale)/dz for every node."""
    values = np.einsum("ni,nij->nj", normals, M) / scale
    return np.repeat(np.arange(len(normals)), 3), columns.ravel(), values.ravel()
