"""The IFC4 file of a truss (``<name>.ifc``: `solve --out`, `run`, ``tw.export_ifc`` and the
Export IFC command), written from a Fabrication alone (no FreeCAD) with IfcOpenShell, which is
optional: it is imported here, lazily, and a run without it writes no IFC and says so.

What the file holds (lengths in mm, forces in kN, whatever the spec's units):

- IfcProject > IfcSite > IfcBuilding > IfcBuildingStorey, which contains one
  IfcElementAssembly (PredefinedType TRUSS, named after the truss) aggregating every member
  and node; every placement is relative to the one above it, all at the origin, so a member's
  placement is in the nodes' own coordinates.
- one IfcMember per member (Name M0000, as in the cut list), placed at its start node's centre
  with local z along the member (node ``E[k, 0]`` to ``E[k, 1]``); its 'Axis' representation is
  the line from node centre to node centre, its 'Body' an IfcExtrudedAreaSolid of the profile
  (IfcCircleHollowProfileDef for a tube, IfcCircleProfileDef for a rod, of the spec's size)
  from z = setback to z = setback + its own cut length: the member as cut, ending inside the
  node spheres.  Each is typed by its cut-list group's IfcMemberType (Name G01, ...), so that a
  schedule by type is the cut list.
- one IfcDiscreteAccessory per node (Name N0000, ObjectType "node sphere"), an IfcSphere of the
  node diameter at its centre, typed by one IfcDiscreteAccessoryType.
- property set Pset_TrussWorkbench on each member: GroupLabel, CutLength (its own),
  NominalCutLength (its group's, what the cut list says to cut), NodeToNodeLength, StartNode,
  EndNode and, when the structural check ran, AxialForce (kN, tension positive) and
  Utilisation; Pset_TrussWorkbenchGroup on each member type (GroupLabel, NominalCutLength,
  Count: named apart, as a reader merges a type's property sets into its members' own);
  Pset_TrussWorkbenchNode on each node (Diameter, Valence).
- with the check's CheckResult (`solve --out`, `run`), its IfcStructuralAnalysisModel
  (ifc_structural.py: nodes, members, supports and loads).

GlobalIds come from the truss's name and the labels (uuid5), so the same truss gets the same
ids on every run and a model checker can follow a member from one version to the next.
"""

import os
import time
import uuid

import numpy as np

from ..core.errors import TrussError
from .ifc_structural import write_structural_model
from .members import perpendicular

IFCOPENSHELL_VERSION = "0.8.4.post1"
# 0.8.x: 0.9 requires numpy 2, which breaks Debian 12's scipy 1.10 in the same interpreter
INSTALL_HINT = (f"run make setup, or pip install ifcopenshell=={IFCOPENSHELL_VERSION} into "
                "FreeCAD's Python")
NAMESPACE = uuid.UUID("6f6c1e2a-5b0e-4c55-9c1d-7472757373ff")


def ifcopenshell_or_none():
    """The ifcopenshell module, or None when it is not installed."""
    try:
        import ifcopenshell
    except ImportError:
        return None
    return ifcopenshell


def require_ifcopenshell(what):
    """The ifcopenshell module, or TrussError: one line naming ``what`` and how to install it."""
    module = ifcopenshell_or_none()
    if module is None:
        raise TrussError(f"{what}: IFC export needs IfcOpenShell, which is not installed; "
                         f"{INSTALL_HINT}")
    return module


def missing_warning():
    """The report's warning of a run that wrote no IFC because IfcOpenShell is missing."""
    return f"no IFC file: IfcOpenShell is not installed ({INSTALL_HINT})"


def write_set_ifc(fab, paths, name, scale=1.0, check=None, warnings=None):
    """``paths["ifc"]`` of an output set when IfcOpenShell is importable (-> write_ifc's dict);
    without it None, and ``missing_warning()`` appended to ``warnings`` (the report's)."""
    if ifcopenshell_or_none() is None:
        if warnings is not None:
            warnings.append(missing_warning())
        return None
    return write_ifc(fab, paths["ifc"], name=name, scale=scale,
                     forces=member_forces(fab, check), check=check)


