"""Layouts by member length and the clipped diamond lattice of an n-sided outline (issue 16).

Hand counts: the 10 x 10 square with lattice spacing sqrt(2) has its nodes on the even-sum
integer points (the lattice's diagonals run at 45 degrees, rows along side 1 from corner 1):
61 of them, 41 inside, 20 on the sides; 100 right triangles of area 1; 160 members.
"""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import polyline_side
from TrussWorkbench.core.errors import BoundaryError, MeshError
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.layout import divisions_for_spacing, layout_patch
from TrussWorkbench.core.layouts.network import Curve, network_from_patch
from TrussWorkbench.core.layouts.outline_domain import mean_value_weights
from TrussWorkbench.core.layouts.outline_patch import outline_patch, smallest_angles
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import parse_spec


def polygon_sides(corners):
    corners = np.asarray(corners, dtype=float)
    count = len(corners)
    return [polyline_side([corners[k], corners[(k + 1) % count]]) for k in range(count)]


def regular(count, radius, phase=np.pi / 2):
    angles = phase + 2 * np.pi * np.arange(count) / count
    return np.column_stack([radius * np.cos(angles), radius * np.sin(angles),
                            np.zeros(count)])


SQUARE = [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]]
L_SHAPE = [[0, 0, 0], [10, 0, 0], [10, 4, 0], [4, 4, 0], [4, 10, 0], [0, 10, 0]]
TRIANGLE = [[0, 0, 0], [10, 0, 0], [3, 7, 0]]


def test_spacing_sets_the_divisions_of_the_structured_patches():
    rectangle = polygon_sides([[0, 0, 0], [0, 6, 0], [10, 6, 0], [10, 0, 0]])
    # sides 2 and 4 are 10 long, sides 1 and 3 are 6
    assert divisions_for_spacing(rectangle, "disk", "grid", 1.0) == (10, 6)
    # a diamond's member is the diagonal of a half cell: (10/2n, 6/2m) = (1, 1), sqrt(2) long
    assert divisions_for_spacing(rectangle, "disk", "diamond", np.sqrt(2)) == (5, 3)
    t = np.linspace(0, 1, 2001)
    rings = [polyline_side(np.column_stack([r * np.cos(2 * np.pi * t), r * np.sin(2 * np.pi * t),
                                            0 * t])) for r in (5.0, 3.0)]
    # mean ring length pi (5 + 3) = 25.1, gap 2
    assert divisions_for_spacing(rings, "annulus", "annulus", 1.0) == (25, 2)
    with pytest.raises(MeshError, match="at most 2000"):
        divisions_for_spacing(rectangle, "disk", "grid", 1e-3)


SPEC = """
name = "spaced"
units = "m"
[boundary]
[[boundary.sides]]
x = "0.05*(2*t-1)^2 - 0.05"
y = "t"
z = "0.25*sin(pi*t)"
range = [0, 1]
[[boundary.sides]]
points = [[0, 0, 0], [1, 0, 0]]
[[boundary.sides]]
x = "1 - 0.05*(2*t-1)^2 + 0.05"
y = "t"
z = "0.25*sin(pi*t)"
range = [0, 1]
[[boundary.sides]]
points = [[0, 1, 0], [1, 1, 0]]
[mesh]
{mesh}
pattern = "diamond"
[flow]
steps = 30
[redistribution]
mode = "uniform"
omega = 100
"""


def test_a_spacing_is_the_same_solve_as_its_divisions():
    import tomllib
    by_spacing = solve_spec(parse_spec(tomllib.loads(SPEC.format(mesh="spacing = 0.1"))))
    # the sides: 1.0 (straight) and about 1.146 (the arches): n = round(1 / 0.1414) = 7,
    # m = round(1.146 / 0.1414) = 8
    lengths = [side.length for side in by_spacing.patch.sides]
    hand = (round(0.5 * (lengths[1] + lengths[3]) / (0.1 * np.sqrt(2))),
            round(0.5 * (lengths[0] + lengths[2]) / (0.1 * np.sqrt(2))))
    by_divisions = solve_spec(parse_spec(tomllib.loads(SPEC.format(
        mesh=f"divisions = [{hand[0]}, {hand[1]}]"))))
    assert hand == (7, 8)
    assert by_spacing.patch.mesh.vertex_count == by_divisions.patch.mesh.vertex_count
    assert np.array_equal(by_spacing.V, by_divisions.V)


