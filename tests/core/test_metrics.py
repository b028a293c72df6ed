"""Report metrics against hand computations on a flat grid and a cylinder."""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.bezier import BezierSurface, bezier_patch, grid_faces
from TrussWorkbench.core.results.metrics import (curve_segments, equal_fraction, family_statistics,
                                         length_groups, member_statistics,
                                         mean_curvature_norms, surface_statistics)
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.mesh.operators import edge_lengths
from TrussWorkbench.core.mesh.projection import ReferenceSurface


def test_member_lengths_by_hand():
    V = np.array([[0, 0, 0], [3, 4, 0], [3, 4, 12.0]])
    E = np.array([[0, 1], [1, 2], [0, 2]])
    np.testing.assert_allclose(edge_lengths(V, E), [5, 12, 13])


def test_length_groups_follow_the_cut_list_rule():
    groups = length_groups([2.0003, 1.0, 1.0011, 2.0, 1.0004], 5e-4)
    assert [g["count"] for g in groups] == [2, 1, 2]
    assert groups[0]["min"] == 1.0 and groups[0]["max"] == 1.0004
    assert groups[0]["length"] == pytest.approx(1.0002)
    assert equal_fraction(groups) == pytest.approx(0.4)


def test_member_statistics_of_a_unit_square_split_once():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]])
    E = np.array([[0, 1], [1, 2], [2, 3], [0, 3], [0, 2]])
    stats = member_statistics(V, E, 1e-6)
    assert stats["count"] == 5 and stats["distinct_lengths"] == 2
    assert stats["equal_fraction"] == pytest.approx(0.8)
    assert stats["groups"][1]["length"] == pytest.approx(np.sqrt(2))


def plane_patch():
    """A 2 x 1 plane as a bilinear Bezier patch, 4 x 4 grid: rows 0.5, columns 0.25 apart."""
    net = [[[0, 0, 0], [0, 1, 0]], [[2, 0, 0], [2, 1, 0.0]]]
    patch, reference = bezier_patch(BezierSurface(net), (4, 4), "grid", refine=2)
    return patch, reference


def moved_centre(patch):
    V = patch.mesh.V.copy()
    centre = int(np.flatnonzero(np.all(np.isclose(patch.uv, 0.5), axis=1))[0])
    V[centre, 0] += 0.1
    return V


def test_curve_segments_cover_every_segment_once():
    patch, _ = plane_patch()
    network = network_from_patch(patch, ["rows", "columns", "boundary"])
    seg = curve_segments(network)
    # 3 rows and 3 columns of 4 segments, boundary 4 sides of 4 segments
    assert len(seg["start"]) == 12 + 12 + 16
    assert (seg["position"] < seg["count"]).all()


def test_family_statistics_in_length_mode_by_hand():
    patch, _ = plane_patch()
    network = network_from_patch(patch, ["rows", "columns", "boundary"])
    rows = {r["name"]: r for r in family_statistics(network, moved_centre(patch), "length", 0.5)}
    # rows (along x, 0.5 apart): inner segments 1 and 2 of 3 rows; the centre row has 0.6, 0.4
    assert rows["rows"]["members"] == 6 and rows["rows"]["target"] == 0.5
    assert rows["rows"]["min"] == pytest.approx(0.4) and rows["rows"]["max"] == pytest.approx(0.6)
    assert rows["rows"]["mean"] == pytest.approx(0.5)
    assert rows["rows"]["max_rel_dev"] == pytest.approx(0.2)
    # columns (along y, 0.25 apart): the centre column's inner segments become hypotenuses
    slanted = np.hypot(0.1, 0.25)
    assert rows["columns"]["members"] == 6
    assert rows["columns"]["max"] == pytest.approx(slanted)
    assert rows["columns"]["max_rel_dev"] == pytest.approx(0.5)      # |0.25 - 0.5| / 0.5
    # the boundary is never length-controlled: uniform within each side
    assert rows["boundary"]["target"] is None and rows["boundary"]["members"] == 16
    assert rows["boundary"]["max_rel_dev"] == pytest.approx(0.0, abs=1e-15)


def test_family_statistics_in_uniform_mode_by_hand():
    patch, _ = plane_patch()
    network = network_from_patch(patch, ["rows", "columns"])
    rows = {r["name"]: r for r in family_statistics(network, moved_centre(patch), "uniform")}
    assert rows["rows"]["members"] == 12 and rows["rows"]["target"] is None
    assert rows["rows"]["max_rel_dev"] == pytest.approx(0.2)    # 0.6 vs the curve mean 0.5
    slanted = np.hypot(0.1, 0.25)
    mean = (0.5 + 2 * slanted) / 4
    assert rows["columns"]["max_rel_dev"] == pytest.approx((slanted - mean) / mean)


def cylinder(radius=1.0, around=96, along=24, height=1.0):
    """An open cylinder strip (a quarter turn) as a structured grid."""
    theta, z = np.meshgrid(np.linspace(0, np.pi / 2, around + 1), np.linspace(0, height,
                                                                              along + 1),
                           indexing="ij")
    V = np.stack([radius * np.cos(theta), radius * np.sin(theta), z], axis=-1).reshape(-1, 3)
    return V, grid_faces(around, along)


def test_mean_curvature_of_a_plane_is_zero_and_of_a_cylinder_is_one_over_r():
    patch, _ = plane_patch()
    stats = surface_statistics(patch.mesh.V, patch.mesh.F)
    assert stats["max_abs_mean_curvature"] < 1e-12
    assert stats["area"] == pytest.approx(2.0)
    V, F = cylinder(radius=2.0)
    H = mean_curvature_norms(V, F)
    stats = surface_statistics(V, F)
    assert stats["max_abs_mean_curvature"] == pytest.approx(0.5, rel=0.02)
    # exact area of the polygonal strip: 96 chords of a quarter circle of radius 2, height 1
    chord = 2 * 2.0 * np.sin(np.pi / 4 / 96)
    assert stats["area"] == pytest.approx(96 * chord * 1.0, rel=1e-12)
    assert H.shape == (len(V),)


def test_distance_to_a_reference_surface():
    patch, (V_ref, F_ref) = plane_patch()
    reference = ReferenceSurface(V_ref, F_ref)
    lifted = patch.mesh.V + np.array([0.0, 0.0, 0.1])
    stats = surface_statistics(lifted, patch.mesh.F, reference=reference)
    assert stats["max_distance_to_reference"] == pytest.approx(0.1, abs=1e-14)
    assert surface_statistics(patch.mesh.V, patch.mesh.F)["max_distance_to_reference"] == 0.0
