"""Closest points on a triangle mesh: the projection of static remeshing (paper section 5).

``ReferenceSurface(V, F)`` holds a triangulated surface; ``.project(P)`` returns, for every row
of ``P``, the exact closest point on the union of its triangles.

Candidate search, and why it is exact: let ``R`` be the largest distance from a triangle's
centroid to one of its corners (every triangle lies in the ball of that radius about its
centroid).  If the ``k`` nearest centroids of a point ``p`` are examined and the best distance
found is ``d``, every other triangle has its centroid at least ``c_k`` (the ``k``-th centroid
distance) away, hence is at least ``c_k - R`` away.  When ``d <= c_k - R`` the answer is
certified; the points that are not certified are retried with ``2k`` candidates, until ``k``
covers every triangle (brute force).  Everything is vectorized over (points x candidates).
"""

import numpy as np
from scipy.spatial import cKDTree

from ..errors import MeshError

_INITIAL_CANDIDATES = 16
_CHUNK_PAIRS = 1 << 18


def closest_points_on_triangles(P, A, B, C):
    """Exact closest points on triangles (Ericson, Real-Time Collision Detection, 5.1.5).

    Args:
        P: (..., 3) query points.
        A, B, C: (..., 3) triangle corners, broadcastable against P.

    Returns:
        Q: (..., 3) the closest point of each triangle to the matching query point.
        bary: (..., 3) its barycentric coordinates (u, v, w) with Q = u A + v B + w C.

    A degenerate triangle (zero area) falls through to its edges: the region tests below only
    reach the face interior when the denominator is positive.
    """
    P, A, B, C = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (P, A, B, C)))
    ab, ac, ap = B - A, C - A, P - A
    bp, cp = P - B, P - C
    dot = lambda x, y: np.einsum("...i,...i->...", x, y)  # noqa: E731
    d1, d2 = dot(ab, ap), dot(ac, ap)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2

    shape = d1.shape
    v = np.zeros(shape)   # weight of B
    w = np.zeros(shape)   # weight of C
    done = np.zeros(shape, dtype=bool)

    def assign(mask, v_value, w_value):
        mask = mask & ~done
        v[mask] = v_value[mask] if np.ndim(v_value) else v_value
        w[mask] = w_value[mask] if np.ndim(w_value) else w_value
        done[mask] = True

    with np.errstate(divide="ignore", invalid="ignore"):
        # Vertex regions.
        assign((d1 <= 0) & (d2 <= 0), 0.0, 0.0)                      # A
        assign((d3 >= 0) & (d4 <= d3), 1.0, 0.0)                     # B
        assign((d6 >= 0) & (d5 <= d6), 0.0, 1.0)                     # C
        # Edge regions.
        assign((vc <= 0) & (d1 >= 0) & (d3 <= 0), d1 / (d1 - d3), 0.0)          # AB
        assign((vb <= 0) & (d2 >= 0) & (d6 <= 0), 0.0, d2 / (d2 - d6))          # AC
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        assign((va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0), 1.0 - t_bc, t_bc)  # BC
        # Face interior.
        denom = va + vb + vc
        interior = denom > 0
        assign(interior, vb / denom, vc / denom)
    if not done.all():
        # Only a degenerate triangle (denominator 0) whose regions all failed by round-off can
        # get here: take the best of its three edges.
        rest = ~done
        _, bary_rest = _closest_on_edges(P[rest], A[rest], B[rest], C[rest])
        v[rest], w[rest] = bary_rest[:, 1], bary_rest[:, 2]
    u = 1.0 - v - w
    Q = A + v[..., None] * ab + w[..., None] * ac
    return Q, np.stack([u, v, w], axis=-1)


def _closest_on_edges(P, A, B, C):
    """(k,3) closest points over the three edges of each triangle and their barycentrics."""
    best_d = np.full(len(P), np.inf)
    best_q = np.zeros_like(P)
    best_b = np.zeros((len(P), 3))
    for (X, Y, i, j) in ((A, B, 0, 1), (B, C, 1, 2), (A, C, 0, 2)):
        e = Y - X
        ee = np.einsum("ij,ij->i", e, e)
        t = np.where(ee > 0, np.einsum("ij,ij->i", P - X, e) / np.where(ee > 0, ee, 1.0), 0.0)
        t = np.clip(t, 0.0, 1.0)
        q = X + t[:, None] * e
        d = np.einsum("ij,ij->i", P - q, P - q)
        better = d < best_d
        best_d[better], best_q[better] = d[better], q[better]
        bary = np.zeros((len(P), 3))
        bary[:, i], bary[:, j] = 1.0 - t, t
        best_b[better] = bary[better]
    return best_q, best_b


