"""Mirror and rotation symmetries of a truss, and the displacements that keep them.

A symmetry is an orthogonal map x -> R (x - c) + c about the centroid ``c`` that maps the
nodes onto the nodes (within a tolerance), members onto members, inner nodes onto inner nodes,
sliders onto sliders (their tangents onto +-tangents) and corners onto corners; since boundary
nodes lie on the side curves, that is a symmetry of the boundary as sampled by the truss.
Candidates: mirrors whose normal is a principal axis of the nodes, rotations of order 2..8
about a principal axis, and, once a rotation of order m >= 3 is found, the 2m mirror planes
through its axis that a dihedral group could have.  The found maps are closed under
composition.

A displacement field u (n, 3) keeps the symmetry when u[perm_g[i]] = R_g u[i] for every map
g; ``symmetric_basis`` gives an orthonormal sparse basis of those fields that also lie in each
node's allowed space: the unknowns shrink by the order of the group.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

RELATIVE_TOLERANCE = 1e-6
_MAX_ORDER = 8


@dataclass
class Symmetry:
    """A finite group of symmetries of the nodes.

    Attributes:
        centre: (3,) the fixed point.
        rotations: (g, 3, 3) orthogonal matrices (the identity first).
        permutations: (g, n) int64, node i goes to permutations[k, i] under map k.
    """
    centre: np.ndarray
    rotations: np.ndarray
    permutations: np.ndarray

    @property
    def order(self):
        return len(self.rotations)

    def names(self):
        """A short description per non-identity map: "mirror" or "rotation 360/m"."""
        out = []
        for R in self.rotations[1:]:
            if np.linalg.det(R) < 0:
                out.append("mirror")
            else:
                angle = np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))
                out.append(f"rotation {angle:.0f}")
        return out


def identity(n):
    return Symmetry(np.zeros(3), np.eye(3)[None], np.arange(n, dtype=np.int64)[None])


def detect_symmetry(V, edges, kind, tangent, tolerance=None):
    """The symmetry group of the truss (identity only when it has none).

    Args:
        V: (n, 3) nodes; edges: (e, 2) members.
        kind: (n,) node kinds (geometry.INNER, SLIDER, FIXED); tangent: (n, 3) slider tangents.
        tolerance: largest node mismatch (default 1e-6 of the bounding-box diagonal).
    """
    V = np.asarray(V, dtype=np.float64)
    n = len(V)
    size = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    tolerance = RELATIVE_TOLERANCE * size if tolerance is None else float(tolerance)
    centre = V.mean(axis=0)
    _, _, axes = np.linalg.svd(V - centre, full_matrices=False)
    tree = cKDTree(V)
    edge_keys = np.sort(_edge_keys(np.asarray(edges, dtype=np.int64), n))
    found = {tuple(range(n)): np.eye(3)}

    def test(R):
        distance, image = tree.query((V - centre) @ R.T + centre)
        if distance.max() > tolerance or len(np.unique(image)) != n:
            return
        if not (kind[image] == kind).all():
            return
        mapped = tangent @ R.T
        slider = kind == 1
        if slider.any() and not np.allclose(np.abs(np.einsum("ij,ij->i", mapped[slider],
                                                             tangent[image[slider]])), 1.0,
                                            atol=1e-6):
            return
        keys = _edge_keys(image[np.asarray(edges, dtype=np.int64)], n)
        position = np.searchsorted(edge_keys, keys)
        if (position >= len(edge_keys)).any() or (edge_keys[position] != keys).any():
            return
        found.setdefault(tuple(image.tolist()), R)

    for axis in axes:
        test(np.eye(3) - 2.0 * np.outer(axis, axis))
    for axis in axes:
        for m in range(2, _MAX_ORDER + 1):
            before = len(found)
            test(_rotation(axis, 2.0 * np.pi / m))
            if len(found) > before and m >= 3:
                radial = V[np.argmax(np.linalg.norm(np.cross(V - centre, axis), axis=1))] - centre
                radial -= (radial @ axis) * axis
                radial /= np.linalg.norm(radial)
                for j in range(2 * m):
                    d = _rotation(axis, j * np.pi / (2 * m)) @ radial
                    normal = np.cross(axis, d)
                    test(np.eye(3) - 2.0 * np.outer(normal, normal))
    permutations, rotations = _closure(found)
    return Symmetry(centre, rotations, permutations)


def _edge_keys(edges, n):
    lo, hi = np.minimum(edges[:, 0], edges[:, 1]), np.maximum(edges[:, 0], edges[:, 1])
    return lo * n + hi


def _rotation(axis, angle):
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def _closure(found):
    """Close the maps under composition; the identity first."""
    maps = dict(found)
    changed = True
    while changed:
        changed = False
        items = list(maps.items())
        for pa, Ra in items:
            for pb, Rb in items:
                composed = tuple(np.asarray(pa)[np.asarray(pb)].tolist())
                if composed not in maps:
                    maps[composed] = Ra @ Rb
                    changed = True
    n = len(next(iter(maps)))
    keys = sorted(maps, key=lambda p: p != tuple(range(n)))
    return (np.asarray(keys, dtype=np.int64).reshape(len(keys), n),
            np.asarray([maps[k] for k in keys]).reshape(len(keys), 3, 3))


def node_orbits(symmetry):
    """(n,) the smallest node index of each node's orbit."""
    return symmetry.permutations.min(axis=0)


def member_orbits(symmetry, edges):
    """(e,) an orbit id per member (the smallest member index its images take)."""
    edges = np.asarray(edges, dtype=np.int64)
    n = symmetry.permutations.shape[1]
    keys = _edge_keys(edges, n)
    order = np.argsort(keys)
    orbit = np.arange(len(edges))
    for perm in symmetry.permutations[1:]:
        image = _edge_keys(perm[edges], n)
        orbit = np.minimum(orbit, order[np.searchsorted(keys[order], image)])
    # orbits of images of images: iterate to the fixed point (a group: one pass suffices for
    # a closed set of maps, the loop guards against round-off in the closure)
    while True:
        updated = np.minimum(orbit, orbit[orbit])
        if (updated == orbit).all():
            return orbit
        orbit = updated


def symmetric_basis(symmetry, projectors):
    """Orthonormal sparse basis B (3n, p) of symmetric displacements in the allowed spaces.

    Args:
        symmetry: a Symmetry.
        projectors: (n, 3, 3) projectors onto each node's allowed displacements.

    Returns:
        csr (3n, p): u.ravel() = B @ z; columns are orthonormal.
    """
    perms, rotations = symmetry.permutations, symmetry.rotations
    n = perms.shape[1]
    representative = node_orbits(symmetry)
    rows, cols, values, column = [], [], [], 0
    for r in np.unique(representative):
        images = perms[:, r]
        stabiliser = images == r
        fixed_space = rotations[stabiliser].mean(axis=0) @ projectors[r]
        U, s, _ = np.linalg.svd(fixed_space)
        basis = U[:, s > 0.5]                               # (3, q)
        q = basis.shape[1]
        if not q:
            continue
        nodes, first = np.unique(images, return_index=True)
        weight = 1.0 / np.sqrt(len(nodes))                  # orthonormal over the orbit
        for node, g in zip(nodes, first):
            block = weight * rotations[g] @ basis          # (3, q)
            rows.append(np.repeat(3 * node + np.arange(3), q))
            cols.append(np.tile(column + np.arange(q), 3))
            values.append(block.ravel())
        column += q
    if not column:
        return sp.csr_matrix((3 * n, 0))
    return sp.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(3 * n, column))
