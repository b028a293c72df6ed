"""Bezier surfaces against independent constructions (de Casteljau, linear precision)."""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.bezier import BezierSurface, bernstein, bezier_patch
from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.mesh.operators import total_area
from TrussWorkbench.core.mesh.projection import ReferenceSurface


def de_casteljau(net, u, v):
    """Repeated linear interpolation of the control net, first along rows then columns."""
    points = np.array(net, dtype=float)
    while points.shape[0] > 1:
        points = (1 - u) * points[:-1] + u * points[1:]
    row = points[0]
    while row.shape[0] > 1:
        row = (1 - v) * row[:-1] + v * row[1:]
    return row[0]


def random_net(rows=9, columns=5, seed=3):
    return np.random.default_rng(seed).normal(size=(rows, columns, 3))


def test_bernstein_basis_is_a_partition_of_unity_with_linear_precision():
    t = np.linspace(0, 1, 11)
    B = bernstein(8, t)
    np.testing.assert_allclose(B.sum(axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(B @ (np.arange(9) / 8), t, atol=1e-15)


def test_evaluate_matches_de_casteljau_on_a_9_by_5_net():
    net = random_net()
    surface = BezierSurface(net.tolist())
    rng = np.random.default_rng(0)
    u, v = rng.uniform(size=50), rng.uniform(size=50)
    expected = np.array([de_casteljau(net, a, b) for a, b in zip(u, v)])
    np.testing.assert_allclose(surface.evaluate(u, v), expected, atol=1e-13)
    assert surface.degree == (8, 4)


def test_corners_and_boundary_interpolate_the_control_net():
    net = random_net()
    surface = BezierSurface(net)
    corners = surface.evaluate(np.array([0, 1, 0, 1.0]), np.array([0, 0, 1, 1.0]))
    np.testing.assert_allclose(corners, net[[0, -1, 0, -1], [0, 0, -1, -1]], atol=1e-14)
    # the boundary v = 0 is the 1-d Bezier curve of the first column of points
    t = np.linspace(0, 1, 7)
    np.testing.assert_allclose(surface.evaluate(t, 0 * t), bernstein(8, t) @ net[:, 0],
                               atol=1e-14)


def test_affine_net_gives_the_plane_and_its_area():
    # Control points at (i/8, j/4) of an affine map: the surface is the affine map itself.
    i, j = np.meshgrid(np.arange(9) / 8, np.arange(5) / 4, indexing="ij")
    net = np.stack([2 * i, j, 0.3 * i - 0.2 * j + 1], axis=-1)
    surface = BezierSurface(net)
    V, F, uv = surface.triangulate((12, 6))
    np.testing.assert_allclose(V[:, 0], 2 * uv[:, 0], atol=1e-14)
    np.testing.assert_allclose(V[:, 2], 0.3 * uv[:, 0] - 0.2 * uv[:, 1] + 1, atol=1e-14)
    # area of the parallelogram spanned by dS/du = (2, 0, 0.3) and dS/dv = (0, 1, -0.2)
    expected = np.linalg.norm(np.cross([2, 0, 0.3], [0, 1, -0.2]))
    assert total_area(V, F) == pytest.approx(expected, rel=1e-13)
    assert len(V) == 13 * 7 and len(F) == 2 * 12 * 6


def test_triangulation_area_converges_quadratically():
    net = random_net(seed=5) * np.array([1, 1, 0.2])
    surface = BezierSurface(net)
    areas = [total_area(*surface.triangulate((8 * k, 8 * k))[:2]) for k in (1, 2, 4)]
    ratio = (areas[1] - areas[0]) / (areas[2] - areas[1])
    assert 3.0 < ratio < 5.0            # O(h^2): differences shrink four times


@pytest.mark.parametrize("pattern, families", [("grid", ["rows", "columns", "boundary"]),
                                               ("diamond", ["diagonals", "antidiagonals",
                                                            "boundary"])])
def test_truss_patch_lies_on_its_reference_and_sides(pattern, families):
    net = random_net(seed=9) * np.array([0.1, 0.1, 0.1]) + np.stack(np.meshgrid(
        np.linspace(0, 2, 9), np.linspace(0, 1, 5), [0], indexing="ij"), axis=-1)[..., 0, :]
    surface = BezierSurface(net)
    patch, (V_ref, F_ref) = bezier_patch(surface, (6, 4), pattern=pattern, refine=3)
    V = patch.mesh.V
    # the truss vertices are Bezier points at their (u, v) ...
    np.testing.assert_allclose(V, surface.evaluate_uv(patch.uv), atol=1e-14)
    # ... and reference vertices
    assert ReferenceSurface(V_ref, F_ref).project(V)[2].max() < 1e-14
    # a boundary vertex is its side evaluated at its side parameter
    on_side = patch.vertex_side >= 0
    for k, side in enumerate(patch.sides):
        mine = np.flatnonzero(patch.vertex_side == k)
        np.testing.assert_allclose(side.evaluate(patch.side_parameter[mine]), V[mine],
                                   atol=1e-14)
    assert on_side.sum() + (patch.vertex_side == -2).sum() == len(patch.mesh.boundary_loops()[0])
    # corners are where the sides start, in the patch loop order (side 0 starts at u = v = 0)
    np.testing.assert_allclose(patch.sides[0].start, net[0, 0], atol=1e-14)
    np.testing.assert_allclose(patch.sides[1].start, net[0, -1], atol=1e-14)
    np.testing.assert_allclose(patch.sides[2].start, net[-1, -1], atol=1e-14)
    network = network_from_patch(patch, families)
    assert network.curve_count == sum(len(patch.families[f]) for f in families)


def test_exact_sides_are_the_boundary_bezier_curves():
    net = random_net(seed=4)
    surface = BezierSurface(net)
    patch, _ = bezier_patch(surface, (6, 4), "grid", refine=2, sides="exact")
    t = np.linspace(0, 1, 9)
    # side 0 is u = 0 (the first row of the net) with v rising; side 3 is v = 0 run backwards
    np.testing.assert_allclose(patch.sides[0].evaluate(t), bernstein(4, t) @ net[0], atol=1e-14)
    np.testing.assert_allclose(patch.sides[3].evaluate(t), bernstein(8, 1 - t) @ net[:, 0],
                               atol=1e-14)
    V = patch.mesh.V
    for k, side in enumerate(patch.sides):
        mine = np.flatnonzero(patch.vertex_side == k)
        np.testing.assert_allclose(side.evaluate(patch.side_parameter[mine]), V[mine],
                                   atol=1e-14)
    with pytest.raises(SpecError, match="sides"):
        bezier_patch(surface, (6, 4), sides="smooth")


def test_bad_control_nets_are_spec_errors():
    with pytest.raises(SpecError, match="rows of"):
        BezierSurface([[[0, 0, 0], [1, 0, 0]], [[0, 1, 0]]])
    with pytest.raises(SpecError, match="at least 2 rows"):
        BezierSurface([[[0, 0, 0], [1, 0, 0]]])
    with pytest.raises(SpecError, match="NaN"):
        BezierSurface([[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, float("nan")]]])
    with pytest.raises(SpecError, match="pattern"):
        bezier_patch(random_net(), (4, 4), pattern="hexagon")
