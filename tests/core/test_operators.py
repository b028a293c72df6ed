"""Operators against hand values and exact identities."""

import numpy as np
import pytest

from TrussWorkbench.core.mesh import operators as op


def right_isoceles():
    # right angle at vertex 0: cot 90 = 0, the two 45-degree corners have cot 1
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    F = np.array([[0, 1, 2]])
    return V, F


def flat_grid(n=6, jitter=0.15, seed=3):
    """A flat, irregular triangulated square with its interior vertex ids."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    inside = (x.ravel() > 0) & (x.ravel() < 1) & (y.ravel() > 0) & (y.ravel() < 1)
    V[inside, :2] += rng.uniform(-jitter, jitter, (inside.sum(), 2)) / n
    ids = np.arange(n * n).reshape(n, n)
    a, b, c, d = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), \
        ids[:-1, 1:].ravel()
    F = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return V, F, np.flatnonzero(inside)


def test_single_triangle_hand_values():
    V, F = right_isoceles()
    L = op.cotangent_laplacian(V, F).toarray()
    # edge (1,2) is opposite the right angle: weight cot(90)/2 = 0
    # edges (0,1) and (0,2) are opposite 45-degree corners: weight 1/2
    expected = np.array([[1.0, -0.5, -0.5], [-0.5, 0.5, 0.0], [-0.5, 0.0, 0.5]])
    np.testing.assert_allclose(L, expected, atol=1e-15)
    np.testing.assert_allclose(op.barycentric_areas(V, F), [1 / 6] * 3)
    np.testing.assert_allclose(op.face_areas(V, F), [0.5])
    np.testing.assert_allclose(op.face_normals(V, F), [[0, 0, 1]])
    np.testing.assert_allclose(op.edge_lengths(V, [[0, 1], [1, 2]]), [1, np.sqrt(2)])


def test_equilateral_weights():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    L = op.cotangent_laplacian(V, [[0, 1, 2]]).toarray()
    w = 0.5 / np.sqrt(3)   # cot 60 / 2
    np.testing.assert_allclose(L, w * np.array([[2, -1, -1], [-1, 2, -1], [-1, -1, 2]]))


def test_symmetric_psd_zero_rows_and_flat_linear_reproduction():
    V, F, inner = flat_grid()
    L = op.cotangent_laplacian(V, F)
    dense = L.toarray()
    np.testing.assert_allclose(dense, dense.T, atol=1e-14)
    np.testing.assert_allclose(dense.sum(axis=1), 0, atol=1e-13)
    np.testing.assert_allclose(L @ np.ones(len(V)), 0, atol=1e-13)
    assert np.linalg.eigvalsh(dense).min() > -1e-12
    # linear functions are discrete harmonic at interior vertices of a flat mesh
    f = 2.0 * V[:, 0] - 3.0 * V[:, 1] + 0.5
    np.testing.assert_allclose((L @ f)[inner], 0, atol=1e-12)
    np.testing.assert_allclose((L @ V)[inner], 0, atol=1e-12)
    # Dirichlet energy of a linear function: 1/2 f^T L f = 1/2 |grad f|^2 * area
    assert f @ (L @ f) == pytest.approx((2.0 ** 2 + 3.0 ** 2) * 1.0, rel=1e-12)


def test_areas_sum_to_total():
    V, F, _ = flat_grid()
    V = V.copy()
    V[:, 2] = np.sin(3 * V[:, 0]) * V[:, 1]
    assert op.barycentric_areas(V, F).sum() == pytest.approx(op.total_area(V, F), rel=1e-14)
    assert op.face_areas(V, F).sum() == pytest.approx(op.total_area(V, F), rel=1e-14)


def test_vertex_normals_are_normalised_means():
    # a roof: two faces folded at the x axis, normals (0, -s, c) and (0, s, c)
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 1], [0, -1, 1]])
    F = np.array([[0, 1, 2], [1, 0, 3]])
    N = op.vertex_normals(V, F)
    np.testing.assert_allclose(N[0], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(N, axis=1), 1)
    fn = op.face_normals(V, F)
    np.testing.assert_allclose(N[2], fn[0])


def test_mean_curvature_vector_on_a_sphere():
    # H N = -2/r * x/r on a sphere of radius r (H = kappa_1 + kappa_2)
    from TrussWorkbench.core.layouts.sphere import sphere_patch
    patch = sphere_patch(2)
    r = 2.5
    V = patch.mesh.V * r
    HN = op.mean_curvature_vector(V, patch.mesh.F)
    H = np.einsum("ij,ij->i", HN, -V / r)
    equator = np.abs(V[:, 2]) < 0.3 * r
    np.testing.assert_allclose(H[equator], 2 / r, rtol=0.02)
