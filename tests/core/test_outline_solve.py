"""The four outlines of issue 16 solved by two-phase form finding on the clipped lattice.

Each spec (tests/data/outlines/) lays 1 m members over its outline; the checks: every
prescribed member equal to the target to 1e-9 (two-phase), no triangle with an angle below 15
degrees after form finding, and the surface area against a fine reference.  The references
are a second computation: the same outline at spacing / 8 (the hexagon / 6) under mean
curvature flow alone, 3000 steps towards a normal speed of 1e-6 (/tmp scripts of issue 16,
numbers below); the L is plane, its area is 10 x 10 - 6 x 6 = 64 exactly.  The truss is a
coarse triangulation of that surface, so its area differs by O(h^2): within 1 %.
"""

import os

import numpy as np
import pytest

from TrussWorkbench.core.layouts.outline_patch import smallest_angles
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import load_spec

OUTLINES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data",
                        "outlines")
FINE_AREA = {"triangle": 28.1976, "pentagon": 61.9997, "hexagon": 66.5071, "l_shape": 64.0}
AREA_TOLERANCE = {"triangle": 0.01, "pentagon": 0.01, "hexagon": 0.01, "l_shape": 1e-9}


def face_areas(V, F):
    P = V[F]
    return 0.5 * np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1)


@pytest.fixture(scope="module", params=sorted(FINE_AREA))
def solved(request):
    spec = load_spec(os.path.join(OUTLINES, f"{request.param}.toml"))
    return request.param, spec, solve_spec(spec)


def test_the_prescribed_members_are_exact(solved):
    name, spec, solution = solved
    rows = {row["name"]: row for row in solution.report["families"]}
    for family in spec.redistribution.families:
        row = rows[family]
        assert row["members"] > 10, (name, row)
        assert row["max_rel_dev"] < 1e-9, (name, row)
        assert abs(row["mean"] - spec.redistribution.length) < 1e-9


def test_no_triangle_is_a_sliver_after_form_finding(solved):
    name, _, solution = solved
    assert smallest_angles(solution.V, solution.F).min() >= 15.0, name


def test_the_area_matches_the_fine_reference(solved):
    name, _, solution = solved
    area = face_areas(solution.V, solution.F).sum()
    assert abs(area / FINE_AREA[name] - 1.0) < AREA_TOLERANCE[name], (name, area)


def test_the_truss_covers_the_outline_once(solved):
    """Every face faces the same way as its neighbours and the boundary is one loop through
    all the side nodes."""
    _, _, solution = solved
    loops = solution.patch.mesh.boundary_loops()
    assert len(loops) == 1
    on_sides = np.flatnonzero(solution.patch.vertex_side != -1)
    assert sorted(loops[0]) == sorted(on_sides.tolist())


@pytest.mark.parametrize("name", sorted(FINE_AREA))
def test_with_the_boundary_curves_the_sides_are_uniform_and_the_lattice_still_exact(name):
    """The network of the issue: the diagonals, the antidiagonals and the boundary as one curve
    per side (uniform, its nodes gliding along the side)."""
    from dataclasses import replace
    spec = load_spec(os.path.join(OUTLINES, f"{name}.toml"))
    families = ("diagonals", "antidiagonals", "boundary")
    spec = replace(spec, redistribution=replace(spec.redistribution, families=families))
    solution = solve_spec(spec)
    rows = {row["name"]: row for row in solution.report["families"]}
    assert rows["diagonals"]["max_rel_dev"] < 1e-9 and rows["antidiagonals"]["max_rel_dev"] < 1e-9
    assert rows["boundary"]["max_rel_dev"] < 1e-6, rows["boundary"]      # equal on each side
    assert len(solution.patch.families["boundary"]) == len(solution.patch.sides)
    assert smallest_angles(solution.V, solution.F).min() >= 15.0
