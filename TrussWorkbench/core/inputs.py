"""Inputs declared once: a row per input carries its spec key, its property, its unit and its
range, and everything else is derived from the table (the spec reader, the object's
properties, ``make_*``'s keywords, the panel's ranges, the run's mapping).

    LOAD_FACTOR = Input("load_factor", "LoadFactor", "number", 1.0, "Every load times this",
                        low=1e-3, high=1e3)
    check_value(LOAD_FACTOR, 2000, "analysis.load_factor")
    # InputError: analysis.load_factor must be from 0.001 to 1000, got 2000

The spec and a document are checked by the same ``check_value``, so ``solve`` and ``run``
accept and refuse the same values; only the name in the message differs (the spec key, or the
object's property).  Lengths are checked in mm and shown in the unit of the caller.

Kinds (``Input.kind``):
    number   a float in [low, high];  ``unset`` (0 in a document, absent in a spec) means "not
             given" and reads as None (E = 0: the material preset's)
    length   a float in mm in [low, high] (a spec gives it in its units)
    integer  a whole number in [low, high]
    groups   "auto" or a whole number in [low, high] (a document stores "auto" as 0)
    flag     true or false
    choice   one of ``choices``
    nodes    a list of node numbers (0, 1, ... below 2^53)
    loads    rows [node, fx, fy, fz] (two properties in a document: nodes and vectors)
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, make_dataclass

import numpy as np

from .errors import TrussError

KINDS = ("number", "length", "integer", "groups", "flag", "choice", "nodes", "loads")
NODE_LIMIT = 2 ** 53      # a node number a float holds exactly (the checks compare in floats)


class InputError(TrussError):
    """A value outside its input's range; the message names the spec key or the property."""


@dataclass(frozen=True)
class Input:
    """One input of a table (the spec's [analysis] or [economy], an object's properties).

    Attributes:
        key: the spec key in its table ("buckling_factor") and make_*'s keyword.
        prop: the property name ("BucklingFactor"); kind "loads": "Nodes/Forces" (two).
        kind: one of KINDS.
        default: the value when not given (lengths in mm); None: not given (``unset``).
        doc: the tooltip and the property's description.
        group: the property group.
        low, high: the range (None: unbounded); ``open_low``: the value must be above low.
        unit: shown after values ("kN/m^2"); kind length: mm, converted for a spec.
        choices: kind choice: the names allowed.
        unset: a document's (and make_*'s) value below the range that means "not given"
            (kind number: 0.0, read as None) or, kind integer, ``unset_label`` (steps 0: the
            start as it is), read as itself; a spec has no such value.
        unset_label: what the unset value means, in messages.
        step: the property editor's and the panel's step.
        extra: for objects/inputs.py: "property_type", a saved document's FreeCAD type kept
            (Omega's FloatConstraint); "property_high", a wider editor range than the check's,
            so that a typo meets the input's own message (the TimeStep's) and is not clamped.
    """
    key: str
    prop: str
    kind: str
    default: object
    doc: str
    group: str = "Inputs"
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    unit: str = ""
    choices: tuple = ()
    unset: float | None = None
    step: float = 1.0
    decimals: int = 3
    extra: dict = field(default_factory=dict, compare=False)
    unset_label: str = "not given"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"Input {self.key}: kind {self.kind!r} is not one of {KINDS}")

    @property
    def props(self) -> tuple[str, ...]:
        """The property names (two for kind loads)."""
        return tuple(self.prop.split("/"))


def _number(value) -> bool:
    """A real number, numpy's too (np.int64 from a script), never a bool."""
    return isinstance(value, numbers.Real) and not _flag(value)


def _flag(value) -> bool:
    return isinstance(value, (bool, np.bool_))          # numpy's bool is no Python bool


