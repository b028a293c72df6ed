"""What every TrussWorkbench document object shares: a declarative property table, stateless
proxies, the Status contract and migrations on restore.

A proxy keeps no state (``dumps`` returns None): everything lives in typed properties, because
FreeCAD 0.20 saves an ``App::PropertyPythonObject`` holding a dict or list as ``null``.  The
proxies' module paths are saved in .FCStd files: never rename a module or class without leaving
an alias behind.
"""

from __future__ import annotations

import math
import numbers
import re
import traceback
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

import FreeCAD

from ..core.errors import SolveCancelled, TrussError, one_line
from . import outcome, upstream
from .upstream import UpstreamFailed, root_failure

if TYPE_CHECKING:        # names for the annotations only
    from collections.abc import Iterable, Sequence

    import FreeCAD as App

RESULTS = "Results"

# The core names spec keys in its messages; an object's Status names its properties instead.
SPEC_KEYS_AS_PROPERTIES = (
    ("redistribution.length", "Length"), ("redistribution.omega", "Omega"),
    ("redistribution.mode", "Mode"), ("redistribution.families", "Families"),
    ("flow.time_step", "TimeStep"), ("flow.steps", "Steps"), ("flow.tolerance", "Tolerance"),
    ("flow.model", "Model"), ("flow.method", "Method"), ("flow.refine", "Refine"),
    ("mesh.divisions", "DivisionsU/DivisionsV"), ("mesh.pattern", "Pattern"),
    ("mesh.initial", "Initial"), ("mesh.spacing", "Spacing"),
    ("boundary.tolerance", "Tolerance"),
)


@dataclass(frozen=True)
class Prop:
    """One row of a property table.

    ``default``: the initial value; for ``App::PropertyEnumeration`` the list of choices (the
    first is selected); for a ``...Constraint`` type the tuple (value, min, max, step).
    Properties of the "Results" group are read-only in the property editor.
    """

    type: str
    name: str
    group: str
    doc: str
    default: object = None
    hidden: bool = False
    initial: object = None     # an enumeration's selected choice when not the first


def add_properties(obj: App.DocumentObject, table: Iterable[Prop]) -> list[str]:
    """Add the missing properties of ``table`` to ``obj`` (new objects and old files alike).

    Returns:
        the names that were added.
    """
    added = []
    for prop in table:
        if prop.name in obj.PropertiesList:
            continue
        obj.addProperty(prop.type, prop.name, prop.group, prop.doc)
        if prop.default is not None:
            setattr(obj, prop.name, prop.default)
        if prop.initial is not None:
            setattr(obj, prop.name, prop.initial)
        added.append(prop.name)
        if prop.hidden:
            obj.setEditorMode(prop.name, 2)
        elif prop.group == RESULTS:
            obj.setEditorMode(prop.name, 1)
    return added


def check_input(prop: Prop, value: object, where: str) -> None:
    """Refuse a value that FreeCAD would clamp or round without a word (a constraint's range,
    a whole number, a length below zero, a choice not offered).  `where` names the argument
    in the message ("make_patch: divisions[0]").

    Raises:
        TrussError: the value, what it must be, and where it came from.
    """
    kind = prop.type
    real = isinstance(value, numbers.Real) and not isinstance(value, bool)
    if kind == "App::PropertyEnumeration":
        if value not in prop.default:
            raise TrussError(f"{where} = {value!r} must be one of {', '.join(prop.default)}")
        return
    if not kind.endswith(("Constraint", "PropertyLength", "PropertyInteger", "PropertyFloat")):
        return
    integer = "Integer" in kind
    if not real or not math.isfinite(value) or (integer and value != int(value)):
        what = "a whole number" if integer else "a finite number"
        raise TrussError(f"{where} = {value!r} must be {what}")
    if kind.endswith("Constraint"):
        low, high = prop.default[1], prop.default[2]
        if not low <= value <= high:
            raise TrussError(f"{where} = {value!r} must be from {low:g} to {high:g}")
    elif kind.endswith("PropertyLength") and value < 0:
        raise TrussError(f"{where} = {value!r} must be a length of zero or more (mm)")


