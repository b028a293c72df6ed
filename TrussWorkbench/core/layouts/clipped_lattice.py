"""A diamond lattice laid in a plane polygon and clipped at its edges.

The lattice is triangular: nodes ``o + h (a e1 + b e2)`` with ``e1`` at 60 degrees and ``e2``
at 120 degrees to the row direction ``e0``, so its cells are pairs of equilateral triangles,
the two diagonal families (lines of constant b: "diagonals"; constant a: "antidiagonals") meet
at 60 degrees and the rows (constant a + b, the cells' split) are members of the same length.

Clipping, so that no triangle at the boundary is a sliver:

- the lattice node nearest each polygon corner, if within CORNER_SNAP h, moves onto the corner;
- a node nearer than EDGE_SNAP h to the boundary (inside or out) moves onto the boundary: its
  two lines end there;
- a line leaving the polygon between an inside node and an outside one ends where it crosses
  the boundary (a new boundary node);
- boundary nodes closer than MERGE h along the boundary become one (a corner first, then a moved
  lattice node, else their midpoint);
- the points are triangulated with every lattice edge between inside nodes, every line's end
  segment and every boundary edge as constraints (core/mesh/constrained_triangulation.py).

Shapes: polygon (N, 2) counter-clockwise; points (n, 2); faces (m, 3) counter-clockwise.
"""

from dataclasses import dataclass

import numpy as np

from ..mesh.constrained_triangulation import constrained_triangulation
from ..errors import MeshError
from .outline_domain import nearest_on_polygon, points_in_polygon

CORNER_SNAP = 0.5
EDGE_SNAP = 0.5
MERGE = 0.5
KEPT, SNAPPED, OUTSIDE = 0, 1, 2


@dataclass
class ClippedLattice:
    """points (n, 2); edge (n,) polygon edge of a boundary node (-1 inside); fraction (n,)
    along it (a corner: 0 on the edge it starts); corner (n,) bool; faces (m, 3); lines: family
    -> list of vertex-id arrays, each from boundary to boundary; boundary: per polygon edge the
    vertex ids from its corner to the next."""
    points: np.ndarray
    edge: np.ndarray
    fraction: np.ndarray
    corner: np.ndarray
    faces: np.ndarray
    lines: dict
    boundary: list


# The names of the lattice's two line families (``lines`` "diagonals" along e1, "antidiagonals"
# along e2) under each pattern are its catalog row's ``clipped_lines``: the diamond's lines run
# at 45 degrees to its rows (the cells' split); a grid's rows and columns are the same square
# lattice turned by 45 degrees (its row's ``clipped_turned``), its cells split along one
# diagonal.


def pattern_row_direction(direction, turned=False):
    """The row direction e0 to hand to ``clipped_lattice``: ``direction`` (2,) itself (the
    cells' split runs along it, a diamond's rows), or ``turned`` by 45 degrees so that the lines
    along e1 run along it (a grid's rows; the pattern's ``clipped_turned``)."""
    d = np.asarray(direction, dtype=np.float64)
    if not turned:
        return d
    c = s = np.sqrt(0.5)
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def lattice_directions(row_direction):
    e0 = np.asarray(row_direction, dtype=np.float64)
    e0 = e0 / np.linalg.norm(e0)
    c = s = np.sqrt(0.5)
    e1 = np.array([c * e0[0] - s * e0[1], s * e0[0] + c * e0[1]])
    e2 = np.array([-c * e0[0] - s * e0[1], s * e0[0] - c * e0[1]])
    return e0, e1, e2


