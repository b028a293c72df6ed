"""Truss: members on the edges and nodes on the vertices of an evolved (or any) mesh.

Its Shape is a compound of one placed copy of a group prototype per member plus a sphere per
node (never fused), built by ``build_truss_shape``, the one place to swap the solid builder.
The cut list and STEP come from the same ``fabrication_of`` (make.export_step/export_cutlist).
"""

import numpy as np

from ..fabrication.cutlist import coarse_grouping
from ..core.errors import TrussError
from ..core.mesh.surface_mesh import SurfaceMesh
from .base import RESULTS, BaseProxy, Prop, require_link
from .solving import vertices_and_faces

TYPE = "TrussTruss"


class Truss(BaseProxy):
    Type = TYPE

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Surface", "Inputs",
                 "The FormFinding or Remesh result (or any mesh) to build the truss on"),
            Prop("App::PropertyEnumeration", "Profile", "Inputs",
                 "tube: round hollow section; rod: solid round bar", ["tube", "rod"]),
            Prop("App::PropertyLength", "Diameter", "Inputs", "Outer diameter of the members",
                 20.0),
            Prop("App::PropertyLength", "Wall", "Inputs", "Wall thickness of a tube", 2.0),
            Prop("App::PropertyLength", "NodeDiameter", "Inputs", "Diameter of the node spheres",
                 50.0),
            Prop("App::PropertyLength", "GroupTolerance", "Inputs",
                 "Members closer in length than this share a cut-list group", 0.5),
            Prop("App::PropertyBool", "Nodes", "Inputs", "Add the node spheres to the shape",
                 True),
            Prop("App::PropertyInteger", "MemberCount", RESULTS, "Members (mesh edges)"),
            Prop("App::PropertyInteger", "NodeCount", RESULTS, "Nodes (mesh vertices)"),
            Prop("App::PropertyInteger", "GroupCount", RESULTS, "Cut-list groups"),
            Prop("App::PropertyFloatList", "GroupLengths", RESULTS,
                 "Nominal cut length of each group (mm)"),
            Prop("App::PropertyIntegerList", "GroupCounts", RESULTS, "Members in each group"),
        ]

    def compute(self, obj):
        fab = fabrication_of(obj)
        obj.Shape = build_truss_shape(fab, nodes=bool(obj.Nodes))
        obj.MemberCount = int(len(fab.members.ids))
        obj.NodeCount = int(len(fab.nodes.ids))
        obj.GroupCount = len(fab.groups)
        obj.GroupLengths = [float(g.length) for g in fab.groups]
        obj.GroupCounts = [int(g.count) for g in fab.groups]
        from ..fabrication.picture import group_colours
        from .cutlist_sheet import fill_cutlist_sheets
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
    from ..fabrication.members import Profile, check_sizes, fabricate
    profile = Profile(kind=obj.Profile, diameter=float(obj.Diameter.Value),
                      wall=float(obj.Wall.Value) if obj.Profile == "tube" else 0.0)
    check_sizes(obj.Profile, float(obj.Diameter.Value), float(obj.Wall.Value),
                float(obj.NodeDiameter.Value), fix="set it in mm",
                keys={"diameter": "Diameter", "wall": "Wall", "node_diameter": "NodeDiameter"})
    V, E = surface_arrays(obj)
    return fabricate(V, E, profile, float(obj.NodeDiameter.Value),
                     float(obj.GroupTolerance.Value))


def build_truss_shape(fab, nodes=True):
    """Part.Compound of member and node solids (fabrication/solids.py)."""
    from ..fabrication.solids import truss_shape
    return truss_shape(fab, nodes=nodes)
