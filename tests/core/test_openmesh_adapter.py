"""OpenMesh adapter: file round trips, the faces OpenMesh would drop refused, half-edge facts,
edge paths.  (Lives in tests/core because it needs no FreeCAD.)  The tests of OpenMesh itself
skip where it cannot be imported (the openmesh-blocked lane, `make test-no-openmesh`); the edge
paths need no openmesh and always run."""

import math

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import formula_side, polyline_side
from TrussWorkbench.core.errors import MeshError
from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh
from TrussWorkbench.core.layouts.patch import annulus_patch, diamond_patch, grid_patch
from TrussWorkbench.meshing.openmesh_adapter import (declared_counts, read_mesh,
                                                     require_surface, to_trimesh, topology,
                                                     trace_edge_path, trace_polyline,
                                                     write_mesh)
from TrussWorkbench.meshing.openmesh_adapter import available as openmesh_available
from TrussWorkbench.meshing.text_formats import FORMATS

needs_openmesh = pytest.mark.skipif(not openmesh_available(),
                                    reason="openmesh blocked in this lane (or not installed)")


def square_sides():
    corners = [[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0], [0, 0, 0]]
    return [polyline_side([a, b]) for a, b in zip(corners[:-1], corners[1:])]


def example2_mesh():
    sides = [formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", (0, 1)),
             formula_side("t", "0", "0", (0, 1)),
             formula_side("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)", (0, 1)),
             formula_side("t", "1", "0", (0, 1))]
    return diamond_patch(sides, (11, 6)).mesh


@needs_openmesh
@pytest.mark.parametrize("extension", FORMATS)
def test_round_trip(tmp_path, extension):
    mesh = example2_mesh()
    path = write_mesh(mesh, tmp_path / f"example2{extension}")
    back = read_mesh(path)
    assert (back.vertex_count, back.face_count, len(back.edges)) == (163, 276, 438)
    # OpenMesh reads single precision
    if extension == ".stl":       # a triangle soup: vertices renumbered, compare triangles
        def key(M):
            return np.sort(np.round(M.V[M.F], 6).reshape(len(M.F), -1), axis=0)
        np.testing.assert_allclose(key(back), key(mesh), atol=1e-6)
    else:
        np.testing.assert_allclose(back.V, mesh.V, atol=1e-7)
        np.testing.assert_array_equal(back.F, mesh.F)
    assert declared_counts(str(path))[1:] == (276, 276)


@needs_openmesh
def test_text_writers_keep_full_precision(tmp_path):
    V = np.array([[0.123456789012345, 0, 0], [1, 0, 0], [0, 1, 0]])
    path = write_mesh(SurfaceMesh(V, [[0, 1, 2]], "tiny"), tmp_path / "tiny.obj")
    with open(path) as handle:
        assert "v 0.123456789012345 0 0" in handle.read()


def write(tmp_path, filename, text):
    path = tmp_path / filename
    path.write_text(text)
    return path


@needs_openmesh
def test_text_files_are_checked_in_numpy_before_openmesh(tmp_path):
    head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
    cases = {
        "nonmanifold.obj": (head + "f 1 2 3\nf 2 1 4\nf 1 2 5\n", "non-manifold"),
        "duplicate.obj": (head + "f 1 2 3\nf 1 2 3\n", r"face 0 \[0, 1, 2\] appears twice"),
        "range.obj": (head + "f 1 2 3\nf 1 2 9\n", "face 1 refers to a vertex outside 0..4"),
        "repeat.obj": (head + "f 1 2 3\nf 1 2 2\n", r"face 1 \[0, 1, 1\] repeats a vertex"),
        "flipped.obj": (head + "f 1 2 3\nf 1 2 4\n", r"OpenMesh refused face 1 \[0, 1, 3\]"),
        "nan.obj": ("v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n", "vertex 1 has a NaN"),
        "garbage.obj": ("v 0 zero 0\n", "line 1 of .* does not parse as obj"),
        "nan.off": ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n", "vertex 2 has a NaN"),
        "repeat.ply": ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                       "0 1 0\n3 0 1 1\n", "repeats a vertex"),
    }
    for filename, (text, message) in cases.items():
        with pytest.raises(MeshError, match=message):
            read_mesh(write(tmp_path, filename, text))


def binary_stl(path, triangles):
    record = np.dtype([("normal", "<f4", 3), ("points", "<f4", (3, 3)), ("attribute", "<u2")])
    data = np.zeros(len(triangles), dtype=record)
    data["points"] = triangles
    with open(path, "wb") as handle:
        handle.write(b"\0" * 80 + np.uint32(len(triangles)).tobytes() + data.tobytes())
    return path