def clipped_lattice(polygon, spacing, direction, origin, pattern, corners=None):
    """The clipped lattice of spacing ``spacing`` over ``polygon`` (see module) of ``pattern``
    (its catalog row: ``clipped_turned`` turns the lattice against ``direction`` (2,), side 1's
    or the loop's start tangent; ``clipped_alternating`` alternates the cells' split).

    ``corners``: None, every polygon vertex is a corner; else the polygon is a fine chordal
    approximation of a smooth outline (core/layouts/loop_patch.py) and only the listed vertices
    (ascending, possibly none: one loop) are corners; ``boundary`` then runs from corner to
    corner, or is one closed list of all boundary nodes in perimeter order."""
    polygon = np.asarray(polygon, dtype=np.float64)
    count = len(polygon)
    smooth = corners is not None
    corner_vertices = list(range(count)) if corners is None else [int(c) for c in corners]
    h = float(spacing)
    _, e1, e2 = lattice_directions(pattern_row_direction(direction, pattern.clipped_turned))
    basis = np.column_stack([e1, e2]) * h
    ab = np.linalg.solve(basis, (polygon - origin).T).T
    a_range = np.arange(int(np.floor(ab[:, 0].min())) - 2, int(np.ceil(ab[:, 0].max())) + 3)
    b_range = np.arange(int(np.floor(ab[:, 1].min())) - 2, int(np.ceil(ab[:, 1].max())) + 3)
    A, B = np.meshgrid(a_range, b_range, indexing="ij")
    nodes = origin + np.stack([A.ravel(), B.ravel()], axis=1) @ basis.T
    if len(nodes) > 4_000_000:
        raise MeshError(f"mesh.spacing {h:g} is too small for the outline ({len(nodes)} lattice "
                        "points); choose a longer spacing")
    inside = points_in_polygon(nodes, polygon)
    distance, near_edge, near_t = nearest_on_polygon(nodes, polygon)
    state = np.where(inside & (distance >= EDGE_SNAP * h), KEPT,
                     np.where(distance < EDGE_SNAP * h, SNAPPED, OUTSIDE))
    # boundary entries: (edge, fraction, priority, node or -1)
    entries = [(k, 0.0, 3, -1) for k in corner_vertices]
    snapped_entry = {}
    for entry, k in enumerate(corner_vertices):
        gaps = np.linalg.norm(nodes - polygon[k], axis=1)
        nearest = int(np.argmin(gaps))
        if gaps[nearest] < CORNER_SNAP * h:
            state[nearest] = SNAPPED
            snapped_entry[nearest] = entry      # entry k is the k-th corner
    for node in np.flatnonzero(state == SNAPPED):
        if node not in snapped_entry:
            snapped_entry[int(node)] = len(entries)
            entries.append((int(near_edge[node]), float(near_t[node]), 2, int(node)))
    table = np.arange(len(nodes)).reshape(A.shape)
    lines = {"diagonals": [table[:, j] for j in range(table.shape[1])],
             "antidiagonals": [table[i, :] for i in range(table.shape[0])]}
    pieces = {family: [] for family in lines}
    for family, family_lines in lines.items():
        for line in family_lines:
            for piece in _pieces(line, state):
                start = _piece_end(piece[0], piece[1], nodes, polygon, state, entries,
                                   snapped_entry)
                end = _piece_end(piece[-1], piece[-2], nodes, polygon, state, entries,
                                 snapped_entry)
                pieces[family].append((start, piece[1:-1], end))
    return _assemble(polygon, h, nodes, state, entries, pieces, A.shape, smooth,
                     (A + B) % 2 == 1 if pattern.clipped_alternating else None)


def _pieces(line, state):
    """Runs of kept nodes along a line, each with its neighbour before and after."""
    kept = state[line] == KEPT
    runs = []
    k = 0
    while k < len(line):
        if not kept[k]:
            k += 1
            continue
        start = k
        while k < len(line) and kept[k]:
            k += 1
        runs.append(line[max(start - 1, 0):k + 1])
    return runs


