"""Tensor-product Bezier surfaces: the free-form shells of static remeshing (paper section 5).

The control net is given as rows of points (the spec's ``[surface] bezier``): ``net[i][j]``,
i = 0..p along u (the rows), j = 0..q along v (the points of a row); the paper used 9 x 5.

    S(u, v) = sum_i sum_j B_i^p(u) B_j^q(v) net[i, j],   (u, v) in [0, 1]^2

The reference triangulation is a uniform grid of the parameter domain, fine; the truss patch
is a coarse grid of the same domain whose vertices are reference vertices, so both start on
the reference surface.
"""

import numpy as np
from scipy.special import comb

from ..catalog import PATTERNS
from ..errors import SpecError
from ..mesh.surface_mesh import SurfaceMesh
from .boundary import MAX_COORDINATE, Side, polyline_side
from .network import Curve
from .patch import Patch


def control_net(rows, name="surface.bezier"):
    """(p+1, q+1, 3) float64 control net from rows of points, validated.

    Raises:
        SpecError: not rows of [x, y, z] points of equal length, fewer than 2 x 2 points, or a
            non-finite coordinate.
    """
    try:
        net = np.array(rows, dtype=np.float64)
    except (TypeError, ValueError):
        raise SpecError(f"{name}: give the control net as rows of [x, y, z] points, every row "
                        "with the same number of points") from None
    if net.ndim != 3 or net.shape[2] != 3:
        raise SpecError(f"{name}: give the control net as rows of [x, y, z] points, got an "
                        f"array of shape {net.shape}")
    if net.shape[0] < 2 or net.shape[1] < 2:
        raise SpecError(f"{name}: the control net needs at least 2 rows of 2 points, got "
                        f"{net.shape[0]} x {net.shape[1]}")
    if not np.isfinite(net).all():
        raise SpecError(f"{name}: a control point has a NaN or infinite coordinate")
    largest = float(np.abs(net).max())
    if largest > MAX_COORDINATE:
        raise SpecError(f"{name}: control points up to {largest:.3g} are too large for double "
                        f"precision arithmetic; use units that keep them below "
                        f"{MAX_COORDINATE:.0e}")
    return net


def bernstein(degree, t):
    """(k, degree+1) Bernstein basis values B_i^degree(t) for parameters t (k,)."""
    t = np.asarray(t, dtype=np.float64).reshape(-1, 1)
    i = np.arange(degree + 1)
    return comb(degree, i) * t ** i * (1.0 - t) ** (degree - i)


class BezierSurface:
    """A tensor-product Bezier surface.

    Attributes:
        net: (p+1, q+1, 3) control points; ``degree`` is (p, q).
    """

    def __init__(self, rows, name="surface.bezier"):
        self.net = control_net(rows, name)
        self.degree = (self.net.shape[0] - 1, self.net.shape[1] - 1)

    def evaluate(self, u, v):
        """(k, 3) points S(u, v) for parameters u, v (k,) (broadcast against each other)."""
        u, v = np.broadcast_arrays(np.asarray(u, dtype=np.float64),
                                   np.asarray(v, dtype=np.float64))
        shape = u.shape
        Bu = bernstein(self.degree[0], u.ravel())
        Bv = bernstein(self.degree[1], v.ravel())
        points = np.einsum("ki,kj,ijc->kc", Bu, Bv, self.net)
        return points.reshape(shape + (3,))

    def evaluate_uv(self, uv):
        """(k, 3) points for parameter pairs uv (k, 2)."""
        uv = np.asarray(uv, dtype=np.float64)
        return self.evaluate(uv[:, 0], uv[:, 1])

    def boundary_curve(self, index):
        """The control polygon (k, 3) of boundary curve ``index``: 0 is v = 0 (u from 0 to 1),
        1 is u = 1, 2 is v = 1, 3 is u = 0 (the loop order of the patch's sides)."""
        net = self.net
        return [net[:, 0], net[-1, :], net[:, -1], net[0, :]][index].copy()

    def triangulate(self, resolution):
        """The reference triangulation on a uniform (a+1) x (b+1) parameter grid.

        Args:
            resolution: (a, b) grid divisions along u and v.

        Returns:
            V (n, 3), F (m, 3) int64 (each grid cell split by its (i, j)-(i+1, j+1) diagonal,
            counter-clockwise in (u, v)), uv (n, 2).  Vertex (i, j) has index i * (b+1) + j.
        """
        a, b = _divisions(resolution)
        uv = grid_uv(a, b)
        return self.evaluate_uv(uv), grid_faces(a, b), uv


def _divisions(resolution):
    a, b = (int(x) for x in resolution)
    if a < 1 or b < 1:
        raise SpecError(f"bezier triangulation: divisions {resolution} must be at least 1 x 1")
    return a, b


def grid_uv(a, b):
    """(a+1)(b+1) x 2 uniform parameters, vertex (i, j) at row i * (b+1) + j."""
    u, v = np.meshgrid(np.linspace(0.0, 1.0, a + 1), np.linspace(0.0, 1.0, b + 1),
                       indexing="ij")
    return np.column_stack([u.ravel(), v.ravel()])


def grid_faces(a, b):
    """(2ab, 3) faces of the (a+1) x (b+1) grid, each cell split along (i,j)-(i+1,j+1)."""
    idx = np.arange((a + 1) * (b + 1)).reshape(a + 1, b + 1)
    p00, p10 = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    p11, p01 = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    return np.concatenate([np.column_stack([p00, p10, p11]),
                           np.column_stack([p00, p11, p01])]).astype(np.int64)


