"""Patch makers: counts against the paper, Coons surfaces against hand formulas, refinement."""

import math

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import formula_side, polyline_side
from TrussWorkbench.core.errors import MeshError
from TrussWorkbench.core.layouts.patch import (annulus_patch, coarse_vertex_map, diamond_patch,
                                       grid_patch, refine_patch)


def example2_sides():
    return [formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", (0, 1), "gamma1"),
            formula_side("t", "0", "0", (0, 1), "gamma2"),
            formula_side("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)", (0, 1), "gamma3"),
            formula_side("t", "1", "0", (0, 1), "gamma4")]


def quad_sides(p00, p01, p11, p10):
    corners = [p00, p01, p11, p10, p00]
    return [polyline_side([a, b]) for a, b in zip(corners[:-1], corners[1:])]


def catenoid_rings():
    r = math.cosh(1.0)
    return [formula_side(f"{r}*cos(2*pi*t)", f"{r}*sin(2*pi*t)", "-1", (0, 1), "bottom"),
            # clockwise and starting at another angle: reversed, and its seam moved
            formula_side(f"{r}*cos(2*pi*t+1)", f"-{r}*sin(2*pi*t+1)", "1", (0, 1), "top")]


def euler_characteristic(mesh):
    return mesh.vertex_count - len(mesh.edges) + mesh.face_count


def assert_consistently_oriented(mesh):
    F = mesh.F
    directed = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    assert len(np.unique(directed, axis=0)) == len(directed), "a directed edge appears twice"


def test_example2_diamond_lattice_counts():
    patch = diamond_patch(example2_sides(), divisions=(11, 6))
    mesh = patch.mesh
    assert (mesh.vertex_count, len(mesh.edges), mesh.face_count) == (163, 438, 276)
    assert euler_characteristic(mesh) == 1
    loops = mesh.boundary_loops()
    assert [len(loop) for loop in loops] == [48]
    assert len(mesh.boundary_edges) == 48
    assert_consistently_oriented(mesh)
    diagonals = patch.families["diagonals"] + patch.families["antidiagonals"]
    assert len(patch.families["diagonals"]) == 17 and len(patch.families["antidiagonals"]) == 17
    # eq. 31: the members between a curve's second and last-but-one point
    assert sum(max(len(c.vertices) - 3, 0) for c in diagonals) == 200
    assert {c.family for c in diagonals} == {"diagonals", "antidiagonals"}
    assert set(patch.families) == {"diagonals", "antidiagonals", "rows", "boundary"}
    assert patch.topology == "disk" and patch.pattern == "diamond"


def test_example2_extra_nodes_lie_on_the_curved_sides():
    patch = diamond_patch(example2_sides(), divisions=(11, 6))
    boundary = patch.families["boundary"]
    assert [c.side for c in boundary] == [0, 1, 2, 3]
    assert [side.name for side in patch.sides] == ["gamma1", "gamma4", "gamma3", "gamma2"]
    V = patch.mesh.V
    for curve in boundary:
        side = patch.sides[curve.side]
        s = side.arclength(patch.side_parameter[curve.vertices[1:-1]])
        steps = np.diff(np.concatenate([[0.0], s, [side.length]])) / side.length
        if curve.side in (0, 2):            # curved: 12 equal steps (extra nodes at even j)
            np.testing.assert_allclose(steps, np.full(12, 1 / 12), atol=1e-9)
        else:                               # straight: half, ten full diamonds, half
            np.testing.assert_allclose(steps, [1 / 22] + [2 / 22] * 10 + [1 / 22], atol=1e-12)
        np.testing.assert_allclose(V[curve.vertices[[0, -1]]], [side.start, side.end],
                                   atol=1e-15)
    # triangles face up (+z) for this roof-like boundary
    F = patch.mesh.F
    normals = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    assert (normals[:, 2] > 0).all()


def test_boundary_vertices_are_exactly_on_their_sides():
    patch = diamond_patch(example2_sides(), divisions=(5, 3))
    V = patch.mesh.V
    on_side = patch.vertex_side >= 0
    corners = patch.vertex_side == -2
    assert corners.sum() == 4
    assert np.isnan(patch.side_parameter[patch.vertex_side == -1]).all()
    for k, side in enumerate(patch.sides):
        ids = np.flatnonzero(patch.vertex_side == k)
        np.testing.assert_array_equal(side.evaluate(patch.side_parameter[ids]), V[ids])
        corner = np.flatnonzero(corners & np.all(np.abs(V - side.start) < 1e-15, axis=1))
        assert len(corner) == 1 and patch.side_parameter[corner[0]] == side.t0
    assert on_side.sum() + corners.sum() == len(patch.mesh.boundary_edges)
    assert np.array_equal(patch.mesh.boundary_mask, on_side | corners)


def test_coons_of_straight_sides_is_the_bilinear_grid():
    square = grid_patch(quad_sides([0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]), (4, 3))
    np.testing.assert_allclose(square.mesh.V[:, :2], square.uv, atol=1e-15)
    np.testing.assert_array_equal(square.mesh.V[:, 2], 0.0)
    corners = np.array([[0, 0, 0], [0.2, 2, 1], [3, 2.5, -1], [2, -0.5, 0.5]], dtype=float)
    skew = grid_patch(quad_sides(*corners), (5, 4))
    u, v = skew.uv[:, :1], skew.uv[:, 1:]
    bilinear = ((1 - u) * (1 - v) * corners[0] + (1 - u) * v * corners[1] + u * v * corners[2]
                + u * (1 - v) * corners[3])
    np.testing.assert_allclose(skew.mesh.V, bilinear, atol=1e-14)


