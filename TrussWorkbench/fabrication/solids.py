"""FreeCAD Part solids of a truss: one analytic prototype per cut-list group, placed copies.

Members are never fused (a boolean fuse of a 1350-member grid took 93 s and came out invalid);
a tube is a ring face extruded, not a cylinder with a boolean cut (0.16 s against 3.6 s per
1000).  Copies of a prototype share its topology and geometry and differ only in their
placement (``placed_copy``).
"""

import numpy as np

from ..document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()
import Part  # noqa: E402

Z_AXIS = FreeCAD.Vector(0, 0, 1)


def member_prototype(profile, length):
    """The member solid along +Z from z = 0 to z = length, at the origin.

    Args:
        profile: members.Profile (tube: ring face of the outer and inner circle extruded;
            rod: a cylinder).
        length: cut length (> 0).

    Returns:
        Part.Solid, volume profile.area * length.
    """
    length = float(length)
    origin = FreeCAD.Vector(0, 0, 0)
    if profile.kind == "rod":
        return Part.makeCylinder(profile.outer_radius, length)
    outer = Part.Wire([Part.Circle(origin, Z_AXIS, profile.outer_radius).toShape()])
    inner = Part.Wire([Part.Circle(origin, Z_AXIS, profile.inner_radius).toShape()])
    ring = Part.Face([outer, inner], "Part::FaceMakerBullseye")
    solid = ring.extrude(FreeCAD.Vector(0, 0, length))
    return solid if solid.ShapeType == "Solid" else solid.Solids[0]


def node_prototype(node_diameter):
    """The node sphere of diameter ``node_diameter`` centred at the origin."""
    return Part.makeSphere(0.5 * float(node_diameter))


def member_placement(origin, direction):
    """Placement that takes a +Z prototype to start at ``origin`` along unit ``direction``."""
    axis = FreeCAD.Vector(*map(float, direction))
    return FreeCAD.Placement(FreeCAD.Vector(*map(float, origin)), FreeCAD.Rotation(Z_AXIS, axis))


def group_prototypes(fab):
    """One member prototype per cut-list group, cut to the group's nominal length."""
    return [member_prototype(fab.profile, group.length) for group in fab.groups]


def placed_copy(prototype, placement):
    """``prototype`` at ``placement``: the same OCC topology (TShape) under another location.

    Copies share the prototype's faces, not only its surfaces, so OCC meshes each prototype
    once for the 3D view: FreeCAD 0.20 drew the 629 members and 230 nodes of
    benchmarks/bench_gui.py in 0.09 s, against 2.05 s when each copy had faces of its own
    (``copy(False)``), and the saved document holds each prototype once.
    """
    shape = Part.Shape(prototype)       # a new handle on the same TShape
    shape.Placement = placement
    return shape


def member_solids(fab):
    """(k,) list of placed member solids, indexed by member id."""
    prototypes = group_prototypes(fab)
    origin, direction = fab.placements()
    return [placed_copy(prototypes[g], member_placement(o, d))
            for g, o, d in zip(fab.group_of_member.tolist(), origin, direction)]


def node_solids(fab):
    """(n,) list of node spheres, indexed by node id."""
    sphere = node_prototype(fab.node_diameter)
    return [placed_copy(sphere, FreeCAD.Placement(FreeCAD.Vector(*map(float, p)),
                                                  FreeCAD.Rotation()))
            for p in np.asarray(fab.nodes.V)]


def truss_shape(fab, nodes=True, scale=1.0):
    """Part.Compound of the member solids (by member id) followed by the node spheres.

    ``scale``: document units (mm) per unit of ``fab`` (1000 for a truss in m).
    """
    if scale != 1.0:
        fab = fab.scaled(scale)
    solids = member_solids(fab)
    if nodes:
        solids += node_solids(fab)
    return Part.Compound(solids)
