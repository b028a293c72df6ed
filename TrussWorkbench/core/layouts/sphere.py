"""The paper's Figure 4 sphere: a latitude-longitude triangulation of the unit sphere.

Level l has P = 2^(l+2) - 1 parallels of Q = 2^(l+3) vertices plus the two poles:
26 = 2 + 3 x 8, 114 = 2 + 7 x 16, 482 = 2 + 15 x 32, 1986 = 2 + 31 x 64 vertices.  The
parallels are equally spaced in polar angle (the mesh is "non-uniform": cells shrink towards
the poles); each band's quads are split by one diagonal, the caps are triangle fans.

Families: "parallels" (closed curves) and "meridians".  A pole lies on every meridian, but a
network vertex may lie on at most two curves, so the meridians run from the first to the last
parallel and leave the poles out: the poles take no tangential velocity (by symmetry they
should not move), and the velocity of every other vertex is the mean of its parallel's and its
meridian's (eq. 8).
"""

import numpy as np

from ..errors import MeshError
from ..mesh.surface_mesh import SurfaceMesh
from .network import Curve
from .patch import Patch


def sphere_counts(level):
    """(parallels, meridians) of level 0..3 (any level >= 0 works)."""
    return 2 ** (level + 2) - 1, 2 ** (level + 3)


def sphere_patch(level, radius=1.0):
    """Patch of the lat-long sphere of the given level (topology "sphere", no sides).

    Vertex 0 is the north pole, then the parallels from north to south (Q vertices each,
    starting at longitude 0), the last vertex is the south pole.  Faces are oriented outward.
    """
    if int(level) != level or level < 0:
        raise MeshError(f"sphere level {level}: use a whole number 0..3")
    level = int(level)
    P, Q = sphere_counts(level)
    theta = np.pi * np.arange(1, P + 1) / (P + 1)
    phi = 2 * np.pi * np.arange(Q) / Q
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    ring = np.column_stack([np.sin(th).ravel() * np.cos(ph).ravel(),
                            np.sin(th).ravel() * np.sin(ph).ravel(), np.cos(th).ravel()])
    V = radius * np.vstack([[0.0, 0.0, 1.0], ring, [0.0, 0.0, -1.0]])
    south = 1 + P * Q
    ids = 1 + np.arange(P * Q).reshape(P, Q)
    nxt = np.roll(ids, -1, axis=1)
    faces = [np.column_stack([np.zeros(Q, dtype=np.int64), ids[0], nxt[0]]),
             np.column_stack([np.full(Q, south), nxt[-1], ids[-1]])]
    a, b = ids[:-1].ravel(), nxt[:-1].ravel()          # upper parallel of each band
    c, d = ids[1:].ravel(), nxt[1:].ravel()            # lower parallel
    faces += [np.column_stack([a, c, d]), np.column_stack([a, d, b])]
    F = np.vstack(faces).astype(np.int64)
    uv = np.vstack([[0.0, 0.0], np.column_stack([ph.ravel() / (2 * np.pi),
                                                 th.ravel() / np.pi]), [0.0, 1.0]])
    families = {
        "parallels": [Curve(ids[p].copy(), closed=True, family="parallels") for p in range(P)],
        "meridians": [Curve(ids[:, q].copy(), closed=False, family="meridians")
                      for q in range(Q)],
    }
    n = len(V)
    return Patch(mesh=SurfaceMesh(V, F, name=f"sphere level {level}"), uv=uv,
                 families=families, sides=[], side_parameter=np.full(n, np.nan),
                 vertex_side=np.full(n, -1, dtype=np.int64), topology="sphere",
                 pattern="latlong")
