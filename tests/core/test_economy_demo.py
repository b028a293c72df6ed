"""The economy step on the demo (examples/demo-economy.toml: Example 2 at 10 m, +-2.5 mm,
nodes within 5 mm): at most 24 cut-list groups, and every claim checked again from the node
coordinates.  One solve for the module (about 5-10 s here)."""

import os

import numpy as np
import pytest

from TrussWorkbench.core.results.cutlist import group_lengths
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.core.mesh.projection import ReferenceSurface
from TrussWorkbench.economy import geometry
from TrussWorkbench.economy.optimise import EconomySettings
from TrussWorkbench.economy.step import economise_solution, prescribed_members, solver_for
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def runs():
    spec = load_spec(os.path.join(ROOT, "examples", "demo-economy.toml"))
    form_found = solve_spec(spec)
    economised, result = economise_solution(form_found)
    return spec, form_found, economised, result


def lengths(V, edges):
    return np.linalg.norm(V[edges[:, 1]] - V[edges[:, 0]], axis=1)


def test_the_demo_reaches_at_most_24_groups(runs):
    spec, form_found, economised, result = runs
    assert result.met and result.groups_before == 39
    assert result.groups_after <= 24
    report = economised.report["economy"]
    assert report["groups_after"] == result.groups_after and report["met"] is True
    # the cut list of the moved nodes (greedy 5 mm windows, core/results/cutlist.py) agrees
    moved = lengths(economised.V, economised.edges)
    assert len(group_lengths(moved, spec.truss.group_tolerance)) <= result.groups_after
    assert economised.report["members"]["distinct_lengths"] <= result.groups_after


def test_every_member_within_the_tolerance_of_its_group(runs):
    spec, form_found, economised, result = runs
    L = lengths(economised.V, economised.edges)
    tolerance = spec.economy.tolerance
    for group in range(result.groups_after):
        own = L[result.labels == group]
        assert own.size
        assert np.abs(own - 0.5 * (own.min() + own.max())).max() <= tolerance
    assert result.max_member_deviation <= tolerance


def test_prescribed_members_stay_in_one_group_cut_to_their_length(runs):
    spec, form_found, economised, result = runs
    prescribed = prescribed_members(form_found.network, form_found.edges, "length")
    assert prescribed.sum() == 200
    assert len(set(result.labels[prescribed].tolist())) == 1
    L = lengths(economised.V, economised.edges)
    group = result.labels == result.labels[prescribed][0]
    assert np.abs(L[group] - spec.redistribution.length).max() <= spec.economy.tolerance


def test_nodes_within_the_shape_limit_and_sliders_on_their_sides(runs):
    spec, form_found, economised, result = runs
    patch = form_found.patch
    inner = patch.vertex_side == -1
    surface = ReferenceSurface(form_found.V, form_found.F)
    distance = surface.project(economised.V[inner])[2]
    assert distance.max() <= spec.economy.max_shape_change
    assert distance.max() == pytest.approx(result.max_node_distance, rel=1e-9)
    corners = patch.vertex_side == -2
    assert np.array_equal(economised.V[corners], form_found.V[corners])
    for index, side in enumerate(patch.sides):
        mine = patch.vertex_side == index
        samples, _ = side.points_at_fractions(np.linspace(0, 1, 40001))
        gap = np.linalg.norm(economised.V[mine, None] - samples[None], axis=2).min(axis=1)
        assert gap.max() < side.length / 40000


def test_no_triangle_flipped_and_the_symmetry_kept(runs):
    spec, form_found, economised, result = runs
    before = geometry.face_normals(form_found.V, form_found.F)
    after = geometry.face_normals(economised.V, economised.F)
    assert np.einsum("ij,ij->i", before, after).min() > 0.9
    assert result.flipped == 0 and result.smallest_angle > 20.0
    # the demo's mirror plane x = 5 (sides 2 and 4 mirror each other): node images match
    V = economised.V
    mirrored = V * [-1, 1, 1] + [10.0, 0, 0]
    from scipy.spatial import cKDTree
    assert cKDTree(V).query(mirrored)[0].max() < 1e-6


def test_a_number_of_groups_that_cannot_be_met_is_reported_not_met(runs):
    spec, form_found, economised, result = runs
    settings = EconomySettings(max_groups=5, tolerance=0.0025, max_shape_change=0.0)
    solver = solver_for(form_found.V, form_found.F, form_found.edges, settings,
                        form_found.patch, form_found.network, "length")
    failed = solver.run()
    assert not failed.met
    assert failed.groups_after == 5 and failed.target == 5
    # the deviation reached is reported, and it is true of the geometry returned
    assert failed.max_member_deviation > 0.0025
    L = lengths(failed.V, form_found.edges)
    deviation = max(np.abs(L[failed.labels == g] - failed.centres[g]).max() for g in range(5))
    assert deviation == pytest.approx(failed.max_member_deviation, rel=1e-9)
    assert failed.report()["met"] is False
