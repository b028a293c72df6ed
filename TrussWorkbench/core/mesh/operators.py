"""Discrete differential operators on triangle meshes (paper eq. 15, 16, 21).

Shapes: ``V`` (n, 3) float64 vertex positions, ``F`` (m, 3) int64 faces, ``E`` (e, 2) int64
edges.  Everything is vectorized; sparse matrices are assembled coo -> csr.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

if TYPE_CHECKING:        # names for the annotations only
    import numpy.typing as npt


def cross(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Row-wise cross product of (k, 3) arrays (np.cross is several times slower)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _corner_cotangents(V, F):
    """(m, 3) cotangent of the angle at each corner of each face.

    With edge vectors e_k opposite corner k, cot at corner k is -(e_(k+1) . e_(k+2)) / (2 A).
    A degenerate face (zero area) gets cotangent 0 instead of inf/nan, so that the paper's
    S = 0 start does not poison the matrix; the flow uses a flat Laplacian there anyway.
    """
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    e0, e1, e2 = c - b, a - c, b - a
    double_area = np.sqrt(np.einsum("ij,ij->i", *(2 * [cross(e1, e2)])))
    dots = np.column_stack([np.einsum("ij,ij->i", e1, e2), np.einsum("ij,ij->i", e2, e0),
                            np.einsum("ij,ij->i", e0, e1)])
    safe = np.where(double_area > 0, double_area, 1.0)
    return np.where(double_area[:, None] > 0, -dots / safe[:, None], 0.0)


def cotangent_weights(V: npt.NDArray[np.float64],
                      F: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(m, 3) half-cotangent weights of the edges opposite each corner.

    Column 0 is the weight of edge (F1, F2), column 1 of (F2, F0), column 2 of (F0, F1).
    """
    return 0.5 * _corner_cotangents(V, F)


def laplacian_from_weights(W: npt.NDArray[np.float64], F: npt.NDArray[np.int64],
                           n: int) -> sp.csr_matrix:
    """The PSD stiffness matrix for per-face opposite-edge weights W (m, 3)."""
    i = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    j = np.concatenate([F[:, 2], F[:, 0], F[:, 1]])
    w = np.concatenate([W[:, 0], W[:, 1], W[:, 2]])
    rows = np.concatenate([i, j, i, j])
    cols = np.concatenate([j, i, i, j])
    vals = np.concatenate([-w, -w, w, w])
    return sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()


def cotangent_laplacian(V: npt.NDArray[np.float64], F: npt.NDArray[np.int64]) -> sp.csr_matrix:
    """(n, n) csr PSD stiffness L with (L X)_i = 1/2 sum_j (cot a_ij + cot b_ij)(X_i - X_j).

    This is eq. 16 with the paper's sign: L is symmetric, its rows sum to zero and
    ``-L @ V / M`` is the mean curvature vector H N.
    """
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    return laplacian_from_weights(cotangent_weights(V, F), F, len(V))


def face_areas(V: npt.NDArray[np.float64], F: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(m,) triangle areas."""
    V = np.asarray(V, dtype=np.float64)
    return 0.5 * np.linalg.norm(_face_cross(V, F), axis=1)


def _face_cross(V, F):
    return cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])


def total_area(V: npt.NDArray[np.float64], F: npt.NDArray[np.int64]) -> float:
    """Surface area (float)."""
    return float(face_areas(V, F).sum())


def barycentric_areas(V: npt.NDArray[np.float64],
                      F: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(n,) lumped areas: a third of each incident triangle (the control volumes of eq. 15)."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    third = np.repeat(face_areas(V, F) / 3.0, 3)
    return np.bincount(F.ravel(), weights=third, minlength=len(V))


def face_normals(V: npt.NDArray[np.float64],
                 F: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(m, 3) unit face normals following the face orientation (zero for degenerate faces)."""
    V = np.asarray(V, dtype=np.float64)
    cross = _face_cross(V, np.asarray(F, dtype=np.int64))
    norm = np.linalg.norm(cross, axis=1, keepdims=True)
    return np.divide(cross, norm, out=np.zeros_like(cross), where=norm > 0)


def vertex_normals(V: npt.NDArray[np.float64],
                   F: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(n, 3) eq. 21: the mean of the unit normals of the incident faces, normalised."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    N = face_normals(V, F)
    summed = np.zeros((len(V), 3))
    for k in range(3):
        np.add.at(summed, F[:, k], N)
    norm = np.linalg.norm(summed, axis=1, keepdims=True)
    return np.divide(summed, norm, out=np.zeros_like(summed), where=norm > 0)


def edge_lengths(V: npt.NDArray[np.float64],
                 E: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(e,) Euclidean lengths of the edges E (e, 2)."""
    V = np.asarray(V, dtype=np.float64)
    E = np.asarray(E, dtype=np.int64)
    return np.linalg.norm(V[E[:, 1]] - V[E[:, 0]], axis=1)


def mean_curvature_vector(V: npt.NDArray[np.float64],
                          F: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """(n, 3) Delta_S S = H N = -L V / M (boundary rows are the caller's business)."""
    V = np.asarray(V, dtype=np.float64)
    L = cotangent_laplacian(V, F)
    M = barycentric_areas(V, F)
    out = -(L @ V)
    return np.divide(out, M[:, None], out=np.zeros_like(out), where=M[:, None] > 0)


def face_geometry(
        V: npt.NDArray[np.float64], F: npt.NDArray[np.int64],
) -> tuple[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]],
           npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """((e0, e1, e2) edge vectors opposite each corner (m, 3), doubled areas (m,), unit face
    normals (m, 3)): what a flow step needs of its faces, from one cross product."""
    a, b, c = (V.take(F[:, k], axis=0) for k in range(3))
    e0, e1, e2 = c - b, a - c, b - a
    C = cross(e1, e2)
    A2 = np.sqrt(np.einsum("ij,ij->i", C, C))
    N = C / np.where(A2 > 0, A2, 1.0)[:, None]
    return (e0, e1, e2), A2, N


def cotangent_weights_from(
        edges: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]],
        A2: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(3m,) half-cotangent weights of the edges (F1,F2), (F2,F0), (F0,F1) stacked, from
    ``face_geometry``'s edge vectors and doubled areas (0 on degenerate faces)."""
    e0, e1, e2 = edges
    dots = np.concatenate([np.einsum("ij,ij->i", e1, e2), np.einsum("ij,ij->i", e2, e0),
                           np.einsum("ij,ij->i", e0, e1)])
    area = np.tile(A2, 3)
    return np.where(area > 0, -0.5 * dots / np.where(area > 0, area, 1.0), 0.0)
