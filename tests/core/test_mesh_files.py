"""The numpy mesh readers and half-edge checks (meshing/mesh_files.py, meshing/half_edges.py):
every format read without openmesh, the fast parsers equal to the line-by-line reference parser,
declared sizes checked before allocating, and the faces OpenMesh would drop refused by name.
Where openmesh is installed, its half-edge facts are the second program the checks agree with."""

import numpy as np
import pytest

from TrussWorkbench.core.errors import MeshError
from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh, row_keys, unique_rows, validate_faces
from TrussWorkbench.meshing import half_edges, mesh_files, openmesh_adapter
from TrussWorkbench.meshing.text_formats import FORMATS, parse_text

from test_openmesh_adapter import binary_stl, example2_mesh


def write(tmp_path, filename, content):
    path = tmp_path / filename
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def read(path):
    return mesh_files.read_mesh(path, second_opinion=False)


@pytest.mark.parametrize("extension", FORMATS)
def test_round_trip_without_openmesh(tmp_path, extension):
    mesh = example2_mesh()
    back = read(mesh_files.write_mesh(mesh, tmp_path / f"example2{extension}"))
    assert (back.vertex_count, back.face_count, len(back.edges)) == (163, 276, 438)
    if extension == ".stl":       # single precision; the merged vertices in first-seen order
        np.testing.assert_allclose(back.V[back.F], mesh.V[mesh.F], atol=1e-6)
    else:
        np.testing.assert_array_equal(back.V, mesh.V)      # 17 digits: exact
        np.testing.assert_array_equal(back.F, mesh.F)


def test_fast_parsers_equal_the_line_by_line_parser(tmp_path):
    """Polygons, slashes, CRLF, tabs and extra spaces: the same arrays as text_formats."""
    cases = {
        "polygons.obj": "# a comment\nv 0 0 0\nv 1 0 0\r\nv 1 1 0\nv\t0 1 0\nv 2 0 0\nv 2 1 0\n"
                        "vn 0 0 1\nf 1/1/1 2/2/1 3/3/1  4/4/1\nf 2//1 5//1 6//1 3//1\n",
        "triangles.off": "OFF\n4 2 0\n\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
        "split-header.off": "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
        "colours.ply": "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                       "property float y\nproperty float z\nproperty uchar red\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n0 0 0 9\n1 0 0 9\n"
                       "1 1 0 9\n0 1 0 9\n4 0 1 2 3\n",
    }
    for filename, text in cases.items():
        path = write(tmp_path, filename, text)
        extension = path.suffix
        fast = mesh_files.parse_mesh_bytes(path.read_bytes(), extension, filename, str(path))
        slow = parse_text(str(path), extension, filename)
        np.testing.assert_array_equal(fast[0], slow[0], err_msg=filename)
        np.testing.assert_array_equal(fast[1], slow[1], err_msg=filename)
    assert read(tmp_path / "polygons.obj").face_count == 4


