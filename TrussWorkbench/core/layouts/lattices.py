"""Index lattices of the structured patches: parameter coordinates, faces and curve families.

Pure combinatorics, no geometry: each function returns ``(uv, F, families)`` with ``uv`` (n, 2)
float64 in [0, 1]^2 (u = first index / its maximum, exact rationals), ``F`` (m, 3) int64
counter-clockwise in (u, v), and ``families`` name -> list of ``(vertices, closed, side)``.
Disk boundaries are listed per side in loop order: side 0 (u = 0, v up), side 1 (v = 1, u up),
side 2 (u = 1, v down), side 3 (v = 0, u down).
"""

import numpy as np


def _index_table(i, j, shape):
    table = np.full(shape, -1, dtype=np.int64)
    table[i, j] = np.arange(len(i))
    return table


def _line(table, i, j):
    """Vertex ids at index pairs (i, j), keeping only lattice points."""
    ids = table[np.asarray(i), np.asarray(j)]
    return ids[ids >= 0]


def _disk_boundary(table, I, J):
    """The four boundary sides of an (I+1) x (J+1) index box, corner to corner in loop order."""
    i, j = np.arange(I + 1), np.arange(J + 1)
    return [(_line(table, np.zeros_like(j), j), False, 0),
            (_line(table, i, np.full_like(i, J)), False, 1),
            (_line(table, np.full_like(j, I), j[::-1]), False, 2),
            (_line(table, i[::-1], np.zeros_like(i)), False, 3)]


def _grid_cells(n, m):
    """The (n+1) x (m+1) grid: uv (V, 2), the index table (n+1, m+1), each cell's (i, j) and
    its corners a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1), cells in i-major order."""
    j, i = np.divmod(np.arange((n + 1) * (m + 1)), n + 1)
    uv = np.stack([i / n, j / m], axis=1)
    table = _index_table(i, j, (n + 1, m + 1))
    qi, qj = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    qi, qj = qi.ravel(), qj.ravel()
    corners = (table[qi, qj], table[qi + 1, qj], table[qi + 1, qj + 1], table[qi, qj + 1])
    return uv, table, (qi, qj), corners


def _rows_and_columns(table, n, m):
    """The inner rows (j = 1..m-1) and columns (i = 1..n-1) of a grid as open curves."""
    return ([(table[:, r], False, -1) for r in range(1, m)],
            [(table[col, :], False, -1) for col in range(1, n)])


def grid_lattice(n, m):
    """(n+1) x (m+1) grid, each quad split from (i, j) to (i+1, j+1).

    Families: rows (j = 1..m-1), columns (i = 1..n-1), diagonals (i - j = d, two or more
    vertices), boundary.
    """
    uv, table, (qi, qj), (a, b, c, d) = _grid_cells(n, m)
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    rows, columns = _rows_and_columns(table, n, m)
    diagonals = []
    for offset in range(-m + 1, n):
        start, stop = max(0, offset), min(n, m + offset)
        steps = np.arange(start, stop + 1)
        diagonals.append((table[steps, steps - offset], False, -1))
    families = {"rows": rows, "columns": columns, "diagonals": diagonals,
                "boundary": _disk_boundary(table, n, m)}
    return uv, F, families


def grid_alternating_lattice(n, m):
    """(n+1) x (m+1) grid whose quads are split by diagonals that alternate like a
    checkerboard: cell (i, j) with i + j even from (i, j) to (i+1, j+1), with i + j odd from
    (i+1, j) to (i, j+1).  A vertex with i + j even meets 8 members, the others 4 (inner).

    Families: rows (j = 1..m-1), columns (i = 1..n-1), diagonals (i - j = d even, through the
    even cells), antidiagonals (i + j = s even, through the odd cells; two or more vertices
    each), boundary.
    """
    uv, table, (qi, qj), (a, b, c, d) = _grid_cells(n, m)
    even = (qi + qj) % 2 == 0
    F = np.concatenate([np.stack([a, b, c], 1)[even], np.stack([a, c, d], 1)[even],
                        np.stack([a, b, d], 1)[~even], np.stack([b, c, d], 1)[~even]])
    rows, columns = _rows_and_columns(table, n, m)
    diagonals = []
    for offset in range(-m + 1, n):
        if offset % 2 == 0:
            steps = np.arange(max(0, offset), min(n, m + offset) + 1)
            diagonals.append((table[steps, steps - offset], False, -1))
    antidiagonals = []
    for total in range(2, n + m, 2):
        steps = np.arange(max(0, total - m), min(n, total) + 1)
        antidiagonals.append((table[steps, total - steps], False, -1))
    families = {"rows": rows, "columns": columns, "diagonals": diagonals,
                "antidiagonals": antidiagonals, "boundary": _disk_boundary(table, n, m)}
    return uv, F, families


