"""Closed polylines split into sides: turning angles, the corners, the pieces between them.

Both ways of giving a surface by its outline use these (core/pipeline.py for a mesh file in a
spec, the FreeCAD Boundary and Remesh objects for edges and mesh features), so ``solve`` and
``run`` cut the same loop at the same corners.
"""

import numpy as np

from ..errors import BoundaryError
from ..layouts.boundary import DISK_SIDES, polyline_side


def turning_angles(loop):
    """(k,) turning angle in radians at every point of a closed polyline (k, 3)."""
    ahead = np.roll(loop, -1, axis=0) - loop
    behind = loop - np.roll(loop, 1, axis=0)
    ahead /= np.maximum(np.linalg.norm(ahead, axis=1), 1e-300)[:, None]
    behind /= np.maximum(np.linalg.norm(behind, axis=1), 1e-300)[:, None]
    return np.arccos(np.clip(np.einsum("ij,ij->i", ahead, behind), -1.0, 1.0))


# Turns closer than this (radians) are equal: rounding differs between CPUs by ~1e-15, so a
# ranking by the raw angles would pick different corners on different machines.
EQUAL_TURN = 1e-9


def rank_turns(angles):
    """(k,) indices of the turns, sharpest first; equal turns (within EQUAL_TURN of the next
    sharper one) in ascending index order, so that the ranking does not depend on rounding."""
    by_angle = np.argsort(-angles, kind="stable")
    ranked = angles[by_angle]
    # a new tier starts wherever the next turn is clearly smaller than the one before it
    tier = np.concatenate([[0], np.cumsum(ranked[:-1] - ranked[1:] > EQUAL_TURN)])
    return by_angle[np.lexsort((by_angle, tier))]


def sharpest_corners(loop, count=4, name=None):
    """Indices of ``count`` corners of a closed polyline (k, 3), in loop order.

    When the ``count``-th sharpest turn is clearly sharper (1.5 times) than the next one, those
    turns are the corners.  Otherwise the loop is smooth (a circle, say): the corners divide
    it into ``count`` arcs of equal length, starting at its sharpest turn.  Equal turns rank by
    index (``rank_turns``), so every machine picks the same corners.  With `name` (the
    owner of the loop) a loop of fewer than ``count`` points is a BoundaryError; without it
    the caller gets the corners there are.
    """
    if name is not None and len(loop) < count:
        raise BoundaryError(f"{name}: the boundary loop has {len(loop)} vertices; {count} "
                            f"sides need at least {count}; use a finer mesh")
    angles = turning_angles(loop)
    order = rank_turns(angles)
    ranked = angles[order]
    if has_clear_corners(ranked, count):
        return sorted(int(i) for i in order[:count])
    start = int(order[0])
    rolled = np.roll(loop, -start, axis=0)
    segment = np.linalg.norm(np.roll(rolled, -1, axis=0) - rolled, axis=1)
    position = np.concatenate([[0.0], np.cumsum(segment)[:-1]])
    targets = segment.sum() * np.arange(count) / count
    picks = np.unique(np.argmin(np.abs(position[None, :] - targets[:, None]), axis=1))
    if len(picks) < count:
        # a few long edges: two arc ends fell on one vertex; the sharpest turns are distinct
        return sorted(int(i) for i in order[:count])
    return sorted(int((start + p) % len(loop)) for p in picks)


def has_clear_corners(ranked, count):
    """True when the ``count`` sharpest of the turns ``ranked`` (sharpest first) are clearly
    (1.5 times) sharper than the next: the loop has corners; otherwise it is smooth."""
    return len(ranked) <= count or ranked[count - 1] > 1.5 * ranked[count]


def is_smooth_cut(loop, count):
    """True when ``sharpest_corners(loop, count)`` cuts at equal arcs (no clear corners): the
    sides are laid out in the loop's fine polygon (core/layouts/loop_patch.py)."""
    angles = turning_angles(loop)
    return not has_clear_corners(angles[rank_turns(angles)], count)


def split_loop(loop, corners):
    """Split a closed polyline (k, 3) at the corner indices (ascending) into open polylines,
    the first starting at corners[0]."""
    k = len(loop)
    pieces = []
    for a, b in zip(corners, corners[1:] + [corners[0] + k]):
        pieces.append(loop[np.arange(a, b + 1) % k])
    return pieces


# A closed loop's corners when no count is asked for: where it turns by more than this.
SHARP_TURN = np.radians(30.0)
ONE_LOOP = 1            # split = 1 / Sides = 1: the closed curve is one loop with no corners


