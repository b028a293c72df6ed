"""The FreeCAD bridge: FreeCAD edges and faces to numpy arrays, numpy arrays to Mesh and Part.

App only (FreeCAD, Part, Mesh; never FreeCADGui).  Shapes: points (k, 3) float64 in mm, faces
(m, 3) int64.  The pure helpers at the end (chaining polylines, picking corners) use numpy only.
"""

import numpy as np

from .freecad_path import ensure_freecad

FreeCAD = ensure_freecad()
import Mesh  # noqa: E402
import Part  # noqa: E402

# --------------------------------------------------------------------------- FreeCAD -> numpy


def vectors(points):
    """FreeCAD.Vector list from (k, 3) points (Mesh and Part need Vectors, never plain tuples)."""
    return [FreeCAD.Vector(float(x), float(y), float(z)) for x, y, z in np.asarray(points)]


def as_array(vector_list):
    """(k, 3) float64 from a list of FreeCAD.Vector (a PropertyVectorList keeps doubles)."""
    if len(vector_list) == 0:
        return np.zeros((0, 3))
    return np.array([(v.x, v.y, v.z) for v in vector_list], dtype=np.float64)


def linked_edges(obj, subelements=()):
    """The edges of a linked object in document coordinates.

    Args:
        obj: a Sketch, Draft wire, Part feature or anything with a Shape.
        subelements: names such as "Edge2"; empty for all edges of the object.

    Returns:
        list of Part.Edge, in the object's edge order.
    """
    shape = getattr(obj, "Shape", None)
    if shape is None or shape.isNull():
        return []
    if not subelements:
        return list(shape.Edges)
    edges = []
    for name in subelements:
        if not name.startswith("Edge"):
            continue
        edges.append(shape.getElement(name))
    return edges


def edge_polyline(edge, deflection):
    """(k, 3) points along an edge from its start to its end (k >= 2; a line gives its ends).

    ``deflection`` bounds the distance between the polyline and the curve (mm).
    """
    points = as_array(edge.discretize(Deflection=float(deflection)))
    first, last = edge.firstVertex().Point, edge.lastVertex().Point
    # discretize follows the parameter; make the ends the edge's vertices exactly.
    points[0] = (first.x, first.y, first.z)
    points[-1] = (last.x, last.y, last.z)
    return points


def mesh_arrays(mesh):
    """(V (n,3), F (m,3)) of a Mesh.Mesh in document coordinates (float32 precision)."""
    points, faces = mesh.Topology
    return as_array(points), np.asarray(faces, dtype=np.int64).reshape(-1, 3)


def face_parameter_grid(face, count_u, count_v):
    """Sample a face on a regular grid of its parameter rectangle.

    Returns:
        V: ((count_u+1)(count_v+1), 3) points face.valueAt(u, v), u fastest.
        F: (2 count_u count_v, 3) triangles of the grid.
        bounds: (u0, u1, v0, v1).
    """
    u0, u1, v0, v1 = face.ParameterRange
    us = np.linspace(u0, u1, count_u + 1)
    vs = np.linspace(v0, v1, count_v + 1)
    V = np.array([tuple(face.valueAt(float(u), float(v))) for v in vs for u in us])
    F = grid_triangles(count_u, count_v)
    return V, F, (u0, u1, v0, v1)


def face_points(face, bounds, uv):
    """(k, 3) points face.valueAt at unit-square coordinates uv (k, 2) mapped to ``bounds``."""
    u0, u1, v0, v1 = bounds
    u = u0 + np.asarray(uv)[:, 0] * (u1 - u0)
    v = v0 + np.asarray(uv)[:, 1] * (v1 - v0)
    return np.array([tuple(face.valueAt(float(a), float(b))) for a, b in zip(u, v)])