def set_inputs(obj: App.DocumentObject, caller: str,
               values: Iterable[tuple[str, str, object]]) -> None:
    """Check every (property, argument, value) of ``values`` against the object's property
    table, then assign them all; a bad one removes the new object from its document (no
    half-made object is left behind) and raises the TrussError of ``check_input``."""
    table = {prop.name: prop for prop in obj.Proxy.properties()}
    # a FreeCAD Quantity ("20 mm") counts by its value in mm, as the property would take it
    values = [(name, argument, getattr(value, "Value", value)) for name, argument, value in values]
    try:
        for name, argument, value in values:
            check_input(table[name], value, f"{caller}: {argument}")
    except TrussError:
        obj.Document.removeObject(obj.Name)
        raise
    for name, _, value in values:
        setattr(obj, name, int(value) if "Integer" in table[name].type else value)


class Stateless:
    """Saves nothing: every proxy (App and view) keeps its state in properties."""

    def dumps(self) -> None:
        return None

    def loads(self, state: object) -> None:
        return None

    # FreeCAD 0.20 calls __getstate__/__setstate__, 0.21.2 and later dumps/loads.
    __getstate__ = dumps
    __setstate__ = loads


class BaseProxy(Stateless):
    """A stateless FeaturePython proxy: subclasses give ``Type``, ``properties()`` and
    ``compute(obj) -> status``; ``execute`` turns any error into Status plus an exception (an
    exception is what marks the object invalid: printing an error would leave it looking
    valid)."""

    Type = "TrussBase"
    is_truss_proxy = True      # what upstream.py recognises our objects by

    def __init__(self, obj: App.DocumentObject) -> None:
        obj.Proxy = self
        add_properties(obj, self.properties())
        obj.Status = "Not computed yet: recompute the document"
        upstream.install()

    def properties(self) -> list[Prop]:
        return [Prop("App::PropertyString", "Status", RESULTS,
                     "The last recompute's outcome: OK with a summary, or the reason it failed"),
                Prop("App::PropertyString", "ErrorKind", RESULTS,
                     "What the last failure was, as data (objects.outcome.KINDS): '' (none), "
                     "input, upstream, cancelled or internal (a bug)", hidden=True)]

    def execute(self, obj: App.DocumentObject) -> None:
        upstream.errors_back()          # an earlier object's input error is over
        try:
            check_ranges(obj, self.properties())
            status = self.compute(obj)
        except SolveCancelled as cancelled:
            obj.Status = (f"{outcome.CANCELLED_PREFIX}{cancelled or 'by the user'}; "
                          "the previous result is kept")
            _set_kind(obj, outcome.CANCELLED)
            raise
        except TrussError as error:
            if isinstance(error, UpstreamFailed):
                # the input that failed has printed its error: say nothing more here
                obj.Status = one_line(error)
                _set_kind(obj, outcome.UPSTREAM)
                upstream.quiet_until_recomputed()
                raise
            _set_kind(obj, outcome.INPUT)
            previous = obj.Status
            message = one_line(error)
            for key, name in SPEC_KEYS_AS_PROPERTIES:
                message = message.replace(key, name)
            # the core names its layer ("boundary: ..."); the label says it better
            kind = type(self).__name__.lower()
            if message.lower().startswith(kind + ": "):
                message = message[len(kind) + 2:]
            if not message.startswith(obj.Label):
                message = f"{obj.Label}: {message}"
            obj.Status = outcome.ERROR_PREFIX + message
            if obj.Status != previous:       # the same error again: printed once already
                FreeCAD.Console.PrintError(message + "\n")
            upstream.quiet_until_recomputed()   # the line says it all: no traceback
            raise
        except Exception as error:  # a bug, not bad input: keep the traceback in the report
            _set_kind(obj, outcome.INTERNAL)
            previous = obj.Status
            obj.Status = f"{outcome.ERROR_PREFIX}{type(error).__name__}: {one_line(error)}"
            if obj.Status != previous:
                FreeCAD.Console.PrintError(f"{obj.Label}: {traceback.format_exc()}\n")
            raise
        obj.Status = status or "OK"
        _set_kind(obj, outcome.NONE)

    def compute(self, obj: App.DocumentObject) -> str | None:
        raise NotImplementedError

    def onDocumentRestored(self, obj: App.DocumentObject) -> None:
        """Migrations: properties added in later versions appear with their defaults (ErrorKind
        read once from the saved Status); ranges of constrained properties are set again.
        Then the restored results are checked (``check_restored``): a damaged file's result is
        thrown away and the object marked for recompute."""
        had_kind = "ErrorKind" in obj.PropertiesList
        add_properties(obj, self.properties())
        if not had_kind:
            _set_kind(obj, outcome.legacy_kind(str(obj.Status)))
        reapply_constraints(obj, self.properties())
        reapply_choices(obj, self.properties())
        check_restored(obj, self.properties())
        upstream.install()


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


