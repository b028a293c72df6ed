"""The patch of a disk of any 3 to 8 sides: a clipped diamond lattice in a polygon domain.

The outline's corners in plan make the parameter polygon (core/layouts/outline_domain.py); the
lattice
of members ``spacing`` long (scaled by the polygon's perimeter over the outline's, so that the
boundary nodes come about ``spacing`` apart) is laid in it with its rows along side 1 and a
node on corner 1, and clipped at the edges (core/layouts/clipped_lattice.py).  Boundary nodes sit on
their side at the arclength fraction of their place on the polygon edge; inner nodes start on
the mean-value map of the outline (``initial = "coons"``, the analogue of the Coons patch) or
at the origin (the paper's S = 0).

With ``pattern = "grid"`` the same square lattice is turned by 45 degrees: its lines are the
"rows" (along side 1) and "columns", the cells split along one diagonal.
Families as the structured diamond patch: "diagonals" and "antidiagonals" (lattice lines from
boundary to boundary, meeting at 60 degrees) and "boundary" (one curve per side, corner to
corner).  The same sides and spacing give the same arrays bit for bit.
"""

import numpy as np

from ..catalog import INITIALS, PATTERNS
from .boundary import DISK_SIDES, chain_sides
from .clipped_lattice import clipped_lattice
from ..errors import MeshError
from ..mesh.operators import edge_lengths
from ..mesh.surface_mesh import SurfaceMesh
from .network import Curve
from .outline_domain import (MeanValueMap, check_simple_polygon, domain_polygon, outline_frame,
                             polygon_perimeter)
from ..mesh.cell_flips import flip_free_edges
from .patch import Patch

CLIPPED_PATTERNS = PATTERNS.where(clipped=True)    # the lattices an outline is clipped from
MAX_VERTICES = 200_000
CALIBRATION_TOLERANCE = 0.02


def outline_patch(sides, spacing, initial="coons", pattern="diamond", name="outline"):
    """The Patch of a disk of 3 to 8 sides (any order and direction) at member ``spacing``.

    Raises:
        BoundaryError: fewer than 3 or more than 8 sides, gaps, a crossing outline, or corners
            that do not make a simple polygon in plan.
        MeshError: a pattern the catalog does not clip (clipped_lines), a bad initial, a
            spacing that is not positive or gives too many nodes.
    """
    if pattern not in CLIPPED_PATTERNS:
        raise MeshError(f"{name}: a disk of {len(list(sides))} sides takes the "
                        f"{' or '.join(CLIPPED_PATTERNS)} lattice; set pattern = "
                        f'"{CLIPPED_PATTERNS[0]}"')
    INITIALS.check(initial, f"{name}: initial", MeshError)
    spacing = float(spacing)
    if not (np.isfinite(spacing) and spacing > 0):
        raise MeshError(f"mesh.spacing must be a positive length, got {spacing!r}")
    sides = chain_sides(sides, count=DISK_SIDES)
    frame = outline_frame(sides)
    polygon = domain_polygon(sides, frame)
    check_simple_polygon(polygon, [f"side {k + 1}" for k in range(len(sides))])
    outline_length = float(sum(side.length for side in sides))
    h = spacing * polygon_perimeter(polygon) / outline_length
    area = 0.5 * abs(float(np.dot(polygon[:, 0], np.roll(polygon[:, 1], -1))
                           - np.dot(np.roll(polygon[:, 0], -1), polygon[:, 1])))
    if area / (0.433 * h * h) > MAX_VERTICES:
        raise MeshError(f"mesh.spacing = {spacing:g} gives about {area / (0.433 * h * h):.3g} "
                        f"nodes (at most {MAX_VERTICES}); choose a longer spacing")
    check_fits(polygon, h, outline_length / polygon_perimeter(polygon), spacing)
    side_one = polygon[1] - polygon[0]
    lattice = clipped_lattice(polygon, h, side_one, polygon[0], PATTERNS[pattern])
    # The mean-value start stretches the domain unevenly (arched sides are longer than their
    # chords, the inside less so): one correction makes its inner members ``spacing`` long.
    natural = median_inner_member(lattice, MeanValueMap(sides, polygon))
    if natural is not None and abs(natural / spacing - 1.0) > CALIBRATION_TOLERANCE:
        h *= spacing / natural
        lattice = clipped_lattice(polygon, h, side_one, polygon[0], PATTERNS[pattern])
    check_fits(polygon, h, outline_length / polygon_perimeter(polygon), spacing, lattice)
    n = len(lattice.points)
    V = np.zeros((n, 3))
    side_parameter = np.full(n, np.nan)
    vertex_side = np.full(n, -1, dtype=np.int64)
    for k, side in enumerate(sides):
        on = np.flatnonzero(lattice.edge == k)
        points, t = side.points_at_fractions(lattice.fraction[on])
        t = np.where(lattice.fraction[on] <= 0.0, side.t0, t)
        V[on], side_parameter[on], vertex_side[on] = points, t, k
        V[on[lattice.corner[on]]] = side.start
    vertex_side[lattice.corner] = -2
    inner = lattice.edge < 0
    if initial == "coons":
        V[inner] = MeanValueMap(sides, polygon)(lattice.points[inner])
    families = line_families(lattice, pattern)
    families["boundary"] = [Curve(ids, False, "boundary", k)
                            for k, ids in enumerate(lattice.boundary)]
    patch = Patch(SurfaceMesh(V, lattice.faces, name), lattice.points.copy(), families,
                  list(sides), side_parameter, vertex_side, topology="disk", pattern=pattern)
    patch.spacing = spacing
    patch.clipped = True
    return patch