def _piece_end(beyond, last, nodes, polygon, state, entries, snapped_entry):
    """The boundary entry where a run ends past its last kept node: a moved node, or a new
    crossing of the segment last -> beyond with the boundary."""
    if state[beyond] == SNAPPED:
        return snapped_entry[int(beyond)]
    p, q = nodes[last], nodes[beyond]
    a = polygon
    d = np.roll(polygon, -1, axis=0) - polygon
    r = q - p
    denominator = r[0] * d[:, 1] - r[1] * d[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((a[:, 0] - p[0]) * d[:, 1] - (a[:, 1] - p[1]) * d[:, 0]) / denominator
        u = ((a[:, 0] - p[0]) * r[1] - (a[:, 1] - p[1]) * r[0]) / denominator
    hit = np.flatnonzero((t >= 0) & (t <= 1) & (u >= 0) & (u <= 1))
    if not hit.size:
        raise MeshError("outline lattice: a lattice line leaves the outline without crossing "
                        "it; change mesh.spacing slightly")
    k = int(hit[np.argmin(t[hit])])
    entries.append((k, float(np.clip(u[k], 0.0, 1.0)), 1, -1))
    return len(entries) - 1


def _lattice_edges(table, flipped=None):
    """(first, second) node ids (k,) each of the lattice's edges: its two line families, then
    each cell's split, (a, b + 1)-(a + 1, b), or (a, b)-(a + 1, b + 1) in the cells whose lower
    corner ``flipped`` (table's shape, bool) marks (the alternating split)."""
    yield table[:-1, :], table[1:, :]
    yield table[:, :-1], table[:, 1:]
    if flipped is None:
        yield table[:-1, 1:], table[1:, :-1]
        return
    cells = flipped[:-1, :-1]
    yield table[:-1, 1:][~cells], table[1:, :-1][~cells]
    yield table[:-1, :-1][cells], table[1:, 1:][cells]


def _assemble(polygon, h, nodes, state, entries, pieces, shape, smooth=False, flipped=None):
    count = len(polygon)
    edge_lengths = np.linalg.norm(np.roll(polygon, -1, axis=0) - polygon, axis=1)
    starts = np.concatenate([[0.0], np.cumsum(edge_lengths)])
    perimeter = starts[-1]
    position = np.array([starts[k] + f * edge_lengths[k] for k, f, _, _ in entries])
    position = np.where(position >= perimeter, position - perimeter, position)
    representative = _merge(position, [e[2] for e in entries], perimeter, MERGE * h)
    # the merged boundary nodes, in perimeter order from corner 0
    chosen = sorted(set(representative.values()), key=lambda e: position[e])
    merged_position = {}
    for rep in chosen:
        group = [e for e, r in representative.items() if r == rep]
        best = max(entries[e][2] for e in group)
        if best == 1:
            places = position[group]
            if np.ptp(places) > 0.5 * perimeter:       # a group across 0 of a smooth loop
                places = np.where(places < 0.5 * perimeter, places + perimeter, places)
            merged_position[rep] = float(np.mean(places) % perimeter)
        else:
            merged_position[rep] = float(position[rep])
    chosen.sort(key=lambda e: merged_position[e])
    kept = np.flatnonzero(state == KEPT)
    kept_id = np.full(len(nodes), -1, dtype=np.int64)
    kept_id[kept] = np.arange(len(kept))
    boundary_id = {rep: len(kept) + k for k, rep in enumerate(chosen)}
    s = np.array([merged_position[rep] for rep in chosen])
    edge = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, count - 1)
    fraction = np.clip((s - starts[edge]) / edge_lengths[edge], 0.0, 1.0)
    is_corner = np.array([entries[rep][2] == 3 for rep in chosen])
    edge = np.where(is_corner, [entries[rep][0] for rep in chosen], edge)
    fraction = np.where(is_corner, 0.0, fraction)
    boundary_points = polygon[edge] + fraction[:, None] * (np.roll(polygon, -1, axis=0)[edge]
                                                             - polygon[edge])
    points = np.concatenate([nodes[kept], boundary_points])
    n = len(points)
    all_edge = np.concatenate([np.full(len(kept), -1), edge])
    all_fraction = np.concatenate([np.full(len(kept), np.nan), fraction])
    corner = np.concatenate([np.zeros(len(kept), bool), is_corner])

    constraints = []
    table = np.arange(len(nodes)).reshape(shape)
    for first, second in _lattice_edges(table, flipped):
        both = (state[first] == KEPT) & (state[second] == KEPT)
        constraints += np.stack([kept_id[first[both]], kept_id[second[both]]], 1).tolist()
    lines = {}
    for family, family_pieces in pieces.items():
        out = []
        for start, inner, end in family_pieces:
            b0, b1 = boundary_id[representative[start]], boundary_id[representative[end]]
            ids = [b0] + kept_id[inner].tolist() + [b1]
            constraints += [[ids[0], ids[1]], [ids[-2], ids[-1]]]
            if b0 != b1:
                out.append(np.array(ids, dtype=np.int64))
        lines[family] = out
    order = np.arange(len(kept), n)
    constraints += np.stack([order, np.roll(order, -1)], 1).tolist()

    # a smooth loop's triangles fill the polygon of its boundary nodes, not the fine one
    region = points[len(kept):] if smooth else polygon
    if len(region) < 3:     # a smooth loop with no corners: too few crossings for a triangle
        width = float(np.ptp(polygon, axis=0).min())
        raise MeshError(f"mesh.spacing {h:.3g} is too long for the outline (about {width:.3g} "
                        f"across): only {len(region)} node(s) on the loop; choose a spacing "
                        f"below {0.5 * width:.3g}")

    def inside(centroids):
        return points_in_polygon(centroids, region)
    faces = constrained_triangulation(points, np.array(constraints), inside)
    _check_cover(points, faces, region)
    if smooth:    # runs between the corners of a fine polygon, or the whole loop
        return ClippedLattice(points, all_edge, all_fraction, corner, faces, lines,
                              _runs(np.arange(len(kept), n, dtype=np.int64), corner))
    boundary = []
    for k in range(count):
        on = np.flatnonzero((all_edge == k) & ~corner)
        on = on[np.argsort(all_fraction[on])]
        start = np.flatnonzero(corner & (all_edge == k))[0]
        stop = np.flatnonzero(corner & (all_edge == (k + 1) % count))[0]
        boundary.append(np.concatenate([[start], on, [stop]]).astype(np.int64))
    return ClippedLattice(points, all_edge, all_fraction, corner, faces, lines, boundary)