# --------------------------------------------------------------------------- truss patch

STATIC_PATTERNS = PATTERNS.where(static=True)     # the disk lattices a surface is remeshed by


def exact_sides(surface, name="bezier"):
    """The four boundary Bezier curves as exact ``Side`` objects in the patch's loop order:
    side 0 is S(0, t), side 1 S(t, 1), side 2 S(1, 1 - t), side 3 S(1 - t, 0), t in [0, 1]."""
    maps = [lambda t: surface.evaluate(0.0 * t, t), lambda t: surface.evaluate(t, 0.0 * t + 1.0),
            lambda t: surface.evaluate(0.0 * t + 1.0, 1.0 - t),
            lambda t: surface.evaluate(1.0 - t, 0.0 * t)]
    return [Side(function, 0.0, 1.0, f"{name} side {k + 1}") for k, function in enumerate(maps)]


def bezier_patch(surface, divisions, pattern="grid", refine=8, name="bezier",
                 sides="reference"):
    """The truss patch of a Bezier surface and its reference triangulation.

    The truss uses the shared lattices (core/layouts/lattices.py, the conventions of
    core/layouts/patch.py:
    side 0 is u = 0 with v rising, side 1 is v = 1, side 2 is u = 1, side 3 is v = 0), its
    vertices on the Bezier surface at their (u, v).  The reference is a uniform grid whose
    parameter step divides the lattice's ``refine`` times, so every truss vertex is a
    reference vertex.  The four sides are the polylines of the reference boundary vertices
    (points of the exact boundary Bezier curves): a boundary vertex gliding on its side stays
    on the reference triangulation.  ``sides="exact"`` uses the boundary Bezier curves
    themselves instead (exact in their parameter; then a boundary vertex lies on the true
    surface but up to the reference's chord error off its triangulation).

    Args:
        surface: BezierSurface (or the control net as rows of points).
        divisions: (n, m) lattice divisions along u and v (as grid_patch / diamond_patch).
        pattern: "grid" | "diamond".
        refine: reference steps per lattice step (>= 1).
        sides: "reference" (polylines of the reference boundary) | "exact".

    Returns:
        (Patch, (V_ref (N, 3), F_ref (M, 3))).
    """
    if not isinstance(surface, BezierSurface):
        surface = BezierSurface(surface)
    row = PATTERNS.get(pattern, f"{name}: pattern", SpecError)
    PATTERNS.check(pattern, f"{name}: pattern", SpecError, allowed=STATIC_PATTERNS)
    n, m = _divisions(divisions)
    refine = int(refine)
    if refine < 1:
        raise SpecError(f"{name}: reference refinement {refine} must be at least 1")
    per_division = row.steps_per_division
    uv, F, families_ij = row.lattice(n, m)
    A, B = n * per_division * refine, m * per_division * refine
    V_ref, F_ref, _ = surface.triangulate((A, B))
    ref_index = lambda i, j: np.asarray(i) * (B + 1) + np.asarray(j)  # noqa: E731
    # reference boundary in the patch's loop order (side 0: u = 0, v up; 1: v = 1, u up; ...)
    along_v, along_u = np.arange(B + 1), np.arange(A + 1)
    ref_loop = [ref_index(0, along_v), ref_index(along_u, B),
                ref_index(A, along_v[::-1]), ref_index(along_u[::-1], 0)]
    if sides not in ("reference", "exact"):
        raise SpecError(f"{name}: sides {sides!r} is unknown; use 'reference' or 'exact'")
    exact = sides == "exact"
    side_list, knots = ([], []) if not exact else (exact_sides(surface, name), [])
    for k, ids in enumerate(ref_loop):
        if exact:
            # the exact side's parameter at reference step q along the side is q / steps
            knots.append(np.linspace(0.0, 1.0, len(ids)))
            continue
        side_list.append(polyline_side(V_ref[ids], f"{name} side {k + 1}"))
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(V_ref[ids], axis=0),
                                                            axis=1))])
        knots.append(s / s[-1])

    I = np.rint(uv[:, 0] * A).astype(np.int64)
    J = np.rint(uv[:, 1] * B).astype(np.int64)
    V = V_ref[ref_index(I, J)]
    count = len(uv)
    families = {family: [Curve(np.asarray(c, dtype=np.int64), closed, family, side)
                         for c, closed, side in curves]
                for family, curves in families_ij.items()}
    # boundary vertices: side and arclength knot of their reference vertex (a corner belongs
    # to the side that starts there, as in core/layouts/patch.py)
    position_on_side = [J, I, B - J, A - I]
    on_side = [I == 0, J == B, I == A, J == 0]
    vertex_side = np.full(count, -1, dtype=np.int64)
    side_parameter = np.full(count, np.nan)
    for k in (3, 2, 1, 0):
        mine = on_side[k]
        vertex_side[mine] = k
        side_parameter[mine] = knots[k][position_on_side[k][mine]]
    corners = (on_side[0] | on_side[2]) & (on_side[1] | on_side[3])
    side_parameter[corners] = 0.0
    vertex_side[corners] = -2
    mesh = SurfaceMesh(V, F, name=name)
    patch = Patch(mesh=mesh, uv=uv, families=families, sides=side_list,
                  side_parameter=side_parameter, vertex_side=vertex_side, topology="disk",
                  pattern=pattern)
    return patch, (V_ref, F_ref)
