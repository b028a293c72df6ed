"""Remesh: the static variant (paper section 5) for an existing surface.

Source: a Part face with a rectangular parameter domain (BSpline, Bezier, or any face; the
object's only face or a chosen Face sub-element) or a Mesh object.  A face is triangulated on a
fine (u, v) grid as the reference surface; the truss patch is built on its parameter rectangle
(sides: the four iso-parameter boundary curves) and starts at face.valueAt of its (u, v).  A mesh
is its own reference; its boundary loop is split into four sides at the sharpest turns and the
patch starts as their Coons patch projected onto the mesh.
"""

import numpy as np

from ..document import geometry
from ..core.catalog import PATTERNS, QT_TRANSLATE_NOOP
from ..core.errors import MeshError, TrussError
from ..core.flow_inputs import REMESH_INPUTS
from ..core.layouts import patch as makers
from ..core.layouts.boundary import chain_sides, polyline_side
from ..core.layouts.limits import check_problem_size
from ..core.layouts.network import network_from_patch
from ..core.mesh.projection import ReferenceSurface
from ..core.mesh.surface_mesh import SurfaceMesh
from ..core.pipeline import mesh_patch, prescribed_length
from .base import BaseProxy, Prop
from .inputs import props
from . import solving

TYPE = "TrussRemesh"
REMESH_PATTERNS = PATTERNS.where(static=True)
SIDE_SAMPLES_PER_CELL = 4    # boundary polyline points per reference cell


class Remesh(BaseProxy):
    Type = TYPE
    # the [flow] inputs a static remesh takes (the time stepping) and the [redistribution] ones
    INPUTS = REMESH_INPUTS + solving.solver_inputs("uniform", 100.0)

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLinkSub", "Source", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The surface to remesh: a Part object "
                                                    "(optionally one Face) or a Mesh")),
            Prop("App::PropertyEnumeration", "Pattern", "Inputs",
                 "; ".join(f"{p.name}: {p.tooltip}" for p in PATTERNS
                           if p.name in REMESH_PATTERNS), list(REMESH_PATTERNS)),
            Prop("App::PropertyIntegerConstraint", "DivisionsU", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Truss cells across (between sides 1 and 3)"),
                 (10, 1, 2000, 1)),
            Prop("App::PropertyIntegerConstraint", "DivisionsV", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Truss cells along sides 1 and 3"),
                 (10, 1, 2000, 1)),
            Prop("App::PropertyStringList", "Families", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Curve families to redistribute along (those "
                                                    "of the pattern)")),
            Prop("App::PropertyIntegerConstraint", "ReferenceDivisions", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Cells per parameter direction of a face's "
                                                    "reference triangulation"), (64, 2, 4096, 8)),
        ] + props(self.INPUTS) + solving.result_properties()

    def compute(self, obj):
        patch, reference, reference_key = build_remesh_patch(obj)
        network = network_from_patch(patch, list(obj.Families), name=obj.Label)
        settings = solving.settings_of(obj, "static")
        key = solving.patch_fingerprint(patch, network, settings, reference_key)
        if not solving.up_to_date(obj, key):
            # checked on the start on the surface, as the pipeline checks a static spec
            settings.length = prescribed_length(settings.mode, settings.length, network,
                                                lambda: patch, "mm", key="Length",
                                                where=f"{obj.Label}: ")
            result = solving.run(obj, patch, network, settings, reference=reference,
                                 label="remesh")
            solving.write_results(obj, result, patch.mesh.F, network, settings, key,
                                  reference=reference)
        # the stored result's summary (the Status may say a failed input since)
        return (f"OK: {obj.StepsTaken} steps in {obj.Seconds:.2f} s, members "
                f"{obj.LengthsMin.Value:.6g}...{obj.LengthsMax.Value:.6g} mm, max distance "
                f"{obj.MaxDistance.Value:.3g} mm")


def build_remesh_patch(obj):
    """(core Patch with its start on the source, ReferenceSurface, reference fingerprint)."""
    if not obj.Source:
        raise TrussError(f"{obj.Label}: no source surface linked; set the Source property")
    source = obj.Source[0]
    divisions = (int(obj.DivisionsU), int(obj.DivisionsV))
    check_problem_size(divisions, obj.Pattern, int(obj.Steps), tolerance=float(obj.Tolerance),
                       keys={"divisions": f"{obj.Label}: DivisionsU/DivisionsV",
                             "steps": "Steps", "tolerance": "Tolerance"})
    maker = makers.MAKERS[obj.Pattern]
    if hasattr(source, "Mesh") and not hasattr(source, "Shape"):
        return _mesh_patch(obj, source, divisions)
    face = _source_face(obj, source)
    cells = int(obj.ReferenceDivisions)
    check_problem_size((cells, cells), "grid", 0, keys={"divisions": f"{obj.Label}: "
                                                         "ReferenceDivisions"})
    V, F, bounds = geometry.face_parameter_grid(face, cells, cells)
    reference = ReferenceSurface(V, F, name=f"{obj.Label} reference")
    sides = [polyline_side(points, name=f"face side {k + 1}") for k, points in
             enumerate(geometry.face_rectangle_sides(face, bounds, SIDE_SAMPLES_PER_CELL * cells))]
    patch = maker(chain_sides(sides), divisions, "coons")
    inside = np.asarray(patch.vertex_side) == -1
    start = np.array(patch.mesh.V)
    # patch u runs from side 1 (face v = v0) to side 3: face (u, v) = (patch v, patch u)
    start[inside] = geometry.face_points(face, bounds, np.asarray(patch.uv)[inside][:, ::-1])
    patch.mesh = patch.mesh.with_vertices(start)
    return patch, reference, solving.fingerprint(V, F)


def _source_face(obj, source):
    shape = getattr(source, "Shape", None)
    if shape is None or shape.isNull():
        raise TrussError(f"{obj.Label}: {source.Label} has no shape; link a face or a mesh")
    subelements = [s for s in (obj.Source[1] if obj.Source else []) if s.startswith("Face")]
    if subelements:
        return shape.getElement(subelements[0])
    if len(shape.Faces) != 1:
        raise TrussError(f"{obj.Label}: {source.Label} has {len(shape.Faces)} faces; choose one "
                         "(Source = (object, 'FaceN'))")
    return shape.Faces[0]


def _mesh_patch(obj, source, divisions):
    """The headless pipeline's mesh_patch on the mesh feature's triangles."""
    V, F = geometry.mesh_arrays(source.Mesh)
    mesh = SurfaceMesh(V, F, name=source.Label)
    patch, reference = mesh_patch(mesh.V, mesh.F, obj.Pattern, divisions,
                                  name=f"{obj.Label}: the mesh {source.Label}", error=MeshError)
    return patch, reference, solving.fingerprint(mesh.V, mesh.F)
