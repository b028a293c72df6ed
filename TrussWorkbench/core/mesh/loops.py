"""Closed polylines split into sides: turning angles, the corners, the pieces between them.

Both ways of giving a surface by its outline use these (core/pipeline.py for a mesh file in a
spec, the FreeCAD Boundary and Remesh objects for edges and mesh features), so ``solve`` and
``run`` cut the same loop at the same corners.
"""

import numpy as np

from ..errors import BoundaryError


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
    if len(ranked) <= count or ranked[count - 1] > 1.5 * ranked[count]:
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


def split_loop(loop, corners):
    """Split a closed polyline (k, 3) at the corner indices (ascending) into open polylines,
    the first starting at corners[0]."""
    k = len(loop)
    pieces = []
    for a, b in zip(corners, corners[1:] + [corners[0] + k]):
        pieces.append(loop[np.arange(a, b + 1) % k])
    return pieces
