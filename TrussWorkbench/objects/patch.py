"""Patch: the structured triangulation of the boundary and its initial surface.

The core Patch (mesh, uv, curve families, sides) is rebuilt on demand by ``build_patch`` from the
Boundary's stored sides and this object's settings: the same inputs give the same arrays bit for
bit, so nothing but the displayed initial mesh is stored here.
"""

from ..core import patch as makers
from ..core.errors import MeshError
from ..core.limits import check_problem_size
from .. import geometry
from .base import RESULTS, BaseProxy, Prop, check_type, require_link
from .boundary import TYPE as BOUNDARY_TYPE, boundary_sides

TYPE = "TrussPatch"
PATTERNS = ["grid", "diamond", "annulus"]
INITIALS = ["coons", "origin"]


class Patch(BaseProxy):
    Type = TYPE

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Boundary", "Inputs", "The Boundary to triangulate"),
            Prop("App::PropertyEnumeration", "Pattern", "Inputs",
                 "grid: quads split by one diagonal; diamond: the paper's checkerboard lattice; "
                 "annulus: rings and meridians", PATTERNS),
            Prop("App::PropertyIntegerConstraint", "DivisionsU", "Inputs",
                 "Cells across, between sides 1 and 3 (annulus: around)", (10, 1, 2000, 1)),
            Prop("App::PropertyIntegerConstraint", "DivisionsV", "Inputs",
                 "Cells along sides 1 and 3 (annulus: across)", (10, 1, 2000, 1)),
            Prop("App::PropertyEnumeration", "Initial", "Inputs",
                 "coons: the Coons patch of the sides; origin: the paper's S = 0", INITIALS),
            Prop("App::PropertyInteger", "VertexCount", RESULTS, "Vertices of the patch mesh"),
            Prop("App::PropertyInteger", "FaceCount", RESULTS, "Triangles of the patch mesh"),
            Prop("App::PropertyInteger", "EdgeCount", RESULTS, "Edges (truss members)"),
            Prop("App::PropertyStringList", "Families", RESULTS,
                 "The curve families this pattern offers"),
        ]

    def compute(self, obj):
        patch = build_patch(obj)
        mesh = patch.mesh
        obj.Mesh = geometry.make_mesh(mesh.V, mesh.F, obj.Placement)
        obj.VertexCount, obj.FaceCount = mesh.vertex_count, mesh.face_count
        obj.EdgeCount = len(mesh.edges)
        obj.Families = sorted(patch.families)
        return (f"OK: {obj.Pattern} {obj.DivisionsU} x {obj.DivisionsV}, {mesh.vertex_count} "
                f"vertices, {len(mesh.edges)} edges, {mesh.face_count} faces")


def divisions(obj):
    return (int(obj.DivisionsU), int(obj.DivisionsV))


def patch_maker(obj):
    """callable(divisions) -> core Patch with this object's boundary, pattern and initial."""
    boundary = check_type(obj, require_link(obj, "Boundary", "Boundary"), (BOUNDARY_TYPE,),
                          "Boundary")
    sides, pattern, initial = boundary_sides(boundary), obj.Pattern, obj.Initial
    return lambda cells: makers.MAKERS[pattern](sides, tuple(cells), initial)


def build_patch(obj, refine=1, initial=None):
    """The core Patch of a Patch object (``refine`` times the divisions for two-phase runs).

    Raises:
        TrussError: no valid Boundary, a pattern that does not fit the topology, bad divisions.
    """
    boundary = check_type(obj, require_link(obj, "Boundary", "Boundary"), (BOUNDARY_TYPE,),
                          "Boundary")
    sides = boundary_sides(boundary)
    pattern = obj.Pattern
    if (boundary.Topology == "annulus") != (pattern == "annulus"):
        raise MeshError(f"{obj.Label}: pattern {pattern} does not fit the {boundary.Topology} "
                        f"boundary {boundary.Label}; use "
                        f"{'annulus' if boundary.Topology == 'annulus' else 'grid or diamond'}")
    initial = initial or obj.Initial
    check_problem_size(divisions(obj), pattern, 0, refine=refine,
                       keys={"divisions": f"{obj.Label}: DivisionsU/DivisionsV",
                             "refine": "Refine"})
    if refine > 1:
        return makers.refine_patch(pattern, sides, divisions(obj), refine, initial=initial)
    return makers.MAKERS[pattern](sides, divisions(obj), initial)
