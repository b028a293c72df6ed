"""The report dict: the keys of docs/spec.md ("The report"), hand-computed numbers, and a non-finite
number anywhere is a SolverError rather than a silently written report."""

import json
import math

import numpy as np
import pytest

from TrussWorkbench.core.errors import SolverError
from TrussWorkbench.core.results.report import (build_report, check_finite, missed_targets,
                                                to_json_ready)

# A 2 x 1 rectangle of two unit squares, each split by a diagonal: 6 vertices, 4 faces,
# 9 edges (7 of length 1, 2 of length sqrt 2), area 2, vertex 1 and 4 on the long sides.
V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], dtype=float)
F = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]], dtype=np.int64)
E = np.array(sorted({tuple(sorted((int(f[a]), int(f[b])))) for f in F
                     for a, b in ((0, 1), (1, 2), (2, 0))}), dtype=np.int64)


def report(**changes):
    arguments = dict(name="rect", units="cm", V=V, F=F, edges=E, network=None, mode="none",
                     target=None, group_tolerance=0.01, steps=10, seconds=0.5)
    arguments.update(changes)
    return build_report(**arguments)


def test_keys_and_hand_computed_numbers():
    r = report()
    assert set(r) >= {"mesh", "members", "families", "surface", "solver", "warnings", "units"}
    assert r["mesh"] == {"vertices": 6, "faces": 4, "edges": 9}
    members = r["members"]
    assert members["count"] == 9 and members["distinct_lengths"] == 2
    assert members["equal_fraction"] == pytest.approx(7 / 9)
    (short, long_) = members["groups"]
    assert (short["count"], long_["count"]) == (7, 2)
    assert short["length"] == pytest.approx(1.0) and long_["length"] == pytest.approx(math.sqrt(2))
    assert set(short) >= {"length", "count", "min", "max"}
    assert r["surface"]["area"] == pytest.approx(2.0)
    # A flat mesh: zero mean curvature (no interior vertex here, so nothing to measure).
    assert r["surface"]["max_abs_mean_curvature"] == pytest.approx(0.0, abs=1e-12)
    assert r["surface"]["max_distance_to_reference"] == 0.0
    assert r["solver"] == {"steps": 10, "seconds": 0.5, "seconds_per_step": 0.05}
    assert r["families"] == [] and r["warnings"] == [] and r["units"] == "cm"
    json.dumps(to_json_ready(r), allow_nan=False)


def test_lengths_scale_with_the_units():
    small, big = report(), report(V=V * 1000.0, group_tolerance=10.0, units="mm")
    for a, b in zip(small["members"]["groups"], big["members"]["groups"]):
        assert b["length"] == pytest.approx(1000.0 * a["length"], rel=1e-12)
    assert big["surface"]["area"] == pytest.approx(1e6 * small["surface"]["area"], rel=1e-12)


def test_solver_warnings_pass_through_and_extra_keys():
    r = report(warnings=["a triangle flipped and was recovered"], extra={"model": "static"})
    assert r["warnings"] == ["a triangle flipped and was recovered"] and r["model"] == "static"


def test_a_group_tolerance_near_the_member_length_is_a_warning():
    """Members of 1 and sqrt 2 (median 1): a tolerance of 0.5 would put them in one group
    (50 % of the median); 0.05 is the edge (5 %, no warning), 0.0501 warns."""
    r = report(group_tolerance=0.5)
    assert r["members"]["distinct_lengths"] == 1
    assert r["warnings"] == [
        "truss.group_tolerance 0.5 cm is 50 % of the median member length 1 cm: members "
        "differing by that much share a cut-list group; lower truss.group_tolerance"]
    assert report(group_tolerance=0.05)["warnings"] == []
    assert len(report(group_tolerance=0.0501)["warnings"]) == 1


def test_a_nan_anywhere_is_a_solver_error():
    bad = V.copy()
    bad[4, 2] = np.nan
    with pytest.raises(SolverError, match="non-finite"):
        report(V=bad)
    with pytest.raises(SolverError, match=r"report\.solver\.seconds is inf"):
        report(seconds=math.inf)
    with pytest.raises(SolverError, match=r"report\.a\[1\]\.b is nan"):
        check_finite({"a": [1.0, {"b": float("nan")}]})
    with pytest.raises(SolverError, match="unexpected ndarray"):
        check_finite({"a": np.zeros(2)})
    check_finite({"a": [1, 2.5, None, "x", True, np.float64(3.0), np.int64(4)]})


def test_missed_targets_name_the_family():
    rows = [{"name": "diagonals", "members": 200, "target": 0.1, "min": 0.0999, "max": 0.1001,
             "mean": 0.1, "max_rel_dev": 0.001},
            {"name": "antidiagonals", "members": 50, "target": 0.1, "min": 0.08, "max": 0.1,
             "mean": 0.095, "max_rel_dev": 0.2},
            {"name": "boundary", "members": 34, "target": None, "min": 0.1, "max": 0.13,
             "mean": 0.11, "max_rel_dev": 0.05}]
    messages = missed_targets(rows, "length")
    assert len(messages) == 2
    assert "lengths not reached: family 'antidiagonals'" in messages[0] and "20.00 %" in messages[0]
    assert "members not uniform: family 'boundary'" in messages[1]
    assert missed_targets(rows[:1], "length") == []
