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
import traceback
from dataclasses import dataclass
from typing import TYPE_CHECKING


import FreeCAD

from ..core.errors import SolveCancelled, TrussError, one_line
from ..core.flow_inputs import INPUTS as FLOW_INPUTS, REDISTRIBUTION_INPUTS
from . import outcome, upstream
from .restored import check_restored
from .upstream import UpstreamFailed, root_failure

if TYPE_CHECKING:        # names for the annotations only
    from collections.abc import Iterable, Sequence

    import FreeCAD as App

RESULTS = "Results"

# Called with every restored object.  The GUI adds its hook when it starts (InitGui.py:
# gui.view_providers.install_restore_hook), so that a document saved without the GUI gets its
# view providers when opened in it; the App side never imports the GUI.
RESTORED_HOOKS = []

# The core names spec keys in its messages; an object's Status names its properties instead
# (the [flow] and [redistribution] keys' from their rows).
SPEC_KEYS_AS_PROPERTIES = tuple(
    (f"redistribution.{inp.key}", inp.prop) for inp in REDISTRIBUTION_INPUTS) + (
    ("redistribution.families", "Families"),
) + tuple((f"flow.{inp.key}", inp.prop) for inp in FLOW_INPUTS) + (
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
        check_restored(obj, [prop for prop in self.properties() if prop.group == RESULTS])
        upstream.install()
        for hook in RESTORED_HOOKS:       # the GUI's, when it is up (issue 24, point 1)
            hook(obj)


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
    restore, so a value typed in afterwards is not clamped by FreeCAD).  A property of a
    core.inputs row (the proxy's INPUTS) is left to its row's check (objects.inputs.read_object),
    whose message is the spec key's with the property's name."""
    rows = {name for inp in getattr(getattr(obj, "Proxy", None), "INPUTS", ())
            for name in inp.props}
    for prop in props:
        if prop.type.endswith("Constraint") and prop.name in obj.PropertiesList \
                and prop.name not in rows:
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
