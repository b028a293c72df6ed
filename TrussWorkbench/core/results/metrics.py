"""Measurements of an evolved mesh for the report (docs/spec.md, "The report").

Shapes: ``V`` (n, 3) float64, ``F`` (m, 3) int64, ``E`` (e, 2) int64 mesh edges (members).
A network is a ``CurveNetwork``: its flat arrays ``nodes`` (N,), ``offsets`` (c+1,), ``closed``
(c,), ``side`` (c,) and its ``curves`` (for the family names) are all that is read here.
"""

import numpy as np

from .cutlist import group_lengths
from ..catalog import MODES
from ..mesh.operators import barycentric_areas, cotangent_laplacian, edge_lengths, total_area

# --------------------------------------------------------------------------- members


def length_groups(lengths, tolerance):
    """Members grouped by length with the cut list's rule (``cutlist.group_lengths``: a group
    starts at the shortest ungrouped length L0 and takes every L < L0 + tolerance).

    Returns:
        list of dicts {length (nominal), count, min, max} ordered by length.
    """
    return [{"length": g.length, "count": g.count, "min": g.min, "max": g.max}
            for g in group_lengths(np.asarray(lengths, dtype=np.float64), tolerance)]


def equal_fraction(groups, count=None):
    """Share of members in the largest length group (the paper's 200 of 438 = 45.66 %)."""
    total = count if count is not None else sum(g["count"] for g in groups)
    if total == 0:
        return 0.0
    return max(g["count"] for g in groups) / total


def member_statistics(V, E, tolerance):
    """The report's "members" dict: count, distinct_lengths, equal_fraction, groups."""
    lengths = edge_lengths(V, E)              # a truss member per mesh edge
    groups = length_groups(lengths, tolerance)
    return {"count": int(len(lengths)), "distinct_lengths": len(groups),
            "equal_fraction": float(equal_fraction(groups, len(lengths))), "groups": groups}


# --------------------------------------------------------------------------- curve families


def curve_segments(network):
    """All segments of all curves of a network at once.

    Returns:
        dict of arrays over the S segments: ``start``, ``end`` (vertex ids), ``curve`` (curve
        index), ``position`` (0-based index of the segment along its curve), ``count`` (number
        of segments of its curve).
    """
    nodes = np.asarray(network.nodes, dtype=np.int64)
    offsets = np.asarray(network.offsets, dtype=np.int64)
    closed = np.asarray(network.closed, dtype=bool)
    sizes = np.diff(offsets)
    seg_per_curve = np.where(closed, sizes, sizes - 1)
    curve = np.repeat(np.arange(len(sizes)), seg_per_curve)
    seg_offsets = np.concatenate([[0], np.cumsum(seg_per_curve)])
    position = np.arange(len(curve)) - seg_offsets[curve]
    first = offsets[curve] + position
    # The closing segment of a closed curve wraps around to the curve's first node.
    second = np.where(position + 1 < sizes[curve], first + 1, offsets[curve])
    return {"start": nodes[first], "end": nodes[second], "curve": curve, "position": position,
            "count": seg_per_curve[curve]}


def is_length_controlled(segments, network):
    """(S,) True on the segments whose length eq. 31 prescribes: the inner segments
    h_1 .. h_(np-2) of an open inner curve.  Curves on a
    boundary side have a fixed total length and closed curves have no ends: both are only
    made uniform (eq. 32), as in redistribution.CurveSweep."""
    closed = np.asarray(network.closed, dtype=bool)[segments["curve"]]
    on_side = np.asarray(network.side)[segments["curve"]] >= 0
    inner = (segments["position"] >= 1) & (segments["position"] <= segments["count"] - 2)
    return ~on_side & ~closed & inner


def family_statistics(network, V, mode, target=None):
    """The report's "families" rows, one per family of the network, in first-seen order.

    Args:
        network: a CurveNetwork.
        V: (n, 3) vertex positions (same units as target).
        mode: a catalog.MODES name ("length" | "uniform" | "none").
        target: the prescribed member length (mode "length").

    Returns:
        list of dicts {name, members, target, min, max, mean, max_rel_dev}.  For "length" the
        members are the length-controlled segments (inner segments of inner curves, eq. 31)
        with ``max_rel_dev = max |h - target| / target``; a family on the boundary and every
        family in "uniform"/"none" mode counts all its segments, ``target`` None and
        ``max_rel_dev`` the largest |h - mean of its curve| / mean of its curve.
    """
    segments = curve_segments(network)
    h = np.linalg.norm(np.asarray(V)[segments["end"]] - np.asarray(V)[segments["start"]], axis=1)
    curves = network.curves
    names = [c.family for c in curves]
    family_of_curve = np.array([names.index(name) for name in names], dtype=np.int64)
    prescribes = MODES[mode].length
    controlled = is_length_controlled(segments, network) if prescribes else None
    curve_count = len(curves)
    curve_mean = (np.bincount(segments["curve"], weights=h, minlength=curve_count)
                  / np.maximum(np.bincount(segments["curve"], minlength=curve_count), 1))
    rows = []
    for family_index in sorted(set(family_of_curve.tolist())):
        in_family = family_of_curve[segments["curve"]] == family_index
        name = names[family_index]
        if prescribes and target is not None and (in_family & controlled).any():
            chosen = in_family & controlled
            values = h[chosen]
            row_target = float(target)
            deviation = np.abs(values - target) / target
        else:
            chosen = in_family
            values = h[chosen]
            row_target = None
            mean = curve_mean[segments["curve"][chosen]]
            deviation = np.abs(values - mean) / np.where(mean > 0, mean, 1.0)
        if values.size == 0:
            continue
        rows.append({"name": name, "members": int(values.size), "target": row_target,
                     "min": float(values.min()), "max": float(values.max()),
                     "mean": float(values.mean()), "max_rel_dev": float(deviation.max())})
    return rows


# --------------------------------------------------------------------------- surface


def mean_curvature_norms(V, F):
    """(n,) |H| = |L V / M| at every vertex (meaningful at interior vertices only)."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    areas = barycentric_areas(V, F)
    hn = -(cotangent_laplacian(V, F) @ V) / np.where(areas > 0, areas, 1.0)[:, None]
    return np.linalg.norm(hn, axis=1)


def interior_mask(n, F):
    """(n,) True on vertices that touch no boundary edge."""
    F = np.asarray(F, dtype=np.int64)
    directed = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    key = np.sort(directed, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = key[counts[inverse.ravel()] == 1]
    mask = np.ones(n, dtype=bool)
    mask[boundary.ravel()] = False
    return mask


def surface_statistics(V, F, reference=None, interior=None):
    """The report's "surface" dict.

    Args:
        V, F: the evolved mesh.
        reference: a ReferenceSurface to measure the distance to (static remeshing, or a
            fine reference minimal surface), or None (distance reported as 0.0).
        interior: (n,) bool mask of the vertices where the mean curvature is measured; by
            default the vertices off the boundary.

    Returns:
        {"area", "max_abs_mean_curvature", "max_distance_to_reference"} (floats, finite).
    """
    V = np.asarray(V, dtype=np.float64)
    if interior is None:
        interior = interior_mask(len(V), F)
    curvature = mean_curvature_norms(V, F)[interior]
    distance = 0.0
    if reference is not None:
        distance = float(reference.project(V)[2].max())
    return {"area": total_area(V, F),
            "max_abs_mean_curvature": float(curvature.max()) if curvature.size else 0.0,
            "max_distance_to_reference": distance}
