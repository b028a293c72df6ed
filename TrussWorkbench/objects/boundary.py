"""Boundary: linked edges and formula curves chained into the closed loop(s) of a patch.

Each linked object (a Sketch, a Draft wire, a Part feature, or chosen sub-edges of one) gives
its edges, sampled with ``edge.discretize`` at a fine deflection and joined end to end into
pieces.  Four open pieces (or pieces and formula sides, 3 to 8 in all) are the sides of a disk,
chained in any order and direction by ``core.layouts.boundary.chain_sides``; any other set of pieces
must join into one closed loop, which is split at its corners (the ``Corners`` the user lists, or
core/mesh/loops.loop_corners, the rule of a spec's ``boundary.split``: the ``Sides`` sharpest turns,
equal arcs for a smooth loop, every sharp turn for Sides = 0), or kept whole as one loop with
``Sides = 1``; one closed formula side is cut (or kept) the same way.  Sides cut at equal arcs
are stored with SideLoop set (laid out in the loop's fine polygon, core/layouts/loop_patch.py).
An annulus takes two closed rings.

The sampled sides are stored (``SidePoints``, doubles) so that everything downstream rebuilds
the same core ``Side`` objects bit for bit, before and after a save: see ``boundary_sides``.
"""

import numpy as np

from ..document import geometry
from ..core.layouts.boundary import (DISK_SIDES, RELATIVE_TOLERANCE, chained_boundary,
                                     formula_side, polyline_side)
from ..core.catalog import QT_TRANSLATE_NOOP, TOPOLOGIES
from ..core.errors import BoundaryError
from ..core.mesh.loops import (ONE_LOOP, closed_loop, cut_closed_side, is_smooth_cut,
                               loop_corners, split_loop)
from .base import RESULTS, BaseProxy, Prop, add_properties
from .side_kinds import SideKind, legacy_side_kind, side_kinds, store_side_kinds

TYPE = "TrussBoundary"
DEFLECTION_RATIO = 1e-5     # default sampling deflection, times the edges' bounding-box diagonal
FORMULA_SAMPLES = 256       # points per formula side in the displayed wire


