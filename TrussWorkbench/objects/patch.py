"""Patch: the structured triangulation of the boundary and its initial surface.

The core Patch (mesh, uv, curve families, sides) is rebuilt on demand by ``build_patch`` from the
Boundary's stored sides and this object's settings: the same inputs give the same arrays bit for
bit, so nothing but the displayed initial mesh is stored here.
"""

import math

from ..document import geometry
from ..core.catalog import INITIALS, LATTICES, PATTERNS, QT_TRANSLATE_NOOP, patterns_for
from ..core.errors import MeshError
from ..core.layouts import patch as makers
from ..core.layouts.layout import (check_layout_size, clipped_layout, layout_patch,
                                   resolve_divisions)
from .base import RESULTS, BaseProxy, Prop, check_type, require_link
from .boundary import TYPE as BOUNDARY_TYPE, boundary_sides

TYPE = "TrussPatch"


class Patch(BaseProxy):
    Type = TYPE

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Boundary", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The Boundary to triangulate")),
            Prop("App::PropertyEnumeration", "Pattern", "Inputs", PATTERNS.tooltip(),
                 list(PATTERNS.names)),
            Prop("App::PropertyIntegerConstraint", "DivisionsU", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Cells across, between sides 1 and 3 "
                                                    "(annulus: around)"), (10, 1, 2000, 1)),
            Prop("App::PropertyIntegerConstraint", "DivisionsV", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Cells along sides 1 and 3 (annulus: across)"),
                 (10, 1, 2000, 1)),
            Prop("App::PropertyLength", "Spacing", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Member length that sets the cells instead of "
                                                    "DivisionsU/V (0: use the divisions); a disk "
                                                    "of 3 or 5 to 8 sides needs it"), 0.0),
            Prop("App::PropertyEnumeration", "Lattice", "Inputs", LATTICES.tooltip(),
                 list(LATTICES.names)),
            Prop("App::PropertyEnumeration", "Initial", "Inputs", INITIALS.tooltip(),
                 list(INITIALS.names)),
            Prop("App::PropertyInteger", "VertexCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Vertices of the patch mesh")),
            Prop("App::PropertyInteger", "FaceCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Triangles of the patch mesh")),
            Prop("App::PropertyInteger", "EdgeCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Edges (truss members)")),
            Prop("App::PropertyStringList", "Families", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "The curve families this pattern offers")),
        ]

    def compute(self, obj):
        patch = build_patch(obj)
        mesh = patch.mesh
        obj.Mesh = geometry.make_mesh(mesh.V, mesh.F, obj.Placement)
        obj.VertexCount, obj.FaceCount = mesh.vertex_count, mesh.face_count
        obj.EdgeCount = len(mesh.edges)
        obj.Families = sorted(patch.families)
        if getattr(patch, "clipped", False):
            layout = f"{obj.Pattern} lattice of {obj.Spacing.Value:g} mm members"
        else:
            cells = divisions(obj)
            layout = f"{obj.Pattern} {cells[0]} x {cells[1]}"
        return (f"OK: {layout}, {mesh.vertex_count} vertices, {len(mesh.edges)} edges, "
                f"{mesh.face_count} faces")


def _spacing(obj):
    """The Spacing in mm, or None when unset (0); a NaN is refused (it read as unset)."""
    value = float(obj.Spacing.Value) if hasattr(obj, "Spacing") else 0.0
    if math.isnan(value):
        raise MeshError(f"{obj.Label}: Spacing = nan must be a length in mm (0: laid out by "
                        "DivisionsU/V)")
    return value if value > 0 else None


def _lattice(obj):
    return getattr(obj, "Lattice", "structured")


def _inputs(obj):
    boundary = check_type(obj, require_link(obj, "Boundary", "Boundary"), (BOUNDARY_TYPE,),
                          "Boundary")
    return boundary, boundary_sides(boundary)


def divisions(obj):
    """The divisions of the patch: DivisionsU/V, or those the Spacing gives (core/layouts/layout.py:
    (1, 1) for the clipped lattice of a disk that is not four-sided)."""
    given = (int(obj.DivisionsU), int(obj.DivisionsV))
    spacing = _spacing(obj)
    if spacing is None:
        return given
    boundary, sides = _inputs(obj)
    return resolve_divisions(sides, boundary.Topology, obj.Pattern, given, spacing,
                             _lattice(obj))


def patch_maker(obj):
    """callable(divisions) -> core Patch with this object's boundary, pattern and initial."""
    boundary, sides = _inputs(obj)
    pattern, initial, spacing = obj.Pattern, obj.Initial, _spacing(obj)
    topology = boundary.Topology
    lattice = _lattice(obj)
    return lambda cells: layout_patch(sides, topology, pattern, tuple(cells), initial,
                                      spacing=spacing, lattice=lattice)


def build_patch(obj, refine=1, initial=None):
    """The core Patch of a Patch object (``refine`` times the divisions for two-phase runs).

    Raises:
        TrussError: no valid Boundary, a pattern that does not fit the topology, bad divisions.
    """
    boundary, sides = _inputs(obj)
    pattern = obj.Pattern
    fitting = patterns_for(boundary.Topology)
    if pattern not in fitting:
        raise MeshError(f"{obj.Label}: pattern {pattern} does not fit the {boundary.Topology} "
                        f"boundary {boundary.Label}; use {' or '.join(fitting)}")
    if boundary.Topology == "annulus" and _lattice(obj) == "clipped":   # it would be ignored
        raise MeshError(f"{obj.Label}: Lattice clipped is for a disk; the annulus "
                        f"{boundary.Label} is laid out by rings and meridians: set Lattice to "
                        "structured")
    spacing = _spacing(obj)
    if clipped_layout(boundary.Topology, sides, _lattice(obj), spacing) and spacing is None:
        raise MeshError(f"{obj.Label}: the boundary {boundary.Label} has {len(sides)} sides "
                        f"({_lattice(obj)} lattice); such a disk is laid out by member length: "
                        "set Spacing (mm)")
    initial = initial or obj.Initial
    cells = divisions(obj)
    clipped = PATTERNS.where(clipped=True)
    if clipped_layout(boundary.Topology, sides, _lattice(obj), spacing) and \
            pattern not in clipped:
        raise MeshError(f"{obj.Label}: a disk of {len(sides)} sides takes the "
                        f"{' or '.join(clipped)} lattice; set Pattern to {clipped[0]}")
    check_size(obj, 0, refine=refine)
    if spacing is None and refine <= 1:
        return makers.MAKERS[pattern](sides, cells, initial)
    if spacing is None:
        return makers.refine_patch(pattern, sides, cells, refine, initial=initial)
    return layout_patch(sides, boundary.Topology, pattern,
                        (cells[0] * refine, cells[1] * refine), initial, spacing=spacing,
                        lattice=_lattice(obj))


def check_size(obj, steps, refine=1, tolerance=0.0, keys=None):
    """The core's size check of this Patch's layout (core/layouts/layout.check_layout_size),
    refined ``refine`` times, with ``steps`` time steps; the properties named in the message."""
    boundary, sides = _inputs(obj)
    return check_layout_size(sides, boundary.Topology, obj.Pattern, divisions(obj),
                             _spacing(obj),
                             _lattice(obj), steps, refine=refine, tolerance=tolerance,
                             keys={"divisions": f"{obj.Label}: DivisionsU/DivisionsV",
                                   "spacing": f"{obj.Label}: Spacing", "refine": "Refine",
                                   **(keys or {})})
