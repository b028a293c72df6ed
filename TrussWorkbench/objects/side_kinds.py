"""Where each side of a Boundary comes from, as typed lists (SideFormula, SideIndex,
SideReversed, SideLoop) instead of the strings a file saved before them holds ("formula 2
reversed": ``legacy_side_kind``, read once on restore by Boundary.onDocumentRestored)."""

from dataclasses import dataclass


@dataclass(frozen=True)
class SideKind:
    """Where a stored side comes from: the index-th polyline of SidePoints, or the index-th
    formula (FormulaX/Y/Z), run backwards when ``reversed``; ``loop``: cut at equal arcs of a
    smooth loop (core/layouts/loop_patch.py).  Stored as the typed lists SideFormula,
    SideIndex, SideReversed and SideLoop (KIND_PROPERTIES)."""
    formula: bool
    index: int
    reversed: bool = False
    loop: bool = False


# SideKind's fields and the list property each is stored in
KIND_PROPERTIES = (("formula", "SideFormula"), ("index", "SideIndex"),
                   ("reversed", "SideReversed"), ("loop", "SideLoop"))


def side_kinds(obj):
    """The stored SideKinds of a computed Boundary, in loop order."""
    columns = [list(getattr(obj, name)) for _, name in KIND_PROPERTIES]
    return [SideKind(bool(f), int(i), bool(r), bool(c)) for f, i, r, c in zip(*columns)]


def store_side_kinds(obj, kinds):
    for field, name in KIND_PROPERTIES:
        setattr(obj, name, [getattr(kind, field) for kind in kinds])


def legacy_side_kind(text):
    """A SideKind of the string a file saved before the typed lists holds ("points 2 loop",
    "formula 0 reversed"): read once, on restore (Boundary.onDocumentRestored)."""
    what, index, *flags = text.split()
    return SideKind(what == "formula", int(index), "reversed" in flags, "loop" in flags)