class Boundary(BaseProxy):
    Type = TYPE

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLinkSubList", "Links", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Sketches, Draft wires, Part edges or "
                                                    "sub-edges forming the boundary")),
            Prop("App::PropertyStringList", "FormulaX", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "x(t) of each formula side (plain arithmetic "
                                                    "in t: + - * / ^, sin, cos, pi, ...)")),
            Prop("App::PropertyStringList", "FormulaY", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "y(t) of each formula side")),
            Prop("App::PropertyStringList", "FormulaZ", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "z(t) of each formula side")),
            Prop("App::PropertyFloatList", "FormulaRange", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Parameter range of each formula side: start, "
                                                    "end, start, end, ...")),
            Prop("App::PropertyFloat", "FormulaScale", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Millimetres per formula unit (1000 when the "
                                                    "formulas are in metres)"), 1.0),
            Prop("App::PropertyEnumeration", "Topology", "Inputs", TOPOLOGIES.tooltip(),
                 list(TOPOLOGIES.names)),
            Prop("App::PropertyIntegerList", "Corners", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Corner vertices (0-based, in loop order, 0 = "
                                                    "the first linked edge's start) where one "
                                                    "closed loop is split into 3 to 8 sides; "
                                                    "empty: its sharp turns")),
            Prop("App::PropertyInteger", "Sides", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Sides to split one closed loop into at its "
                                                    "sharpest turns, or equal arcs from its "
                                                    "sharpest turn when it is smooth (3 to 8; 1: "
                                                    "one loop with no corners; 0: one side per "
                                                    "sharp turn, four equal arcs for a smooth "
                                                    "loop)"), 0),
            Prop("App::PropertyInteger", "FirstSide", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Which side is side 1 (0-based: linked pieces "
                                                    "first, then formula sides)"), 0),
            Prop("App::PropertyBool", "Reversed", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Run a disk's loop the other way: side 1 "
                                                    "keeps its place, reversed, and the side "
                                                    "before it becomes side 2"), False),
            Prop("App::PropertyLength", "Tolerance", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Largest gap between joined ends; 0: 1e-6 of "
                                                    "the boundary's size"), 0.0),
            Prop("App::PropertyLength", "Deflection", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Largest distance between an edge and its "
                                                    "sampled polyline; 0: automatic"), 0.0),
            Prop("App::PropertyVectorList", "SidePoints", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Sampled points of the polyline sides, "
                                                    "concatenated (document coordinates)")),
            Prop("App::PropertyIntegerList", "SideOffsets", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Start of each polyline side in SidePoints, "
                                                    "then the end")),
            Prop("App::PropertyBoolList", "SideFormula", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "For each side in order: a formula (else a "
                                                    "polyline of SidePoints)")),
            Prop("App::PropertyIntegerList", "SideIndex", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "For each side: which formula or polyline")),
            Prop("App::PropertyBoolList", "SideReversed", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "For each side: the formula run backwards")),
            Prop("App::PropertyBoolList", "SideLoop", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "For each side: cut at equal arcs of a "
                                                    "smooth loop")),
            Prop("App::PropertyStringList", "SideNames", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Where each side came from")),
            Prop("App::PropertyInteger", "SideCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Number of sides (rings)")),
            Prop("App::PropertyLength", "BoundaryLength", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Total length of the loop(s)")),
            Prop("App::PropertyVectorList", "CornerPoints", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "The corners between the sides, in loop order"),
                 ),
        ]

    def compute(self, obj):
        kinds, names, polylines = _gather_sides(obj)
        sides = [_side(obj, kind, name, polylines) for kind, name in zip(kinds, names)]
        tolerance = _tolerance(obj)
        if obj.Topology == "annulus":
            _refuse_loop_settings(obj)
        # not snapped: the stored polylines stay as sampled (boundary_sides snaps them)
        chained = _chained(obj, sides, tolerance, snap=False)
        if obj.Topology != "annulus" and obj.Reversed:
            chained = reversed_loop(chained)
        kinds, names, polylines = _loop_order(sides, kinds, names, chained)
        obj.SidePoints = geometry.vectors(np.concatenate(polylines)) if polylines else []
        obj.SideOffsets = np.concatenate([[0], np.cumsum([len(p) for p in polylines])]
                                         ).astype(int).tolist() if polylines else []
        store_side_kinds(obj, kinds)
        obj.SideNames = names
        sides = boundary_sides(obj)
        loops = [[side] for side in sides] if obj.Topology == "annulus" else [sides]
        obj.SideCount = len(sides)
        obj.BoundaryLength = float(sum(side.length for side in sides))
        obj.CornerPoints = [] if obj.Topology == "annulus" else \
            geometry.vectors([side.start for side in sides])
        wires = []
        for loop in loops:
            points = np.concatenate([_display_points(side)[:-1] for side in loop])
            wires.append(geometry.polyline_wire(points, closed=True))
        obj.Shape = wires[0] if len(wires) == 1 else geometry.Part.Compound(wires)
        what = "rings" if obj.Topology == "annulus" else "sides"
        return f"OK: {len(sides)} {what}, length {obj.BoundaryLength.Value:.6g} mm"

    def onDocumentRestored(self, obj):
        """A file saved before the typed side lists holds SideKinds strings: read them into
        the lists once and drop the strings (the result stays up to date: no recompute),
        before the restored results are checked (the lists must match SideNames)."""
        if "SideKinds" in obj.PropertiesList:
            touched = "Touched" in obj.State
            add_properties(obj, self.properties())
            store_side_kinds(obj, [legacy_side_kind(text) for text in obj.SideKinds])
            obj.removeProperty("SideKinds")
            if not touched:
                obj.purgeTouched()
        super().onDocumentRestored(obj)


def _refuse_loop_settings(obj):
    """Reversed and Sides shape a disk's one loop; an annulus's rings would silently ignore
    them (a spec refuses boundary.split on an annulus too)."""
    if getattr(obj, "Reversed", False):
        raise BoundaryError(f"{obj.Label}: Reversed is for a disk's loop (an annulus's rings "
                            "are oriented by themselves); clear Reversed")
    if int(getattr(obj, "Sides", 0)):
        raise BoundaryError(f"{obj.Label}: Sides is for a disk bounded by one closed loop (an "
                            "annulus has two whole rings); set Sides to 0")


