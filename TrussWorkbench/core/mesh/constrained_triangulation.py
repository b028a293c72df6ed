"""A constrained Delaunay triangulation of a plane polygon's points, by edge flips.

Qhull's Delaunay triangulation of the points (scipy) is made to contain every constraint
segment by flipping the edges that cross it (Sloan 1993), then made Delaunay again wherever
no constraint forbids it (Lawson flips), and the triangles outside the polygon are dropped.
Small inputs (a truss lattice's boundary strip): the flips run in Python over a dict of edges.

Shapes: points (n, 2), constraints (c, 2) vertex ids, faces (m, 3) counter-clockwise.
"""

import numpy as np
from scipy.spatial import Delaunay

from ..errors import MeshError

MAX_FLIP_ROUNDS = 10000


def _orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _properly_cross(a, b, c, d):
    return (_orient(a, b, c) * _orient(a, b, d) < 0) and (_orient(c, d, a) * _orient(c, d, b) < 0)


def _in_circle(a, b, c, d):
    """> 0 when d lies inside the circumcircle of the counter-clockwise triangle abc."""
    rows = np.array([a - d, b - d, c - d])
    return float(np.linalg.det(np.column_stack([rows, (rows ** 2).sum(axis=1)])))


class _Triangulation:
    def __init__(self, points, faces):
        self.P = points
        self.faces = {}
        self.edges = {}
        self.vertex_faces = {}
        self.next_id = 0
        for face in faces:
            self.add(tuple(int(v) for v in face))

    def add(self, face):
        a, b, c = face
        if _orient(self.P[a], self.P[b], self.P[c]) < 0:
            face = (a, c, b)
        fid = self.next_id
        self.next_id += 1
        self.faces[fid] = face
        for u, v in ((face[0], face[1]), (face[1], face[2]), (face[2], face[0])):
            self.edges.setdefault((min(u, v), max(u, v)), set()).add(fid)
            self.vertex_faces.setdefault(u, set()).add(fid)

    def remove(self, fid):
        face = self.faces.pop(fid)
        for u, v in ((face[0], face[1]), (face[1], face[2]), (face[2], face[0])):
            self.vertex_faces[u].discard(fid)
            key = (min(u, v), max(u, v))
            self.edges[key].discard(fid)
            if not self.edges[key]:
                del self.edges[key]

    def opposite(self, key):
        """The two faces on an edge and their vertices opposite it, or None on the hull."""
        fids = self.edges.get(key, ())
        if len(fids) != 2:
            return None
        f1, f2 = fids
        r = [v for v in self.faces[f1] if v not in key][0]
        s = [v for v in self.faces[f2] if v not in key][0]
        return f1, f2, r, s

    def flippable(self, key):
        found = self.opposite(key)
        if found is None:
            return None
        _, _, r, s = found
        p, q = key
        if _properly_cross(self.P[p], self.P[q], self.P[r], self.P[s]):
            return found
        return None

    def flip(self, key, found):
        f1, f2, r, s = found
        p, q = key
        self.remove(f1)
        self.remove(f2)
        self.add((p, s, r))
        self.add((s, q, r))
        return (min(r, s), max(r, s))


def constrained_triangulation(points, constraints, polygon_inside):
    """Triangles of ``points`` (n, 2) containing every constraint edge (c, 2), inside the
    region ``polygon_inside(centroids (m, 2)) -> (m,) bool``.

    Raises:
        MeshError: a constraint that could not be recovered (two constraints cross).
    """
    points = np.asarray(points, dtype=np.float64)
    tri = _Triangulation(points, Delaunay(points).simplices)
    constrained = {(min(a, b), max(a, b)) for a, b in np.asarray(constraints).tolist()}
    for a, b in sorted(constrained):
        if (a, b) in tri.edges:
            continue
        _recover(tri, a, b)
    _lawson(tri, constrained)
    faces = np.array(list(tri.faces.values()), dtype=np.int64)
    # Qhull leaves flat triangles along collinear hull points: they cover nothing
    p = points[faces]
    twice_area = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                  - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    size = float(np.ptp(points, axis=0).max())
    faces = faces[twice_area > 1e-12 * size * size]
    centroids = points[faces].mean(axis=1)
    return faces[polygon_inside(centroids)]


def _crossing_edges(tri, a, b):
    """Edges that the segment ab crosses, walking from a across the triangles it passes
    through; a segment through another vertex falls back to testing every edge."""
    P = tri.P
    start = None
    for fid in tri.vertex_faces.get(a, ()):
        face = tri.faces[fid]
        i = face.index(a)
        u, v = face[(i + 1) % 3], face[(i + 2) % 3]
        if _properly_cross(P[a], P[b], P[u], P[v]):
            start = (u, v, fid)
            break
    if start is None:
        return _crossing_edges_by_testing_all(tri, a, b)
    u, v, fid = start
    crossing = []
    for _ in range(len(tri.faces)):
        key = (min(u, v), max(u, v))
        crossing.append(key)
        others = tri.edges.get(key, set()) - {fid}
        if not others:
            break
        fid = others.pop()
        w = [x for x in tri.faces[fid] if x not in key][0]
        if w == b:
            return crossing
        if _properly_cross(P[a], P[b], P[u], P[w]):
            v = w
        elif _properly_cross(P[a], P[b], P[w], P[v]):
            u = w
        else:
            break
    return _crossing_edges_by_testing_all(tri, a, b)


def _crossing_edges_by_testing_all(tri, a, b):
    keys = np.array(list(tri.edges), dtype=np.int64)
    P = tri.P
    p, q = P[keys[:, 0]], P[keys[:, 1]]
    A, B = P[a], P[b]

    def orient(x, y, z):
        return (y[..., 0] - x[..., 0]) * (z[..., 1] - x[..., 1]) - \
            (y[..., 1] - x[..., 1]) * (z[..., 0] - x[..., 0])
    cross = (orient(A, B, p) * orient(A, B, q) < 0) & (orient(p, q, A) * orient(p, q, B) < 0)
    cross &= (keys != a).all(axis=1) & (keys != b).all(axis=1)
    return [tuple(k) for k in keys[cross].tolist()]


def _recover(tri, a, b):
    pending = _crossing_edges(tri, a, b)
    rounds = 0
    P = tri.P
    while pending:
        rounds += 1
        if rounds > MAX_FLIP_ROUNDS:
            raise MeshError(f"outline lattice: the edge from ({P[a][0]:.4g}, {P[a][1]:.4g}) to "
                            f"({P[b][0]:.4g}, {P[b][1]:.4g}) could not be made a mesh edge (it "
                            "crosses another required edge); change mesh.spacing slightly")
        key = pending.pop(0)
        if key not in tri.edges:
            continue
        found = tri.flippable(key)
        if found is None:
            pending.append(key)
            continue
        new = tri.flip(key, found)
        if a not in new and b not in new and _properly_cross(P[a], P[b], P[new[0]], P[new[1]]):
            pending.append(new)


def _lawson(tri, constrained):
    P = tri.P
    for _ in range(50):
        flipped = 0
        for key in list(tri.edges):
            if key in constrained or key not in tri.edges:
                continue
            found = tri.opposite(key)
            if found is None:
                continue
            f1, _, r, s = found
            a, b, c = tri.faces[f1]
            if _in_circle(P[a], P[b], P[c], P[s]) > 1e-12 * _scale2(P, a, b, c) ** 2 and \
                    tri.flippable(key) is not None:
                tri.flip(key, found)
                flipped += 1
        if not flipped:
            return


def _scale2(P, a, b, c):
    return float(np.ptp(P[[a, b, c]], axis=0).max()) ** 2