def loop_corners(loop, wanted=0, name="boundary"):
    """Where one closed polyline (k, 3) is cut into sides, the one rule of the spec's
    ``boundary.split = N`` and the FreeCAD Boundary's ``Sides = N``:

    - N (3 to 8): ``sharpest_corners`` -- the N sharpest turns when they are clearly (1.5 times)
      sharper than the rest, else N arcs of equal length from the sharpest turn (equal turns,
      as on a circle: the first in loop order, i.e. the curve's start);
    - 0 (automatic, FreeCAD's default): every turn sharper than SHARP_TURN when there are 3 to
      8 of them, else four equal arcs.

    Raises:
        BoundaryError: N outside 3 to 8, more than 8 sharp turns, or too few points.
    """
    low, high = DISK_SIDES
    if wanted and not low <= wanted <= high:
        raise BoundaryError(f"{name}: a closed loop is split into {low} to {high} sides (or 1: "
                            f"one loop, 0: automatic), got {wanted}")
    if not wanted:
        sharp = np.flatnonzero(turning_angles(loop) > SHARP_TURN)
        if len(sharp) > high:
            raise BoundaryError(f"{name}: the loop turns sharply at {len(sharp)} points, more "
                                f"than {high} sides; ask for {low} to {high} sides or list the "
                                "corners")
        if len(sharp) >= low:
            return sorted(int(c) for c in sharp)
        wanted = 4
    corners = sharpest_corners(loop, wanted)
    if len(corners) < wanted:
        raise BoundaryError(f"{name}: the loop has fewer than {wanted} points to put corners "
                            "on; give a finer curve or list the corners")
    return corners


def check_encloses_area(loop, what):
    """Refuse a closed polyline (k, 3) of zero vector area (out and back along a line, a figure
    eight) before it is cut: its pieces would be called closed, a misleading hint at an
    annulus.

    Raises:
        BoundaryError: "<what> encloses no area ...".
    """
    relative = loop - loop.mean(axis=0)
    area = 0.5 * np.cross(relative, np.roll(relative, -1, axis=0)).sum(axis=0)
    if not np.linalg.norm(area) > 1e-9 * float(np.linalg.norm(np.ptp(loop, axis=0))) ** 2:
        raise BoundaryError(f"{what} encloses no area (its vector area is zero); give a loop "
                            "that goes around once")


def closed_loop(side, name="boundary", setting="boundary.split"):
    """The samples (k, 3) of one closed ``Side`` (a formula's arclength table, a polyline's
    points) without the repeated end: the loop that ``setting`` (the spec's
    ``boundary.split``, the Boundary's ``Sides = N``) keeps whole or cuts.

    Raises:
        BoundaryError: the side is not closed (naming the gap and ``setting``), or it encloses
            no area (``check_encloses_area``).
    """
    if not side.closed:
        gap = float(np.linalg.norm(side.end - side.start))
        raise BoundaryError(f"{name}: {side.name} is not closed (its ends are {gap:.6g} apart); "
                            f"{setting} needs one closed curve: make its ends meet")
    loop = np.array(side.points, dtype=np.float64)[:-1]
    check_encloses_area(loop, f"{name}: {side.name}")
    return loop


def cut_closed_side(side, split, name="boundary", setting="boundary.split"):
    """One closed ``Side`` cut by ``loop_corners`` into ``split`` sides (3 to 8, or 0:
    automatic), the one cut of ``solve`` (``split_closed_side``) and of the FreeCAD Boundary
    (a closed formula with ``Sides = N``).

    Returns:
        (pieces, names, smooth): the open polylines (k, 3) in loop order, their names
        "<side> k/N", and whether the loop was cut at equal arcs (``is_smooth_cut``).

    Raises:
        BoundaryError: as ``closed_loop`` and ``loop_corners``.
    """
    loop = closed_loop(side, name, setting)
    corners = loop_corners(loop, split, name)
    names = [f"{side.name} {k + 1}/{len(corners)}" for k in range(len(corners))]
    return split_loop(loop, corners), names, is_smooth_cut(loop, len(corners))


def split_closed_side(side, split, name="boundary"):
    """The sides of a disk bounded by one closed ``Side``: itself for ``split = 1`` (one loop),
    else the polyline sides of ``cut_closed_side``, in loop order.  Sides cut at equal arcs
    of a smooth loop are marked ``cut_from_loop``, so that core/layouts/layout.py lays them out
    in the loop's fine polygon; sides cut at clear corners are an n-sided outline.

    Raises:
        BoundaryError: the side is not closed, or as ``loop_corners``.
    """
    if split == ONE_LOOP:
        closed_loop(side, name)
        return [side]
    pieces, names, smooth = cut_closed_side(side, split, name)
    sides = [polyline_side(piece, name=piece_name) for piece, piece_name in zip(pieces, names)]
    for piece in sides if smooth else ():
        piece.cut_from_loop = True
    return sides