def face_rectangle_sides(face, bounds, samples):
    """The four sides of a face's parameter rectangle as (samples+1, 3) polylines, in loop
    order v=v0 (u up), u=u1 (v up), v=v1 (u down), u=u0 (v down)."""
    u0, u1, v0, v1 = bounds
    t = np.linspace(0.0, 1.0, samples + 1)
    paths = [(u0 + t * (u1 - u0), np.full_like(t, v0)), (np.full_like(t, u1), v0 + t * (v1 - v0)),
             (u1 - t * (u1 - u0), np.full_like(t, v1)), (np.full_like(t, u0), v1 - t * (v1 - v0))]
    return [np.array([tuple(face.valueAt(float(a), float(b))) for a, b in zip(us, vs)])
            for us, vs in paths]


# --------------------------------------------------------------------------- numpy -> FreeCAD


def make_mesh(V, F, placement=None):
    """A Mesh.Mesh with the vertices and faces in this order (indices are kept).

    ``placement`` is set on the mesh before it is assigned to a Mesh feature, because assigning a
    mesh resets the feature's Placement to the mesh's own.
    """
    mesh = Mesh.Mesh((vectors(V), [tuple(int(i) for i in f) for f in np.asarray(F)]))
    if placement is not None:
        mesh.Placement = placement
    return mesh


def polyline_wire(points, closed=False):
    """A Part.Wire through (k, 3) points; ``closed`` joins the last point back to the first."""
    points = np.asarray(points, dtype=np.float64)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 0])
    points = points[keep]
    pts = vectors(points)
    if closed and len(pts) > 2:
        pts.append(pts[0])
    return Part.makePolygon(pts)


def polylines_compound(polylines):
    """A Part.Compound of wires, one per (points (k,3), closed) pair."""
    return Part.Compound([polyline_wire(p, c) for p, c in polylines if len(p) >= 2])


# --------------------------------------------------------------------------- pure helpers


def grid_triangles(count_u, count_v):
    """(2 count_u count_v, 3) triangles of a (count_u+1) x (count_v+1) point grid, u fastest."""
    i, j = np.meshgrid(np.arange(count_u), np.arange(count_v), indexing="xy")
    a = (j * (count_u + 1) + i).ravel()
    b, c, d = a + 1, a + count_u + 2, a + count_u + 1
    return np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]).astype(np.int64)


def chain_polylines(polylines, tolerance):
    """Join polylines end to end into chains, in any order and direction.

    Args:
        polylines: list of (k_i, 3) arrays.
        tolerance: the largest gap between two ends that still counts as joined.

    Returns:
        list of (points (k,3), closed, pieces, breaks): ``pieces`` lists (index, reversed) of
        the input polylines in chain order, ``breaks`` the point index where each piece starts;
        a closed chain does not repeat its first point.
    """
    unused = list(range(len(polylines)))
    chains = []
    while unused:
        first = unused.pop(0)
        parts = [(first, False)]
        points = [np.asarray(polylines[first], dtype=np.float64)]
        grown = True
        while grown and unused:
            grown = False
            head, tail = points[0][0], points[-1][-1]
            for index in unused:
                candidate = np.asarray(polylines[index], dtype=np.float64)
                if np.linalg.norm(candidate[0] - tail) <= tolerance:
                    points.append(candidate), parts.append((index, False))
                elif np.linalg.norm(candidate[-1] - tail) <= tolerance:
                    points.append(candidate[::-1]), parts.append((index, True))
                elif np.linalg.norm(candidate[-1] - head) <= tolerance:
                    points.insert(0, candidate), parts.insert(0, (index, False))
                elif np.linalg.norm(candidate[0] - head) <= tolerance:
                    points.insert(0, candidate[::-1]), parts.insert(0, (index, True))
                else:
                    continue
                unused.remove(index)
                grown = True
                break
        joined = np.concatenate([points[0]] + [p[1:] for p in points[1:]])
        breaks = np.concatenate([[0], np.cumsum([len(p) - 1 for p in points])[:-1]])
        closed = len(joined) > 2 and np.linalg.norm(joined[-1] - joined[0]) <= tolerance
        if closed:
            joined = joined[:-1]
        chains.append((joined, bool(closed), parts, [int(b) for b in breaks]))
    return chains
