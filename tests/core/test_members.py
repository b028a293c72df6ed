"""Member and node tables, the setback rule, the CSV schedules (no FreeCAD needed).

The small fixed mesh: a 2 x 2 grid of 1000 mm squares, each split by the diagonal from its
(i, j) corner to its (i+1, j+1) corner: 9 nodes, 12 members of 1000 mm and 4 of 1000 sqrt(2).
Tube 40 x 3, nodes of 100 mm: setback = sqrt(50^2 - 20^2) = sqrt(2100) = 45.8257569...
"""

import csv
import math
import os

import numpy as np
import pytest

from TrussWorkbench.core.errors import TrussError
from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh
from TrussWorkbench.fabrication import Profile, fabricate, member_table, node_table, setback
from TrussWorkbench.fabrication.schedules import (CUTLIST_HEADER, NODE_HEADER, write_cutlist_csv,
                                                  write_node_csv)

DATA = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data")
TUBE = Profile("tube", 40.0, 3.0)


def split_grid(n=2, m=2, h=1000.0):
    """Vertex (i, j) is j (n+1) + i at (i h, j h, 0); quads split from (i, j) to (i+1, j+1)."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(m + 1), indexing="xy")
    V = np.c_[i.ravel() * h, j.ravel() * h, np.zeros(i.size)]
    v = lambda a, b: b * (n + 1) + a  # noqa: E731
    F = [f for a in range(n) for b in range(m)
         for f in ([v(a, b), v(a + 1, b), v(a + 1, b + 1)],
                   [v(a, b), v(a + 1, b + 1), v(a, b + 1)])]
    return SurfaceMesh(V, np.array(F))


def test_setback_puts_the_cut_rim_on_the_node_sphere():
    assert setback(TUBE, 100.0) == pytest.approx(math.sqrt(2100.0), rel=1e-15)
    # a point of the cut end's outer rim: setback along the axis, r across it
    rim = np.array([setback(TUBE, 100.0), TUBE.outer_radius, 0.0])
    assert np.linalg.norm(rim) == pytest.approx(50.0, rel=1e-15)
    assert setback(Profile("rod", 10.0), 26.0) == pytest.approx(12.0, rel=1e-15)


def test_profiles_areas_and_bad_profiles():
    assert TUBE.area == pytest.approx(math.pi * (20.0 ** 2 - 17.0 ** 2), rel=1e-15)
    assert Profile("rod", 10.0).area == pytest.approx(25 * math.pi, rel=1e-15)
    with pytest.raises(TrussError, match="wall 20"):
        Profile("tube", 40.0, 20.0)
    with pytest.raises(TrussError, match="profile 'square' is unknown"):
        Profile("square", 40.0, 3.0)
    with pytest.raises(TrussError, match="node_diameter 40"):
        setback(TUBE, 40.0)


def test_member_table_of_the_split_grid():
    mesh = split_grid()
    table = member_table(mesh.V, mesh.edges, TUBE, 100.0)
    diagonal = [2, 5, 9, 12]    # edges (0,4) (1,5) (3,7) (4,8) in the sorted edge list
    assert mesh.edges[diagonal].tolist() == [[0, 4], [1, 5], [3, 7], [4, 8]]
    expected = np.full(16, 1000.0)
    expected[diagonal] = 1000.0 * math.sqrt(2.0)
    np.testing.assert_allclose(table.node_length, expected, rtol=1e-15)
    np.testing.assert_allclose(table.cut_length, expected - 2 * math.sqrt(2100.0), rtol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(table.direction, axis=1), 1.0, rtol=1e-15)
    assert table.labels[:3] == ["M0000", "M0001", "M0002"]


def test_too_short_member_is_named():
    V = np.array([[0, 0, 0], [1000, 0, 0], [0, 80, 0]], dtype=float)
    E = np.array([[0, 1], [0, 2], [1, 2]])
    with pytest.raises(TrussError, match=r"member M0001 \(nodes 0-2\) is 80 long"):
        member_table(V, E, TUBE, 100.0)
    with pytest.raises(TrussError, match="member M0000 joins nodes 0 and 1 at the same point"):
        member_table(np.zeros((2, 3)), np.array([[0, 1]]), TUBE, 100.0)


def test_node_schedule_valences_and_angles():
    mesh = split_grid()
    nodes = node_table(mesh.V, mesh.edges)
    assert nodes.valence.sum() == 2 * len(mesh.edges)
    # corners (0,0), (2,2) carry a diagonal; (2,0), (0,2) do not; centre 4 + 2 diagonals
    assert nodes.valence.tolist() == [3, 4, 2, 4, 6, 4, 2, 4, 3]
    assert nodes.members[0].tolist() == [0, 1, 2]
    np.testing.assert_allclose(nodes.angles[0], [90.0, 45.0, 45.0], atol=1e-12)
    np.testing.assert_allclose(nodes.angles[2], [90.0], atol=1e-12)
    np.testing.assert_allclose(nodes.min_angle, [45, 45, 90, 45, 45, 45, 90, 45, 45], atol=1e-12)
    # at the centre: 6 members, 15 pairs; the two diagonals are opposite (180 degrees)
    assert len(nodes.angles[4]) == 15
    assert max(nodes.angles[4]) == pytest.approx(180.0, abs=1e-12)


def test_node_angles_of_a_tetrahedron_corner():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    E = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
    nodes = node_table(V, E)
    np.testing.assert_allclose(nodes.angles[0], [90.0, 90.0, 90.0], atol=1e-12)
    # at (1,0,0): towards the origin and towards (0,1,0): 45 degrees; (0,1,0)-(0,0,1): 60
    np.testing.assert_allclose(nodes.angles[1], [45.0, 45.0, 60.0], atol=1e-12)


def test_grouped_prototypes_are_centred_on_their_members():
    mesh = split_grid(4, 3, 1000.0)
    V = mesh.V.copy()
    V[:, 2] = np.random.default_rng(1).uniform(-3.0, 3.0, len(V))   # lengths spread by mm
    fab = fabricate(V, mesh.edges, TUBE, 100.0, tolerance=5.0)
    assert sum(g.count for g in fab.groups) == len(mesh.edges)
    origin, direction = fab.placements()
    nominal = fab.group_length_of_member
    first_end = origin - fab.members.start
    last_end = fab.members.end - (origin + nominal[:, None] * direction)
    np.testing.assert_allclose(np.linalg.norm(first_end, axis=1),
                               np.linalg.norm(last_end, axis=1), rtol=1e-9)
    offset = np.linalg.norm(first_end, axis=1) - fab.members.setback
    np.testing.assert_allclose(offset, 0.5 * (fab.members.cut_length - nominal), atol=1e-9)
    assert np.abs(offset).max() < 5.0 / 4 + 1e-9


def test_cutlist_csv_matches_the_hand_checked_golden_file(tmp_path):
    mesh = split_grid()
    fab = fabricate(mesh.V, mesh.edges, TUBE, 100.0, tolerance=0.5)
    path = write_cutlist_csv(fab, tmp_path / "grid-cutlist.csv")
    with open(path, "rb") as written, open(os.path.join(DATA, "golden_cutlist.csv"), "rb") as gold:
        assert written.read() == gold.read()
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == CUTLIST_HEADER
    assert sum(int(r[2]) for r in rows[1:]) == 16
    assert rows[2][6].split() == ["M0002", "M0005", "M0009", "M0012"]


def test_node_csv_rows(tmp_path):
    mesh = split_grid()
    fab = fabricate(mesh.V, mesh.edges, TUBE, 100.0, tolerance=0.5)
    with open(write_node_csv(fab, tmp_path / "grid-nodes.csv"), newline="") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == NODE_HEADER
    assert rows[1] == ["N0000", "0.0", "0.0", "0.0", "3", "45.0", "M0000 M0001 M0002",
                       "90.0 45.0 45.0"]
    assert sum(int(r[4]) for r in rows[1:]) == 2 * 16
    assert [float(v) for v in rows[9][1:4]] == [2000.0, 2000.0, 0.0]


def test_scaled_truss_equals_the_truss_of_scaled_input():
    mesh = split_grid(3, 2, 1.0)                       # in m
    in_m = fabricate(mesh.V, mesh.edges, Profile("tube", 0.04, 0.003), 0.1, 0.0005)
    in_mm = fabricate(mesh.V * 1000, mesh.edges, TUBE, 100.0, 0.5)
    scaled = in_m.scaled(1000.0)
    assert scaled.profile == in_mm.profile
    assert [g.members for g in scaled.groups] == [g.members for g in in_mm.groups]
    np.testing.assert_allclose([g.length for g in scaled.groups],
                               [g.length for g in in_mm.groups], rtol=1e-14)
    np.testing.assert_allclose(scaled.members.cut_length, in_mm.members.cut_length, rtol=1e-14)
    np.testing.assert_allclose(scaled.placements()[0], in_mm.placements()[0], rtol=1e-14,
                               atol=1e-9)
    assert scaled.members.setback == pytest.approx(in_mm.members.setback, rel=1e-14)
    np.testing.assert_allclose(scaled.nodes.V, in_mm.nodes.V, rtol=1e-15)
