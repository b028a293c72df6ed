"""A test mesh shared by the fabrication and STEP tests: a grid of squares split by diagonals
and lifted to a dome, so its members come in many distinct lengths."""

import numpy as np

from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh


def dome(n=5, m=4, h=1000.0, rise=600.0):
    """n x m squares of side h, z = rise sin(pi u) sin(pi v)."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(m + 1), indexing="xy")
    u, v = i.ravel() / n, j.ravel() / m
    V = np.c_[i.ravel() * h, j.ravel() * h, rise * np.sin(np.pi * u) * np.sin(np.pi * v)]
    k = lambda a, b: b * (n + 1) + a  # noqa: E731
    F = [f for a in range(n) for b in range(m)
         for f in ([k(a, b), k(a + 1, b), k(a + 1, b + 1)],
                   [k(a, b), k(a + 1, b + 1), k(a, b + 1)])]
    return SurfaceMesh(V, np.array(F))
