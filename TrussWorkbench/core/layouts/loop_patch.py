"""The patch of a disk bounded by one smooth closed curve with no corners (one loop).

A circle or an ellipse used as one loop (spec ``boundary.split = 1``, the FreeCAD Boundary's
``Sides = 1``): the curve, sampled at LOOP_VERTICES equal arclength fractions and projected onto
its mean plane (core/layouts/outline_domain.py), is a fine polygon; the diamond lattice of
core/layouts/clipped_lattice.py is laid in it with ``smooth = True`` (its vertices are no
corners) and clipped as for any outline.  A boundary node at fraction f of polygon edge k sits
on the curve at arclength fraction (k + f) / LOOP_VERTICES.  Inner nodes start on the mean-value
map of the curve over the polygon (``initial = "coons"``) or at the origin.

Families: "diagonals" and "antidiagonals" (grid: "rows" and "columns", the lattice turned by
45 degrees; lattice lines from boundary to boundary) and
"boundary": one closed curve on side 0, gliding along it as an annulus ring does.  The polygon
does not depend on the spacing, so the two-phase method's refined patch (spacing / refine) has
the same parameter domain as the truss patch.
"""

import numpy as np

from ..catalog import INITIALS, PATTERNS
from ..errors import BoundaryError, MeshError
from ..mesh.surface_mesh import SurfaceMesh
from .clipped_lattice import clipped_lattice
from .network import Curve
from .outline_domain import MeanValueMap, outline_frame, polygon_perimeter
from .outline_patch import CLIPPED_PATTERNS, check_fits, line_families, median_inner_member
from .patch import Patch

LOOP_VERTICES = 256        # chord sagitta of a circle: R (1 - cos(pi / 256)) = 7.5e-5 R
MAX_VERTICES = 200_000
CALIBRATION_TOLERANCE = 0.02


def loop_patch(sides, spacing, initial="coons", pattern="diamond", name="outline"):
    """The Patch of the disk inside one closed side (a ``Side`` whose ends meet, alone in
    ``sides``) or inside the 3 to 8 chained sides cut out of one (core/mesh/loops.py), at member
    ``spacing``.  Each side gets about LOOP_VERTICES * (its share of the length) polygon
    vertices at equal arclength fractions; the sides' starts are the corners.

    Raises:
        BoundaryError: one side that is not closed, or a plan that crosses itself.
        MeshError: a pattern the catalog does not clip (clipped_lines), a bad initial or spacing.
    """
    if pattern not in CLIPPED_PATTERNS:
        quoted = " or ".join(f'"{choice}"' for choice in CLIPPED_PATTERNS)
        raise MeshError(f"{name}: a smooth outline takes the {' or the '.join(CLIPPED_PATTERNS)} "
                        f"lattice; set pattern = {quoted}")
    INITIALS.check(initial, f"{name}: initial", MeshError)
    spacing = float(spacing)
    if not (np.isfinite(spacing) and spacing > 0):
        raise MeshError(f"mesh.spacing must be a positive length, got {spacing!r}")
    sides = list(sides)
    if len(sides) == 1 and not sides[0].closed:
        side = sides[0]
        raise BoundaryError(f"boundary: {side.name} is not closed (its ends are "
                            f"{np.linalg.norm(side.end - side.start):.6g} apart); one loop "
                            "needs a closed curve")
    total = float(sum(side.length for side in sides))
    counts = [max(4, int(round(LOOP_VERTICES * side.length / total))) for side in sides]
    samples = np.concatenate([side.points_at_fractions(np.arange(m) / m)[0]
                              for side, m in zip(sides, counts)])
    first = np.concatenate([[0], np.cumsum(counts)])          # each side's first vertex
    corners = [] if len(sides) == 1 else first[:-1].tolist()
    origin, axes = outline_frame(sides)
    polygon = (samples - origin) @ axes.T
    check_simple_loop(polygon, "the outline" if len(sides) > 1 else sides[0].name)
    h = spacing * polygon_perimeter(polygon) / total
    area = 0.5 * abs(_double_area(polygon))
    if area / (0.433 * h * h) > MAX_VERTICES:
        raise MeshError(f"mesh.spacing = {spacing:g} gives about {area / (0.433 * h * h):.3g} "
                        f"nodes (at most {MAX_VERTICES}); choose a longer spacing")
    # rows along the tangent at the outline's start, a lattice node on the polygon's centre
    centre = polygon.mean(axis=0)
    radial = polygon[0] - centre
    tangent = np.array([-radial[1], radial[0]])
    check_fits(polygon, h, total / polygon_perimeter(polygon), spacing)
    mapping = MeanValueMap.from_samples(polygon, samples)
    lattice = clipped_lattice(polygon, h, tangent, centre, PATTERNS[pattern], corners=corners)
    natural = median_inner_member(lattice, mapping)
    if natural is not None and abs(natural / spacing - 1.0) > CALIBRATION_TOLERANCE:
        h *= spacing / natural
        lattice = clipped_lattice(polygon, h, tangent, centre, PATTERNS[pattern],
                                  corners=corners)
    check_fits(polygon, h, total / polygon_perimeter(polygon), spacing, lattice)
    n = len(lattice.points)
    V = np.zeros((n, 3))
    side_parameter = np.full(n, np.nan)
    vertex_side = np.full(n, -1, dtype=np.int64)
    on = np.flatnonzero(lattice.edge >= 0)
    owner = np.searchsorted(first, lattice.edge[on], side="right") - 1
    where = (lattice.edge[on] - first[owner] + lattice.fraction[on]) / np.take(counts, owner)
    for k, side in enumerate(sides):
        mine = owner == k
        fractions = np.mod(where[mine], 1.0) if len(sides) == 1 else np.clip(where[mine], 0, 1)
        V[on[mine]], side_parameter[on[mine]] = side.points_at_fractions(fractions)
        vertex_side[on[mine]] = k
    vertex_side[lattice.corner] = -2
    inner = lattice.edge < 0
    if initial == "coons":
        V[inner] = mapping(lattice.points[inner])
    families = line_families(lattice, pattern)
    if len(sides) == 1:
        families["boundary"] = [Curve(lattice.boundary[0], True, "boundary", 0)]
    else:   # the runs start at the corner of polygon vertex 0, side 1's start
        families["boundary"] = [Curve(ids, False, "boundary", k)
                                for k, ids in enumerate(lattice.boundary)]
    patch = Patch(SurfaceMesh(V, lattice.faces, name), lattice.points.copy(), families,
                  sides, side_parameter, vertex_side, topology="disk", pattern=pattern)
    patch.spacing = spacing
    patch.clipped = True
    return patch


def check_simple_loop(polygon, label):
    """Refuse a closed polygon (k, 2) whose non-neighbouring edges meet (vectorized: a fine
    loop has hundreds of edges).

    Raises:
        BoundaryError.
    """
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    count = len(a)

    def orient(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - \
            (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])
    P, Q = a[:, None, :], b[:, None, :]
    R, S = a[None, :, :], b[None, :, :]
    cross = (orient(R, S, P) * orient(R, S, Q) < 0) & (orient(P, Q, R) * orient(P, Q, S) < 0)
    i, j = np.meshgrid(np.arange(count), np.arange(count), indexing="ij")
    apart = (np.abs(i - j) > 1) & (np.abs(i - j) < count - 1)
    if (cross & apart).any() or not _double_area(polygon) > 0:
        raise BoundaryError(f"boundary: {label} crosses itself seen along its mean normal; one "
                            "loop must go once around a simple outline")


def _double_area(polygon):
    x, y = polygon[:, 0], polygon[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