def test_the_clipped_square_matches_the_hand_count():
    patch = layout_patch(polygon_sides(SQUARE), "disk", "diamond", (1, 1), "coons",
                         spacing=np.sqrt(2), lattice="clipped")
    mesh = patch.mesh
    assert (mesh.vertex_count, mesh.face_count, len(mesh.edges)) == (61, 100, 160)
    assert (patch.vertex_side == -2).sum() == 4 and (patch.vertex_side >= 0).sum() == 16
    assert len(patch.families["diagonals"]) == len(patch.families["antidiagonals"]) == 9
    assert [len(c.vertices) for c in patch.families["boundary"]] == [6, 6, 6, 6]
    # every node on the even-sum integer points, every triangle of area 1
    V = mesh.V
    assert np.allclose(V[:, :2], np.round(V[:, :2]), atol=1e-12)
    assert (np.round(V[:, :2]).sum(axis=1) % 2 == 0).all()
    P = V[mesh.F]
    area = 0.5 * np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1)
    assert np.allclose(area, 1.0, atol=1e-12)


@pytest.mark.parametrize("corners", [TRIANGLE, L_SHAPE, regular(5, 7.0), regular(8, 6.0)],
                         ids=["triangle", "L", "pentagon", "octagon"])
def test_lines_run_boundary_to_boundary_and_no_layout_triangle_is_a_sliver(corners):
    for spacing in np.linspace(0.6, 1.6, 11):
        patch = outline_patch(polygon_sides(corners), spacing)
        network_from_patch(patch, ["diagonals", "antidiagonals", "boundary"])
        flat = np.column_stack([patch.uv, np.zeros(len(patch.uv))])
        assert smallest_angles(flat, patch.mesh.F).min() >= 15.0, spacing
        for family in ("diagonals", "antidiagonals"):
            for curve in patch.families[family]:
                sides = patch.vertex_side[curve.vertices]
                assert sides[0] != -1 and sides[-1] != -1
                assert (sides[1:-1] == -1).all()


def test_mean_value_weights_reproduce_linear_functions_in_a_concave_polygon():
    polygon = np.asarray(L_SHAPE, dtype=float)[:, :2]
    points = np.array([[1.0, 1.0], [8.0, 2.0], [2.0, 8.0], [3.9, 3.9]])
    weights = mean_value_weights(points, polygon)
    assert np.allclose(weights.sum(axis=1), 1.0, atol=1e-14)
    assert np.allclose(weights @ polygon, points, atol=1e-12)


def test_a_flat_outline_keeps_its_layout_because_curves_keep_their_end_ratio():
    """A plane outline with straight sides is its own minimal surface and the layout has every
    inner member of the target length: the flow must leave it alone.  With eq. 31's equal
    ends instead (every end ratio 1) the lines shift along themselves and shear the lattice."""
    patch = outline_patch(polygon_sides(regular(5, 7.0)), 1.0)
    settings = FlowSettings(model="mean-curvature", time_step=6.25e-3, steps=60,
                            mode="length", omega=800, length=1.0)
    families = ["diagonals", "antidiagonals"]
    kept = FlowSolver(patch, network_from_patch(patch, families), settings).run().V
    assert np.abs(kept - patch.mesh.V).max() < 1e-9 * 14
    for family in families:
        patch.families[family] = [Curve(c.vertices, c.closed, c.family, c.side)
                                  for c in patch.families[family]]
    sheared = FlowSolver(patch, network_from_patch(patch, families), settings).run().V
    assert np.abs(sheared - patch.mesh.V).max() > 0.05


def test_bad_outlines_are_refused_with_one_line():
    with pytest.raises(BoundaryError, match="a disk needs 3 to 8 sides, got 2"):
        outline_patch(polygon_sides(TRIANGLE)[:1] + [polyline_side([TRIANGLE[1], TRIANGLE[0]])],
                      1.0)
    star = regular(5, 5.0)[[0, 2, 4, 1, 3]]
    with pytest.raises(BoundaryError, match="cross"):
        outline_patch(polygon_sides(star), 1.0)
    with pytest.raises(MeshError, match='takes the grid or diamond or grid-alternating lattice'):
        outline_patch(polygon_sides(TRIANGLE), 1.0, pattern="annulus")
    with pytest.raises(MeshError, match="mesh.spacing must be a positive length"):
        outline_patch(polygon_sides(TRIANGLE), -1.0)