@needs_openmesh
def test_binary_files_openmesh_drops_or_splits_are_caught(tmp_path, capfd):
    a, b, c, d, e = [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]
    good = binary_stl(tmp_path / "good.stl", [[a, b, c], [b, a, d]])
    assert declared_counts(str(good)) == (None, 2, 2)
    mesh = read_mesh(good)
    assert (mesh.vertex_count, mesh.face_count) == (4, 2)
    with pytest.raises(MeshError, match="vertices had to be duplicated"):
        read_mesh(binary_stl(tmp_path / "fin.stl", [[a, b, c], [b, a, d], [a, b, e]]))
    with pytest.raises(MeshError, match="read 1 of 2 triangles"):
        read_mesh(binary_stl(tmp_path / "sliver.stl", [[a, b, c], [a, b, b]]))
    # OpenMesh's own complaints are captured into our message, not printed
    assert capfd.readouterr().err == ""


@needs_openmesh
def test_polygons_are_triangulated_and_isolated_vertices_dropped(tmp_path):
    quad = write(tmp_path, "quad.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                                       "9 9 9\n4 0 1 2 3\n")
    assert declared_counts(str(quad)) == (5, 1, 2)
    mesh = read_mesh(quad)
    assert (mesh.vertex_count, mesh.face_count) == (4, 2)
    np.testing.assert_allclose(mesh.V.max(axis=0), [1, 1, 0])


@needs_openmesh
def test_file_errors(tmp_path):
    with pytest.raises(MeshError, match="no such mesh file"):
        read_mesh(tmp_path / "missing.obj")
    with pytest.raises(MeshError, match="no such mesh file"):
        read_mesh(write(tmp_path, "empty.obj", ""))
    with pytest.raises(MeshError, match="unknown mesh format '.step'"):
        read_mesh(tmp_path / "shell.step")
    with pytest.raises(MeshError, match="no triangles"):
        read_mesh(write(tmp_path, "points.obj", "v 0 0 0\nv 1 0 0\n"))
    mesh = example2_mesh()
    with pytest.raises(MeshError, match="cannot write"):
        write_mesh(mesh, tmp_path / "no" / "such" / "dir.obj")


@needs_openmesh
def test_faces_are_validated_before_openmesh():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    with pytest.raises(MeshError, match="repeats a vertex"):
        to_trimesh(V, [[0, 1, 1]], "bad")               # would segfault in OpenMesh
    with pytest.raises(MeshError, match="appears twice"):
        to_trimesh(V, [[0, 1, 2], [1, 2, 0]], "bad")
    with pytest.raises(MeshError, match=r"OpenMesh refused face 1 \[1, 2, 3\]"):
        to_trimesh(V, [[0, 1, 2], [1, 2, 3]], "flipped")  # edge 1-2 twice in one direction
    assert to_trimesh(V, [[0, 1, 2], [1, 3, 2]]).n_faces() == 2


def test_topology_of_patches():
    disk = topology(example2_mesh())
    assert (disk["vertices"], disk["edges"], disk["faces"]) == (163, 438, 276)
    assert disk["euler"] == 1 and disk["boundary_loop_sizes"] == [48] and disk["manifold"]
    r = math.cosh(1.0)
    rings = [formula_side(f"{r}*cos(2*pi*t)", f"{r}*sin(2*pi*t)", "-1", (0, 1)),
             formula_side(f"{r}*cos(2*pi*t)", f"{r}*sin(2*pi*t)", "1", (0, 1))]
    annulus = annulus_patch(rings, (12, 3)).mesh
    facts = require_surface(annulus, boundary_loops=2)
    assert facts["euler"] == 0 and facts["boundary_loop_sizes"] == [12, 12]
    with pytest.raises(MeshError, match="2 boundary loops, expected 1"):
        require_surface(annulus, boundary_loops=1)
    bowtie = SurfaceMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]],
                         [[0, 1, 2], [0, 3, 4]], "bowtie")
    assert topology(bowtie)["non_manifold_vertices"] == [0]
    with pytest.raises(MeshError, match="vertex 0 is non-manifold"):
        require_surface(bowtie)


def test_trace_edge_path_on_a_grid():
    mesh = grid_patch(square_sides(), (4, 4)).mesh        # id = j*5 + i at (i/4, j/4)
    np.testing.assert_array_equal(trace_edge_path(mesh, 0, 24), [0, 6, 12, 18, 24])
    np.testing.assert_array_equal(trace_edge_path(mesh, 0, 4), [0, 1, 2, 3, 4])
    # across the split diagonals there is no shortcut: the shortest path is Manhattan, 2.0
    path = trace_edge_path(mesh, 4, 20)
    steps = np.linalg.norm(np.diff(mesh.V[path], axis=0), axis=1)
    assert steps.sum() == pytest.approx(2.0)
    np.testing.assert_array_equal(trace_polyline(mesh, [0, 24, 20]), [0, 6, 12, 18, 24, 23, 22,
                                                                       21, 20])
    assert trace_edge_path(mesh, 7, 7).tolist() == [7]
    with pytest.raises(MeshError, match="vertex 25 is outside 0..24"):
        trace_edge_path(mesh, 0, 25)
    two = SurfaceMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]],
                      [[0, 1, 2], [3, 4, 5]], "pieces")
    with pytest.raises(MeshError, match="different pieces"):
        trace_edge_path(two, 0, 4)
