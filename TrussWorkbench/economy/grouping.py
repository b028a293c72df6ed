"""Grouping member lengths: exact optimal 1-D k-means and the fewest +-tolerance windows.

Both work on sorted values: an optimal 1-D k-means partition is contiguous in sorted order
(two clusters that interleave can swap their crossing points and lower the sum of squares), so
the dynamic programme over contiguous segments is exact (Wang and Song, Ckmeans.1d.dp, 2011).
"""

import numpy as np


def kmeans_1d(values, k, weights=None):
    """Optimal weighted 1-D k-means by dynamic programming over sorted values.

    Args:
        values: (n,) finite numbers.
        k: clusters, k >= 1 (at most n are made).
        weights: (n,) positive weights (default ones).

    Returns:
        labels: (n,) int64 cluster of each value, clusters numbered by increasing centre.
        centres: (k',) weighted means, increasing (k' = min(k, n)).
        cost: the weighted sum of squared distances to the centres (the minimum).

    D[l, j] = min over i of D[l-1, i-1] + sse(i..j).  The best start i of the last cluster is
    nondecreasing in j (the sum of squares over segments satisfies the quadrangle inequality),
    so each level is solved by divide and conquer: O(k n log n), every recursion depth at once
    in numpy.
    """
    values = np.asarray(values, dtype=np.float64).ravel()
    n = len(values)
    weights = np.ones(n) if weights is None else np.asarray(weights, dtype=np.float64).ravel()
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0), 0.0
    k = int(max(1, min(k, n)))
    order = np.argsort(values, kind="stable")
    x, w = values[order], weights[order]
    W = np.concatenate([[0.0], np.cumsum(w)])
    S = np.concatenate([[0.0], np.cumsum(w * x)])
    Q = np.concatenate([[0.0], np.cumsum(w * x * x)])
    # shifting by the mean keeps Q - S^2 / W free of cancellation
    shift = float(np.sum(w * x) / np.sum(w))
    S = np.concatenate([[0.0], np.cumsum(w * (x - shift))])
    Q = np.concatenate([[0.0], np.cumsum(w * (x - shift) ** 2)])

    def sse(i, j):
        s = S[j + 1] - S[i]
        return np.maximum(Q[j + 1] - Q[i] - s * s / (W[j + 1] - W[i]), 0.0)

    best = sse(np.zeros(n, np.int64), np.arange(n))
    starts = np.zeros((k, n), dtype=np.int64)
    for level in range(1, k):
        previous = np.concatenate([[np.inf], best[:-1]])   # previous[i] = best[i - 1]
        previous[:level] = np.inf                          # earlier clusters need one value each
        starts[level], best = _monotone_argmin(previous, sse, n, level)
    labels_sorted = np.empty(n, dtype=np.int64)
    end = n - 1
    for level in range(k - 1, -1, -1):
        start = starts[level, end] if level else 0
        labels_sorted[start:end + 1] = level
        end = start - 1
    labels = np.empty(n, dtype=np.int64)
    labels[order] = labels_sorted
    centres = (np.bincount(labels, weights=weights * values, minlength=k)
               / np.bincount(labels, weights=weights, minlength=k))
    cost = float(np.sum(weights * (values - centres[labels]) ** 2))
    return labels, centres, cost


def _monotone_argmin(previous, sse, n, level):
    """For every j: the smallest i in [level, j] minimising previous[i] + sse(i, j), and the
    minimum; i is nondecreasing in j, so each j's search is bounded by its neighbours'."""
    start = np.zeros(n, dtype=np.int64)
    value = np.full(n, np.inf)
    # pending intervals: j in [j_lo, j_hi], i in [i_lo, i_hi]
    j_lo, j_hi = np.array([level]), np.array([n - 1])
    i_lo, i_hi = np.array([level]), np.array([n - 1])
    while j_lo.size:
        mid = (j_lo + j_hi) // 2
        top = np.minimum(i_hi, mid)
        counts = top - i_lo + 1
        owner = np.repeat(np.arange(len(mid)), counts)
        i = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts) + \
            np.repeat(i_lo, counts)
        j = mid[owner]
        cost = previous[i] + sse(i, j)
        first = np.cumsum(counts) - counts
        minimum = np.minimum.reduceat(cost, first)
        hit = np.flatnonzero(cost <= minimum[owner])
        _, position = np.unique(owner[hit], return_index=True)
        chosen = i[hit[position]]
        start[mid], value[mid] = chosen, minimum
        left = mid > j_lo
        right = mid < j_hi
        j_lo, j_hi, i_lo, i_hi = (np.concatenate([j_lo[left], mid[right] + 1]),
                                  np.concatenate([mid[left] - 1, j_hi[right]]),
                                  np.concatenate([i_lo[left], chosen[right]]),
                                  np.concatenate([chosen[left], i_hi[right]]))
    return start, value


def fewest_windows(values, tolerance):
    """The fewest groups in which every value lies within +-tolerance of its group's centre.

    Greedy from the smallest value: a window [v0, v0 + 2 tolerance] takes every value in it and
    the next window starts at the first value left over.  Greedy is optimal for covering points
    on a line with intervals of one width (any cover needs a window at the smallest value; the
    greedy one reaches furthest), so the count is the minimum.

    Args:
        values: (n,) numbers.
        tolerance: half the window, >= 0.

    Returns:
        labels: (n,) int64 group of each value, by increasing length.
        centres: (g,) the midpoints (min + max) / 2 of each group.
    """
    values = np.asarray(values, dtype=np.float64).ravel()
    order = np.argsort(values, kind="stable")
    x = values[order]
    labels_sorted = np.empty(len(x), dtype=np.int64)
    centres, start, group = [], 0, 0
    while start < len(x):
        stop = int(np.searchsorted(x, x[start] + 2.0 * tolerance, side="right"))
        labels_sorted[start:stop] = group
        centres.append(0.5 * (x[start] + x[stop - 1]))
        start, group = stop, group + 1
    labels = np.empty(len(x), dtype=np.int64)
    labels[order] = labels_sorted
    return labels, np.asarray(centres)


def window_deviation(values, labels, k=None):
    """(g,) centres (min + max) / 2 of each labelled group (nan for an empty one) and the
    largest |value - centre|."""
    values = np.asarray(values, dtype=np.float64)
    labels = np.asarray(labels, dtype=np.int64)
    k = int(labels.max()) + 1 if k is None else k
    low = np.full(k, np.inf)
    high = np.full(k, -np.inf)
    np.minimum.at(low, labels, values)
    np.maximum.at(high, labels, values)
    with np.errstate(invalid="ignore"):
        centres = 0.5 * (low + high)            # nan for a label no value has
    deviation = float(np.max(np.abs(values - centres[labels]))) if len(values) else 0.0
    return centres, deviation

