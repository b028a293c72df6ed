"""OpenMesh bridge: mesh files (obj, off, ply, stl), half-edge checks and edge paths.

The only module that imports ``openmesh``, and only when called: openmesh is optional.  The
workbench reads meshes with the numpy readers (mesh_files.py, half_edges.py) and asks OpenMesh
for a second opinion where it is installed (``second_opinion``); this module's ``read_mesh`` is
the OpenMesh reader, kept as the peer of the benchmark (benchmarks/bench_mesh_reading.py).
OpenMesh 1.2.1 segfaults on a face that repeats a vertex and silently drops non-manifold,
duplicate and inconsistently oriented faces (and faces with out-of-range indices when reading),
so faces are validated in numpy first (``core.mesh.surface_mesh.validate_faces``) and face
counts are compared after every build or read.
``write_mesh`` returns nothing in OpenMesh: the written file is checked instead.
"""

import contextlib
import os
import sys
import tempfile

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from ..core.errors import MeshError
from ..core.mesh.operators import edge_lengths
from ..core.mesh.surface_mesh import SurfaceMesh, validate_faces
from .text_formats import declared_counts, mesh_format, parse_text, write_text
from .half_edges import check_surface, topology as numpy_topology


def _openmesh():
    try:
        import openmesh  # optional: a second opinion where installed
    except ImportError:
        raise MeshError("openmesh is not installed; run `bash tools/setup.sh` (or `make setup`)") \
            from None
    return openmesh


