"""Structured patches: the triangulation of a parameter domain, its curve families and its
initial surface.

Parameter domain of a disk: the unit square, ``u`` running from side 1 (u = 0) to side 3
(u = 1), ``v`` from side 4 (v = 0) to side 2 (v = 1).  The chained loop runs side 1 from
(u, v) = (0, 0) to (0, 1), side 2 to (1, 1), side 3 to (1, 0), side 4 back to (0, 0); faces are
counter-clockwise in (u, v).  Sides are indexed 0..3 in code (``Patch.sides``, ``Curve.side``)
and 1..4 in messages.

``divisions = (n, m)``: n cells in u (between sides 1 and 3, so sides 2 and 4 are cut into n),
m cells in v (sides 1 and 3 are cut into m).  This is how "[11, 6] along sides 1/3 and 2/4"
(Example 2's lattice, docs/numerics.md) is read: with Example 2's curved gamma_1 as side 1,
``diamond_patch(divisions=(11, 6))`` has 11 diamonds across and puts its extra nodes on the
curved sides gamma_1 and gamma_3.

Boundary vertices sit at equal arclength along each side (``spacing="arclength"``, default) or at
equal parameter (``spacing="parameter"``).  Interior vertices are placed by the bilinearly
blended Coons patch of the four sides (``initial="coons"``) or at the origin (``initial="origin"``,
the paper's S = 0).
"""

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from ..catalog import INITIALS, PATTERNS
from ..errors import MeshError
from ..mesh.surface_mesh import SurfaceMesh
from .boundary import chain_rings, chain_sides
from .lattices import annulus_lattice
from .network import Curve

INITIAL_SHAPES = INITIALS.names
SPACINGS = ("arclength", "parameter")


@dataclass
class Patch:
    """A triangulated patch with its curve families.

    Attributes:
        mesh: the initial surface.
        uv: (n, 2) parameter-domain coordinates.
        families: family name -> list[Curve]; "boundary" holds one Curve per side.
        sides: list[Side] in loop order (empty for a closed surface).
        side_parameter: (n,) parameter on its side for boundary vertices, nan inside.
        vertex_side: (n,) side index of a boundary vertex, -1 inside, -2 on a corner.
        topology: "disk" | "annulus" | "sphere".
        pattern: "grid" | "diamond" | "annulus" | "latlong".
    """

    mesh: SurfaceMesh
    uv: np.ndarray
    families: dict
    sides: list = field(default_factory=list)
    side_parameter: np.ndarray = None
    vertex_side: np.ndarray = None
    topology: str = "disk"
    pattern: str = "grid"


def grid_patch(sides, divisions=(10, 10), initial="coons", spacing="arclength", name="grid"):
    """Quads split by one diagonal (from (i, j) to (i+1, j+1)).

    Families: rows (constant v, inner), columns (constant u, inner), diagonals (i - j constant,
    all with two or more vertices), boundary.  (n+1)(m+1) vertices, 2nm faces.
    """
    return pattern_patch("grid", sides, divisions, initial, spacing, name)


def diamond_patch(sides, divisions=(11, 6), initial="coons", spacing="arclength",
                  name="diamond"):
    """The paper's Example 2 checkerboard diamond lattice.

    Lattice points (i, j), i in 0..2n, j in 0..2m with i + j odd, plus the points with j even on
    sides 1 and 3 (i = 0 and i = 2n, corners included); u = i / 2n, v = j / 2m.  Every diamond is
    split along its u-direction diagonal, so the mesh is rows of near-equilateral triangles and
    the extra nodes are where the rows end.  (11, 6): 163 vertices, 438 edges, 276 faces.

    Families: diagonals (i - j constant), antidiagonals (i + j constant), rows (j constant,
    inner), boundary.  Vertex count (2n+1)(2m+1) // 2 + 2(m + 1).
    """
    return pattern_patch("diamond", sides, divisions, initial, spacing, name)


def pattern_patch(pattern, sides, divisions=(10, 10), initial="coons", spacing="arclength",
                  name=None):
    """The patch of any pattern of the catalog (core/catalog.py ``PATTERNS``): a disk's lattice
    on four chained sides, or the annulus between two rings."""
    row = PATTERNS.get(pattern, "mesh.pattern", MeshError)
    name = name or pattern
    if row.topology == "annulus":
        return annulus_patch(sides, divisions, initial, spacing, name)
    n, m = _divisions(divisions, name, minimum=(1, 1))
    return _disk_patch(sides, row.lattice(n, m), initial, spacing, name, pattern)