def check_fits(polygon, h, scale, spacing, lattice=None):
    """Refuse a spacing too long for the outline: the lattice of spacing ``h`` (in the plane
    polygon's (N, 2) units; ``scale`` spec units each, ``spacing`` in spec units) would have no
    node inside it (a spacing above the outline's width; or, given the ``lattice`` laid, none
    there), a truss of boundary members alone that no mode can even out."""
    width = float(np.ptp(polygon, axis=0).min())
    if h <= width and (lattice is None or (lattice.edge < 0).any()):
        return
    raise MeshError(f"mesh.spacing = {spacing:g} is too long for the outline (about "
                    f"{width * scale:.3g} across): no node would lie inside it; choose a "
                    f"spacing below {0.5 * width * scale:.3g}")


def settle_cell_splits(patch, V, network=None):
    """After form finding at positions V (n, 3): flip the members of a clipped patch that lie
    on no curve towards fatter triangles (core/mesh/cell_flips.py) and store the faces in
    ``patch.mesh``.  Any other patch, and a clipped one whose pattern alternates its splits
    (the checkerboard is the pattern, not a choice to improve), is left as it is."""
    if not getattr(patch, "clipped", False) or PATTERNS[patch.pattern].clipped_alternating:
        return patch
    fixed = np.zeros((0, 2), dtype=np.int64)
    if network is not None:
        fixed = np.asarray(network.nodes)[np.asarray(network.segments)]
    F = flip_free_edges(np.asarray(V, dtype=np.float64), patch.mesh.F, fixed)
    patch.mesh = SurfaceMesh(patch.mesh.V, F, patch.mesh.name)
    return patch


def line_families(lattice, pattern):
    """The clipped lattice's two line families as open curves, named by the pattern's
    ``clipped_lines`` (core/catalog.py): {family: [Curve]}."""
    uv = lattice.points

    def line(ids, family):
        # the ends keep their layout's ratio: eq. 31's equal ends would shift each line along
        # itself by half the difference and shear the lattice between neighbouring lines
        first = np.linalg.norm(uv[ids[1]] - uv[ids[0]])
        last = np.linalg.norm(uv[ids[-1]] - uv[ids[-2]])
        return Curve(ids, False, family, -1, float(first / last))
    return {family: [line(ids, family) for ids in lattice.lines[key]]
            for family, key in zip(PATTERNS[pattern].clipped_lines,
                                   ("diagonals", "antidiagonals"))}


def median_inner_member(lattice, mapping):
    """Median length on the mean-value start of the lattice lines' segments between inner
    nodes (None when there are none)."""
    inner = lattice.edge < 0
    pairs = [np.stack([ids[:-1], ids[1:]], axis=1) for family in lattice.lines.values()
             for ids in family if len(ids) > 3]
    if not pairs:
        return None
    pairs = np.concatenate(pairs)
    pairs = pairs[inner[pairs[:, 0]] & inner[pairs[:, 1]]]
    if not len(pairs):
        return None
    position = np.zeros((len(lattice.points), 3))
    position[inner] = mapping(lattice.points[inner])
    return float(np.median(edge_lengths(position, pairs)))


def smallest_angles(V, F):
    """(m,) smallest interior angle in degrees of each triangle F (m, 3) at positions V."""
    P = V[F]
    angles = []
    for k in range(3):
        a = P[:, (k + 1) % 3] - P[:, k]
        b = P[:, (k + 2) % 3] - P[:, k]
        cosine = (a * b).sum(axis=1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
        angles.append(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0))))
    return np.min(angles, axis=0)
