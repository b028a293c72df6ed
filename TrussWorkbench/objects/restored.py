"""Restored results checked: what a damaged or hand-edited file can leave cut short, zeroed
or inconsistent (FreeCAD reads a VectorList cut short as zero vectors, without a word) is found
when the document opens (``check_restored``, called by BaseProxy.onDocumentRestored), thrown
away, and the object marked to be recomputed.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

import numpy as np

import FreeCAD

if TYPE_CHECKING:        # names for the annotations only
    from collections.abc import Sequence

    import FreeCAD as App

DAMAGED_PREFIX = "Damaged in the file: "
FINGERPRINT = re.compile(r"[0-9a-f]{64}")
# Result lists that run in parallel, one entry per family, phase, member, group or side.
PARALLEL_RESULTS = (
    ("FamilyNames", "FamilyMembers", "FamilyMin", "FamilyMax", "FamilyMean", "FamilyMaxRelDev"),
    ("PhaseNames", "PhaseSteps", "PhaseSeconds", "PhaseConverged"),    # PhaseVertices: 1
    ("AxialForces", "Utilisations"),
    ("GroupLengths", "GroupCounts"),
    ("SideNames", "SideFormula", "SideIndex", "SideReversed", "SideLoop"),
)
# A stored number and the result list it sums up: (list, number, the number from the list).
# A float list cut short in the file reads back with zeros at its end: caught when the
# largest (or the count over 1) was in the lost part.
SUMMARIES = (
    ("AxialForces", "MaxAxialForce", lambda values: float(np.abs(values).max())),
    ("Utilisations", "MaxUtilisation", lambda values: float(values.max())),
    ("Utilisations", "MembersOver1", lambda values: int(np.count_nonzero(values > 1.0))),
    ("FamilyMin", "LengthsMin", lambda values: float(values.min())),
    ("FamilyMax", "LengthsMax", lambda values: float(values.max())),
    ("GroupLengths", "GroupCount", len),
)
_FLOAT_RESULTS = ("App::PropertyFloat", "App::PropertyLength", "App::PropertyArea",
                  "App::PropertyFloatList", "App::PropertyVectorList")


def check_restored(obj: App.DocumentObject, results: Sequence[object]) -> str:
    """Check the results a restored object keeps, which a damaged or hand-edited file can
    leave cut short, zeroed or inconsistent (FreeCAD reads a VectorList cut short as zero
    vectors, without a word).  When they are not whole: the broken results are emptied (so
    that no object reads them: an Economy on them says its input has no result yet), the
    InputHash is cleared (no stored result is taken for up to date), Status says what was
    damaged in one line, and the object is marked touched, so that the next recompute solves
    it again and its dependents after it.

    Returns:
        what was damaged, or "" when the results are whole.
    """
    problem, broken = restored_damage(obj, results)
    if not problem:
        return ""
    for name in broken:
        if name == "Mesh":
            import Mesh    # only here: base is imported by objects without meshes too
            empty = Mesh.Mesh()
            empty.Placement = obj.Placement       # assigning a mesh sets the Placement
            obj.Mesh = empty
        else:
            setattr(obj, name, [])
    if "InputHash" in obj.PropertiesList:
        obj.InputHash = ""
    obj.Status = f"{DAMAGED_PREFIX}{problem}; marked to be recomputed"
    FreeCAD.Console.PrintWarning(f"{obj.Label}: {obj.Status}\n")
    obj.touch()
    # FreeCAD 0.20 clears every touched mark once the document is restored: touch it again
    _touch_later.setdefault(obj.Document.Name, set()).add(obj.Name)
    if _touch_later_observer["installed"] is None:
        _touch_later_observer["installed"] = _TouchAfterRestore()
        FreeCAD.addDocumentObserver(_touch_later_observer["installed"])
    return problem


_touch_later: dict[str, set[str]] = {}      # document name -> damaged objects to touch
_touch_later_observer: dict[str, object] = {"installed": None}


class _TouchAfterRestore:
    """Touches the objects ``check_restored`` found damaged once their document is restored:
    FreeCAD activates a document it opened (slotActivateDocument, 0.20 to 1.1), and at the
    latest before its next recompute."""

    def slotActivateDocument(self, doc):
        self.touch(doc)

    def slotBeforeRecomputeDocument(self, doc):
        self.touch(doc)

    @staticmethod
    def touch(doc):
        try:
            if getattr(doc, "Restoring", False) or doc.Name not in _touch_later:
                return
            for name in _touch_later.pop(doc.Name):
                obj = doc.getObject(name)
                if obj is not None:
                    obj.touch()
        except (ReferenceError, RuntimeError):      # a document closed meanwhile
            pass


def restored_damage(obj: App.DocumentObject, results: Sequence[object]
                    ) -> tuple[str, list[str]]:
    """(what is damaged, the result properties to empty) of a restored object; ("", []) when
    its results are whole.  Checked: the InputHash is a fingerprint; Vertices (FormFinding,
    Remesh, Economy) has one finite node per point of the Mesh, at those points, no two
    alike, and the Mesh's faces index its points; parallel result lists (PARALLEL_RESULTS)
    are as long as each other and as the members, groups or sides they describe; every float
    result is finite."""
    names = set(obj.PropertiesList)
    if "InputHash" in names and obj.InputHash and not FINGERPRINT.fullmatch(obj.InputHash):
        return "InputHash is not a fingerprint", []
    if "Vertices" in names and "Mesh" in names:
        problem, broken = _vertex_damage(obj)
        if problem:
            return problem, broken
    for group in PARALLEL_RESULTS:
        present = [name for name in group if name in names]
        lengths = [len(getattr(obj, name)) for name in present]
        if len(set(lengths)) > 1:
            counts = ", ".join(f"{name} {n}" for name, n in zip(present, lengths))
            return f"the result lists differ in length ({counts})", present
    for check in (_count_damage, _summary_damage):
        problem, broken = check(obj, names)
        if problem:
            return problem, broken
    for prop in results:                   # the Prop rows of the object's Results group
        if prop.type not in _FLOAT_RESULTS or prop.name not in names:
            continue
        value = getattr(obj, prop.name)
        value = getattr(value, "Value", value)
        if prop.type == "App::PropertyVectorList":
            value = [c for v in value for c in (v.x, v.y, v.z)]
        if not np.all(np.isfinite(np.asarray(value, dtype=np.float64))):
            listed = prop.type.endswith("List")
            return f"{prop.name} is not finite", [prop.name] if listed else []
    return "", []


def _vertex_damage(obj):
    """Vertices against the Mesh they were stored with (its float32 points in document
    coordinates: the object's Placement applied)."""
    V = np.array([(v.x, v.y, v.z) for v in obj.Vertices], dtype=np.float64).reshape(-1, 3)
    points, faces = obj.Mesh.Topology
    P = np.array([(p.x, p.y, p.z) for p in points], dtype=np.float64).reshape(-1, 3)
    F = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(V) == 0:
        if len(P) and obj.InputHash:
            return f"Vertices is empty, the mesh has {len(P)} points", []
        return "", []
    if len(P) != len(V):
        return f"Vertices holds {len(V)} nodes, the mesh {len(P)} points", ["Vertices"]
    if not np.isfinite(V).all():
        bad = int(np.flatnonzero(~np.isfinite(V).all(axis=1))[0])
        return f"node N{bad:04d} of Vertices is not finite", ["Vertices"]
    if not np.isfinite(P).all() or (len(F) and (F.min() < 0 or F.max() >= len(P))):
        return "the mesh has points that are not finite or faces beyond its points", \
            ["Vertices", "Mesh"]
    order = np.lexsort(V.T[::-1])
    same = np.flatnonzero((V[order][1:] == V[order][:-1]).all(axis=1))
    if len(same):
        a, b = sorted((int(order[same[0]]), int(order[same[0] + 1])))
        where = ", ".join(f"{c:.6g}" for c in V[a])
        return (f"{len(same) + 1} nodes of Vertices coincide (N{a:04d} and N{b:04d} at "
                f"({where}))"), ["Vertices"]
    matrix = obj.Placement.toMatrix()
    A = np.array(matrix.A, dtype=np.float64).reshape(4, 4)
    placed = V @ A[:3, :3].T + A[:3, 3]
    distance = np.linalg.norm(placed - P, axis=1)
    # the mesh keeps float32 points: 6e-8 relative, far below this
    tolerance = 1e-6 * (1.0 + float(np.abs(placed).max()))
    if distance.max() > tolerance:
        worst = int(distance.argmax())
        return (f"{int((distance > tolerance).sum())} nodes of Vertices are off the mesh "
                f"(N{worst:04d} by {distance[worst]:.6g} mm)"), ["Vertices"]
    return "", []


def _summary_damage(obj, names):
    """A result list against the number stored with it (SUMMARIES), lengths positive, and each
    family's shortest member no longer than its mean and longest, the members' shortest and
    longest around them."""
    for values_name, number_name, summary in SUMMARIES:
        if values_name not in names or number_name not in names:
            continue
        values = np.asarray(getattr(obj, values_name), dtype=np.float64)
        if not len(values):
            continue
        stored = getattr(obj, number_name)
        stored = float(getattr(stored, "Value", stored))
        found = summary(values)
        if values_name.startswith("Family"):      # the families' members are some of all
            holds = found >= stored * (1 - 1e-9) if number_name == "LengthsMin" else \
                found <= stored * (1 + 1e-9)
        else:
            holds = abs(found - stored) <= 1e-9 * max(abs(stored), abs(found), 1e-300)
        if not holds:
            return f"{values_name} does not match {number_name} ({found:.6g} against " \
                   f"{stored:.6g})", [values_name]
    for name in ("GroupLengths", "FamilyMin"):
        if name in names and len(getattr(obj, name)) and min(getattr(obj, name)) <= 0:
            return f"{name} holds lengths of zero", [name]
    if {"FamilyMin", "FamilyMean", "FamilyMax"} <= names and len(obj.FamilyMean):
        low, mean, high = (np.asarray(getattr(obj, n)) for n in ("FamilyMin", "FamilyMean",
                                                                  "FamilyMax"))
        slack = 1e-9 * np.abs(high)
        if len(low) == len(mean) == len(high) and \
                not ((low <= mean + slack) & (mean <= high + slack)).all():
            return "FamilyMin, FamilyMean and FamilyMax are out of order", \
                ["FamilyMin", "FamilyMean", "FamilyMax"]
    return "", []


def _count_damage(obj, names):
    """Counts stored beside the results: members, groups, sides, mesh points and faces."""
    if "AxialForces" in names and "Shape" in names and len(obj.AxialForces):
        members = 0 if obj.Shape.isNull() else len(obj.Shape.Edges)
        if members != len(obj.AxialForces):
            return (f"AxialForces holds {len(obj.AxialForces)} members, the shape "
                    f"{members}"), ["AxialForces", "Utilisations"]
    if {"GroupCounts", "GroupCount", "MemberCount"} <= names and len(obj.GroupCounts):
        counts = list(obj.GroupCounts)
        if len(counts) != obj.GroupCount or sum(counts) != obj.MemberCount or min(counts) < 1:
            return (f"GroupCounts ({len(counts)} groups of {sum(counts)} members) does not "
                    f"match GroupCount {obj.GroupCount} and MemberCount {obj.MemberCount}"), \
                ["GroupLengths", "GroupCounts"]
    if {"SideOffsets", "SidePoints"} <= names and len(obj.SideOffsets):
        offsets = list(obj.SideOffsets)
        if offsets[0] != 0 or offsets != sorted(offsets) or offsets[-1] != len(obj.SidePoints):
            return (f"SideOffsets ends at {offsets[-1]}, SidePoints holds "
                    f"{len(obj.SidePoints)} points"), ["SidePoints", "SideOffsets"]
    if {"VertexCount", "FaceCount", "Mesh"} <= names and "Vertices" not in names and \
            obj.VertexCount:
        mesh = obj.Mesh
        if (mesh.CountPoints, mesh.CountFacets) != (obj.VertexCount, obj.FaceCount):
            return (f"the mesh has {mesh.CountPoints} points and {mesh.CountFacets} faces, "
                    f"VertexCount {obj.VertexCount} and FaceCount {obj.FaceCount}"), []
    return "", []