def annulus_patch(rings, divisions=(24, 6), initial="coons", spacing="arclength",
                  name="annulus"):
    """Quads between two closed rings, split by one diagonal.

    ``u`` runs around (``around`` = divisions[0] vertices per ring), ``v`` across from ring 1
    (v = 0, side 0) to ring 2 (v = 1, side 1) in ``across`` = divisions[1] steps.  Ring 2's
    first vertex is its point nearest ring 1's first vertex, so meridians do not twist.

    Families: rings (closed, inner), meridians (open, ring 1 to ring 2), boundary (the two rings,
    closed, sides 0 and 1).  The Coons start is the ruled surface between the rings.
    """
    around, across = _divisions(divisions, name, minimum=(3, 1))
    _choice(initial, INITIAL_SHAPES, f"{name}: initial")
    _choice(spacing, SPACINGS, f"{name}: spacing")
    rings = chain_rings(rings)
    uv, F, families_ij = annulus_lattice(around, across)
    k = np.rint(uv[:, 0] * around).astype(np.int64)
    j = np.rint(uv[:, 1] * across).astype(np.int64)
    offsets = [0.0, _nearest_arclength(rings[1], rings[0].start) / rings[1].length]
    ring_points, ring_parameters = [], []
    for ring, offset in zip(rings, offsets):
        fractions = np.mod(offset + np.arange(around) / around, 1.0)
        points, t = _side_points(ring, fractions, spacing)
        ring_points.append(points)
        ring_parameters.append(t)
    V = np.zeros((len(uv), 3))
    if initial == "coons":
        v = uv[:, 1:2]
        V = (1.0 - v) * ring_points[0][k] + v * ring_points[1][k]
    side_parameter = np.full(len(uv), np.nan)
    vertex_side = np.full(len(uv), -1, dtype=np.int64)
    for side, level in ((0, 0), (1, across)):
        on = j == level
        V[on] = ring_points[side][k[on]]
        side_parameter[on] = ring_parameters[side][k[on]]
        vertex_side[on] = side
    mesh = SurfaceMesh(V, F, name)
    families = {family: [Curve(np.asarray(c, dtype=np.int64), closed, family, side)
                         for c, closed, side in curves]
                for family, curves in families_ij.items()}
    return Patch(mesh, uv, families, list(rings), side_parameter, vertex_side,
                 topology="annulus", pattern="annulus")


# maker(sides, divisions, initial, ...) of every pattern, by name
MAKERS = {row.name: partial(pattern_patch, row.name) for row in PATTERNS}


def refine_patch(maker_name=None, sides=None, divisions=None, refine=1, initial="coons",
                 pattern=None, topology=None, **options):
    """The same maker at ``refine`` times the divisions (the flow phase of the two-phase method).

    Called as ``refine_patch("diamond", sides, (11, 6), 4, "coons")``; the keyword form
    ``refine_patch(sides, pattern="diamond", divisions=..., refine=..., initial=...)`` (with an
    unused ``topology``) is accepted too.

    Where a coarse vertex's (u, v) is a vertex of the refined patch, the two coincide exactly in
    uv and in their initial position (same formulas on the same floats): every vertex for grid and
    annulus; for diamond every vertex when ``refine`` is odd, only the vertices of sides 1 and 3
    when it is even (a coarse lattice point then falls on a refined diamond centre).  Use
    :func:`coarse_vertex_map` to find them.
    """
    if not isinstance(maker_name, str):
        maker_name, sides = pattern, maker_name if sides is None else sides
    PATTERNS.check(maker_name, "patch: pattern", MeshError)
    refine = _positive_int(refine, "patch: refine")
    n, m = _divisions(divisions, maker_name, minimum=(1, 1))
    return MAKERS[maker_name](sides, (n * refine, m * refine), initial, **options)


def coarse_vertex_map(coarse, fine, decimals=9):
    """(n_coarse,) int64: the fine vertex with the same uv as each coarse vertex, -1 if none."""
    keys = {tuple(p): i for i, p in enumerate(np.round(np.asarray(fine.uv), decimals).tolist())}
    return np.array([keys.get(tuple(p), -1)
                     for p in np.round(np.asarray(coarse.uv), decimals).tolist()], dtype=np.int64)


def _disk_patch(sides, lattice, initial, spacing, name, pattern):
    _choice(initial, INITIAL_SHAPES, f"{name}: initial")
    _choice(spacing, SPACINGS, f"{name}: spacing")
    sides = chain_sides(sides)
    uv, F, families_ij = lattice
    u, v = uv[:, 0], uv[:, 1]
    side_of, fraction = _disk_side_fractions(u, v)
    V = coons_points(sides, u, v, spacing) if initial == "coons" else np.zeros((len(uv), 3))
    side_parameter = np.full(len(uv), np.nan)
    vertex_side = np.full(len(uv), -1, dtype=np.int64)
    for side in range(4):
        on = side_of == side
        points, t = _side_points(sides[side], fraction[on], spacing)
        V[on] = points
        side_parameter[on] = t
        vertex_side[on] = side
    corners = _corner_mask(u, v)
    vertex_side[corners] = -2
    mesh = SurfaceMesh(V, F, name)
    families = {family: [Curve(np.asarray(c, dtype=np.int64), closed, family, side)
                         for c, closed, side in curves]
                for family, curves in families_ij.items()}
    return Patch(mesh, uv, families, list(sides), side_parameter, vertex_side,
                 topology="disk", pattern=pattern)


