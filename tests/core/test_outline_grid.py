"""The grid pattern on the outlines of issue 16: the clipped square lattice turned by 45 degrees
(rows along side 1, columns across, cells split along one diagonal), two-phase on the four
test outlines with the rows and columns prescribed.

Truths: the prescribed members equal the target (1 m); no triangle below 15 degrees; the area
against the fine references of tests/core/test_outline_solve.py (the L is plane: 64 exactly);
on the L-shape, whose sides run along the lattice, every triangle is a right isosceles half
cell (45 degrees).
"""

import os
from dataclasses import replace

import numpy as np
import pytest

from TrussWorkbench.core.errors import TrussError
from TrussWorkbench.core.layouts.outline_patch import smallest_angles
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import load_spec

OUTLINES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data",
                        "outlines")
FINE_AREA = {"triangle": 28.1976, "pentagon": 61.9997, "hexagon": 66.5071, "l_shape": 64.0}
AREA_TOLERANCE = {"triangle": 0.01, "pentagon": 0.01, "hexagon": 0.01, "l_shape": 1e-9}


def grid_spec(name, families=("rows", "columns")):
    spec = load_spec(os.path.join(OUTLINES, f"{name}.toml"))
    return replace(spec, mesh=replace(spec.mesh, pattern="grid"),
                   redistribution=replace(spec.redistribution, families=families))


@pytest.fixture(scope="module", params=sorted(FINE_AREA))
def solved(request):
    spec = grid_spec(request.param)
    return request.param, spec, solve_spec(spec)


def face_areas(V, F):
    P = V[F]
    return 0.5 * np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1)


def test_rows_and_columns_are_exact_and_no_triangle_is_a_sliver(solved):
    name, spec, solution = solved
    assert solution.patch.pattern == "grid"
    assert set(solution.patch.families) == {"rows", "columns", "boundary"}
    rows = {row["name"]: row for row in solution.report["families"]}
    for family in ("rows", "columns"):
        assert rows[family]["members"] > 10, (name, rows[family])
        assert rows[family]["max_rel_dev"] < 1e-9, (name, rows[family])
        assert abs(rows[family]["mean"] - 1.0) < 1e-9
    angles = smallest_angles(solution.V, solution.F)
    assert angles.min() >= 15.0, name
    if name == "l_shape":
        assert np.allclose(angles, 45.0, atol=1e-9)


def test_the_grid_area_matches_the_fine_reference(solved):
    name, _, solution = solved
    area = face_areas(solution.V, solution.F).sum()
    assert abs(area / FINE_AREA[name] - 1.0) < AREA_TOLERANCE[name], (name, area)


def test_rows_run_along_side_one():
    from TrussWorkbench.core.layouts.layout import layout_patch
    from TrussWorkbench.core.pipeline import build_sides
    spec = grid_spec("l_shape")
    sides = build_sides(spec.boundary)
    patch = layout_patch(sides, "disk", "grid", (1, 1), "coons", spacing=1.0)
    along = sides[0].end - sides[0].start
    along /= np.linalg.norm(along)
    V = patch.mesh.V
    for curve in patch.families["rows"]:
        steps = np.diff(V[curve.vertices], axis=0)
        steps /= np.linalg.norm(steps, axis=1)[:, None]
        assert np.allclose(np.abs(steps @ along), 1.0, atol=1e-9)


def test_a_clipped_grid_has_no_diagonals_family():
    with pytest.raises(TrussError) as error:
        solve_spec(grid_spec("triangle", families=("rows", "diagonals")))
    assert "unknown family 'diagonals'" in str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("pattern, alternating", [("grid", False),
                                                  ("grid-alternating", True)])
def test_the_clipped_split_alternates_for_grid_alternating(pattern, alternating):
    """Every whole cell of the clipped square lattice has exactly one of its diagonals as a
    member: the same one in every cell for a grid, the other one in the cells whose lower
    corner's lattice indices a + b are odd for grid-alternating (a checkerboard)."""
    from TrussWorkbench.core.catalog import PATTERNS
    from TrussWorkbench.core.layouts.clipped_lattice import (
        clipped_lattice, lattice_directions, pattern_row_direction)
    polygon = 6.0 * np.column_stack([np.cos(np.arange(5) * 2 * np.pi / 5),
                                     np.sin(np.arange(5) * 2 * np.pi / 5)])
    row = PATTERNS[pattern]
    lattice = clipped_lattice(polygon, 0.8, polygon[1] - polygon[0], polygon[0], row)
    _, e1, e2 = lattice_directions(pattern_row_direction(polygon[1] - polygon[0], True))
    ab = np.linalg.solve(np.column_stack([e1, e2]) * 0.8, (lattice.points - polygon[0]).T).T
    # the inside nodes (a node moved onto the boundary leaves its cells to the triangulation)
    on_lattice = np.all(np.abs(ab - np.round(ab)) < 1e-9, axis=1) & (lattice.edge == -1)
    index = {tuple(k): v for v, k in enumerate(np.round(ab).astype(int)) if on_lattice[v]}
    edges = {tuple(sorted(e)) for f in lattice.faces for e in ((f[0], f[1]), (f[1], f[2]),
                                                              (f[2], f[0]))}
    cells = 0
    for (a, b), corner in index.items():
        quad = [index.get(k) for k in ((a + 1, b), (a, b + 1), (a + 1, b + 1))]
        if None in quad:
            continue
        right, up, far = quad
        main = tuple(sorted((corner, far))) in edges
        anti = tuple(sorted((right, up))) in edges
        assert main != anti, (a, b)               # one diagonal per cell
        if main or anti:
            cells += 1
            assert main == (alternating and (a + b) % 2 == 1), (a, b)
    assert cells > 60          # of about 134 cells in the pentagon's 85.6 area


def test_the_form_finding_keeps_the_alternating_splits(tmp_path):
    """After the form finding a clipped patch's free cell splits are flipped towards fatter
    triangles (settle_cell_splits); grid-alternating's splits are the pattern: kept."""
    from TrussWorkbench.core.pipeline import laid_out
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    text = open(os.path.join(root, "tests", "data", "outlines", "triangle.toml")).read()
    text = text.replace('pattern = "diamond"', 'pattern = "grid-alternating"').replace(
        'mode = "length"', 'mode = "uniform"').replace("length = 1.0", "").replace(
        '"diagonals", "antidiagonals"', '"rows", "columns"').replace("steps = 400", "steps = 40")
    path = tmp_path / "triangle.toml"
    path.write_text(text)
    spec = load_spec(str(path))
    before = laid_out(spec)[2].mesh.F
    after = solve_spec(spec).F
    assert sorted(map(tuple, np.sort(before, axis=1))) == sorted(map(tuple, np.sort(after,
                                                                                    axis=1)))