def diamond_lattice(n, m):
    """The checkerboard diamond lattice of n x m diamonds (the paper's Example 2 for (11, 6)).

    Points (i, j), i in 0..2n, j in 0..2m, i + j odd, plus j even on i = 0 and i = 2n.  The
    diamond around each centre (i, j), i + j even, is split along (i-1, j)-(i+1, j); on sides
    0 and 2 the centre itself is a vertex and splits the half diamond there.

    Families: diagonals (i - j odd constant), antidiagonals (i + j odd constant), rows (j =
    1..2m-1), boundary.
    """
    I, J = 2 * n, 2 * m
    jj, ii = np.divmod(np.arange((I + 1) * (J + 1)), I + 1)
    keep = ((ii + jj) % 2 == 1) | (((ii == 0) | (ii == I)) & (jj % 2 == 0))
    i, j = ii[keep], jj[keep]
    uv = np.stack([i / I, j / J], axis=1)
    table = _index_table(i, j, (I + 1, J + 1))
    cj, ci = np.divmod(np.arange((I + 1) * (J + 1)), I + 1)
    centre = (ci + cj) % 2 == 0
    ci, cj = ci[centre], cj[centre]
    left = table[np.maximum(ci - 1, 0), cj]
    right = table[np.minimum(ci + 1, I), cj]
    up = np.where(cj < J, table[ci, np.minimum(cj + 1, J)], -1)
    down = np.where(cj > 0, table[ci, np.maximum(cj - 1, 0)], -1)
    upper = np.stack([left, right, up], 1)[up >= 0]
    lower = np.stack([left, down, right], 1)[down >= 0]
    F = np.concatenate([upper, lower])
    diagonals = []
    for offset in range(-(J - 1), I, 2):
        steps = np.arange(max(0, offset), min(I, J + offset) + 1)
        diagonals.append((_line(table, steps, steps - offset), False, -1))
    antidiagonals = []
    for total in range(1, I + J, 2):
        steps = np.arange(max(0, total - J), min(I, total) + 1)
        antidiagonals.append((_line(table, steps, total - steps), False, -1))
    rows = [(_line(table, np.arange(I + 1), np.full(I + 1, r)), False, -1) for r in range(1, J)]
    families = {"diagonals": diagonals, "antidiagonals": antidiagonals, "rows": rows,
                "boundary": _disk_boundary(table, I, J)}
    return uv, F, families


def annulus_lattice(around, across):
    """``around`` x (``across`` + 1) vertices on a periodic strip, quads split (k,j)-(k+1,j+1).

    Families: rings (j = 1..across-1, closed), meridians (k = 0..around-1), boundary (ring j = 0
    as side 0 and ring j = across as side 1, both closed).
    """
    j, k = np.divmod(np.arange(around * (across + 1)), around)
    uv = np.stack([k / around, j / across], axis=1)
    table = _index_table(k, j, (around, across + 1))
    qk, qj = np.meshgrid(np.arange(around), np.arange(across), indexing="ij")
    qk, qj = qk.ravel(), qj.ravel()
    nk = (qk + 1) % around
    a, b, c, d = table[qk, qj], table[nk, qj], table[nk, qj + 1], table[qk, qj + 1]
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    rings = [(table[:, r], True, -1) for r in range(1, across)]
    meridians = [(table[col, :], False, -1) for col in range(around)]
    boundary = [(table[:, 0], True, 0), (table[:, across], True, 1)]
    return uv, F, {"rings": rings, "meridians": meridians, "boundary": boundary}
