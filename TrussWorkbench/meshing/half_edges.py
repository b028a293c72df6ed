"""Half-edge checks in numpy: what OpenMesh would refuse (an edge run twice in one direction, a
complex vertex where two fans of faces meet), and the facts OpenMesh's half-edge mesh gives
(boundary loops, Euler characteristic).  Linear in the faces up to one sort; no openmesh.

Shapes: V (n, 3) float64, F (m, 3) int64; half-edge h = j * m + f runs along face f from its
corner j to corner (j + 1) % 3 (the order of core.mesh.surface_mesh.face_half_edges).
"""

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ..core.errors import MeshError
from ..core.mesh.surface_mesh import face_half_edges, row_keys


def edge_pairs(F, vertex_count):
    """(h1, h2): the two half-edges of every edge shared by two faces (faces validated:
    no edge has more than two), h1 < h2, found by one sort of the undirected edge keys."""
    keys = row_keys(np.sort(face_half_edges(F), axis=1), vertex_count)
    order = np.argsort(keys, kind="stable")
    pair = np.flatnonzero(keys[order[1:]] == keys[order[:-1]])
    return order[pair], order[pair + 1]


def orientation_conflict(F, vertex_count, pairs=None):
    """(f1, f2, (a, b)) for the first two faces (f1 < f2) that run along edge a -> b in the
    same direction (an inconsistent orientation), or None."""
    h1, h2 = pairs if pairs is not None else edge_pairs(F, vertex_count)
    directed = face_half_edges(F)
    same = np.flatnonzero(directed[h1, 0] == directed[h2, 0])
    if not same.size:
        return None
    m = len(F)
    first = same[0]                                   # the smallest such edge
    f1, f2 = sorted((int(h1[first] % m), int(h2[first] % m)))
    return f1, f2, tuple(int(x) for x in directed[h1[first]])


def complex_vertices(F, vertex_count, pairs=None):
    """(k,) ids of the vertices where more than one fan of faces meets (non-manifold vertices:
    two sheets touching at a point, a bow tie), for consistently oriented faces.

    Corners (face, vertex) are joined across every interior edge; a manifold vertex has all its
    corners in one connected piece."""
    m = len(F)
    h1, h2 = pairs if pairs is not None else edge_pairs(F, vertex_count)
    block1, face1 = np.divmod(h1, m)
    block2, face2 = np.divmod(h2, m)
    start1, end1 = 3 * face1 + block1, 3 * face1 + (block1 + 1) % 3
    start2, end2 = 3 * face2 + block2, 3 * face2 + (block2 + 1) % 3
    # consistent orientation: h1 = a -> b and h2 = b -> a, so start1 ~ end2 and end1 ~ start2
    rows = np.concatenate([start1, end1])
    cols = np.concatenate([end2, start2])
    graph = sp.csr_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(3 * m, 3 * m))
    _, label = connected_components(graph, directed=False)
    corner_vertex = F.ravel()                       # corner 3 f + j sits on F[f, j]
    fans = np.unique(corner_vertex.astype(np.int64) * (3 * m) + label)
    count = np.bincount(fans // (3 * m), minlength=vertex_count)
    return np.flatnonzero(count > 1)


def check_half_edges(F, vertex_count, name="mesh"):
    """Refuse what a half-edge mesh (OpenMesh) cannot hold, naming the faces or the vertex.

    Raises:
        MeshError: two faces along one edge in the same direction, or a complex vertex.
    """
    pairs = edge_pairs(F, vertex_count)
    conflict = orientation_conflict(F, vertex_count, pairs)
    if conflict is not None:
        f1, f2, (a, b) = conflict
        raise MeshError(f"{name}: faces {f1} and {f2} both run along the edge {a} -> {b} "
                        "(an inconsistently oriented face); reorient face "
                        f"{max(f1, f2)} {F[max(f1, f2)].tolist()} or repair the mesh")
    bad = complex_vertices(F, vertex_count, pairs)
    if bad.size:
        raise MeshError(f"{name}: vertex {bad[0]} is non-manifold (two surface sheets meet "
                        "there); repair the mesh")


def topology(mesh):
    """Half-edge facts of a SurfaceMesh (numpy; the same dict as the OpenMesh adapter's).

    Returns:
        dict: vertices, edges, faces, boundary_loops (int), boundary_loop_sizes (list),
        euler (V - E + F), manifold (bool), non_manifold_vertices (list of ids),
        isolated_vertices (list of ids).
    """
    n, F = mesh.vertex_count, mesh.F
    conflict = orientation_conflict(F, n)
    if conflict is not None:
        raise MeshError(f"{mesh.name}: faces {conflict[0]} and {conflict[1]} both run along the "
                        f"edge {conflict[2][0]} -> {conflict[2][1]}; reorient the mesh")
    bad = complex_vertices(F, n)
    loops = mesh.boundary_loops() if not bad.size else []
    incident = np.bincount(F.ravel(), minlength=n)
    edges = len(mesh.edges)
    return {"vertices": n, "edges": edges, "faces": len(F), "boundary_loops": len(loops),
            "boundary_loop_sizes": sorted(len(loop) for loop in loops),
            "euler": n - edges + len(F), "manifold": not bad.size,
            "non_manifold_vertices": bad.tolist(),
            "isolated_vertices": np.flatnonzero(incident == 0).tolist()}


def require_surface(mesh, boundary_loops=None):
    """A manifold surface, optionally with a given number of boundary loops (1 for a disk,
    2 for an annulus).  Returns ``topology(mesh)``.

    Raises:
        MeshError: a non-manifold vertex, or the wrong number of boundary loops.
    """
    return check_surface(mesh, topology(mesh), boundary_loops)


def check_surface(mesh, facts, boundary_loops=None):
    """``facts`` (a ``topology`` dict of ``mesh``) if they describe a manifold surface with
    ``boundary_loops`` loops (None: any number).

    Raises:
        MeshError: a non-manifold vertex, or the wrong number of boundary loops.
    """
    if not facts["manifold"]:
        vertex = facts["non_manifold_vertices"][0]
        raise MeshError(f"{mesh.name}: vertex {vertex} is non-manifold (two surface sheets meet "
                        "there); repair the mesh")
    if boundary_loops is not None and facts["boundary_loops"] != boundary_loops:
        raise MeshError(f"{mesh.name}: {facts['boundary_loops']} boundary loops, expected "
                        f"{boundary_loops}; use a mesh of the required topology")
    return facts
