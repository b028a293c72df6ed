"""Boundary sides: parametric space curve pieces, chained into the closed loop(s) of a patch.

A :class:`Side` is exact in its own parameter ``t`` in ``[t0, t1]`` (a formula is evaluated, a
polyline is interpolated piecewise linearly in normalised arclength), and carries a dense
arclength table for equal-length sampling.  ``chain_sides`` orders and orients the 3 to 8 sides
of a disk, ``chain_rings`` the two rings of an annulus; both check gaps and crossings.

Shapes: parameters and arclengths are (k,) float64, points (k, 3) float64.
"""

import numpy as np

from ..errors import BoundaryError
from .expressions import check_no_pole, compile_expression, evaluate_checked

TABLE_SAMPLES = 4097          # arclength table of a formula side (odd: Richardson on pairs)
RELATIVE_TOLERANCE = 1e-6     # default gap tolerance, times the loop's bounding-box diagonal
MAX_COORDINATE = 1e75          # beyond this, fourth powers (segment distances, areas) overflow
MIN_EXTENT = 1e-60            # below this, areas and curvatures underflow to 0
CROSSING_SAMPLES = 64         # segments per side in the coarse crossing test
DISK_SIDES = (3, 8)           # sides of a disk (four: structured patches; others: clipped)


class Side:
    """A parametric space curve piece.

    Args:
        function: f(t (k,)) -> (k, 3) exact points.
        t0, t1: the parameter range, t0 < t1.
        name: what to call it in messages.
        samples: size of the arclength table (ignored when ``table`` is given).
        table: optional (t_table (K,), s_table (K,)) when the caller knows the exact arclength
            (a polyline); otherwise chords of ``samples`` points, Richardson-corrected.
    """

    def __init__(self, function, t0, t1, name="side", samples=TABLE_SAMPLES, table=None):
        t0, t1 = float(t0), float(t1)
        if not (np.isfinite(t0) and np.isfinite(t1) and t1 > t0):
            raise BoundaryError(f"{name}: the parameter range [{t0:g}, {t1:g}] must be finite "
                                "and increasing; give range = [start, end] with start < end")
        self._function = function
        self.t0, self.t1 = t0, t1
        self.name = name
        if table is None:
            t_table = np.linspace(t0, t1, samples)
            t_table[-1] = t1
        else:
            t_table = np.asarray(table[0], dtype=np.float64)
        points = self._raw(t_table)
        if not np.isfinite(points).all():
            row = int(np.flatnonzero(~np.isfinite(points).all(axis=1))[0])
            raise BoundaryError(f"{name}: the curve is not finite at t = {t_table[row]:.6g}; "
                                "change the formula or its range")
        _check_magnitude(points, name)
        if table is None:
            s_table = _arclength_table(points)
        else:
            s_table = np.asarray(table[1], dtype=np.float64)
        self._t_table, self._s_table, self._points = t_table, s_table, points
        self.length = float(s_table[-1])
        if not self.length > 0.0:
            raise BoundaryError(f"{name}: the curve has zero length; give a side that moves")

    def _raw(self, t):
        return np.asarray(self._function(np.asarray(t, dtype=np.float64)), dtype=np.float64)

    def evaluate_unclipped(self, t):
        """(k, 3) points at parameters ``t`` (k,), which may step past [t0, t1]: a finite
        difference at an end of the side (the formula is defined beyond its range)."""
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        return self._raw(t).reshape(len(t), 3)

    def evaluate(self, t):
        """(k, 3) exact points at parameters ``t`` (k,), clipped into [t0, t1]."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=np.float64)), self.t0, self.t1)
        return self._raw(t).reshape(len(t), 3)

    def arclength(self, t):
        """(k,) arclength from the start to parameters ``t`` (k,) (table interpolation)."""
        return np.interp(np.atleast_1d(np.asarray(t, dtype=np.float64)),
                         self._t_table, self._s_table)

    def parameter_at(self, s):
        """(k,) parameters at arclengths ``s`` (k,), the inverse of :meth:`arclength`.

        The point ``evaluate(parameter_at(s))`` lies exactly on the curve (evaluation is exact);
        only its arclength carries the table error (about 1e-12 of the length for a smooth
        formula, exact for a polyline).
        """
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=np.float64)), 0.0, self.length)
        return np.interp(s, self._s_table, self._t_table)

    def points_at_fractions(self, fractions):
        """(k, 3) points at arclength fractions (k,) in [0, 1], and their parameters (k,)."""
        t = self.parameter_at(np.asarray(fractions, dtype=np.float64) * self.length)
        return self.evaluate(t), t

    def derivative(self, t):
        """(k, 3) dP/dt by central differences (one-sided at the ends of the range)."""
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        step = 1e-6 * (self.t1 - self.t0)
        lo, hi = np.maximum(t - step, self.t0), np.minimum(t + step, self.t1)
        return (self.evaluate(hi) - self.evaluate(lo)) / (hi - lo)[:, None]

    @property
    def points(self):
        """(k, 3) float64: the side's samples in order, read-only (a view, not a copy)."""
        view = self._points.view()
        view.flags.writeable = False
        return view

    @property
    def parameters(self):
        """(k,) float64: the curve parameter t of each sample (``points``), read-only."""
        view = self._t_table.view()
        view.flags.writeable = False
        return view

    @property
    def start(self):
        return self._points[0].copy()

    @property
    def end(self):
        return self._points[-1].copy()

    @property
    def size(self):
        """Bounding-box diagonal of the side's samples."""
        return float(np.linalg.norm(self._points.max(axis=0) - self._points.min(axis=0)))

    @property
    def closed(self):
        """True when the ends meet (within 1e-6 of the side's size): a ring of an annulus."""
        return bool(np.linalg.norm(self.end - self.start) <= RELATIVE_TOLERANCE * self.size)

    def reversed(self):
        """The same curve run backwards: parameter t' = t0 + t1 - t, same range."""
        t0, t1, function = self.t0, self.t1, self._function
        table = ((t0 + t1 - self._t_table)[::-1], (self.length - self._s_table)[::-1])
        return Side(lambda t: function(t0 + t1 - t), t0, t1, self.name, table=table)

    def scaled(self, factor, origin=(0.0, 0.0, 0.0)):
        """The curve scaled by ``factor`` > 0 about ``origin`` (3,); same parameter."""
        factor = float(factor)
        if not (np.isfinite(factor) and factor > 0):
            raise BoundaryError(f"{self.name}: scale factor must be positive, got {factor}")
        origin = np.asarray(origin, dtype=np.float64).reshape(3)
        function = self._function
        table = (self._t_table, factor * self._s_table)
        return Side(lambda t: origin + factor * (np.asarray(function(t)) - origin),
                    self.t0, self.t1, self.name, table=table)

    def __repr__(self):
        return f"<Side {self.name!r} t in [{self.t0:g}, {self.t1:g}], length {self.length:.6g}>"