def binary_ply(path, V, F, order="<", extra=False, declared=None):
    vertex = [("x", order + "f8"), ("y", order + "f8"), ("z", order + "f8")]
    if extra:
        vertex.append(("quality", order + "f4"))
    table = np.zeros(len(V), dtype=vertex)
    for k, axis in enumerate("xyz"):
        table[axis] = V[:, k]
    faces = np.zeros(len(F), dtype=[("k", "u1"), ("ids", order + "i4", 3)])
    faces["k"], faces["ids"] = 3, F
    endian = "binary_little_endian" if order == "<" else "binary_big_endian"
    props = "".join(f"property {'double' if t.endswith('f8') else 'float'} {n}\n"
                    for n, t in vertex)
    header = (f"ply\nformat {endian} 1.0\nelement vertex {declared or len(V)}\n{props}"
              f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    path.write_bytes(header.encode() + table.tobytes() + faces.tobytes())
    return path


@pytest.mark.parametrize("order, extra", [("<", False), (">", True)])
def test_binary_ply_in_double_precision(tmp_path, order, extra):
    mesh = example2_mesh()
    back = read(binary_ply(tmp_path / "e2.ply", mesh.V, mesh.F, order, extra))
    np.testing.assert_array_equal(back.V, mesh.V)
    np.testing.assert_array_equal(back.F, mesh.F)


def test_sizes_are_checked_before_allocating(tmp_path):
    mesh = example2_mesh()
    huge = binary_ply(tmp_path / "huge.ply", mesh.V, mesh.F, declared=10 ** 9)
    with pytest.raises(MeshError, match="declares 1,000,000,000 vertex elements but holds only "
                                        r"7,\d+ of the 24,000,000,000 bytes"):
        read(huge)
    data = binary_ply(tmp_path / "whole.ply", mesh.V, mesh.F).read_bytes()
    with pytest.raises(MeshError, match="declares 276 face elements but holds only"):
        read(write(tmp_path, "truncated.ply", data[:-100]))
    with pytest.raises(MeshError, match="is not a PLY file"):
        read(write(tmp_path, "garbage.ply", b"\x00\xff garbage" * 100))
    with pytest.raises(MeshError, match="the PLY header of .* does not parse"):
        read(write(tmp_path, "header.ply", "ply\nformat ascii 1.0\nelement vertex many\n"
                                           "end_header\n"))
    text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" \
           "property float z\nelement face 1\nproperty list uchar int vertex_indices\n" \
           "end_header\n0 0 0\n1 0 0\n"
    with pytest.raises(MeshError, match="does not parse as ply"):
        read(write(tmp_path, "short.ply", text))


def test_stl_nan_and_fins_are_named(tmp_path):
    a, b, c, d, e = [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]
    good = read(binary_stl(tmp_path / "good.stl", [[a, b, c], [b, a, d]]))
    assert (good.vertex_count, good.face_count) == (4, 2)
    np.testing.assert_array_equal(good.F, [[0, 1, 2], [1, 0, 3]])
    with pytest.raises(MeshError, match="triangle 1 has a NaN or infinite coordinate"):
        read(binary_stl(tmp_path / "nan.stl", [[a, b, c], [b, a, [0, np.nan, 0]]]))
    with pytest.raises(MeshError, match="an edge is shared by more than two faces"):
        read(binary_stl(tmp_path / "fin.stl", [[a, b, c], [b, a, d], [a, b, e]]))
    with pytest.raises(MeshError, match=r"face 1 \[0, 1, 1\] repeats a vertex"):
        read(binary_stl(tmp_path / "sliver.stl", [[a, b, c], [a, b, b]]))
    ascii_stl = ("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                 "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n")
    assert read(write(tmp_path, "a.stl", ascii_stl)).face_count == 1
    with pytest.raises(MeshError, match="neither binary STL"):
        read(write(tmp_path, "junk.stl", b"\x01" * 200))


def test_what_openmesh_drops_is_refused_by_name(tmp_path):
    head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
    with pytest.raises(MeshError, match=r"faces 0 and 1 both run along the edge 0 -> 1 \(an "
                                        r"inconsistently oriented face\); reorient face 1"):
        read(write(tmp_path, "flipped.obj", head + "f 1 2 3\nf 1 2 4\n"))
    bowtie = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n"
    with pytest.raises(MeshError, match="vertex 0 is non-manifold"):
        read(write(tmp_path, "bowtie.obj", bowtie))
    with pytest.raises(MeshError, match="line 1 of .* does not parse as obj"):
        read(write(tmp_path, "garbage.obj", "v 0 zero 0\n"))


def test_topology_agrees_with_hand_counts_and_openmesh():
    disk = example2_mesh()
    facts = half_edges.topology(disk)
    assert (facts["vertices"], facts["edges"], facts["faces"]) == (163, 438, 276)
    assert facts["euler"] == 1 and facts["boundary_loops"] == 1 and facts["manifold"]
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], dtype=float)
    bowtie = SurfaceMesh(V, [[0, 1, 2], [0, 3, 4]], "bowtie")
    assert half_edges.topology(bowtie)["non_manifold_vertices"] == [0]
    # two cones meeting at their apex 0, each a closed fan: no boundary gap shows it
    fans = [[0, s + k, s + (k + 1) % 4] for s in (1, 5) for k in range(4)]
    cones = SurfaceMesh(np.random.default_rng(0).normal(size=(9, 3)), fans, "cones")
    assert half_edges.complex_vertices(cones.F, cones.vertex_count).tolist() == [0]
    if not openmesh_adapter.available():
        return
    for mesh in (disk, bowtie):
        assert half_edges.topology(mesh) == openmesh_adapter.topology(mesh)


def test_row_keys_order_rows_like_np_unique():
    rng = np.random.default_rng(1)
    rows = rng.integers(0, 50, size=(400, 3))
    unique, counts = unique_rows(rows, 50)
    expected, expected_counts = np.unique(rows, axis=0, return_counts=True)
    np.testing.assert_array_equal(unique, expected)
    np.testing.assert_array_equal(counts, expected_counts)
    big = rows * 1_000_000                 # beyond the direct key: ranks instead
    keys = row_keys(big, 50_000_001)
    assert (np.argsort(keys, kind="stable") == np.lexsort(big.T[::-1])).all()
    with pytest.raises(MeshError, match=r"face 2 \[3, 4, 5\] appears twice"):
        validate_faces([[0, 1, 2], [2, 3, 4], [3, 4, 5], [5, 4, 3]], 6)