def test_coons_reproduces_a_sum_of_univariate_functions():
    # z = x^2 + sin(y) on the unit square: the Coons patch (P1 + P2 - P1 P2) is exact for
    # f(x) + g(y), with the sides sampled at equal parameter t = x or y.
    sides = [formula_side("0", "t", "sin(t)", (0, 1)), formula_side("t", "1", "t^2+sin(1)", (0, 1)),
             formula_side("1", "t", "1+sin(t)", (0, 1)), formula_side("t", "0", "t^2", (0, 1))]
    patch = grid_patch(sides, (6, 5), spacing="parameter")
    x, y, z = patch.mesh.V.T
    np.testing.assert_allclose(x, patch.uv[:, 0], atol=1e-15)
    np.testing.assert_allclose(y, patch.uv[:, 1], atol=1e-15)
    np.testing.assert_allclose(z, x ** 2 + np.sin(y), atol=1e-14)


def test_origin_start_and_grid_families():
    sides = example2_sides()
    coons = grid_patch(sides, (4, 3))
    origin = grid_patch(sides, (4, 3), initial="origin")
    inside = coons.vertex_side == -1
    np.testing.assert_array_equal(origin.mesh.V[inside], 0.0)
    np.testing.assert_array_equal(origin.mesh.V[~inside], coons.mesh.V[~inside])
    assert (coons.mesh.vertex_count, coons.mesh.face_count) == (20, 24)
    assert {k: len(v) for k, v in coons.families.items()} == {
        "rows": 2, "columns": 3, "diagonals": 6, "boundary": 4}
    assert_consistently_oriented(coons.mesh)
    assert euler_characteristic(coons.mesh) == 1
    # a row runs from side 1 to side 3, a column from side 4 to side 2
    row = coons.families["rows"][0].vertices
    assert coons.vertex_side[row[0]] == 0 and coons.vertex_side[row[-1]] == 2


def test_annulus_between_catenoid_rings():
    patch = annulus_patch(catenoid_rings(), divisions=(16, 4))
    mesh = patch.mesh
    assert (mesh.vertex_count, mesh.face_count) == (80, 128)
    assert euler_characteristic(mesh) == 0
    assert sorted(len(loop) for loop in mesh.boundary_loops()) == [16, 16]
    assert_consistently_oriented(mesh)
    rings, boundary = patch.families["rings"], patch.families["boundary"]
    assert len(rings) == 3 and all(c.closed for c in rings)
    assert [(c.closed, c.side) for c in boundary] == [(True, 0), (True, 1)]
    assert len(patch.families["meridians"]) == 16
    # the top ring was reversed to run like the bottom one, and its seam is aligned: every
    # meridian is a vertical straight line of the ruled start at one angle
    V = mesh.V
    for meridian in patch.families["meridians"]:
        P = V[meridian.vertices]
        # the seam is found by golden-section search: aligned to about sqrt(eps)
        np.testing.assert_allclose(P[:, :2], np.repeat(P[:1, :2], len(P), axis=0), atol=1e-7)
        np.testing.assert_allclose(P[:, 2], np.linspace(-1, 1, 5), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(V[:, :2], axis=1), math.cosh(1.0), rtol=1e-12)
    angles = np.arctan2(V[:16, 1], V[:16, 0]) % (2 * np.pi)
    np.testing.assert_allclose(np.diff(angles), 2 * np.pi / 16, atol=1e-9)
    np.testing.assert_allclose(np.arctan2(V[-16:, 1], V[-16:, 0]) % (2 * np.pi), angles,
                               atol=1e-7)
    assert (patch.vertex_side[:16] == 0).all() and (patch.vertex_side[-16:] == 1).all()


def test_refinement_keeps_coarse_vertices():
    sides = example2_sides()
    coarse = grid_patch(sides, (3, 2))
    fine = refine_patch("grid", sides, (3, 2), 4)
    assert fine.mesh.vertex_count == 13 * 9
    mapping = coarse_vertex_map(coarse, fine)
    assert (mapping >= 0).all()
    np.testing.assert_array_equal(fine.mesh.V[mapping], coarse.mesh.V)
    coarse_d = diamond_patch(sides, (3, 2))
    odd = refine_patch("diamond", sides, (3, 2), 3)
    mapping = coarse_vertex_map(coarse_d, odd)
    assert (mapping >= 0).all()
    np.testing.assert_array_equal(odd.mesh.V[mapping], coarse_d.mesh.V)
    even = refine_patch(sides, pattern="diamond", topology="disk", divisions=(3, 2), refine=2,
                        initial="coons")
    kept = coarse_vertex_map(coarse_d, even) >= 0
    np.testing.assert_array_equal(kept, np.isin(coarse_d.vertex_side, [0, 2])
                                  | (coarse_d.vertex_side == -2))
    assert diamond_patch(sides, (22, 12)).mesh.vertex_count == 588
    ring = refine_patch("annulus", catenoid_rings(), (8, 2), 2)
    mapping = coarse_vertex_map(annulus_patch(catenoid_rings(), (8, 2)), ring)
    assert (mapping >= 0).all()


def test_maker_input_errors():
    sides = example2_sides()
    with pytest.raises(MeshError, match="divisions must be two integers"):
        grid_patch(sides, (0, 3))
    with pytest.raises(MeshError, match="divisions must be two integers"):
        diamond_patch(sides, (2.5, 3))
    with pytest.raises(MeshError, match="initial must be one of coons, origin"):
        diamond_patch(sides, (2, 2), initial="sphere")
    with pytest.raises(MeshError, match="pattern = 'hexagon' must be one of grid, diamond"):
        refine_patch("hexagon", sides, (2, 2), 2)
    with pytest.raises(MeshError, match="refine must be an integer"):
        refine_patch("grid", sides, (2, 2), 0)
    with pytest.raises(MeshError, match="at least"):
        annulus_patch(catenoid_rings(), (2, 2))

