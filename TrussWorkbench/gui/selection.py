"""What the Truss_* commands accept from the selection.

Each ``*_inputs`` function takes the list of (object, subelement names) and returns the
command's inputs, or None when the selection does not fit (the command is then greyed out).
"""

import FreeCADGui

TRUSS_KINDS = ("Boundary", "Patch", "CurveNetwork", "FormFinding", "Remesh", "Economy", "Truss",
               "StructuralCheck")
SURFACE_KINDS = ("FormFinding", "Remesh")


def selected():
    """The current selection as a list of (object, tuple of subelement names)."""
    return [(item.Object, tuple(item.SubElementNames))
            for item in FreeCADGui.Selection.getSelectionEx()]


def kind(obj):
    """The Truss object type ("Boundary", ..., "Truss") or None for other objects.

    The proxies' ``Type`` is "Truss" + kind ("TrussBoundary", ..., "TrussTruss").
    """
    proxy_type = getattr(getattr(obj, "Proxy", None), "Type", None)
    if not isinstance(proxy_type, str) or not proxy_type.startswith("Truss"):
        return None
    name = proxy_type[len("Truss"):]
    return name if name in TRUSS_KINDS else None


def ref(obj):
    """The console expression of a document object."""
    return f"FreeCAD.ActiveDocument.getObject({obj.Name!r})"


def single_of_kind(selection, *kinds):
    objects = [obj for obj, _ in selection]
    if len(objects) == 1 and kind(objects[0]) in kinds:
        return objects[0]
    return None


def _count(obj, element):
    """How many Edge/Face elements the object's shape has (IsActive runs on every GUI refresh:
    countElement avoids building a Python object per element)."""
    shape = getattr(obj, "Shape", None)
    try:
        return 0 if shape is None or shape.isNull() else int(shape.countElement(element))
    except Exception:
        return 0


def _has_edges(obj):
    return _count(obj, "Edge") > 0


def _has_faces(obj):
    return _count(obj, "Face") > 0


def _is_mesh(obj):
    return obj.isDerivedFrom("Mesh::Feature")


def boundary_inputs(selection):
    """Sketches, Draft wires, Part objects with edges, or picked edges of them."""
    if not selection:
        return None
    items = []
    for obj, subs in selection:
        if kind(obj) is not None or not _has_edges(obj):
            return None
        edges = tuple(sub for sub in subs if sub.startswith("Edge"))
        if subs and len(edges) != len(subs):
            return None
        items.append((obj, edges))
    return items


def patch_of(network):
    """The Patch a CurveNetwork was built on (its link property)."""
    target = getattr(network, "Patch", None)
    return target if target is not None and kind(target) == "Patch" else None


def form_finding_inputs(selection):
    """A CurveNetwork (its patch from its link), a Patch and a CurveNetwork, or a Patch alone
    (the plain mean curvature flow, no redistribution)."""
    objects = [obj for obj, _ in selection]
    kinds = [kind(obj) for obj in objects]
    if kinds == ["Patch"]:
        return (objects[0], None)
    if kinds == ["CurveNetwork"]:
        patch = patch_of(objects[0])
        return (patch, objects[0]) if patch is not None else None
    if sorted(kinds) == ["CurveNetwork", "Patch"]:
        patch = objects[kinds.index("Patch")]
        return (patch, objects[kinds.index("CurveNetwork")])
    return None


def remesh_source(selection):
    """A Part face object, a mesh, or a form-finding result to remesh statically."""
    objects = [obj for obj, _ in selection]
    if len(objects) != 1:
        return None
    obj = objects[0]
    if kind(obj) in SURFACE_KINDS or (kind(obj) is None and (_is_mesh(obj) or _has_faces(obj))):
        return obj
    return None


def surface_of(selection):
    """A FormFinding or Remesh result (or an Economy on one) to build a truss on."""
    return single_of_kind(selection, *SURFACE_KINDS, "Economy")
