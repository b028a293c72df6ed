"""Truss: members on the edges and nodes on the vertices of an evolved (or any) mesh.

Its Shape is a compound of one placed copy of a group prototype per member plus a sphere per
node (never fused), built by ``build_truss_shape``, the one place to swap the solid builder.
The cut list and STEP come from the same ``fabrication_of`` (document.make.export_step and
export_cutlist).
"""

import numpy as np

from ..core.catalog import QT_TRANSLATE_NOOP
from ..core.errors import TrussError
from ..core.mesh.surface_mesh import SurfaceMesh
from ..core.results.cutlist import coarse_grouping
from .base import RESULTS, BaseProxy, Prop, require_link
from .solving import vertices_and_faces
from ..fabrication.members import check_sizes, fabricate, profile_of
from ..fabrication.spec_table import INPUTS, ROD_SKIPS
from .inputs import props, read_object
from .cutlist_sheet import fill_cutlist_sheets

TYPE = "TrussTruss"


class Truss(BaseProxy):
    Type = TYPE
    INPUTS = INPUTS            # the inputs declared once (the panel reads their ranges)

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Surface", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The FormFinding or Remesh result (or any "
                                                    "mesh) to build the truss on")),
        ] + props(INPUTS) + [
            Prop("App::PropertyBool", "Nodes", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Add the node spheres to the shape"), True),
            Prop("App::PropertyInteger", "MemberCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Members (mesh edges)")),
            Prop("App::PropertyInteger", "NodeCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Nodes (mesh vertices)")),
            Prop("App::PropertyInteger", "GroupCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Cut-list groups")),
            Prop("App::PropertyFloatList", "GroupLengths", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Nominal cut length of each group (mm)")),
            Prop("App::PropertyIntegerList", "GroupCounts", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Members in each group")),
        ]

    def compute(self, obj):
        fab = fabrication_of(obj)
        obj.Shape = build_truss_shape(fab, nodes=bool(obj.Nodes))
        obj.MemberCount = int(len(fab.members.ids))
        obj.NodeCount = int(len(fab.nodes.ids))
        obj.GroupCount = len(fab.groups)
        obj.GroupLengths = [float(g.length) for g in fab.groups]
        obj.GroupCounts = [int(g.count) for g in fab.groups]
        from ..fabrication.picture import group_colours    # matplotlib: heavy, only here
        fill_cutlist_sheets(obj, fab, group_colours(len(fab.groups)))
        status = (f"OK: {obj.MemberCount} members in {obj.GroupCount} length groups, "
                  f"{obj.NodeCount} nodes")
        coarse = coarse_grouping(fab.members.cut_length, fab.tolerance, key="GroupTolerance",
                                 units="mm")
        return f"{status}; warning: {coarse}" if coarse else status


def surface_arrays(obj):
    """(V (n,3) document coordinates, E (e,2) members) of the Truss's surface."""
    surface = require_link(obj, "Surface", "surface")
    if not hasattr(surface, "Mesh"):
        raise TrussError(f"{obj.Label}: {surface.Label} is not a mesh; link a FormFinding, "
                         "Remesh or Mesh object")
    V, F = vertices_and_faces(surface)
    if len(F) == 0:
        raise TrussError(f"{obj.Label}: {surface.Label} has no triangles yet; recompute it")
    mesh = SurfaceMesh(V, F, name=surface.Label)
    return np.asarray(mesh.V), mesh.edges


def fabrication_of(obj):
    """The fabrication tables (members, nodes, cut-list groups) of a Truss object."""
    values = read_object(obj, INPUTS, skip=ROD_SKIPS if obj.Profile == "rod" else ())
    values.setdefault("wall", None)
    check_sizes(values["profile"], values["diameter"], values["wall"],
                values["node_diameter"], fix="set it in mm",
                keys={inp.key: inp.prop for inp in INPUTS})
    profile = profile_of(values["profile"], values["diameter"], values["wall"])
    V, E = surface_arrays(obj)
    return fabricate(V, E, profile, values["node_diameter"], values["group_tolerance"])


def build_truss_shape(fab, nodes=True):
    """Part.Compound of member and node solids (fabrication/solids.py)."""
    from ..fabrication.solids import truss_shape    # Part (OCC): heavy, only to build the shape
    return truss_shape(fab, nodes=nodes)
