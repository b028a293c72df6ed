"""The "grid-alternating" pattern (issue 11: a pattern added through the catalog alone, its
lattice in core/layouts/lattices.py and its row in core/catalog.py): a grid whose cell diagonals
alternate direction like a checkerboard.  Counts and diagonals computed by hand."""

import numpy as np
import pytest

from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.core.layouts.boundary import formula_side
from TrussWorkbench.core.layouts.lattices import grid_alternating_lattice
from TrussWorkbench.core.layouts.patch import MAKERS
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import parse_spec

SQUARE = [("0", "t", "0"), ("t", "1", "0"), ("1", "1-t", "0"), ("1-t", "0", "0")]


def index_edges(n, m):
    """The lattice's edges as sets of index pairs ((i, j), (i', j'))."""
    uv, F, families = grid_alternating_lattice(n, m)
    ij = [tuple(p) for p in np.rint(uv * [n, m]).astype(int).tolist()]
    edges = {frozenset((ij[a], ij[b])) for face in F for a, b in zip(face, np.roll(face, -1))}
    return ij, F, edges, families


def test_three_by_two_by_hand():
    """3 x 2 cells: 12 vertices, 12 triangles, 9 + 8 grid members and one diagonal per cell:
    (i, j) = (0,0), (2,0), (1,1) are even cells ("/" from (i, j) to (i+1, j+1)); (1,0),
    (0,1), (2,1) are odd ("\\" from (i+1, j) to (i, j+1))."""
    ij, F, edges, families = index_edges(3, 2)
    assert (len(ij), len(F), len(edges)) == (12, 12, 23)
    diagonals = {e for e in edges if all(abs(p - q) == 1 for p, q in zip(*sorted(e)))}
    expected = [((0, 0), (1, 1)), ((2, 0), (1, 1)), ((2, 0), (3, 1)),
                ((1, 1), (0, 2)), ((1, 1), (2, 2)), ((3, 1), (2, 2))]
    assert diagonals == {frozenset(e) for e in expected}
    # counter-clockwise in (u, v): every triangle has a positive signed area
    uv = np.array(ij, dtype=float)
    a, b, c = uv[F[:, 0]], uv[F[:, 1]], uv[F[:, 2]]
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    assert np.all(cross == 1.0)               # each half cell has area 1/2
    lines = {name: [[ij[v] for v in vertices] for vertices, _, _ in curves]
             for name, curves in families.items()}
    assert lines["diagonals"] == [[(0, 0), (1, 1), (2, 2)], [(2, 0), (3, 1)]]
    assert lines["antidiagonals"] == [[(0, 2), (1, 1), (2, 0)], [(2, 2), (3, 1)]]
    assert lines["rows"] == [[(0, 1), (1, 1), (2, 1), (3, 1)]]
    assert lines["columns"] == [[(1, 0), (1, 1), (1, 2)], [(2, 0), (2, 1), (2, 2)]]


def test_two_by_two_is_the_union_jack():
    """2 x 2 cells: the four diagonals meet at the centre, which has 8 members; the 8 boundary
    vertices have 3 each (16 members)."""
    ij, F, edges, _ = index_edges(2, 2)
    degree = {p: sum(p in e for e in edges) for p in ij}
    assert len(edges) == 16 and degree.pop((1, 1)) == 8
    assert set(degree.values()) == {3}


def spec(pattern="grid-alternating"):
    sides = [{"x": x, "y": y, "z": z, "range": [0, 1]} for x, y, z in SQUARE]
    return parse_spec({"name": "alternating", "units": "m", "boundary": {"sides": sides},
                       "mesh": {"divisions": [4, 4], "pattern": pattern},
                       "flow": {"steps": 20},
                       "redistribution": {"mode": "uniform", "omega": 100}}, "t.toml")


def test_spec_and_solve_of_a_flat_square():
    """The unit square in z = 0 at 4 x 4 is its own minimal surface and the uniform grid its
    equal spacing: the solve keeps every vertex, and the report counts 40 members of 1/4
    (rows, columns, sides) and 16 diagonals of sqrt(2)/4 in two cut-list groups."""
    s = spec()
    assert s.redistribution.families == ("rows", "columns", "boundary")
    solution = solve_spec(s)
    sides = [formula_side(*xyz, (0, 1)) for xyz in SQUARE]
    start = MAKERS["grid-alternating"](sides, (4, 4), "coons").mesh.V
    np.testing.assert_allclose(solution.V, start, atol=1e-12)
    np.testing.assert_allclose(solution.V[:, 2], 0.0, atol=1e-12)
    report = solution.report
    assert report["mesh"] == {"vertices": 25, "faces": 32, "edges": 56}
    V, E = solution.V, solution.edges
    lengths = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)
    assert np.sum(np.isclose(lengths, 0.25, atol=1e-12)) == 40
    assert np.sum(np.isclose(lengths, np.sqrt(2) / 4, atol=1e-12)) == 16
    assert [(g["count"], g["length"]) for g in report["members"]["groups"]] == \
        [(40, pytest.approx(0.25, abs=1e-12)), (16, pytest.approx(np.sqrt(2) / 4, abs=1e-12))]


def test_unknown_family_for_the_pattern():
    with pytest.raises(SpecError, match="unknown family 'meridians' for pattern "
                                        "'grid-alternating'"):
        sides = [{"x": x, "y": y, "z": z, "range": [0, 1]} for x, y, z in SQUARE]
        parse_spec({"boundary": {"sides": sides},
                    "mesh": {"divisions": [4, 4], "pattern": "grid-alternating"},
                    "redistribution": {"mode": "uniform", "omega": 100,
                                       "families": ["rows", "meridians"]}}, "t.toml")