def check_restored(obj: App.DocumentObject, props: Sequence[Prop]) -> str:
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
    problem, broken = restored_damage(obj, props)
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


def restored_damage(obj: App.DocumentObject, props: Sequence[Prop]) -> tuple[str, list[str]]:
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
    for prop in props:
        if prop.group != RESULTS or prop.type not in _FLOAT_RESULTS or prop.name not in names:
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


def reapply_constraints(obj: App.DocumentObject, props: Iterable[Prop]) -> None:
    """A restored constrained property has lost its range (FreeCAD saves only the value): a
    value beyond the range (a file saying Steps = 999999999) is clamped and the range set again.
    (An in-range value is left alone: setting it would mark the object touched.)"""
    for prop in props:
        if prop.type.endswith("Constraint") and prop.name in obj.PropertiesList:
            value, low, high, step = prop.default
            current = getattr(obj, prop.name)
            if not low <= current <= high:
                setattr(obj, prop.name, (min(max(current, low), high), low, high, step))


def reapply_choices(obj: App.DocumentObject, props: Iterable[Prop]) -> None:
    """A restored enumeration has the list of choices saved with the file, so a file older
    than a catalog choice would never offer it: give it the catalog's list again, keeping
    the selected choice and the touched state.  A saved choice the catalog does not know
    (a newer file) is left for the recompute to refuse."""
    for prop in props:
        if prop.type != "App::PropertyEnumeration" or prop.name not in obj.PropertiesList:
            continue
        choices, current = list(prop.default), getattr(obj, prop.name)
        if obj.getEnumerationsOfProperty(prop.name) == choices or current not in choices:
            continue
        touched = "Touched" in obj.State
        setattr(obj, prop.name, choices)
        setattr(obj, prop.name, current)
        if not touched:
            obj.purgeTouched()


def check_ranges(obj: App.DocumentObject, props: Iterable[Prop]) -> None:
    """Refuse a constrained property beyond its range before any work (ranges are lost on
    restore, so a value typed in afterwards is not clamped by FreeCAD)."""
    for prop in props:
        if prop.type.endswith("Constraint") and prop.name in obj.PropertiesList:
            low, high = prop.default[1], prop.default[2]
            current = getattr(obj, prop.name)
            if not low <= current <= high:
                raise TrussError(f"{obj.Label}: {prop.name} = {current:g} must be from {low:g} "
                                 f"to {high:g}")


def _set_kind(obj, kind):
    """ErrorKind (a file saved before it existed gets it on restore: onDocumentRestored)."""
    if "ErrorKind" in obj.PropertiesList and obj.ErrorKind != kind:
        obj.ErrorKind = kind


def require_link(obj: App.DocumentObject, name: str, what: str) -> App.DocumentObject:
    """The object linked in property ``name``, or a TrussError saying what to link."""
    target = getattr(obj, name, None)
    if target is None:
        raise TrussError(f"{obj.Label}: no {what} linked; set the {name} property")
    if hasattr(target, "isValid") and not target.isValid():
        raise UpstreamFailed(root_failure(target))
    return target


def check_type(obj: App.DocumentObject, target: App.DocumentObject, proxy_types: Sequence[str],
               what: str) -> App.DocumentObject:
    """Raise when ``target`` is not one of our objects of the given proxy Types."""
    proxy = getattr(target, "Proxy", None)
    if getattr(proxy, "Type", None) not in proxy_types:
        raise TrussError(f"{obj.Label}: {target.Label} is not a {what}; link a "
                         f"{' or '.join(proxy_types)} object")
    return target
