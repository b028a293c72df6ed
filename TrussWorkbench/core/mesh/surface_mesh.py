"""SurfaceMesh: a triangle mesh as two arrays, validated once, with its edges and boundary.

Shapes: ``V`` is (n, 3) float64, ``F`` is (m, 3) int64, edges are (e, 2) int64 with the smaller
vertex index first, sorted lexicographically.
"""

import numpy as np

from ..errors import MeshError


def validate_faces(F, vertex_count, name="mesh"):
    """Check a face array before anything (OpenMesh, the solver) trusts it.

    Args:
        F: (m, 3) integer array of vertex indices.
        vertex_count: number of vertices the indices refer to.
        name: what to call the mesh in error messages.

    Returns:
        F as a contiguous (m, 3) int64 array.

    Raises:
        MeshError: out-of-range index, a repeated vertex in one face, a duplicate face, or an
            edge shared by more than two faces (non-manifold).
    """
    F = np.asarray(F)
    if F.ndim != 2 or F.shape[1] != 3 or F.shape[0] == 0:
        raise MeshError(f"{name}: faces must be a non-empty (m, 3) array, got shape {F.shape}")
    if not np.issubdtype(F.dtype, np.integer):
        raise MeshError(f"{name}: face indices must be integers, got {F.dtype}")
    F = np.ascontiguousarray(F, dtype=np.int64)
    bad = np.flatnonzero((F < 0).any(axis=1) | (F >= vertex_count).any(axis=1))
    if bad.size:
        raise MeshError(f"{name}: face {bad[0]} refers to a vertex outside 0..{vertex_count - 1}; "
                        "remove it or fix the indices")
    repeated = np.flatnonzero((F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 0] == F[:, 2]))
    if repeated.size:
        raise MeshError(f"{name}: face {repeated[0]} {F[repeated[0]].tolist()} repeats a vertex; "
                        "remove degenerate faces")
    sorted_faces = np.sort(F, axis=1)
    keys = row_keys(sorted_faces, vertex_count)
    order = np.argsort(keys, kind="stable")
    twice = np.flatnonzero(keys[order[1:]] == keys[order[:-1]])
    if twice.size:
        face = int(order[twice[0]])
        raise MeshError(f"{name}: face {face} {F[face].tolist()} appears twice; remove duplicates")
    undirected = row_keys(np.sort(face_half_edges(F), axis=1), vertex_count)
    undirected.sort()
    if undirected.size > 2 and (undirected[2:] == undirected[:-2]).any():
        raise MeshError(f"{name}: an edge is shared by more than two faces (non-manifold); "
                        "split the mesh or remove the extra faces")
    return F


def row_keys(rows, vertex_count):
    """(k,) int64 keys of (k, 2) or (k, 3) rows of vertex ids, ordered like the rows
    lexicographically (one integer sort instead of a row-wise np.unique).

    Rows of three ids need vertex_count**3 < 2**63 (about two million vertices); beyond that
    the keys are the ranks of the rows in lexicographic order."""
    rows = np.asarray(rows, dtype=np.int64)
    base = max(int(vertex_count), 1)
    if rows.shape[1] == 2 or base ** 3 < 2 ** 62:
        keys = rows[:, 0].copy()
        for column in range(1, rows.shape[1]):
            keys *= base
            keys += rows[:, column]
        return keys
    order = np.lexsort(rows.T[::-1])
    ranked = rows[order]
    new = np.ones(len(rows), dtype=bool)
    new[1:] = (ranked[1:] != ranked[:-1]).any(axis=1)
    keys = np.empty(len(rows), dtype=np.int64)
    keys[order] = np.cumsum(new) - 1
    return keys


def unique_rows(rows, vertex_count, return_inverse=False):
    """np.unique(rows, axis=0, return_counts=True) (and the inverse) through row_keys."""
    keys = row_keys(rows, vertex_count)
    _, first, inverse, counts = np.unique(keys, return_index=True, return_inverse=True,
                                          return_counts=True)
    unique = np.asarray(rows)[first]
    return (unique, inverse.ravel(), counts) if return_inverse else (unique, counts)


def face_half_edges(F):
    """(3m, 2) directed edges of every face, in the order (0,1), (1,2), (2,0) per face block."""
    return np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])


class SurfaceMesh:
    """A validated triangle mesh.

    Attributes:
        V: (n, 3) float64 vertex positions.
        F: (m, 3) int64 faces.
    """

    def __init__(self, V, F, name="mesh", validate=True):
        V = np.ascontiguousarray(V, dtype=np.float64)
        if V.ndim != 2 or V.shape[1] != 3:
            raise MeshError(f"{name}: vertices must be an (n, 3) array, got shape {V.shape}")
        if not np.isfinite(V).all():
            row = int(np.flatnonzero(~np.isfinite(V).all(axis=1))[0])
            raise MeshError(f"{name}: vertex {row} has a NaN or infinite coordinate")
        self.name = name
        self.V = V
        self.F = validate_faces(F, len(V), name) if validate else np.asarray(F, dtype=np.int64)
        self._edges = None
        self._edge_face_count = None

    @property
    def vertex_count(self):
        return len(self.V)

    @property
    def face_count(self):
        return len(self.F)

    def with_vertices(self, V):
        """The same connectivity with new positions (no revalidation of the faces)."""
        mesh = SurfaceMesh(V, self.F, self.name, validate=False)
        mesh._edges, mesh._edge_face_count = self._edges, self._edge_face_count
        return mesh

    def _compute_edges(self):
        undirected = np.sort(face_half_edges(self.F), axis=1)
        self._edges, self._edge_face_count = unique_rows(undirected, self.vertex_count)

    @property
    def edges(self):
        """(e, 2) unique undirected edges, smaller index first."""
        if self._edges is None:
            self._compute_edges()
        return self._edges

    @property
    def boundary_edges(self):
        """(b, 2) edges that belong to one face only, oriented as in that face."""
        directed = face_half_edges(self.F)
        _, inverse, counts = unique_rows(np.sort(directed, axis=1), self.vertex_count,
                                         return_inverse=True)
        return directed[counts[inverse] == 1]

    @property
    def boundary_mask(self):
        """(n,) bool, True on vertices of a boundary edge."""
        mask = np.zeros(self.vertex_count, dtype=bool)
        mask[self.boundary_edges.ravel()] = True
        return mask

    def boundary_loops(self):
        """Boundary loops as lists of vertex indices, each following the face orientation.

        Raises:
            MeshError: a boundary vertex with more than two boundary edges (a pinch point).
        """
        edges = self.boundary_edges
        if len(edges) == 0:
            return []
        starts, counts = np.unique(edges[:, 0], return_counts=True)
        if (counts > 1).any():
            raise MeshError(f"{self.name}: boundary vertex {starts[counts > 1][0]} is a pinch "
                            "point (two boundary loops touch); separate them")
        successor = dict(zip(edges[:, 0].tolist(), edges[:, 1].tolist()))
        loops, seen = [], set()
        for start in edges[:, 0].tolist():
            if start in seen:
                continue
            loop, v = [], start
            while v not in seen:
                seen.add(v)
                loop.append(v)
                v = successor[v]
            loops.append(np.array(loop, dtype=np.int64))
        return loops