def boundary_sides(obj):
    """The core Sides of a computed Boundary, chained: a disk's four sides in loop order, or an
    annulus's two rings.  Rebuilt from the stored results, so identical after a reopen.

    Raises:
        BoundaryError: the boundary has not been computed, or its sides do not chain.
    """
    if not len(obj.SideIndex):
        raise BoundaryError(f"{obj.Label}: the boundary has no sides yet; recompute it")
    points = geometry.as_array(obj.SidePoints)
    offsets = list(obj.SideOffsets)
    polylines = [points[offsets[k]:offsets[k + 1]] for k in range(len(offsets) - 1)]
    sides = [_side(obj, kind, name, polylines) for kind, name in zip(side_kinds(obj),
                                                                       obj.SideNames)]
    # Stored in loop order.  With a Tolerance, gaps are closed exactly as the headless pipeline
    # does (joints at the midpoints) so that the patch makers' exact chaining holds and `run`
    # and `solve` see the same sides; without one the core's default tolerance applies.
    return _chained(obj, sides, _tolerance(obj), snap=True)


def _chained(obj, sides, tolerance, snap):
    """core/layouts/boundary.chained_boundary of the object's sides: a disk's loop (or the one
    closed side of Sides = 1, refused when open or of no area), an annulus's two rings;
    ``snap`` closes the gaps within ``tolerance``."""
    if obj.Topology != "annulus":
        _check_one_loop(obj, sides)
    return chained_boundary(sides, obj.Topology, tolerance,
                            one_loop=_one_loop_side(obj, sides), snap=snap)


def _one_loop_side(obj, sides):
    return len(sides) == 1 and int(getattr(obj, "Sides", 0)) == ONE_LOOP


def _check_one_loop(obj, sides):
    """Sides = 1 keeps one closed curve whole: refuse an open one or one of no area
    (core/mesh/loops.closed_loop, as a spec's boundary.split = 1)."""
    if _one_loop_side(obj, sides):
        closed_loop(sides[0], obj.Label, setting="Sides = 1")


def reversed_loop(loop):
    """The same closed loop run the other way: side 1 stays first (reversed) and the others
    follow in the opposite order, so the old last side is side 2."""
    return [loop[0].reversed()] + [side.reversed() for side in reversed(loop[1:])]


def _side(obj, kind, name, polylines):
    """The core Side of a SideKind."""
    side = _formula(obj, kind.index, name) if kind.formula else \
        polyline_side(polylines[kind.index], name=name)
    side = side.reversed() if kind.reversed else side
    if kind.loop:        # cut at equal arcs of a smooth loop (core/layouts/loop_patch.py)
        side.cut_from_loop = True
    return side


def _loop_order(sides, kinds, names, chained):
    """Kinds, names and polylines of the chained sides, in loop order and direction."""
    by_name = {side.name: k for k, side in enumerate(sides)}
    new_kinds, new_names, new_polylines = [], [], []
    for side in chained:
        k = by_name[side.name]
        original = sides[k]
        quarter = original.t0 + 0.25 * (original.t1 - original.t0)
        flipped = not np.allclose(side.evaluate([quarter]), original.evaluate([quarter]),
                                  rtol=0, atol=1e-9 * max(original.size, 1e-300))
        if kinds[k].formula:
            new_kinds.append(SideKind(True, kinds[k].index, reversed=flipped))
        else:
            new_kinds.append(SideKind(False, len(new_polylines), loop=kinds[k].loop))
            new_polylines.append(np.array(side.points))
        new_names.append(names[k])
    return new_kinds, new_names, new_polylines


def _formula(obj, index, name):
    ranges = list(obj.FormulaRange)
    if not (len(obj.FormulaX) == len(obj.FormulaY) == len(obj.FormulaZ)):
        raise BoundaryError(f"{obj.Label}: FormulaX, FormulaY and FormulaZ must list the same "
                            "number of formulas")
    if len(ranges) < 2 * (index + 1):
        raise BoundaryError(f"{obj.Label}: FormulaRange needs a start and an end for {name}")
    side = formula_side(obj.FormulaX[index], obj.FormulaY[index], obj.FormulaZ[index],
                        ranges[2 * index:2 * index + 2], name=name)
    if obj.FormulaScale != 1.0:
        side = side.scaled(obj.FormulaScale)
    return side