def member_forces(fab, check):
    """(axial kN (k,), utilisation (k,)) of the members from a CheckResult (N), matched by
    their node pairs; None without a check or when its members are not the truss's."""
    if check is None:
        return None
    row = {(int(a), int(b)): i for i, (a, b) in enumerate(np.sort(check.E, axis=1).tolist())}
    pairs = np.sort(fab.members.E, axis=1).tolist()
    index = [row.get((a, b)) for a, b in pairs]
    if len(row) != len(pairs) or None in index:
        return None
    index = np.asarray(index, dtype=np.int64)
    return (np.asarray(check.axial, dtype=np.float64)[index] * 1e-3,
            np.asarray(check.utilisation, dtype=np.float64)[index])


class _Writer:
    """One file being written: ``f`` (an ifcopenshell file) and the shared entities."""

    def __init__(self, ifcopenshell, name):
        self.ifc, self.name = ifcopenshell, name
        self.f = ifcopenshell.file(schema="IFC4")
        self.origin = self.point((0.0, 0.0, 0.0))
        self.z = self.f.createIfcDirection((0.0, 0.0, 1.0))
        self.x = self.f.createIfcDirection((1.0, 0.0, 0.0))
        self.world = self.f.createIfcAxis2Placement3D(self.origin, self.z, self.x)
        self.shared = {}     # (name, IFC type, value) -> its IfcPropertySingleValue

    def guid(self, label):
        return self.ifc.guid.compress(uuid.uuid5(NAMESPACE, f"{self.name}/{label}").hex)

    def point(self, xyz):
        return self.f.createIfcCartesianPoint(tuple(float(c) for c in xyz))

    def placement(self, relative_to, location=None, axis=None, ref=None):
        if location is None:
            position = self.world
        else:
            position = self.f.createIfcAxis2Placement3D(
                self.point(location), self.f.createIfcDirection(tuple(map(float, axis))),
                self.f.createIfcDirection(tuple(map(float, ref))))
        return self.f.createIfcLocalPlacement(relative_to, position)

    def single_value(self, key, kind, value):
        """One IfcPropertySingleValue per distinct (name, type, value), shared by the sets that
        hold it (IFC4 lets a property be in many sets): a group's label, a node's name, the
        node diameter are written once, not once a member (a fifth fewer entities)."""
        row = (key, kind, value)
        if row not in self.shared:
            self.shared[row] = self.f.createIfcPropertySingleValue(
                key, None, self.f.create_entity(kind, value), None)
        return self.shared[row]

    def properties(self, owner_label, pset, objects, values):
        """A property set ``pset`` of ``values`` [(name, IFC type, value)] on ``objects``."""
        props = [self.single_value(*row) for row in values]
        props_set = self.f.createIfcPropertySet(self.guid(f"{owner_label}/{pset}"), None, pset,
                                                None, props)
        if objects is not None:
            self.f.createIfcRelDefinesByProperties(self.guid(f"{owner_label}/{pset}/rel"), None,
                                                   None, None, objects, props_set)
        return props_set


