"""CurveNetwork: flat arrays checked by hand on a small grid, the paper's rules enforced."""

import math

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import formula_side, polyline_side
from TrussWorkbench.core.errors import NetworkError
from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh
from TrussWorkbench.core.layouts.network import Curve, CurveNetwork, network_from_patch
from TrussWorkbench.core.layouts.patch import annulus_patch, diamond_patch, grid_patch


def grid_mesh(n=3, m=2):
    """(n+1) x (m+1) vertices, id = j*(n+1) + i at (i, j, 0), quads split (i,j)-(i+1,j+1)."""
    j, i = np.divmod(np.arange((n + 1) * (m + 1)), n + 1)
    V = np.stack([i, j, 0 * i], axis=1).astype(float)
    faces = []
    for b in range(m):
        for a in range(n):
            p = b * (n + 1) + a
            faces += [[p, p + 1, p + n + 2], [p, p + n + 2, p + n + 1]]
    return SurfaceMesh(V, np.array(faces))


def curve(ids, family="rows", closed=False, side=-1):
    return Curve(np.array(ids, dtype=np.int64), closed, family, side)


def example2_patch():
    sides = [formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", (0, 1)),
             formula_side("t", "0", "0", (0, 1)),
             formula_side("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)", (0, 1)),
             formula_side("t", "1", "0", (0, 1))]
    return diamond_patch(sides, (11, 6))


def test_flat_arrays_by_hand():
    # 4 x 3 vertices:   8  9 10 11
    #                   4  5  6  7
    #                   0  1  2  3
    mesh = grid_mesh()
    network = CurveNetwork([curve([4, 5, 6, 7]), curve([1, 5, 9], "columns"),
                            curve([0, 1, 2, 3], "boundary", side=3)], mesh)
    np.testing.assert_array_equal(network.nodes, [4, 5, 6, 7, 1, 5, 9, 0, 1, 2, 3])
    np.testing.assert_array_equal(network.offsets, [0, 4, 7, 11])
    np.testing.assert_array_equal(network.curve_of_node, [0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2])
    np.testing.assert_array_equal(network.position_in_curve, [0, 1, 2, 3, 0, 1, 2, 0, 1, 2, 3])
    np.testing.assert_array_equal(network.next_node, [1, 2, 3, -1, 5, 6, -1, 8, 9, 10, -1])
    np.testing.assert_array_equal(network.prev_node, [-1, 0, 1, 2, -1, 4, 5, -1, 7, 8, 9])
    np.testing.assert_array_equal(network.side, [-1, -1, 3])
    np.testing.assert_array_equal(network.closed, [False, False, False])
    assert network.names == ["rows[0]", "columns[0]", "boundary[0]"]
    # vertex 5 is on the row and the column; vertex 1 is on the boundary curve, which alone
    # drives it (the column's end there does not count)
    np.testing.assert_array_equal(network.vertex_nodes[5], [1, 5])
    np.testing.assert_array_equal(network.vertex_nodes[1], [8, -1])
    np.testing.assert_array_equal(network.vertex_nodes[10], [-1, -1])
    assert not network.drives[4] and network.drives[8]
    np.testing.assert_array_equal(network.segments[:3], [[0, 1], [1, 2], [2, 3]])
    # inner segments of open inner curves: all but the first and the last
    np.testing.assert_array_equal(network.inner_segment,
                                  [False, True, False, False, False, False, False, False])
    T = network.node_tangents(mesh.V)
    np.testing.assert_allclose(T[[0, 1, 4]], [[1, 0, 0], [1, 0, 0], [0, 1, 0]])


def test_closed_curve_wraps():
    mesh = grid_mesh(2, 2)           # 3 x 3: ring around the centre vertex 4
    ring = curve([0, 1, 2, 5, 8, 7, 6, 3], "rings", closed=True)
    network = CurveNetwork([ring], mesh)
    assert network.next_node[7] == 0 and network.prev_node[0] == 7
    assert len(network.segments) == 8 and not network.inner_segment.any()
    T = network.node_tangents(mesh.V)
    np.testing.assert_allclose(T[0], [1 / math.sqrt(2), -1 / math.sqrt(2), 0])


def test_three_curves_at_a_vertex_is_refused():
    mesh = grid_mesh()
    curves = [curve([4, 5, 6, 7]), curve([1, 5, 9], "columns"), curve([0, 5, 10], "diagonals")]
    with pytest.raises(NetworkError) as caught:
        CurveNetwork(curves, mesh)
    message = str(caught.value)
    assert "vertex 5 lies on 3 curves (rows[0], columns[0], diagonals[0])" in message
    assert "drop one of the families columns, diagonals, rows" in message