def _sequence(value):
    """A list of ``value`` when it is a list, tuple, range or numpy array; else None."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (list, tuple, range)):
        return list(value)
    return None


def _finite(value) -> bool:
    try:
        return _number(value) and math.isfinite(value)
    except OverflowError:          # an integer beyond the float range
        return False


def is_finite(value) -> bool:
    """A finite real number (numpy's too), never a bool nor an integer beyond the floats."""
    return _finite(value)


def _shown(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:12]}...{text[-6:]} ({len(text)} characters)"


def range_text(inp: Input, scale: float = 1.0, unit: str | None = None,
               allow_unset: bool = True) -> str:
    """'from 0.01 to 100', 'above 0 and at most 1000 mm' ... of ``inp`` in the caller's unit
    (a length's range divided by ``scale`` mm per unit; any other kind's as it is)."""
    if inp.kind != "length":
        scale, unit = 1.0, None
    unit = inp.unit if unit is None else unit
    suffix = f" {unit}" if unit else ""
    low = None if inp.low is None else inp.low / scale
    high = None if inp.high is None else inp.high / scale
    if low is not None and high is not None:
        text = (f"above {low:g} and at most {high:g}" if inp.open_low
                else f"from {low:g} to {high:g}")
    elif low is not None:
        text = f"above {low:g}" if inp.open_low else f"at least {low:g}"
    elif high is not None:
        text = f"at most {high:g}"
    else:
        text = "a finite number"
    if inp.unset is not None and allow_unset and not _in_range(inp, inp.unset, False):
        text = f"{inp.unset:g} ({inp.unset_label}) or {text}"
    return text + suffix


def _in_range(inp: Input, value: float, allow_unset: bool = True) -> bool:
    if inp.unset is not None and allow_unset and value == inp.unset:
        return True
    if inp.low is not None and (value <= inp.low if inp.open_low else value < inp.low):
        return False
    return inp.high is None or value <= inp.high


def check_value(inp: Input, value: object, name: str, scale: float = 1.0,
                unit: str | None = None, allow_unset: bool = True) -> object:
    """``value`` checked against ``inp`` and normalised (a float, an int, a tuple of rows).

    Args:
        value: a length in the caller's unit, ``scale`` mm each (a spec: its mm_per_unit).
        name: what the message names: "analysis.buckling_factor", "Check: BucklingFactor".
        unit: the caller's unit of a length ("m"; default mm).
        allow_unset: a number's ``unset`` value means "not given" (a document's property, a
            make_* keyword); False for a spec, which leaves the key out instead (there
            ``density = 0`` is weightless and ``E = 0`` is refused).

    Returns:
        the value in the caller's units (a length as given, its range checked in mm); None
        for a number left ``unset``.

    Raises:
        InputError: one line: the name, the value, what it must be.
    """
    def fail(what):
        raise InputError(f"{name} must be {what}, got {_shown(value)}")
    kind = inp.kind
    if kind == "flag":
        if not _flag(value):
            fail("true or false")
        return bool(value)
    if kind == "choice":
        if value not in inp.choices:
            fail(f"one of {', '.join(inp.choices)}")
        return value
    if kind == "nodes":
        items = _sequence(value)
        if items is None or not all(_node(v) for v in items):
            fail("a list of node numbers (0, 1, ... as N0000, N0001 in the node schedule)")
        return tuple(int(v) for v in items)
    if kind == "loads":
        return _loads(inp, value, fail)
    if kind == "groups" and value == "auto":
        return "auto"
    if kind == "number" and value is None and inp.unset is not None:
        return None                               # not given (the material preset's)
    shown = {"allow_unset": allow_unset}
    whole = kind in ("integer", "groups")
    auto = '"auto" or ' if kind == "groups" else ""
    if whole and (not _finite(value) or value != int(value)):
        fail(f"{auto}a whole number {range_text(inp, **shown)}")
    if not _finite(value):
        fail("a finite number " + range_text(inp, scale, unit, **shown))
    mm = value * scale if kind == "length" else value
    if not _in_range(inp, mm, allow_unset):
        fail(auto + ("a whole number " if whole else "") + range_text(inp, scale, unit, **shown))
    if kind == "number" and allow_unset and inp.unset is not None and value == inp.unset:
        return None                  # a document's 0: the preset's (a custom density: 0)
    return int(value) if whole else float(value)