def _project(w, name):
    """Project, units, contexts and Site > Building > Storey -> (storey, its placement, body
    context, axis context)."""
    f = w.f
    units = [f.create_entity("IfcSIUnit", UnitType="LENGTHUNIT", Prefix="MILLI", Name="METRE"),
             f.create_entity("IfcSIUnit", UnitType="AREAUNIT", Name="SQUARE_METRE"),
             f.create_entity("IfcSIUnit", UnitType="VOLUMEUNIT", Name="CUBIC_METRE"),
             f.create_entity("IfcSIUnit", UnitType="PLANEANGLEUNIT", Name="RADIAN"),
             f.create_entity("IfcSIUnit", UnitType="FORCEUNIT", Prefix="KILO", Name="NEWTON")]
    context = f.createIfcGeometricRepresentationContext(None, "Model", 3, 1e-5, w.world, None)
    body = f.createIfcGeometricRepresentationSubContext("Body", "Model", None, None, None, None,
                                                        context, None, "MODEL_VIEW", None)
    axis = f.createIfcGeometricRepresentationSubContext("Axis", "Model", None, None, None, None,
                                                        context, None, "GRAPH_VIEW", None)
    project = f.createIfcProject(w.guid("project"), None, name, None, None, None, None,
                                 [context], f.createIfcUnitAssignment(units))
    parent, placement = project, None
    for kind, label in (("IfcSite", "Site"), ("IfcBuilding", "Building"),
                        ("IfcBuildingStorey", "Storey")):
        placement = w.placement(placement)
        element = f.create_entity(kind, GlobalId=w.guid(label), Name=label,
                                  ObjectPlacement=placement, CompositionType="ELEMENT")
        f.createIfcRelAggregates(w.guid(f"{label}/aggregates"), None, None, None, parent,
                                 [element])
        parent = element
    return project, parent, placement, body, axis


def write_ifc(fab, path, name="truss", scale=1.0, forces=None, check=None):
    """Write the IFC4 file of ``fab`` (see the module doc).

    Args:
        fab: members.Fabrication, lengths in units of ``scale`` mm (1000 for m).
        path: the file to write.
        name: the project's and the assembly's name (the spec's or the Truss's).
        forces: (axial force kN (k,), utilisation (k,)) per member (member_forces of the
            structural check), or None: the members' AxialForce and Utilisation.
        check: the structural check's CheckResult, or None: with it the file holds its
            IfcStructuralAnalysisModel (ifc_structural.py; its members must be fab's).

    Returns:
        dict {"path", "bytes", "seconds", "members", "nodes", "types"}.
    """
    started = time.perf_counter()
    ifcopenshell = require_ifcopenshell(f"IFC file {os.path.basename(path)}")
    fab = fab.scaled(scale) if scale != 1.0 else fab
    w = _Writer(ifcopenshell, name)
    f = w.f
    project, storey, storey_place, body_context, axis_context = _project(w, name)
    assembly_place = w.placement(storey_place)
    assembly = f.createIfcElementAssembly(w.guid("assembly"), None, name, None, None,
                                          assembly_place, None, None, "SITE", "TRUSS")
    f.createIfcRelContainedInSpatialStructure(w.guid("storey/contains"), None, None, None,
                                              [assembly], storey)
    members = _members(w, fab, assembly_place, body_context, axis_context, forces)
    types = _member_types(w, fab, members)
    nodes = _nodes(w, fab, assembly_place, body_context)
    f.createIfcRelAggregates(w.guid("assembly/aggregates"), None, None, None, assembly,
                             members + nodes)
    f.createIfcRelDeclares(w.guid("project/declares"), None, None, None, project, types)
    if check is not None and forces is not None:          # forces: the same members
        write_structural_model(w, fab, check, assembly_place, axis_context)
    f.write(str(path))
    return {"path": os.path.abspath(path), "bytes": os.path.getsize(path),
            "seconds": time.perf_counter() - started, "members": len(members),
            "nodes": len(nodes), "types": len(types) - 1}


def _profile(w, profile):
    if profile.kind == "tube":
        return w.f.createIfcCircleHollowProfileDef(
            "AREA", f"CHS {profile.diameter:.6g}x{profile.wall:.6g}", None,
            profile.outer_radius, profile.wall)
    return w.f.createIfcCircleProfileDef("AREA", f"RD {profile.diameter:.6g}", None,
                                         profile.outer_radius)