def test_parallel_crossing_and_meeting_ends():
    mesh = grid_mesh()
    with pytest.raises(NetworkError, match=r"rows\[0\] and rows\[1\] cross at vertex 1 with "
                                           r"parallel tangents"):
        CurveNetwork([curve([0, 1, 2]), curve([1, 2, 3])], mesh)
    # two curves that only meet end to end (a corner) are fine even when collinear
    network = CurveNetwork([curve([0, 1]), curve([1, 2, 3])], mesh)
    np.testing.assert_array_equal(network.vertex_nodes[1], [1, 2])
    # a crossing at 45 degrees is fine
    CurveNetwork([curve([4, 5, 6]), curve([0, 5, 10], "diagonals")], mesh)


def test_curve_shape_errors():
    mesh = grid_mesh()
    CurveNetwork([curve([0, 5])], mesh)        # (0,0)-(1,1) is a quad's diagonal: an edge
    with pytest.raises(NetworkError, match=r"curve rows\[0\] joins vertices 1 and 4, which are "
                                           r"not a mesh edge"):
        CurveNetwork([curve([0, 1, 4])], mesh)   # (1,0)-(0,1) is the other diagonal
    with pytest.raises(NetworkError, match="1 vertices, an open curve needs at least 2"):
        CurveNetwork([curve([3])], mesh)
    with pytest.raises(NetworkError, match="2 vertices, a closed curve needs at least 3"):
        CurveNetwork([curve([0, 1], closed=True)], mesh)
    with pytest.raises(NetworkError, match="vertex 1 appears twice"):
        CurveNetwork([curve([0, 1, 2, 1])], mesh)
    with pytest.raises(NetworkError, match="outside 0..11"):
        CurveNetwork([curve([11, 12])], mesh)
    with pytest.raises(NetworkError, match="no curves"):
        CurveNetwork([], mesh)


def test_example2_network():
    patch = example2_patch()
    network = network_from_patch(patch, ["diagonals", "antidiagonals", "boundary"])
    assert network.curve_count == 38
    assert int(network.inner_segment.sum()) == 200
    assert len(network.segments) == 264 + 48
    driven = (network.vertex_nodes >= 0).sum(axis=1)
    inside = patch.vertex_side == -1
    # inner vertices on a diagonal and an antidiagonal; boundary vertices on their side alone,
    # corners on two sides
    assert (driven[inside] == 2).all()
    assert (driven[patch.vertex_side >= 0] == 1).all()
    assert (driven[patch.vertex_side == -2] == 2).all()
    boundary_nodes = network.vertex_nodes[patch.vertex_side >= 0, 0]
    assert (network.side[network.curve_of_node[boundary_nodes]] >= 0).all()


def test_network_from_patch_family_errors():
    patch = example2_patch()
    with pytest.raises(NetworkError, match="unknown family 'columns' for the diamond pattern; "
                                           "choose from diagonals, antidiagonals, rows, boundary"):
        network_from_patch(patch, ["diagonals", "columns"])
    with pytest.raises(NetworkError, match="no families chosen"):
        network_from_patch(patch, [])
    with pytest.raises(NetworkError, match="lies on 3 curves"):
        network_from_patch(patch, ["diagonals", "antidiagonals", "rows"])
    square = [polyline_side(p) for p in ([[0, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 1, 0]],
                                         [[1, 1, 0], [1, 0, 0]], [[1, 0, 0], [0, 0, 0]])]
    grid = grid_patch(square, (4, 4))
    network_from_patch(grid, ["rows", "columns", "boundary"])
    with pytest.raises(NetworkError, match="drop one of the families columns, diagonals, rows"):
        network_from_patch(grid, ["rows", "columns", "diagonals"])


def test_annulus_network():
    r = math.cosh(1.0)
    rings = [formula_side(f"{r}*cos(2*pi*t)", f"{r}*sin(2*pi*t)", "-1", (0, 1)),
             formula_side(f"{r}*cos(2*pi*t)", f"{r}*sin(2*pi*t)", "1", (0, 1))]
    patch = annulus_patch(rings, (12, 4))
    network = network_from_patch(patch, ["rings", "meridians", "boundary"])
    assert network.closed.sum() == 3 + 2
    assert len(network.segments) == 5 * 12 + 12 * 4
    driven = (network.vertex_nodes >= 0).sum(axis=1)
    assert (driven[patch.vertex_side == -1] == 2).all()
    assert (driven[patch.vertex_side >= 0] == 1).all()


def test_origin_start_checks_tangents_in_the_parameter_domain():
    square = [polyline_side(p) for p in ([[0, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 1, 0]],
                                         [[1, 1, 0], [1, 0, 0]], [[1, 0, 0], [0, 0, 0]])]
    patch = grid_patch(square, (4, 4), initial="origin")
    inner = patch.vertex_side == -1
    assert (patch.mesh.V[inner] == 0).all()      # every interior segment has zero length
    row = patch.families["rows"][1].vertices
    patch.families["copy"] = [Curve(row[1:4], False, "copy")]
    with pytest.raises(NetworkError, match=r"rows\[1\] and copy\[0\] cross at vertex \d+ with "
                                           "parallel tangents"):
        network_from_patch(patch, ["rows", "copy"])
    network_from_patch(patch, ["rows", "columns", "boundary"])
