"""A table of core.inputs rows as a document object's properties: the Prop rows, the checked
values an object's properties give, and make_*'s assignment of keyword values.

The same core.inputs.check_value checks a spec and a document, so a value ``solve`` refuses is
refused by the object too, and the message names the property instead of the spec key.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import FreeCAD

from ..core.errors import TrussError
from ..core.inputs import Input, check_value
from .base import Prop

if TYPE_CHECKING:
    import FreeCAD as App

# how a kind is stored when neither bound is open (a spin box with its range)
PROPERTY_TYPES = {"length": "App::PropertyLength", "integer": "App::PropertyIntegerConstraint",
                  "groups": "App::PropertyIntegerConstraint", "flag": "App::PropertyBool",
                  "choice": "App::PropertyEnumeration", "nodes": "App::PropertyIntegerList"}


def property_type(inp: Input) -> str:
    """FreeCAD's type of ``inp``'s property: a bounded number without a "not given" value is a
    FloatConstraint (the editor's spin box keeps the range), any other number a Float (0: not
    given, or a range too wide for a spin box)."""
    if "property_type" in inp.extra:           # a saved document's type, kept
        return inp.extra["property_type"]
    if inp.kind == "loads":
        return "App::PropertyIntegerList"      # and a VectorList (props)
    if inp.kind == "number":
        bounded = inp.low is not None and inp.high is not None and inp.unset is None
        return "App::PropertyFloatConstraint" if bounded and inp.high <= 1e3 else \
            "App::PropertyFloat"
    return PROPERTY_TYPES[inp.kind]


def props(table: tuple[Input, ...]) -> list[Prop]:
    """The Prop rows of ``table`` (objects.base.add_properties adds them)."""
    rows = []
    for inp in table:
        kind, doc = property_type(inp), inp.doc
        if inp.kind == "loads":
            nodes, forces = inp.props
            rows += [Prop("App::PropertyIntegerList", nodes, inp.group, f"{doc}: the nodes"),
                     Prop("App::PropertyVectorList", forces, inp.group,
                          f"{doc}: the forces ({inp.unit}), one per node of {nodes}")]
        elif kind.endswith("Constraint"):
            default = 0 if inp.default == "auto" else inp.default
            # "property_high": a wider editor range, so that a typo meets the input's own
            # message (the time step's) rather than FreeCAD's clamping
            high = inp.extra.get("property_high", inp.high)
            low = 0 if inp.kind == "groups" else inp.low
            if inp.unset is not None:            # a document's Steps = 0: the start as it is
                low = min(low, inp.unset)
            bounds = (default, low, high, inp.step)
            whole = kind == "App::PropertyIntegerConstraint"     # FreeCAD wants ints there
            rows.append(Prop(kind, inp.prop, inp.group, doc,
                             tuple(int(v) if whole else float(v) for v in bounds)))
        elif kind == "App::PropertyEnumeration":
            rows.append(Prop(kind, inp.prop, inp.group, doc, list(inp.choices),
                             initial=inp.default))
        elif kind == "App::PropertyIntegerList":
            rows.append(Prop(kind, inp.prop, inp.group, doc))
        else:
            default = inp.unset if inp.default is None else inp.default
            rows.append(Prop(kind, inp.prop, inp.group, doc, default))
    return rows


def read_object(obj: App.DocumentObject, table: tuple[Input, ...], skip: tuple = ()) -> dict:
    """{key: value} of ``obj``'s properties, each checked like the spec's key (lengths in mm);
    the keys in ``skip`` are neither read nor checked (a rod's wall: the spec has none).

    Raises:
        TrussError: "<Label>: <Property> = <value> must be ...".
    """
    values = {}
    for inp in table:
        if inp.key in skip:
            continue
        name = f"{obj.Label}: {inp.prop}"
        if inp.kind == "loads":
            nodes_name, forces_name = inp.props
            nodes, forces = list(getattr(obj, nodes_name)), list(getattr(obj, forces_name))
            if len(nodes) != len(forces):
                raise TrussError(f"{obj.Label}: {len(nodes)} {nodes_name} but {len(forces)} "
                                 f"{forces_name}; give one force per node")
            raw = [[n, f.x, f.y, f.z] for n, f in zip(nodes, forces)]
            values[inp.key] = check_value(inp, raw, f"{obj.Label}: {inp.prop}")
            continue
        raw = getattr(obj, inp.prop)
        raw = getattr(raw, "Value", raw)                 # a Length's mm
        if inp.kind == "groups" and raw == 0:
            raw = "auto"
        if inp.kind == "nodes":
            raw = list(raw)
        values[inp.key] = check_value(inp, raw, name)
    return values


def write_object(obj: App.DocumentObject, table: tuple[Input, ...], values: dict,
                 caller: str) -> None:
    """Check ``values`` {key: value} (make_*'s keywords, lengths in mm; a FreeCAD Quantity
    counts by its mm) like the spec's keys, then assign them; a bad one removes the new object
    from its document (no half-made object is left) and raises "<caller>: <key> = ...".

    Raises:
        TrussError: an unknown keyword, or a value out of range.
    """
    known = {inp.key: inp for inp in table}
    try:
        unknown = sorted(set(values) - set(known))
        if unknown:
            raise TrussError(f"{caller}: unknown keyword {unknown[0]!r}; allowed: "
                             f"{', '.join(known)}")
        checked = {key: check_value(known[key], getattr(value, "Value", value),
                                    f"{caller}: {key}") for key, value in values.items()}
    except TrussError:
        obj.Document.removeObject(obj.Name)
        raise
    for key, value in checked.items():
        _assign(obj, known[key], value)


def _assign(obj, inp, value):
    if inp.kind == "loads":
        nodes_name, forces_name = inp.props
        setattr(obj, nodes_name, [row[0] for row in value])
        setattr(obj, forces_name, [FreeCAD.Vector(*row[1:]) for row in value])
    elif inp.kind == "nodes":
        setattr(obj, inp.prop, list(value))
    elif inp.kind == "groups":
        setattr(obj, inp.prop, 0 if value == "auto" else int(value))
    elif inp.kind == "number" and value is None:
        setattr(obj, inp.prop, inp.unset)
    else:
        setattr(obj, inp.prop, value)
