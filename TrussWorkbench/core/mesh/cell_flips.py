"""Choose the split of each cell after form finding: flip the members that are on no curve.

A clipped lattice's diamonds shear on a curved surface (a net of equal members cannot keep its
angles where the surface is curved), and the cells at the boundary take what the lattice
leaves.  Every member that lies on no curve of the network (a diamond's split, an edge of the
boundary strip) may join either pair of opposite corners of its two triangles without changing
any curve or any node: it is flipped where that raises the smaller of the two triangles'
smallest angles and does not fold the surface.

Shapes: V (n, 3), F (m, 3) int64, fixed edges (e, 2) int64.
"""

import numpy as np

MAX_PASSES = 20


def smallest_angle(P):
    """Smallest interior angle (degrees) of the triangle P (3, 3)."""
    best = 180.0
    for k in range(3):
        a, b = P[(k + 1) % 3] - P[k], P[(k + 2) % 3] - P[k]
        cosine = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
        best = min(best, float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))))
    return best


def _normal(P):
    return np.cross(P[1] - P[0], P[2] - P[0])


def flip_free_edges(V, F, fixed_edges, gain=1e-6):
    """(m, 3) faces with the free edges flipped towards fatter triangles (see module).

    Args:
        V: (n, 3) positions.
        F: (m, 3) faces, consistently oriented.
        fixed_edges: (e, 2) edges that must stay (curve segments).
        gain: smallest improvement in degrees that makes a flip.
    """
    F = np.array(F, dtype=np.int64)
    fixed = {(min(a, b), max(a, b)) for a, b in np.asarray(fixed_edges).tolist()}
    for _ in range(MAX_PASSES):
        edges = {}
        for f, (a, b, c) in enumerate(F.tolist()):
            for u, v in ((a, b), (b, c), (c, a)):
                edges.setdefault((min(u, v), max(u, v)), []).append(f)
        flipped = 0
        touched = set()
        for key, faces in edges.items():
            if key in fixed or len(faces) != 2 or touched.intersection(faces):
                continue
            f1, f2 = faces
            p, q = key
            t1, t2 = F[f1].tolist(), F[f2].tolist()
            # orient so that t1 runs p -> q
            i = t1.index(p)
            if t1[(i + 1) % 3] != q:
                f1, f2, t1, t2 = f2, f1, t2, t1
                i = t1.index(p)
            r = t1[(i + 2) % 3]
            s = [v for v in t2 if v not in key][0]
            if (min(r, s), max(r, s)) in edges:
                continue
            old = min(smallest_angle(V[t1]), smallest_angle(V[t2]))
            new1, new2 = [p, s, r], [s, q, r]
            new = min(smallest_angle(V[new1]), smallest_angle(V[new2]))
            if not new > old + gain:
                continue
            normal = _normal(V[t1]) + _normal(V[t2])
            if np.dot(_normal(V[new1]), normal) <= 0 or np.dot(_normal(V[new2]), normal) <= 0:
                continue
            F[f1], F[f2] = new1, new2
            touched.update((f1, f2))
            flipped += 1
        if not flipped:
            break
    return F
