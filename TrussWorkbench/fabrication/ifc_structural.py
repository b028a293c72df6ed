"""The structural check in the IFC file (fabrication/ifc_export.py writes it when `solve --out`
or `run` ran the check): an IfcStructuralAnalysisModel of the same truss, for analysis
programs that read IFC's structural view.

- an IfcStructuralPointConnection per node (N0000) on an IfcVertexPoint at the node's centre;
  a supported node's AppliedCondition is an IfcBoundaryNodeCondition (translations held, and
  rotations too with supports "fixed");
- an IfcStructuralCurveMember per member (M0000) on an IfcEdge from its start to its end node,
  RIGID_JOINED_MEMBER or PIN_JOINED_MEMBER as the check's joints, connected to its two nodes
  (IfcRelConnectsStructuralMember);
- one IfcStructuralLoadGroup of the check's design loads (factored self weight, area and point
  loads): an IfcStructuralPointAction with an IfcStructuralLoadSingleForce (kN) at each loaded
  node (IfcRelConnectsStructuralActivity).

Everything sits at the model's SharedPlacement (the assembly's, at the origin), so the vertex
points are the node coordinates in mm.  The analysis results themselves are the members'
Pset_TrussWorkbench (AxialForce, Utilisation).
"""

import numpy as np

from .members import perpendicular


def write_structural_model(w, fab, check, placement, axis_context):
    """Add the IfcStructuralAnalysisModel of ``check`` (a CheckResult: loads N (n, 3),
    supported (n,) bool, summary with supports and joints) on ``fab`` (lengths in mm) to the
    writer ``w`` (ifc_export._Writer); ``placement`` the shared IfcLocalPlacement."""
    f = w.f
    table = fab.members
    supports, joints = check.summary.get("supports"), check.summary.get("joints")
    held = f.createIfcBoolean(True)
    free = f.createIfcBoolean(False)
    rotation = held if supports == "fixed" else free
    condition = f.createIfcBoundaryNodeCondition(f"support ({supports})", held, held, held,
                                                 rotation, rotation, rotation)
    supported = np.asarray(check.supported, dtype=bool)
    vertices, connections = [], []
    for i, label in enumerate(fab.nodes.labels):
        vertex = f.createIfcVertexPoint(w.point(fab.nodes.V[i]))
        connection = f.createIfcStructuralPointConnection(
            w.guid(f"structural/{label}"), None, label, None, None, placement,
            _topology(f, axis_context, "Vertex", vertex),
            condition if supported[i] else None, None)
        vertices.append(vertex)
        connections.append(connection)
    kind = "PIN_JOINED_MEMBER" if joints == "pinned" else "RIGID_JOINED_MEMBER"
    refs = perpendicular(table.direction)
    members = []
    for k, label in enumerate(table.labels):
        a, b = table.E[k].tolist()
        member = f.createIfcStructuralCurveMember(
            w.guid(f"structural/{label}"), None, label, None, None, placement,
            _topology(f, axis_context, "Edge", f.createIfcEdge(vertices[a], vertices[b])),
            kind, f.createIfcDirection(tuple(map(float, refs[k]))))
        for end, node in (("a", a), ("b", b)):
            f.createIfcRelConnectsStructuralMember(
                w.guid(f"structural/{label}/{end}"), None, None, None, member, connections[node],
                None, None, None, None)
        members.append(member)
    group = f.createIfcStructuralLoadGroup(
        w.guid("structural/loads"), None, "design loads",
        "the structural check's factored loads (self weight, area and point loads)", None,
        "LOAD_GROUP", "NOTDEFINED", "NOTDEFINED", None, None)
    loads = np.asarray(check.loads, dtype=np.float64) * 1e-3          # N -> kN
    actions = []
    for i in np.flatnonzero(np.abs(loads).max(axis=1) > 0).tolist():
        label = fab.nodes.labels[i]
        force = f.createIfcStructuralLoadSingleForce(f"load {label}", *map(float, loads[i]),
                                                     None, None, None)
        action = f.createIfcStructuralPointAction(
            w.guid(f"structural/load/{label}"), None, f"load {label}", None, None, placement,
            _topology(f, axis_context, "Vertex", vertices[i]), force, "GLOBAL_COORDS", None)
        f.createIfcRelConnectsStructuralActivity(w.guid(f"structural/load/{label}/rel"), None,
                                                 None, None, connections[i], action)
        actions.append(action)
    model = f.createIfcStructuralAnalysisModel(
        w.guid("structural/model"), None, f"{w.name} structural check", None, None,
        "LOADING_3D", None, [group], None, placement)
    f.createIfcRelAssignsToGroup(w.guid("structural/model/members"), None, None, None,
                                 members + connections, None, model)
    if actions:
        f.createIfcRelAssignsToGroup(w.guid("structural/loads/actions"), None, None, None,
                                     actions, None, group)
    return model


def _topology(f, context, kind, item):
    return f.createIfcProductDefinitionShape(None, None, [
        f.createIfcTopologyRepresentation(context, "Reference", kind, [item])])