@contextlib.contextmanager
def _captured_stderr(lines):
    """Collect what OpenMesh's C++ code prints on file descriptor 2 into ``lines`` (so that a
    command line shows one error line, ours, not OpenMesh's warnings)."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            lines.extend(line for line in sink.read().decode("utf-8", "replace").splitlines()
                         if line.strip())


def to_trimesh(V, F, name="mesh"):
    """An ``openmesh.TriMesh`` of V (n, 3), F (m, 3), refusing faces OpenMesh would drop.

    Raises:
        MeshError: invalid faces (see validate_faces), or a face OpenMesh refused (for example
            an edge used twice in the same direction: inconsistent orientation), naming it.
    """
    V = np.ascontiguousarray(V, dtype=np.float64)
    F = validate_faces(F, len(V), name)
    openmesh, said = _openmesh(), []
    with _captured_stderr(said):
        mesh = openmesh.TriMesh(V, F)
    if mesh.n_faces() != len(F):
        built = mesh.face_vertex_indices()
        first = _first_missing_face(F, built)
        raise MeshError(f"{name}: OpenMesh refused face {first} {F[first].tolist()} "
                        f"({len(F) - mesh.n_faces()} of {len(F)} faces dropped: a complex vertex "
                        "or an inconsistently oriented edge); repair or reorient the mesh")
    return mesh


def available():
    """True when openmesh imports (it is optional: the numpy readers work without it)."""
    try:
        _openmesh()
    except MeshError:
        return False
    return True


def second_opinion(mesh):
    """Where openmesh is installed, OpenMesh must build ``mesh`` keeping every face (the numpy
    checks of mesh_files.read_mesh should have refused anything it drops); a no-op without it."""
    if available():
        to_trimesh(mesh.V, mesh.F, mesh.name)


def _first_missing_face(F, built):
    """Index of the first face of F that is not in the built face list (kept in order)."""
    k = 0
    for index, face in enumerate(F):
        if k < len(built) and np.array_equal(np.sort(built[k]), np.sort(face)):
            k += 1
        else:
            return index
    return len(F) - 1


def read_mesh(path, name=None):
    """Read a triangle mesh file into a SurfaceMesh.

    Text files (OBJ, OFF, ASCII PLY) are parsed here in double precision, polygons split into
    fans, and checked (finite vertices, validate_faces) before OpenMesh builds its half-edge
    mesh from them, which must keep every face.  Binary PLY and STL are read by OpenMesh (single
    precision) and its face and vertex counts compared with what the file declares.  Vertices
    used by no face are dropped.

    Raises:
        MeshError: a missing or empty file, an unknown format, a line that does not parse, no
            faces, a NaN vertex, a degenerate, duplicate or non-manifold face, or faces OpenMesh
            dropped or split off.
    """
    path = os.fspath(path)
    name = name or os.path.basename(path)
    extension = mesh_format(path, name)
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise MeshError(f"{name}: no such mesh file (or it is empty): {path}")
    parsed = parse_text(path, extension, name)
    if parsed is not None:
        V, F = parsed
        if len(F) == 0:
            raise MeshError(f"{name}: no triangles in {path}; check the file")
        SurfaceMesh(V, F, name)                  # NaN vertices, bad faces: named errors
        to_trimesh(V, F, name)                   # faces OpenMesh would refuse
    else:
        V, F = _read_with_openmesh(path, name)
    used = np.zeros(len(V), dtype=bool)
    used[F.ravel()] = True
    if not used.all():
        remap = np.cumsum(used) - 1
        V, F = V[used], remap[F]
    return SurfaceMesh(V, F, name)


def _read_with_openmesh(path, name):
    said = []
    with _captured_stderr(said):
        mesh = _openmesh().read_trimesh(path)
    reason = f" (OpenMesh: {said[0]})" if said else ""
    faces = mesh.n_faces()
    if faces == 0:
        raise MeshError(f"{name}: no triangles could be read from {path}{reason}; check the file")
    vertices, polygons, triangles = declared_counts(path)
    expected = triangles if triangles is not None else polygons
    if expected is not None and faces < expected:
        raise MeshError(f"{name}: OpenMesh read {faces} of {expected} triangles{reason}; the "
                        "others are non-manifold, duplicate, degenerate or refer to missing "
                        "vertices: repair the mesh")
    V = mesh.points()
    # OpenMesh adds a face it cannot attach (a non-manifold edge, a duplicate) on fresh copies of
    # its vertices, so a split-off face shows as extra vertices
    split = len(V) - (len(np.unique(V, axis=0)) if vertices is None else vertices)
    if split > 0:
        raise MeshError(f"{name}: {split} vertices had to be duplicated to read the faces{reason}:"
                        " the mesh has non-manifold edges or duplicate faces; repair the mesh")
    return V, mesh.face_vertex_indices().astype(np.int64)


def write_mesh(mesh, path):
    """Write a SurfaceMesh to .obj/.off/.ply/.stl and check the file was written.

    OBJ, OFF and PLY are written here as text with 17 significant digits (OpenMesh's writers
    keep 6 decimals); STL (single precision by format) is written by OpenMesh in binary.  The
    faces go through OpenMesh either way, so a face it would refuse is an error.

    Raises:
        MeshError: an unknown format, invalid faces, or no (or an empty) file afterwards.
    """
    path = os.fspath(path)
    name = getattr(mesh, "name", "mesh")
    extension = mesh_format(path, name)
    trimesh = to_trimesh(mesh.V, mesh.F, name)
    if os.path.exists(path):
        os.remove(path)
    try:
        if extension == ".stl":
            _openmesh().write_mesh(path, trimesh, binary=True)
        else:
            write_text(mesh.V, mesh.F, path, extension)
    except OSError as exc:
        raise MeshError(f"{name}: cannot write {path} ({exc.strerror}); check the folder") \
            from None
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise MeshError(f"{name}: writing {path} produced no file; check the folder exists and "
                        "is writable")
    return path


def topology(mesh):
    """Half-edge facts of a SurfaceMesh (through OpenMesh; without it, the same facts from
    half_edges.topology in numpy).

    Returns:
        dict: vertices, edges, faces, boundary_loops (int), boundary_loop_sizes (list),
        euler (V - E + F), manifold (bool: every vertex has at most one boundary gap),
        non_manifold_vertices (list of ids), isolated_vertices (list of ids).
    """
    if not available():
        return numpy_topology(mesh)
    trimesh = to_trimesh(mesh.V, mesh.F, mesh.name)
    face_of = trimesh.halfedge_face_indices()
    start = trimesh.halfedge_from_vertex_indices()
    end = trimesh.halfedge_to_vertex_indices()
    boundary = face_of < 0
    gaps = np.bincount(start[boundary], minlength=trimesh.n_vertices())
    incident = np.bincount(trimesh.face_vertex_indices().ravel(), minlength=trimesh.n_vertices())
    non_manifold = np.flatnonzero(gaps > 1)
    loops = _loops(start[boundary], end[boundary]) if not non_manifold.size else []
    return {"vertices": trimesh.n_vertices(), "edges": trimesh.n_edges(),
            "faces": trimesh.n_faces(), "boundary_loops": len(loops),
            "boundary_loop_sizes": sorted(len(loop) for loop in loops),
            "euler": trimesh.n_vertices() - trimesh.n_edges() + trimesh.n_faces(),
            "manifold": not non_manifold.size, "non_manifold_vertices": non_manifold.tolist(),
            "isolated_vertices": np.flatnonzero(incident == 0).tolist()}


def _loops(start, end):
    successor = dict(zip(start.tolist(), end.tolist()))
    loops, seen = [], set()
    for first in start.tolist():
        if first in seen:
            continue
        loop, v = [], first
        while v not in seen:
            seen.add(v)
            loop.append(v)
            v = successor[v]
        loops.append(loop)
    return loops


def require_surface(mesh, boundary_loops=None):
    """Check an imported mesh is a manifold surface, optionally with a given number of boundary
    loops (1 for a disk, 2 for an annulus).  Returns ``topology(mesh)``.

    Raises:
        MeshError: a non-manifold vertex, or the wrong number of boundary loops.
    """
    return check_surface(mesh, topology(mesh), boundary_loops)


def nearest_vertex(mesh, point):
    """Id of the mesh vertex nearest a point (3,)."""
    return int(np.argmin(np.linalg.norm(mesh.V - np.asarray(point, dtype=float), axis=1)))


def trace_edge_path(mesh, start_vertex, end_vertex):
    """The shortest edge path (by Euclidean edge length) between two vertices.

    Returns:
        (k,) int64 vertex ids from start_vertex to end_vertex, consecutive ids joined by mesh
        edges (a Curve's vertices).

    Raises:
        MeshError: a vertex id out of range, or no path (different components).
    """
    n = mesh.vertex_count
    for vertex in (start_vertex, end_vertex):
        if not 0 <= int(vertex) < n:
            raise MeshError(f"{mesh.name}: vertex {vertex} is outside 0..{n - 1}")
    start_vertex, end_vertex = int(start_vertex), int(end_vertex)
    if start_vertex == end_vertex:
        return np.array([start_vertex], dtype=np.int64)
    E = mesh.edges
    lengths = edge_lengths(mesh.V, E)
    # zero-length edges would vanish from a sparse matrix: give them a tiny positive weight
    lengths = np.maximum(lengths, 1e-300)
    graph = sp.coo_matrix((lengths, (E[:, 0], E[:, 1])), shape=(n, n)).tocsr()
    distance, predecessor = dijkstra(graph, directed=False, indices=start_vertex,
                                     return_predecessors=True)
    if not np.isfinite(distance[end_vertex]):
        raise MeshError(f"{mesh.name}: no edge path from vertex {start_vertex} to vertex "
                        f"{end_vertex} (they are on different pieces of the mesh)")
    path = [end_vertex]
    while path[-1] != start_vertex:
        path.append(int(predecessor[path[-1]]))
    return np.array(path[::-1], dtype=np.int64)


def trace_polyline(mesh, vertices):
    """Edge path through a sequence of vertices (k >= 2,), joined end to end without repeats."""
    vertices = [int(v) for v in vertices]
    if len(vertices) < 2:
        raise MeshError(f"{mesh.name}: tracing needs at least two vertices")
    path = [vertices[0]]
    for a, b in zip(vertices[:-1], vertices[1:]):
        path.extend(trace_edge_path(mesh, a, b)[1:].tolist())
    return np.array(path, dtype=np.int64)
