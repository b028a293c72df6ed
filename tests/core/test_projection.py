"""Closest points on triangle meshes against hand cases and an independent brute force."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from TrussWorkbench.core.errors import MeshError
from TrussWorkbench.core.mesh.projection import ReferenceSurface, closest_points_on_triangles

TRI = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]])


def _closest(p):
    q, bary = closest_points_on_triangles(np.array(p, float), *TRI)
    return q, bary


def test_point_above_interior_drops_straight_down():
    q, bary = _closest([0.5, 0.4, 3.0])
    np.testing.assert_allclose(q, [0.5, 0.4, 0.0], atol=1e-15)
    np.testing.assert_allclose(bary, [0.55, 0.25, 0.2], atol=1e-15)


def test_point_beyond_hypotenuse_lands_on_that_edge():
    # (2, 2, 1) projects onto the line x + y = 2 at (1, 1, 0).
    q, _ = _closest([2.0, 2.0, 1.0])
    np.testing.assert_allclose(q, [1.0, 1.0, 0.0], atol=1e-15)
    q, _ = _closest([1.0, -0.5, -0.25])         # below edge AB
    np.testing.assert_allclose(q, [1.0, 0.0, 0.0], atol=1e-15)
    q, _ = _closest([-1.0, 1.5, 0.0])           # beside edge AC
    np.testing.assert_allclose(q, [0.0, 1.5, 0.0], atol=1e-15)


def test_points_in_vertex_regions_snap_to_the_corner():
    for p, corner in (([-1.0, -2.0, 0.5], TRI[0]), ([3.0, -0.5, 1.0], TRI[1]),
                      ([-0.2, 5.0, -1.0], TRI[2])):
        q, bary = _closest(p)
        np.testing.assert_allclose(q, corner, atol=1e-15)
        assert np.isclose(bary.max(), 1.0)


def test_degenerate_triangle_uses_its_segment():
    A, B, C = np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([2.0, 0, 0])
    q, _ = closest_points_on_triangles(np.array([1.5, 1.0, 0.0]), A, B, C)
    np.testing.assert_allclose(q, [1.5, 0.0, 0.0], atol=1e-15)


def _plane_mesh(n=12):
    x, y = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n), indexing="ij")
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    idx = np.arange(n * n).reshape(n, n)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return V, F


def test_flat_plane_projection_is_orthogonal_inside_and_clamped_outside():
    V, F = _plane_mesh()
    surface = ReferenceSurface(V, F)
    rng = np.random.default_rng(1)
    P = np.column_stack([rng.uniform(-1.5, 1.5, 400), rng.uniform(-1.5, 1.5, 400),
                         rng.uniform(-0.5, 0.5, 400)])
    Q, faces, dist = surface.project(P)
    expected = np.column_stack([np.clip(P[:, :2], -1, 1), np.zeros(len(P))])
    np.testing.assert_allclose(Q, expected, atol=1e-14)
    np.testing.assert_allclose(dist, np.linalg.norm(P - expected, axis=1), atol=1e-14)
    assert faces.min() >= 0 and faces.max() < len(F)


def _sphere_mesh(count=400):
    i = np.arange(count) + 0.5
    phi = np.arccos(1 - 2 * i / count)
    theta = np.pi * (1 + 5 ** 0.5) * i
    V = np.column_stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)])
    return V, ConvexHull(V).simplices.astype(np.int64)


def _brute_force(P, V, F):
    """Closest points by a different construction: the plane projection where it falls
    inside the triangle, else the best of the three clamped segment projections."""
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    best = np.full(len(P), np.inf)
    best_q = np.zeros_like(P)
    n = np.cross(B - A, C - A)
    n /= np.linalg.norm(n, axis=1)[:, None]
    for k, p in enumerate(P):
        foot = p - np.einsum("ij,ij->i", p - A, n)[:, None] * n
        # Inside test by same-sign cross products.
        s1 = np.einsum("ij,ij->i", np.cross(B - A, foot - A), n)
        s2 = np.einsum("ij,ij->i", np.cross(C - B, foot - B), n)
        s3 = np.einsum("ij,ij->i", np.cross(A - C, foot - C), n)
        inside = (s1 >= 0) & (s2 >= 0) & (s3 >= 0)
        candidates = [foot[inside]]
        for X, Y in ((A, B), (B, C), (C, A)):
            e = Y - X
            t = np.clip(np.einsum("ij,ij->i", p - X, e) / np.einsum("ij,ij->i", e, e), 0, 1)
            candidates.append(X + t[:, None] * e)
        cand = np.concatenate(candidates)
        d = np.linalg.norm(cand - p, axis=1)
        j = np.argmin(d)
        best[k], best_q[k] = d[j], cand[j]
    return best_q, best


def test_sphere_matches_brute_force_and_lands_on_the_mesh():
    V, F = _sphere_mesh()
    surface = ReferenceSurface(V, F)
    rng = np.random.default_rng(7)
    directions = rng.normal(size=(300, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    P = directions * rng.uniform(0.2, 1.8, 300)[:, None]
    Q, faces, dist = surface.project(P)
    Q_ref, d_ref = _brute_force(P, V, F)
    np.testing.assert_allclose(dist, d_ref, rtol=0, atol=1e-13)
    np.testing.assert_allclose(Q, Q_ref, atol=1e-9)   # ties between faces differ only by round-off
    # Q lies on its triangle: barycentrics in [0, 1] and Q rebuilt from them to 1e-12.
    bary = surface.barycentric(Q, faces)
    assert bary.min() >= -1e-12
    rebuilt = (bary[:, :1] * V[F[faces, 0]] + bary[:, 1:2] * V[F[faces, 1]]
               + bary[:, 2:] * V[F[faces, 2]])
    np.testing.assert_allclose(rebuilt, Q, atol=1e-12)
    normal = np.cross(V[F[faces, 1]] - V[F[faces, 0]], V[F[faces, 2]] - V[F[faces, 0]])
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    assert np.abs(np.einsum("ij,ij->i", Q - V[F[faces, 0]], normal)).max() < 1e-12
    # Projection is idempotent: projected points project onto themselves.
    Q2, _, d2 = surface.project(Q)
    assert d2.max() < 1e-12 and np.abs(Q2 - Q).max() < 1e-12


def test_far_points_need_more_candidates_and_still_match():
    V, F = _sphere_mesh(200)
    surface = ReferenceSurface(V, F)
    P = np.array([[30.0, -4.0, 2.0], [0.0, 0.0, 0.0], [0.01, -0.02, 0.03]])
    Q, _, dist = surface.project(P)
    Q_ref, d_ref = _brute_force(P, V, F)
    np.testing.assert_allclose(dist, d_ref, atol=1e-13)


def test_bad_input_names_the_surface():
    V, F = _plane_mesh(3)
    with pytest.raises(MeshError, match="reference surface"):
        ReferenceSurface(V, F + 100)
    with pytest.raises(MeshError, match="query points"):
        ReferenceSurface(V, F).project(np.zeros((4, 2)))
