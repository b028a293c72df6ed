"""Cut list: members grouped by cut length within a tolerance (pure numpy, deterministic).

Grouping rule (greedy from the shortest, anchored): sort the lengths ascending (ties by member
id); a group starts at the shortest length L0 not yet grouped and takes every length L with
``L < L0 + tolerance``; the next group starts at the first length left over.  Every length of a
group lies within ``tolerance`` of the group's *first* length, so a run of lengths that are each
close to their neighbour (1.0, 1.0004, 1.0008, ...) is never chained into one group: the spread
``max - min`` of a group is always below ``tolerance``.  ``tolerance = 0`` groups equal lengths.

Nominal length: a fabricator cuts every member of a group to one length.  We take the centre of
the group's range, ``(min + max) / 2``, which makes the largest error of any member the smallest
possible, below ``tolerance / 2``.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import TrussError


@dataclass(frozen=True)
class Group:
    """One row of the cut list.

    Attributes:
        id: "G01", "G02", ... in order of increasing length.
        length: nominal cut length, (min + max) / 2.
        count: number of members.
        min, max: shortest and longest member cut length in the group.
        total: sum of the members' own cut lengths.
        members: member ids, ascending.
    """
    id: str
    length: float
    count: int
    min: float
    max: float
    total: float
    members: tuple


def group_id(index, group_count):
    """The label of group ``index`` (0-based): "G01".., three digits past 99 groups."""
    width = max(2, len(str(group_count)))
    return f"G{index + 1:0{width}d}"


def group_lengths(lengths, tolerance, ids=None):
    """Group member cut lengths for fabrication.

    Args:
        lengths: (k,) positive cut lengths.
        tolerance: members whose lengths differ by less than this share a group (>= 0).
        ids: (k,) integer member ids (default 0..k-1).

    Returns:
        list[Group] in order of increasing length; the counts add up to k.

    Raises:
        TrussError: a non-finite or non-positive length, a negative tolerance, or ids that do
            not match the lengths.
    """
    lengths = np.asarray(lengths, dtype=np.float64).ravel()
    tolerance = float(tolerance)
    if not np.isfinite(tolerance) or tolerance < 0:
        raise TrussError(f"cut list: group tolerance {tolerance} must be a finite number >= 0")
    ids = (np.arange(len(lengths), dtype=np.int64) if ids is None
           else np.asarray(ids, np.int64).ravel())
    if ids.shape != lengths.shape:
        raise TrussError(f"cut list: {len(ids)} member ids for {len(lengths)} lengths; "
                         "give one id per length")
    bad = np.flatnonzero(~np.isfinite(lengths) | (lengths <= 0))
    if bad.size:
        raise TrussError(f"cut list: member {ids[bad[0]]} has cut length {lengths[bad[0]]}; "
                         "every cut length must be positive and finite")
    order = np.lexsort((ids, lengths))
    sorted_lengths, sorted_ids = lengths[order], ids[order]
    bounds = _group_bounds(sorted_lengths, tolerance)
    groups = []
    for index, (first, last) in enumerate(zip(bounds[:-1], bounds[1:])):
        chunk = sorted_lengths[first:last]
        low, high = float(chunk[0]), float(chunk[-1])
        groups.append(Group(id=group_id(index, len(bounds) - 1), length=0.5 * (low + high),
                            count=int(last - first), min=low, max=high,
                            total=float(chunk.sum()),
                            members=tuple(int(i) for i in np.sort(sorted_ids[first:last]))))
    return groups


COARSE_GROUPING = 0.05   # a tolerance above this fraction of the median length hides real spread


def coarse_grouping(lengths, tolerance, key="truss.group_tolerance", units=""):
    """A warning (str) when the group tolerance is a large part of the members' length (a model
    drawn in the wrong unit, say): members that differ by up to that much would be cut to one
    length.  None otherwise.  `key` names the setting, `units` follows the numbers."""
    lengths = np.asarray(lengths, dtype=np.float64)
    if not len(lengths) or not tolerance > 0:
        return None
    median = float(np.median(lengths))
    if not tolerance > COARSE_GROUPING * median:
        return None
    unit = f" {units}" if units else ""
    percent = 100 * tolerance / median
    shown = f"{percent:.0f}" if percent < 1e6 else f"{percent:.3g}"   # never 300 digits
    return (f"{key} {tolerance:g}{unit} is {shown} % of the median "
            f"member length {median:.4g}{unit}: members differing by that much share a "
            f"cut-list group; lower {key}")


def _group_bounds(sorted_lengths, tolerance):
    """(g+1,) start offsets of the groups in ``sorted_lengths`` (one step per group)."""
    bounds, start, count = [0], 0, len(sorted_lengths)
    while start < count:
        anchor = sorted_lengths[start]
        stop = int(np.searchsorted(sorted_lengths, anchor + tolerance, side="left"))
        # tolerance 0 (or below round-off): the anchor's equal lengths still belong to it
        stop = max(stop, int(np.searchsorted(sorted_lengths, anchor, side="right")))
        bounds.append(stop)
        start = stop
    return np.asarray(bounds, dtype=np.int64)


def group_index(groups, member_count):
    """(member_count,) int64: the index into ``groups`` of every member id 0..member_count-1.

    Raises:
        TrussError: a member id outside 0..member_count-1 or in no group.
    """
    index = np.full(member_count, -1, dtype=np.int64)
    for g, group in enumerate(groups):
        members = np.asarray(group.members, dtype=np.int64)
        if members.size and (members.min() < 0 or members.max() >= member_count):
            raise TrussError(f"cut list: group {group.id} names a member outside "
                             f"0..{member_count - 1}; regroup the current members")
        index[members] = g
    missing = np.flatnonzero(index < 0)
    if missing.size:
        raise TrussError(f"cut list: member {missing[0]} is in no group; regroup all members")
    return index