def _node(value) -> bool:
    return (_number(value) and _finite(value) and value == int(value)
            and 0 <= value < NODE_LIMIT)


def _loads(inp, value, fail):
    """Rows (node, fx, fy, fz) with each force component within [-high, high]."""
    what = ("rows [node, fx, fy, fz] (node numbers 0, 1, ...; forces "
            f"{range_text(inp)})")
    rows_given = _sequence(value)
    if rows_given is None:
        fail(what)
    rows = []
    for row in rows_given:
        row = _sequence(row)
        if row is None or len(row) != 4 or not _node(row[0]) \
                or not all(_finite(v) and _in_range(inp, v) for v in row[1:]):
            fail(what)
        rows.append((int(row[0]),) + tuple(float(v) for v in row[1:]))
    return tuple(rows)


def settings_class(name: str, table: tuple[Input, ...]) -> type:
    """A frozen dataclass with a field per input of ``table`` (its key, its default), the
    settings a core function takes: subclass it to add methods."""
    fields = []
    for inp in table:
        default = inp.default
        if isinstance(default, list):
            default = tuple(default)
        fields.append((inp.key, object, field(default=default)))
    return make_dataclass(name, fields, frozen=True)


def defaults(table: tuple[Input, ...]) -> dict:
    """{key: default} of ``table``."""
    return {inp.key: inp.default for inp in table}


def by_key(table: tuple[Input, ...]) -> dict[str, Input]:
    return {inp.key: inp for inp in table}


def read_table(values: dict, table: tuple[Input, ...], prefix: str, where: str,
               scale: float = 1.0, unit: str | None = None,
               defaults_given: dict | None = None, extra_keys: tuple = ()) -> dict:
    """{key: checked value} of a spec table ``values`` (a parsed TOML table), every key of
    ``table`` present (its default when absent).

    Args:
        prefix: the table's name in messages ("analysis"); where: the spec's name.
        scale, unit: the spec's mm per unit and its unit (lengths).
        defaults_given: defaults that depend on the rest of the spec (in its units).
        extra_keys: keys the caller reads itself (not refused as unknown).

    Raises:
        SpecError: "<where>: <prefix>.<key> = ... must be ..." or an unknown key.
    """
    from .errors import SpecError
    allowed = tuple(inp.key for inp in table) + tuple(extra_keys)
    unknown = sorted(set(values) - set(allowed))
    if unknown:
        raise SpecError(f"{where}: unknown key `{prefix}.{unknown[0]}`; allowed keys in "
                        f"[{prefix}]: {', '.join(allowed)}")
    result = {}
    for inp in table:
        if inp.key not in values:
            given = (defaults_given or {}).get(inp.key, inp.default)
            result[inp.key] = tuple(given) if isinstance(given, list) else given
            continue
        try:
            result[inp.key] = check_value(inp, values[inp.key], f"{prefix}.{inp.key}", scale,
                                          unit, allow_unset=False)
        except InputError as error:
            raise SpecError(f"{where}: {error}") from None
    for key, given in (defaults_given or {}).items():
        if key not in values:        # a default the rest of the spec sets: in range too
            try:
                check_value(by_key(table)[key], given, f"{prefix}.{key} (its default)",
                            scale, unit, allow_unset=False)
            except InputError as error:
                raise SpecError(f"{where}: {error}; give {prefix}.{key}") from None
    return result


def keywords(settings: object, table: tuple[Input, ...], scale: float = 1.0) -> dict:
    """make_*'s keywords of a settings object (lengths to mm by ``scale``)."""
    result = {}
    for inp in table:
        value = getattr(settings, inp.key)
        result[inp.key] = value * scale if inp.kind == "length" and value is not None \
            else value
    return result