def _tolerance(obj):
    """The user's Tolerance, or None: the core's default (1e-6 of the loop's size)."""
    return float(obj.Tolerance.Value) if obj.Tolerance.Value > 0 else None


def _display_points(side):
    """Points to draw a side: its own polyline points, or samples of a formula."""
    fractions = np.linspace(0.0, 1.0, FORMULA_SAMPLES + 1)
    points, _ = side.points_at_fractions(fractions)
    table = getattr(side, "_points", None)
    if side.name.startswith("formula") or table is None:
        return points
    return np.asarray(table)


def _gather_sides(obj):
    """Sample the links, join their edges into pieces and split them into sides.

    Returns:
        (kinds, names, polylines): the SideKinds and SideNames, and the (k,3) polylines.
    """
    formula_count = len(obj.FormulaX)
    pieces = _linked_pieces(obj)
    if not pieces and not formula_count:
        raise BoundaryError(f"{obj.Label}: nothing to build the boundary from; link sketches, "
                            "Draft wires or Part edges in Links, or add formula sides")
    tolerance = _piece_tolerance(obj, pieces)
    smooth = False
    if obj.Topology == "annulus":
        polylines, names = _rings(obj, pieces, tolerance)
    elif not pieces and formula_count == 1 and int(getattr(obj, "Sides", 0)) > ONE_LOOP:
        polylines, names, smooth = _cut_formula_loop(obj)      # `run` of a spec's split
        formula_count = 0
    else:
        polylines, names, smooth = _disk_sides(obj, pieces, formula_count, tolerance)
    entries = [(SideKind(False, k, loop=smooth), name) for k, name in enumerate(names)]
    entries += [(SideKind(True, k), f"formula {k + 1}") for k in range(formula_count)]
    first = obj.FirstSide
    if not 0 <= first < len(entries):
        raise BoundaryError(f"{obj.Label}: FirstSide {first} is not a side index; use 0 to "
                            f"{len(entries) - 1}")
    entries = [entries[first]] + entries[:first] + entries[first + 1:]
    seen = {}
    for position, (kind, name) in enumerate(entries):  # names identify sides after chaining
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            entries[position] = (kind, f"{name} ({seen[name]})")
    return [k for k, _ in entries], [n for _, n in entries], polylines


def _linked_pieces(obj):
    """(points, closed, label, breaks) per connected chain of each link's edges."""
    entries = [(o, subs) for o, subs in obj.Links]
    edge_lists = []
    for linked, subelements in entries:
        edges = geometry.linked_edges(linked, tuple(s for s in subelements if s))
        if not edges:
            raise BoundaryError(f"{obj.Label}: the linked {linked.Label} has no edges; link a "
                                "sketch, wire or edge, or remove it from Links")
        edge_lists.append((linked.Label, edges))
    all_edges = [e for _, edges in edge_lists for e in edges]
    if not all_edges:
        return []
    deflection = obj.Deflection.Value
    if deflection <= 0:
        box = all_edges[0].BoundBox
        for edge in all_edges[1:]:
            box.add(edge.BoundBox)
        deflection = max(DEFLECTION_RATIO * box.DiagonalLength, 1e-6)
    tolerance = obj.Tolerance.Value if obj.Tolerance.Value > 0 else None
    pieces = []
    for label, edges in edge_lists:
        polylines = [geometry.edge_polyline(edge, deflection) for edge in edges]
        size = _size(np.concatenate(polylines))
        join = tolerance if tolerance is not None else max(RELATIVE_TOLERANCE * size, 1e-7)
        for points, closed, parts, breaks in geometry.chain_polylines(polylines, join):
            if closed:  # start a closed loop at the first edge's start, as Corners counts
                order = [i for i, _ in parts]
                points, breaks = _rotated(points, breaks, breaks[order.index(min(order))])
            pieces.append((points, closed, label, breaks))
    return pieces


