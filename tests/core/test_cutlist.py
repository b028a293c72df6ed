"""Cut-list grouping: counts, the no-chaining rule, nominal lengths, determinism, errors."""

import numpy as np
import pytest

from TrussWorkbench.core.results.cutlist import group_index, group_lengths
from TrussWorkbench.core.errors import TrussError


def test_chain_of_near_lengths_is_not_merged_into_one_group():
    # each length is 0.0004 from its neighbour, under the tolerance 0.0005, but the chain
    # spans 0.0076: a single-linkage rule would put all twenty into one group
    lengths = 1.0 + 0.0004 * np.arange(20)
    groups = group_lengths(lengths, 0.0005)
    assert len(groups) == 10
    assert [g.members for g in groups] == [(2 * i, 2 * i + 1) for i in range(10)]
    assert all(g.max - g.min < 0.0005 for g in groups)


def test_every_group_spans_less_than_the_tolerance_and_counts_add_up():
    rng = np.random.default_rng(7)
    lengths = rng.uniform(900.0, 1400.0, 777)
    tolerance = 2.5
    groups = group_lengths(lengths, tolerance)
    assert sum(g.count for g in groups) == len(lengths)
    members = np.concatenate([g.members for g in groups])
    assert np.array_equal(np.sort(members), np.arange(len(lengths)))
    for g in groups:
        own = lengths[list(g.members)]
        assert g.count == len(own)
        assert g.min == own.min() and g.max == own.max()
        assert g.max - g.min < tolerance
        assert g.length == pytest.approx(0.5 * (own.min() + own.max()), rel=1e-15)
        assert np.abs(own - g.length).max() < tolerance / 2
        assert g.total == pytest.approx(own.sum(), rel=1e-12)
        assert list(g.members) == sorted(g.members)
    # groups are ordered by length and the next group starts beyond the previous anchor's reach
    for previous, following in zip(groups[:-1], groups[1:]):
        assert following.min >= previous.min + tolerance


def test_greedy_anchor_rule_on_hand_made_lengths():
    lengths = [3.0, 1.0, 1.2, 2.05, 1.9, 1.45, 2.0]
    groups = group_lengths(lengths, 0.5)
    # 1.0 takes 1.2 and 1.45 (< 1.5); 1.9 takes 2.0 and 2.05 (< 2.4); 3.0 alone
    assert [g.members for g in groups] == [(1, 2, 5), (3, 4, 6), (0,)]
    assert [g.id for g in groups] == ["G01", "G02", "G03"]
    first = groups[0]
    assert (first.id, first.count, first.min, first.max) == ("G01", 3, 1.0, 1.45)
    assert first.length == pytest.approx(1.225, abs=1e-15)
    assert first.total == pytest.approx(3.65, abs=1e-14)
    assert groups[1].length == pytest.approx(1.975, abs=1e-15)


def test_zero_tolerance_groups_equal_lengths_only():
    groups = group_lengths([2.0, 1.0, 2.0, 1.0 + 1e-12], 0.0)
    assert [(g.length, g.members) for g in groups] == [(1.0, (1,)), (1.0 + 1e-12, (3,)),
                                                       (2.0, (0, 2))]


def test_grouping_does_not_depend_on_input_order():
    rng = np.random.default_rng(3)
    lengths = np.round(rng.uniform(1.0, 2.0, 300), 3)
    ids = np.arange(300) * 3 + 5
    permutation = rng.permutation(300)
    first = group_lengths(lengths, 0.01, ids)
    second = group_lengths(lengths[permutation], 0.01, ids[permutation])
    assert first == second


def test_group_ids_widen_past_99_groups():
    groups = group_lengths(np.arange(1, 121, dtype=float), 0.5)
    assert len(groups) == 120
    assert groups[0].id == "G001" and groups[-1].id == "G120"


def test_group_index_maps_every_member_to_its_group():
    lengths = np.array([1.0, 5.0, 1.1, 5.05, 9.0])
    groups = group_lengths(lengths, 0.2)
    index = group_index(groups, len(lengths))
    assert index.tolist() == [0, 1, 0, 1, 2]
    with pytest.raises(TrussError, match="member 4 is in no group"):
        group_index(groups[:2], len(lengths))


@pytest.mark.parametrize("lengths, tolerance, message", [
    ([1.0, -2.0], 0.1, "member 1 has cut length -2.0"),
    ([1.0, float("nan")], 0.1, "member 1 has cut length nan"),
    ([1.0, 0.0], 0.1, "member 1 has cut length 0.0"),
    ([1.0], -0.1, "tolerance -0.1"),
])
def test_bad_lengths_and_tolerances_raise(lengths, tolerance, message):
    with pytest.raises(TrussError, match=message):
        group_lengths(lengths, tolerance)
