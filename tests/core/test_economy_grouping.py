"""Grouping for the economy step: exact 1-D k-means (against brute force) and the fewest
+-tolerance windows (against a dynamic programme over contiguous groups)."""

import itertools

import numpy as np
import pytest

from TrussWorkbench.economy.grouping import fewest_windows, kmeans_1d, window_deviation


def brute_force_kmeans(values, k, weights):
    """The least weighted sum of squares over every assignment of the values to k labels."""
    best = np.inf
    for labels in itertools.product(range(k), repeat=len(values)):
        labels = np.array(labels)
        cost = 0.0
        for g in range(k):
            mine = labels == g
            if mine.any():
                mean = np.sum(weights[mine] * values[mine]) / weights[mine].sum()
                cost += np.sum(weights[mine] * (values[mine] - mean) ** 2)
        best = min(best, cost)
    return best


def test_kmeans_hand_case():
    # two clusters {1, 2, 3} and {10, 11, 12}: centres 2 and 11, cost 2 + 2
    labels, centres, cost = kmeans_1d([10.0, 1.0, 12.0, 2.0, 11.0, 3.0], 2)
    assert labels.tolist() == [1, 0, 1, 0, 1, 0]
    assert centres.tolist() == [2.0, 11.0]
    assert cost == pytest.approx(4.0, abs=1e-12)


def test_kmeans_weighted_hand_case():
    # weights 3 at 0 and 1 at 4 in one cluster: mean 1, cost 3*1 + 1*9 = 12; with k = 2 the
    # heavy point pulls nothing: cost 0
    _, centres, cost = kmeans_1d([0.0, 4.0], 1, weights=[3.0, 1.0])
    assert centres[0] == pytest.approx(1.0) and cost == pytest.approx(12.0)
    assert kmeans_1d([0.0, 4.0], 2, weights=[3.0, 1.0])[2] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("seed", range(40))
def test_kmeans_is_optimal_against_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    k = int(rng.integers(1, 4))
    values = rng.random(n)
    if seed % 3 == 0:
        values = np.round(values, 1)           # repeated values
    weights = rng.random(n) + 0.1
    labels, centres, cost = kmeans_1d(values, k, weights)
    assert cost == pytest.approx(brute_force_kmeans(values, k, weights), abs=1e-12)
    # the labels and centres are the ones that give that cost
    recomputed = sum(np.sum(weights[labels == g] * (values[labels == g] - c) ** 2)
                     for g, c in enumerate(centres))
    assert recomputed == pytest.approx(cost, abs=1e-12)
    assert np.all(np.diff(centres) > 0)


def fewest_by_dynamic_programme(values, tolerance):
    """min groups over contiguous groups of the sorted values with spread <= 2 tolerance."""
    x = np.sort(values)
    best = [0] + [np.inf] * len(x)
    for j in range(1, len(x) + 1):
        for i in range(j):
            if x[j - 1] - x[i] <= 2 * tolerance:
                best[j] = min(best[j], best[i] + 1)
    return best[-1]


def test_fewest_windows_hand_case():
    # window 5: [1000, 1004] then 1006 starts a group that reaches 1011
    labels, centres = fewest_windows([1006.0, 1000.0, 1011.0, 1004.0], 2.5)
    assert labels.tolist() == [1, 0, 1, 0]
    assert centres.tolist() == [1002.0, 1008.5]


@pytest.mark.parametrize("seed", range(20))
def test_fewest_windows_is_the_minimum(seed):
    rng = np.random.default_rng(100 + seed)
    values = rng.uniform(0.0, 10.0, int(rng.integers(1, 30)))
    tolerance = float(rng.uniform(0.05, 1.0))
    labels, centres = fewest_windows(values, tolerance)
    assert len(centres) == fewest_by_dynamic_programme(values, tolerance)
    assert np.abs(values - centres[labels]).max() <= tolerance + 1e-12


def test_window_deviation():
    centres, deviation = window_deviation([1.0, 1.4, 3.0, 3.1], [0, 0, 1, 1])
    assert centres == pytest.approx([1.2, 3.05])
    assert deviation == pytest.approx(0.2)