def _check_magnitude(points, name):
    largest = float(np.abs(points).max()) if len(points) else 0.0
    if largest > MAX_COORDINATE:
        raise BoundaryError(f"{name}: coordinates up to {largest:.3g} are too large for double "
                            f"precision arithmetic; use units that keep them below "
                            f"{MAX_COORDINATE:.0e}")
    extent = float(np.ptp(points, axis=0).max()) if len(points) else 0.0
    if 0.0 < extent < MIN_EXTENT:
        raise BoundaryError(f"{name}: it spans only {extent:.3g}, too small for double "
                            f"precision arithmetic; use units that make it larger than "
                            f"{MIN_EXTENT:.0e}")


def _arclength_table(points):
    """(K,) cumulative arclength of a smooth curve sampled at equal parameter steps.

    Chords underestimate by O(h^2); pairs of chords are Richardson-extrapolated against the
    chord that spans them (O(h^4)) except where the two disagree by more than a smooth curve
    could (a kink), where the chords are kept.
    """
    chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
    pairs = len(chords) // 2
    if pairs:
        fine = chords[:2 * pairs].reshape(pairs, 2).sum(axis=1)
        coarse = np.linalg.norm(points[2:2 * pairs + 1:2] - points[0:2 * pairs - 1:2], axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(fine > 0, (4.0 * fine - coarse) / (3.0 * fine), 1.0)
        ratio = np.where(np.abs(ratio - 1.0) < 1e-4, ratio, 1.0)
        chords[:2 * pairs] *= np.repeat(ratio, 2)
    return np.concatenate([[0.0], np.cumsum(chords)])


def formula_side(x, y, z, t_range=(0.0, 1.0), name="side"):
    """A side given by three formulas in t (strings or numbers, see core/layouts/expressions.py).

    Raises:
        ExpressionError: a formula that is not plain arithmetic in t, or not finite on the range.
        BoundaryError: a bad range or a side of zero length.
    """
    try:
        t0, t1 = (float(v) for v in t_range)
    except (TypeError, ValueError):
        raise BoundaryError(f"{name}: range must be two numbers [start, end], got {t_range!r}") \
            from None
    coordinates = [compile_expression(text, f"{name} {axis}")
                   for axis, text in zip("xyz", (x, y, z))]
    probe = np.linspace(t0, t1, TABLE_SAMPLES) if t1 > t0 else np.array([t0])
    for axis, function in zip("xyz", coordinates):
        evaluate_checked(function, probe, f"{name} {axis}")
        if t1 > t0:        # a pole between the samples: the spec and the FreeCAD Boundary alike
            check_no_pole(function, (t0, t1), f"{name} {axis}")

    def function(t):
        return np.stack([f(t) for f in coordinates], axis=-1)

    return Side(function, t0, t1, name)


def polyline_side(points, name="side"):
    """A side through points (k >= 2, 3), parametrised by normalised arclength t in [0, 1].

    Consecutive repeated points are dropped.  Evaluation interpolates linearly between the
    points, so arclength and its inverse are exact.
    """
    try:
        P = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise BoundaryError(f"{name}: points must be a list of [x, y, z]") from None
    if P.ndim != 2 or P.shape[1] != 3 or len(P) < 2:
        raise BoundaryError(f"{name}: points must be at least two [x, y, z], got shape {P.shape}")
    if not np.isfinite(P).all():
        raise BoundaryError(f"{name}: a point is NaN or infinite")
    _check_magnitude(P, name)
    steps = np.linalg.norm(np.diff(P, axis=0), axis=1)
    scale = max(float(np.linalg.norm(P.max(axis=0) - P.min(axis=0))), 1e-300)
    keep = np.concatenate([[True], steps > 1e-12 * scale])
    P = P[keep]
    if len(P) < 2:
        raise BoundaryError(f"{name}: all points coincide; give a side that moves")
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
    knots = s / s[-1]
    knots[-1] = 1.0

    def function(t):
        t = np.atleast_1d(t)
        return np.stack([np.interp(t, knots, P[:, c]) for c in range(3)], axis=-1)

    return Side(function, 0.0, 1.0, name, table=(knots, s))


def _label(index, side):
    default = side.name in ("", "side", f"side {index + 1}")
    return f"side {index + 1}" if default else f"side {index + 1} ({side.name})"


def _point(p):
    return "(" + ", ".join(f"{v:.6g}" for v in p) + ")"


def _loop_size(sides):
    points = np.concatenate([side._points for side in sides])
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def chain_sides(sides, tolerance=None, count=4):
    """Order and orient the sides of a disk into one closed loop.

    Side 1 (the first given) keeps its place and direction; each next side is the one with a
    free end nearest the current end, reversed when needed.

    Args:
        sides: list of Side in any order and direction.
        tolerance: largest gap between joined ends; default 1e-6 times the loop's bounding-box
            diagonal.
        count: the number of sides required (4 for the structured patches; a pair (low,
            high) for a range, DISK_SIDES = (3, 8) for any disk; None: any number >= 2).

    Returns:
        list[Side] in loop order: the end of each is the start of the next, the last ends at the
        start of the first.

    Raises:
        BoundaryError: a wrong number of sides, a closed side, a gap wider than the tolerance
            (naming both ends, their coordinates and the gap) or sides that cross.
    """
    sides = list(sides)
    if isinstance(count, tuple):
        low, high = count
        if not low <= len(sides) <= high:
            raise BoundaryError(f"boundary: a disk needs {low} to {high} sides, got "
                                f"{len(sides)}; give {low} to {high} sides (split or join "
                                "curves)")
    elif count is not None and len(sides) != count:
        raise BoundaryError(f"boundary: a disk needs exactly {count} sides, got {len(sides)}; "
                            f"give {count} sides (split or join curves)")
    if len(sides) < 2:
        raise BoundaryError(f"boundary: a loop needs at least 2 sides, got {len(sides)}")
    labels = [_label(k, side) for k, side in enumerate(sides)]
    tolerance = _tolerance(sides, tolerance)
    for label, side in zip(labels, sides):
        ends_apart = float(np.linalg.norm(side.end - side.start))
        if ends_apart <= tolerance and ends_apart > 1e-9 * side.size:
            raise BoundaryError(f"boundary: the gap tolerance {tolerance:.4g} is larger than "
                                f"{label}, whose ends are {ends_apart:.4g} apart; lower the "
                                "tolerance far below the side lengths")
        if ends_apart <= tolerance:
            raise BoundaryError(f"boundary: {label} is closed (its ends meet); a disk needs open "
                                "sides, use topology = \"annulus\" for rings")
    ordered, order = [sides[0]], [0]
    remaining = list(range(1, len(sides)))
    while remaining:
        current = ordered[-1].end
        gaps = np.array([[np.linalg.norm(sides[k].start - current),
                          np.linalg.norm(sides[k].end - current)] for k in remaining])
        row, which = np.unravel_index(int(np.argmin(gaps)), gaps.shape)
        index = remaining[row]
        gap = float(gaps[row, which])
        if gap > tolerance:
            end = sides[index].start if which == 0 else sides[index].end
            raise BoundaryError(
                f"boundary: the end of {labels[order[-1]]} at {_point(current)} and the nearest "
                f"free end, the {'start' if which == 0 else 'end'} of {labels[index]} at "
                f"{_point(end)}, are {gap:.6g} apart (tolerance {tolerance:.3g}); move these ends "
                "together or raise the tolerance")
        ordered.append(sides[index] if which == 0 else sides[index].reversed())
        order.append(index)
        remaining.remove(index)
    gap = float(np.linalg.norm(ordered[-1].end - ordered[0].start))
    if gap > tolerance:
        raise BoundaryError(
            f"boundary: the loop does not close: the end of {labels[order[-1]]} at "
            f"{_point(ordered[-1].end)} and the start of {labels[0]} at {_point(ordered[0].start)} "
            f"are {gap:.6g} apart (tolerance {tolerance:.3g}); move these ends together")
    _check_crossings([ordered], [[labels[k] for k in order]])
    return ordered


def chain_rings(sides, tolerance=None):
    """Check and orient the two closed rings of an annulus.

    Ring 1 (the first given) keeps its direction; ring 2 is reversed when its vector area points
    against ring 1's, so both run the same way around.

    Raises:
        BoundaryError: not exactly two sides, a side whose ends do not meet, rings that cross or
            touch, or a ring without a direction (zero vector area).
    """
    sides = list(sides)
    if len(sides) != 2:
        raise BoundaryError(f"boundary: an annulus needs exactly 2 closed rings, got "
                            f"{len(sides)} sides; give two closed curves")
    labels = [_label(k, side).replace("side", "ring", 1) for k, side in enumerate(sides)]
    tolerance = _tolerance(sides, tolerance)
    areas = []
    for label, side in zip(labels, sides):
        gap = float(np.linalg.norm(side.end - side.start))
        if gap > tolerance:
            raise BoundaryError(f"boundary: {label} is not closed: its start {_point(side.start)} "
                                f"and end {_point(side.end)} are {gap:.6g} apart (tolerance "
                                f"{tolerance:.3g}); close the curve")
        P = side._points
        area = 0.5 * np.cross(P[:-1] - P[0], P[1:] - P[0]).sum(axis=0)
        if np.linalg.norm(area) <= 1e-9 * side.size ** 2:
            raise BoundaryError(f"boundary: {label} encloses no area, so its direction is "
                                "undefined; give a ring that goes around once")
        areas.append(area)
    ordered = [sides[0], sides[1] if np.dot(areas[0], areas[1]) >= 0 else sides[1].reversed()]
    _check_crossings([[ordered[0]], [ordered[1]]], [[labels[0]], [labels[1]]])
    return ordered


def chained_boundary(sides, topology, tolerance=None, one_loop=False, snap=True):
    """The sides of a boundary as a patch takes them: a disk's loop chained (any order and
    direction, 3 to 8 sides), an annulus's two rings paired, or one closed side kept whole
    (``one_loop``: a spec's ``boundary.split = 1``, a Boundary's ``Sides = 1``).  With a
    ``tolerance`` the gaps it closes are snapped to their midpoints (``snap``) so that the
    patch makers' exact chaining holds; without one the core's default (1e-6 of the size)
    applies and nothing moves.  The one rule both paths use: ``pipeline.build_sides`` (a
    spec) and ``objects/boundary.boundary_sides`` (a document), so that `run` and `solve`
    see the same sides."""
    if topology == "annulus":
        rings = chain_rings(sides, tolerance=tolerance)
        return rings if tolerance is None or not snap else \
            [snapped(ring, ring.start, ring.start) for ring in rings]
    if one_loop:
        return list(sides)
    loop = chain_sides(sides, tolerance=tolerance, count=DISK_SIDES)
    return loop if tolerance is None or not snap else snap_loop(loop)


def snap_loop(sides):
    """Close the gaps (within the spec's tolerance) of a chained loop: each joint moves to the
    midpoint of the two ends, each side blended linearly in its parameter towards its new ends,
    so that the patch makers' exact chaining accepts the loop."""
    joints = [0.5 * (sides[k - 1].end + sides[k].start) for k in range(len(sides))]
    return [snapped(side, joints[k], joints[(k + 1) % len(sides)])
            for k, side in enumerate(sides)]


def snapped(side, start, end):
    """``side`` with its ends moved to ``start`` and ``end``, blended linearly in t."""
    shift0, shift1 = start - side.start, end - side.end
    if not (shift0.any() or shift1.any()):
        return side
    t0, t1, evaluate = side.t0, side.t1, side.evaluate

    def function(t):
        w = ((np.asarray(t, dtype=np.float64) - t0) / (t1 - t0))[:, None]
        return evaluate(t) + (1.0 - w) * shift0 + w * shift1
    return Side(function, t0, t1, name=side.name)


def _tolerance(sides, tolerance):
    if tolerance is None:
        return RELATIVE_TOLERANCE * _loop_size(sides)
    tolerance = float(tolerance)
    if not (np.isfinite(tolerance) and tolerance >= 0):
        raise BoundaryError(f"boundary: tolerance must be a non-negative number, got {tolerance}")
    return tolerance


def _check_crossings(loops, labels):
    """Refuse loops whose sides cross or touch (a coarse test on CROSSING_SAMPLES chords/side).

    Args:
        loops: list of loops, each a list of chained Side (cyclic).
        labels: the same nesting, a label per side.
    """
    points, owner, loop_of, successor = [], [], [], []
    start = 0
    for loop_index, loop in enumerate(loops):
        for side_index, side in enumerate(loop):
            P, _ = side.points_at_fractions(np.linspace(0.0, 1.0, CROSSING_SAMPLES + 1))
            points.append(P[:-1])
            owner += [(loop_index, side_index)] * CROSSING_SAMPLES
        count = CROSSING_SAMPLES * len(loop)
        successor.append(start + (np.arange(count) + 1) % count)
        loop_of.append(np.full(count, loop_index))
        start += count
    A = np.concatenate(points)
    successor, loop_of = np.concatenate(successor), np.concatenate(loop_of)
    B = A[successor]
    i, j = np.triu_indices(len(A), k=1)
    adjacent = (successor[i] == j) | (successor[j] == i)
    i, j = i[~adjacent], j[~adjacent]
    distance = _segment_distances(A[i], B[i], A[j], B[j])
    # Not the gap tolerance: chords two apart are only side/CROSSING_SAMPLES apart, so a
    # generous gap tolerance would report a straight side as crossing itself.
    threshold = 1e-9 * _loop_size([s for loop in loops for s in loop])
    hits = np.flatnonzero(distance <= threshold)
    if hits.size:
        hit = hits[np.argmin(distance[hits])]
        (la, sa), (lb, sb) = owner[i[hit]], owner[j[hit]]
        where = _point(0.5 * (A[i[hit]] + B[i[hit]]))
        first, second = labels[la][sa], labels[lb][sb]
        what = f"{first} crosses itself" if (la, sa) == (lb, sb) else f"{first} and {second} cross"
        raise BoundaryError(f"boundary: {what} near {where}; the boundary must be a simple "
                            "loop, move the sides apart")


def _segment_distances(P0, P1, Q0, Q1):
    """(k,) distances between segments P0P1 and Q0Q1, all (k, 3) (clamped closest points)."""
    d1, d2, r = P1 - P0, Q1 - Q0, P0 - Q0
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    denominator = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(denominator > 1e-14 * a * e, (b * f - c * e) / denominator, 0.0)
        s = np.clip(np.nan_to_num(s), 0.0, 1.0)
        t = np.where(e > 0, (b * s + f) / e, 0.0)
        s = np.where(t < 0, np.clip(np.where(a > 0, -c / a, 0.0), 0.0, 1.0), s)
        s = np.where(t > 1, np.clip(np.where(a > 0, (b - c) / a, 0.0), 0.0, 1.0), s)
        t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm((P0 + d1 * s[:, None]) - (Q0 + d2 * t[:, None]), axis=1)