class ReferenceSurface:
    """A triangulated reference surface with exact closest-point queries.

    Attributes:
        V: (n, 3) float64 vertices.
        F: (m, 3) int64 faces.
        centroids: (m, 3) triangle centroids (the k-d tree's points).
        radius: largest centroid-to-corner distance over all triangles.
    """

    def __init__(self, V, F, name="reference surface"):
        V = np.ascontiguousarray(V, dtype=np.float64)
        F = np.ascontiguousarray(F, dtype=np.int64)
        if V.ndim != 2 or V.shape[1] != 3 or len(V) < 3:
            raise MeshError(f"{name}: vertices must be an (n, 3) array with n >= 3, "
                            f"got shape {V.shape}")
        if F.ndim != 2 or F.shape[1] != 3 or len(F) == 0:
            raise MeshError(f"{name}: faces must be a non-empty (m, 3) array, got {F.shape}")
        if F.min() < 0 or F.max() >= len(V):
            raise MeshError(f"{name}: a face refers to a vertex outside 0..{len(V) - 1}; "
                            "fix the face indices")
        if not np.isfinite(V).all():
            raise MeshError(f"{name}: a vertex has a NaN or infinite coordinate")
        self.name = name
        self.V, self.F = V, F
        self.A, self.B, self.C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
        self.centroids = (self.A + self.B + self.C) / 3.0
        corner_distance = np.stack([np.linalg.norm(X - self.centroids, axis=1)
                                    for X in (self.A, self.B, self.C)], axis=1)
        self.radius = float(corner_distance.max())
        self.tree = cKDTree(self.centroids)

    @property
    def face_count(self):
        return len(self.F)

    def project(self, P):
        """Closest points on the surface.

        Args:
            P: (k, 3) query points.

        Returns:
            Q: (k, 3) closest points on the triangles.
            face_ids: (k,) int64 the triangle each Q lies on.
            distances: (k,) |P - Q|.
        """
        P = np.asarray(P, dtype=np.float64)
        if P.ndim != 2 or P.shape[1] != 3:
            raise MeshError(f"{self.name}: query points must be a (k, 3) array, got {P.shape}")
        count = len(P)
        Q = np.empty((count, 3))
        face_ids = np.empty(count, dtype=np.int64)
        distances = np.empty(count)
        pending = np.arange(count)
        k = min(_INITIAL_CANDIDATES, self.face_count)
        while pending.size:
            # Bound the (points x candidates) work arrays to about _CHUNK_PAIRS entries.
            chunk = max(1, _CHUNK_PAIRS // k)
            retry = []
            for start in range(0, pending.size, chunk):
                rows_ids = pending[start:start + chunk]
                certified = self._project_candidates(P[rows_ids], k, Q, face_ids, distances,
                                                     rows_ids)
                retry.append(rows_ids[~certified])
            pending = np.concatenate(retry)
            k = min(2 * k, self.face_count)
        return Q, face_ids, distances

    def _project_candidates(self, points, k, Q, face_ids, distances, ids):
        """Try the k nearest centroids for each point; write the certified answers into
        Q, face_ids, distances at ids and return the (len(points),) certified mask."""
        centroid_distance, candidates = self.tree.query(points, k=k)
        candidates = np.asarray(candidates).reshape(len(points), k)
        centroid_distance = np.asarray(centroid_distance).reshape(len(points), k)
        q, _ = closest_points_on_triangles(points[:, None, :], self.A[candidates],
                                           self.B[candidates], self.C[candidates])
        d = np.linalg.norm(q - points[:, None, :], axis=2)
        best = np.argmin(d, axis=1)
        rows = np.arange(len(points))
        best_d = d[rows, best]
        if k >= self.face_count:
            certified = np.ones(len(points), dtype=bool)
        else:
            certified = best_d <= centroid_distance[:, -1] - self.radius
        accepted = ids[certified]
        Q[accepted] = q[rows, best][certified]
        face_ids[accepted] = candidates[rows, best][certified]
        distances[accepted] = best_d[certified]
        return certified

    def distance(self, P):
        """(k,) distances of the points to the surface."""
        return self.project(P)[2]

    def barycentric(self, Q, face_ids):
        """(k, 3) barycentric coordinates of points Q (k, 3) in the triangles face_ids (k,)."""
        _, bary = closest_points_on_triangles(Q, self.A[face_ids], self.B[face_ids],
                                              self.C[face_ids])
        return bary