def _rotated(points, breaks, start):
    """A closed loop (k,3) restarted at point ``start``, with its vertex indices shifted."""
    return np.roll(points, -start, axis=0), sorted((b - start) % len(points) for b in breaks)


def _size(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def _piece_tolerance(obj, pieces):
    if obj.Tolerance.Value > 0:
        return float(obj.Tolerance.Value)
    if not pieces:
        return 1e-7
    return max(RELATIVE_TOLERANCE * _size(np.concatenate([p for p, *_ in pieces])), 1e-7)


def _disk_sides(obj, pieces, formula_count, tolerance):
    closed_count = sum(1 for _, closed, *_ in pieces if closed)
    low, high = DISK_SIDES
    given = len(pieces) + formula_count
    if not pieces and formula_count == 1 and int(getattr(obj, "Sides", 0)) == ONE_LOOP:
        return [], [], False           # the closed formula is the loop (_chained)
    if not obj.Corners and closed_count == 0 and not getattr(obj, "Sides", 0) and \
            (given == 4 or formula_count):
        if not low <= given <= high:
            raise BoundaryError(f"{obj.Label}: a disk needs {low} to {high} sides, the links "
                                f"give {len(pieces)} pieces and {formula_count} formulas; "
                                "add or remove sides")
        return [p for p, *_ in pieces], [label for _, _, label, _ in pieces], False
    if formula_count:
        raise BoundaryError(f"{obj.Label}: with formula sides the links must give the other "
                            f"sides one piece each ({low} to {high} in all), got {len(pieces)} "
                            f"linked pieces and {formula_count} formulas")
    loop, breaks, label = _one_loop(obj, pieces, tolerance)
    if not obj.Corners and int(getattr(obj, "Sides", 0)) == ONE_LOOP:
        return [np.concatenate([loop, loop[:1]])], [label], False
    corners = _loop_corners(obj, loop, breaks)
    polylines = split_loop(loop, corners)
    smooth = not obj.Corners and is_smooth_cut(loop, len(corners))
    return polylines, [f"{label} {k + 1}/{len(corners)}" for k in range(len(corners))], smooth


def _cut_formula_loop(obj):
    """One closed formula side cut into Sides polyline sides by the cut of a spec's
    ``boundary.split`` (core/mesh/loops.cut_closed_side), on the same samples: `run` and
    `solve` cut alike.  -> (polylines, names, smooth)"""
    return cut_closed_side(_formula(obj, 0, "formula 1"), int(obj.Sides), obj.Label,
                           setting=f"Sides = {obj.Sides}")


def _loop_corners(obj, loop, breaks):
    """Where one closed loop is cut into sides: the listed Corners, else the rule of a spec's
    ``boundary.split`` (core/loops.loop_corners: the Sides sharpest turns, equal arcs from the
    sharpest turn for a smooth loop; Sides = 0: every sharp turn, else four equal arcs)."""
    low, high = DISK_SIDES
    if obj.Corners:
        corners = sorted(set(int(c) for c in obj.Corners))
        if not low <= len(corners) <= high or not all(0 <= c < len(breaks) for c in corners):
            raise BoundaryError(f"{obj.Label}: Corners must list {low} to {high} different "
                                f"vertex indices between 0 and {len(breaks) - 1} (the loop's "
                                f"vertices), got {list(obj.Corners)}")
        return [breaks[c] for c in corners]
    wanted = int(getattr(obj, "Sides", 0))
    if wanted and not low <= wanted <= high:
        raise BoundaryError(f"{obj.Label}: Sides must be {low} to {high} (1: one loop, 0: "
                            f"automatic), got {wanted}")
    return loop_corners(loop, wanted, obj.Label)


def loop_vertices(obj):
    """The vertices of a disk Boundary's linked pieces joined into one closed loop, in the
    order ``Corners`` counts them (0 = the first linked edge's start), as (k, 3) document
    coordinates; empty when Corners cannot apply (an annulus, formula sides, links that do not
    close one loop)."""
    if obj.Topology != "disk" or len(obj.FormulaX):
        return np.zeros((0, 3))
    try:
        pieces = _linked_pieces(obj)
        if not pieces:
            return np.zeros((0, 3))
        loop, breaks, _ = _one_loop(obj, pieces, _piece_tolerance(obj, pieces))
    except BoundaryError:
        return np.zeros((0, 3))
    return np.asarray(loop, dtype=np.float64)[list(breaks)]


def _one_loop(obj, pieces, tolerance):
    """Join all pieces into one closed loop; an open result names the gap to close."""
    if len(pieces) == 1 and pieces[0][1]:
        points, _, label, breaks = pieces[0]
        return points, breaks, label
    open_pieces = [p for p in pieces if not p[1]]
    if len(open_pieces) != len(pieces):
        raise BoundaryError(f"{obj.Label}: a disk needs one closed loop, but the links give a "
                            f"closed loop and other edges too ({len(pieces)} pieces); remove "
                            "the extra edges or use topology annulus")
    chains = geometry.chain_polylines([p for p, *_ in open_pieces], tolerance)
    if len(chains) == 1 and chains[0][1]:
        points, _, parts, chain_breaks = chains[0]
        breaks = []
        for (index, reversed_), offset in zip(parts, chain_breaks):
            piece_points, _, _, piece_breaks = open_pieces[index]
            last = len(piece_points) - 1
            local = piece_breaks if not reversed_ else [0] + [last - b for b in piece_breaks[1:]]
            breaks += [offset + b for b in local]
        labels = "+".join(dict.fromkeys(open_pieces[i][2] for i, _ in parts))
        first = chain_breaks[[i for i, _ in parts].index(0)]
        points, breaks = _rotated(points, breaks, first)
        return points, breaks, labels
    raise BoundaryError(_gap_message(obj, chains, open_pieces, tolerance))


def _gap_message(obj, chains, pieces, tolerance):
    """The boundary is open: say where the widest-needed join is."""
    points, _, parts, _ = chains[0]
    end, start = points[-1], points[0]
    if len(chains) == 1:
        gap = float(np.linalg.norm(end - start))
        where = "+".join(dict.fromkeys(pieces[i][2] for i, _ in parts))
        return (f"{obj.Label}: the boundary is open: the ends of {where} at {_fmt(start)} and "
                f"{_fmt(end)} are {gap:.6g} mm apart (tolerance {tolerance:.3g} mm); close the "
                "gap or link the missing side")
    best = None
    for other, (q, _, other_parts, _) in enumerate(chains[1:], start=1):
        for a in (start, end):
            for b in (q[0], q[-1]):
                gap = float(np.linalg.norm(a - b))
                if best is None or gap < best[0]:
                    best = (gap, a, b, other_parts)
    gap, a, b, other_parts = best
    first = "+".join(dict.fromkeys(pieces[i][2] for i, _ in parts))
    second = "+".join(dict.fromkeys(pieces[i][2] for i, _ in other_parts))
    return (f"{obj.Label}: the boundary is open: a gap of {gap:.6g} mm between {first} at "
            f"{_fmt(a)} and {second} at {_fmt(b)} (tolerance {tolerance:.3g} mm); move the "
            "ends together or raise Tolerance")


def _rings(obj, pieces, tolerance):
    formula_count = len(obj.FormulaX)
    closed = [p for p in pieces if p[1]]
    if len(closed) != len(pieces):
        chains = geometry.chain_polylines([p for p, *_ in pieces], tolerance)
        if not all(c[1] for c in chains):
            raise BoundaryError(_gap_message(obj, [c for c in chains if not c[1]], pieces,
                                             tolerance).replace("boundary is open", "ring is open"))
        closed = [(c[0], True, "+".join(dict.fromkeys(pieces[i][2] for i, _ in c[2])), c[3])
                  for c in chains]
    if len(closed) + formula_count != 2:
        raise BoundaryError(f"{obj.Label}: an annulus needs exactly 2 closed rings, the links "
                            f"and formulas give {len(closed) + formula_count}")
    polylines = [np.concatenate([p, p[:1]]) for p, *_ in closed]
    return polylines, [label for _, _, label, _ in closed]


def _fmt(point):
    return "(" + ", ".join(f"{v:.6g}" for v in point) + ")"

