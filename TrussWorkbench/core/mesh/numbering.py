"""The one numbering of a truss's nodes and members, the same in `solve`, `run` and the GUI.

Node i is vertex i of the form-found mesh, in the order the layout made its vertices
(``Patch.mesh.V``; the FreeCAD objects keep it: a FormFinding's ``Vertices`` and its Mesh's
points are that order, ``geometry.make_mesh`` keeps indices).  Member k is row k of
``SurfaceMesh.edges``: the mesh's unique edges with the smaller node first, sorted by
(first node, second node); so the numbering depends on the nodes and the triangles' edge set
only, not on the order or orientation of the triangles.  Names: ``M%04d`` and ``N%04d``
(``fabrication.members.member_label`` / ``node_label``).

When a message or a report names "the shortest member" or "the worst node", several may be
equal up to the last digits (a regular lattice has many equal members); which of them is the
smallest in floating point depends on the units the lengths are in (m or mm).
``first_extreme`` names the lowest-numbered of those within a relative margin of the extreme,
so both paths name the same member.
"""

import numpy as np

from .surface_mesh import face_half_edges, unique_rows

# Values within this fraction of the extreme's magnitude count as equal to it: far above the
# round-off of a unit change (1e-16 per operation) and far below any difference that matters.
TIE_MARGIN = 1e-9


def canonical_edges(F, vertex_count):
    """(e, 2) int64 members of triangles F (m, 3) in the canonical order (module doc): what
    ``SurfaceMesh(V, F).edges`` gives."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    return unique_rows(np.sort(face_half_edges(F), axis=1), vertex_count)[0]


def first_extreme(values, largest=False, among=None, margin=TIE_MARGIN):
    """The lowest index whose value is within ``margin`` (relative) of the smallest (or the
    largest) of ``values``.

    Args:
        values: (k,) numbers.
        largest: look for the largest instead of the smallest.
        among: optional (j,) indices to choose from (default all).
        margin: the relative margin within which values tie.

    Returns:
        int, an index into ``values``.
    """
    values = np.asarray(values, dtype=np.float64).ravel()
    candidates = np.arange(len(values)) if among is None else \
        np.asarray(among, dtype=np.int64).ravel()
    chosen = values[candidates]
    sign = -1.0 if largest else 1.0
    extreme = float((sign * chosen).min()) * sign
    slack = margin * max(abs(extreme), np.finfo(np.float64).tiny)
    tied = np.abs(chosen - extreme) <= slack
    return int(candidates[tied].min())