def coons_points(sides, u, v, spacing="arclength"):
    """(k, 3) bilinearly blended Coons patch of four chained sides at (u, v) (k,) each.

    L(v) = side 1 at fraction v, T(u) = side 2 at fraction u, R(v) = side 3 at fraction 1 - v,
    B(u) = side 4 at fraction 1 - u; C = (1-u) L + u R + (1-v) B + v T - bilinear(corners).
    """
    u = np.asarray(u, dtype=np.float64)[:, None]
    v = np.asarray(v, dtype=np.float64)[:, None]
    left = _side_points(sides[0], v[:, 0], spacing)[0]
    top = _side_points(sides[1], u[:, 0], spacing)[0]
    right = _side_points(sides[2], 1.0 - v[:, 0], spacing)[0]
    bottom = _side_points(sides[3], 1.0 - u[:, 0], spacing)[0]
    p00, p01, p11, p10 = (side.start for side in sides)
    bilinear = ((1 - u) * (1 - v) * p00 + (1 - u) * v * p01 + u * v * p11 + u * (1 - v) * p10)
    return (1 - u) * left + u * right + (1 - v) * bottom + v * top - bilinear


def _disk_side_fractions(u, v):
    """Side index (k,) (-1 inside) and fraction along that side for uv on the square's border.

    A corner belongs to the side that starts there.
    """
    side = np.full(len(u), -1, dtype=np.int64)
    fraction = np.full(len(u), np.nan)
    for index, on, f in ((3, v == 0.0, 1.0 - u), (2, u == 1.0, 1.0 - v),
                         (1, v == 1.0, u), (0, u == 0.0, v)):
        side[on] = index
        fraction[on] = f[on]
    # a corner belongs to the side that starts there: (0,0) side 1, (0,1) side 2, (1,1) side 3,
    # (1,0) side 4 (0-based 0..3 below)
    fraction[_corner_mask(u, v)] = 0.0
    side[(u == 1.0) & (v == 1.0)] = 2
    side[(u == 1.0) & (v == 0.0)] = 3
    side[(u == 0.0) & (v == 1.0)] = 1
    return side, fraction


def _corner_mask(u, v):
    return ((u == 0.0) | (u == 1.0)) & ((v == 0.0) | (v == 1.0))


def _side_points(side, fractions, spacing):
    """Points (k, 3) and parameters (k,) at fractions (k,) of a side's arclength or range."""
    fractions = np.asarray(fractions, dtype=np.float64)
    if spacing == "arclength":
        t = side.parameter_at(fractions * side.length)
    else:
        t = side.t0 + fractions * (side.t1 - side.t0)
    t = np.where(fractions <= 0.0, side.t0, np.where(fractions >= 1.0, side.t1, t))
    return side.evaluate(t), t


def _nearest_arclength(side, point):
    """Arclength along ``side`` of its point nearest ``point``: the nearest table sample,
    refined by golden-section search between its neighbours."""
    table = side.parameters
    nearest = int(np.argmin(np.linalg.norm(side.points - point, axis=1)))
    lo, hi = table[max(nearest - 1, 0)], table[min(nearest + 1, len(table) - 1)]
    ratio = (np.sqrt(5.0) - 1.0) / 2.0

    def distance(t):
        return float(np.linalg.norm(side.evaluate([t])[0] - point))

    for _ in range(60):
        a, b = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        if distance(a) < distance(b):
            hi = b
        else:
            lo = a
    return float(side.arclength([0.5 * (lo + hi)])[0]) % side.length


def _divisions(divisions, name, minimum):
    try:
        values = [int(d) for d in divisions]
        exact = all(float(d) == int(d) for d in divisions)
    except (TypeError, ValueError):
        values, exact = [], False
    if len(values) != 2 or not exact or any(d < low for d, low in zip(values, minimum)):
        raise MeshError(f"{name}: divisions must be two integers of at least {minimum}, got "
                        f"{divisions!r}; set mesh.divisions = [n, m]")
    return tuple(values)


def _positive_int(value, label):
    if isinstance(value, bool) or not float(value) == int(value) or int(value) < 1:
        raise MeshError(f"{label} must be an integer >= 1, got {value!r}")
    return int(value)


def _choice(value, allowed, label):
    if value not in allowed:
        raise MeshError(f"{label} must be one of {', '.join(allowed)}, got {value!r}")