def _runs(loop, corner):
    """The boundary node ids ``loop`` (perimeter order) cut at its corners into runs from one
    corner to the next (both included); no corner: the whole loop, once."""
    at = np.flatnonzero(corner[loop])
    if not len(at):
        return [loop]
    loop = np.roll(loop, -int(at[0]))
    at = np.append(at - at[0], len(loop))
    return [loop[np.arange(a, b + 1) % len(loop)] for a, b in zip(at[:-1], at[1:])]


def _merge(position, priority, perimeter, gap):
    """entry -> representative entry.  Entries within ``gap`` of a corner (priority 3) along
    the perimeter join that corner; the others form greedy clusters of span below ``gap``
    between the corners, represented by their highest priority."""
    position = np.asarray(position, dtype=np.float64)
    corners = [e for e in range(len(position)) if priority[e] == 3]
    corner_at = np.array([position[c] for c in corners])
    representative = {c: c for c in corners}
    free = []
    for e in np.argsort(position, kind="stable").tolist():
        if e in representative:
            continue
        if not corners:          # a smooth loop (clipped_lattice's smooth)
            free.append(e)
            continue
        apart = np.abs(corner_at - position[e])
        apart = np.minimum(apart, perimeter - apart)
        nearest = int(np.argmin(apart))
        if apart[nearest] < gap:
            representative[e] = corners[nearest]
        else:
            free.append(e)
    clusters = []
    for e in free:
        if clusters and position[e] - position[clusters[-1][0]] < gap:
            clusters[-1].append(e)
        else:
            clusters.append([e])
    if not corners and len(clusters) > 1 and \
            position[clusters[0][0]] + perimeter - position[clusters[-1][-1]] < gap:
        clusters[0] = clusters.pop() + clusters[0]     # the loop's two ends meet at 0
    for cluster in clusters:
        best = max(cluster, key=lambda e: (priority[e], -e))
        for e in cluster:
            representative[e] = best
    return representative


def _check_cover(points, faces, polygon):
    """The triangles must tile the polygon: their area equals its area."""
    p = points[faces]
    area = 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                  - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    x, y = polygon[:, 0], polygon[:, 1]
    target = 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    if (area <= 0).any() or abs(area.sum() - target) > 1e-9 * target:
        raise MeshError("outline lattice: the clipped lattice does not tile the outline (a "
                        "lattice line grazes a corner); change mesh.spacing slightly")