def _members(w, fab, relative_to, body_context, axis_context, forces):
    """One IfcMember per member, with its Pset_TrussWorkbench -> list (k,)."""
    f, table = w.f, fab.members
    profile = _profile(w, fab.profile)
    at_setback = f.createIfcAxis2Placement3D(w.point((0.0, 0.0, table.setback)), w.z, w.x)
    refs = perpendicular(table.direction)
    nominal = fab.group_length_of_member
    group_label = [fab.groups[g].id for g in fab.group_of_member.tolist()]
    members = []
    for k, label in enumerate(table.labels):
        solid = f.createIfcExtrudedAreaSolid(profile, at_setback, w.z, float(table.cut_length[k]))
        line = f.createIfcPolyline([w.origin, w.point((0.0, 0.0, table.node_length[k]))])
        shape = f.createIfcProductDefinitionShape(None, None, [
            f.createIfcShapeRepresentation(axis_context, "Axis", "Curve3D", [line]),
            f.createIfcShapeRepresentation(body_context, "Body", "SweptSolid", [solid])])
        placement = w.placement(relative_to, table.start[k], table.direction[k], refs[k])
        member = f.createIfcMember(w.guid(label), None, label, None, None, placement, shape,
                                   None, "MEMBER")
        a, b = table.E[k].tolist()
        values = [("GroupLabel", "IfcLabel", group_label[k]),
                  ("CutLength", "IfcPositiveLengthMeasure", float(table.cut_length[k])),
                  ("NominalCutLength", "IfcPositiveLengthMeasure", float(nominal[k])),
                  ("NodeToNodeLength", "IfcPositiveLengthMeasure", float(table.node_length[k])),
                  ("StartNode", "IfcLabel", f"N{a:04d}"), ("EndNode", "IfcLabel", f"N{b:04d}")]
        if forces is not None:
            values += [("AxialForce", "IfcForceMeasure", float(forces[0][k])),
                       ("Utilisation", "IfcRatioMeasure", float(forces[1][k]))]
        w.properties(label, "Pset_TrussWorkbench", [member], values)
        members.append(member)
    return members


def _member_types(w, fab, members):
    """One IfcMemberType per cut-list group (Name G01, ...) typing its members, and the nodes'
    IfcDiscreteAccessoryType (last) -> list of the types."""
    f = w.f
    types = []
    for group in fab.groups:
        pset = w.properties(group.id, "Pset_TrussWorkbenchGroup", None, [
            ("GroupLabel", "IfcLabel", group.id),
            ("NominalCutLength", "IfcPositiveLengthMeasure", float(group.length)),
            ("Count", "IfcCountMeasure", int(group.count))])
        member_type = f.createIfcMemberType(
            w.guid(f"type/{group.id}"), None, group.id,
            f"cut length {group.length:.6g} mm, {group.count} members", None, [pset], None,
            None, None, "MEMBER")
        f.createIfcRelDefinesByType(w.guid(f"type/{group.id}/rel"), None, None, None,
                                    [members[m] for m in group.members], member_type)
        types.append(member_type)
    w.node_type = f.createIfcDiscreteAccessoryType(
        w.guid("type/node"), None, "node", f"sphere {fab.node_diameter:.6g} mm", None, None,
        None, None, "node sphere", "USERDEFINED")
    types.append(w.node_type)
    return types


def _nodes(w, fab, relative_to, body_context):
    """One IfcDiscreteAccessory per node, all sharing one sphere shape -> list (n,)."""
    f, table = w.f, fab.nodes
    sphere = f.createIfcSphere(w.world, 0.5 * fab.node_diameter)
    shape = f.createIfcProductDefinitionShape(None, None, [
        f.createIfcShapeRepresentation(body_context, "Body", "CSG", [sphere])])
    nodes = []
    for i, label in enumerate(table.labels):
        placement = f.createIfcLocalPlacement(relative_to, f.createIfcAxis2Placement3D(
            w.point(table.V[i]), None, None))
        node = f.createIfcDiscreteAccessory(w.guid(label), None, label, None, "node sphere",
                                            placement, shape, None, "USERDEFINED")
        w.properties(label, "Pset_TrussWorkbenchNode", [node], [
            ("Diameter", "IfcPositiveLengthMeasure", float(fab.node_diameter)),
            ("Valence", "IfcCountMeasure", int(table.valence[i]))])
        nodes.append(node)
    f.createIfcRelDefinesByType(w.guid("type/node/rel"), None, None, None, nodes, w.node_type)
    return nodes
