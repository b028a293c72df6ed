"""Remesh (static variant) of a Bezier face and of a mesh, checked against the exact face; the
Truss solids and exports checked against hand-computed volumes and groups."""

import csv

import numpy as np

import FreeCAD
import Mesh
import Part

import TrussWorkbench as tw
from TrussWorkbench.document.geometry import as_array, face_parameter_grid, vectors


def bezier_face(doc, name="Shell"):
    """A doubly curved Bezier patch 100 x 100 mm with a 3 x 3 control net."""
    net = [[(0, 0, 0), (50, 0, 30), (100, 0, 0)],
           [(0, 50, 20), (50, 50, 60), (100, 50, 20)],
           [(0, 100, 0), (50, 100, 30), (100, 100, 0)]]
    surface = Part.BezierSurface()
    surface.increase(2, 2)
    for i, row in enumerate(net):
        for j, point in enumerate(row):
            surface.setPole(i + 1, j + 1, FreeCAD.Vector(*point))
    feature = doc.addObject("Part::Feature", name)
    feature.Shape = surface.toShape()
    return feature


def distances_to_face(face, V):
    return np.array([face.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0] for p in V])


def test_remesh_of_a_bezier_face_stays_on_the_face_and_evens_the_rows(doc):
    shell = bezier_face(doc)
    doc.recompute()
    remesh = tw.make_remesh(shell, divisions=(6, 6), pattern="grid",
                            families=["rows", "columns", "boundary"], mode="uniform",
                            omega=50, steps=60, reference_divisions=48)
    doc.recompute()
    assert remesh.isValid(), remesh.Status
    V = as_array(remesh.Vertices)
    assert V.shape == (49, 3)
    face = shell.Shape.Faces[0]
    # Inner vertices are projected onto the reference triangulation, boundary vertices glide
    # on the finer boundary polylines: both within the reference's chord error of the exact
    # face.  By hand: z_uu = 2 (20 - 2 * 60 + 20) / 100^2 = 0.016 / mm at most (curvature
    # radius 62 mm); a reference cell's diagonal is 100 sqrt(2) / 48 = 2.95 mm, so the chord
    # error is at most 2.95^2 * 0.016 / 8 = 0.017 mm.
    assert remesh.MaxDistance.Value < 0.02
    assert distances_to_face(face, V).max() < 0.02
    # Uniform redistribution along rows and columns: every curve's segments end up closer to
    # their own mean than on the start (equal parameter steps of a non-uniform Bezier).
    start_remesh = tw.make_remesh(shell, divisions=(6, 6), pattern="grid",
                                  families=["rows", "columns", "boundary"], mode="uniform",
                                  omega=50, steps=0, reference_divisions=48, name="Start")
    doc.recompute()
    assert start_remesh.isValid(), start_remesh.Status
    rows = remesh.FamilyNames.index("rows")
    assert remesh.FamilyMaxRelDev[rows] < 0.5 * start_remesh.FamilyMaxRelDev[rows]
    assert remesh.Runs == 1 and remesh.StepsTaken == 60


def test_remesh_of_a_mesh_object(doc):
    shell = bezier_face(doc)
    doc.recompute()
    face = shell.Shape.Faces[0]
    V, F, _ = face_parameter_grid(face, 40, 40)
    mesh = doc.addObject("Mesh::Feature", "ShellMesh")
    mesh.Mesh = Mesh.Mesh((vectors(V), [tuple(int(i) for i in f) for f in F]))
    remesh = tw.make_remesh(mesh, divisions=(5, 5), pattern="diamond", mode="uniform",
                            omega=30, steps=30)
    doc.recompute()
    assert remesh.isValid(), remesh.Status
    R = as_array(remesh.Vertices)
    assert remesh.MaxDistance.Value < 1e-3    # the mesh points are float32
    assert distances_to_face(face, R).max() < 0.05
    # the four corners of the shell are found as the sharpest turns of the mesh boundary
    for corner in [(0, 0, 0), (100, 0, 0), (100, 100, 0), (0, 100, 0)]:
        assert np.min(np.linalg.norm(R - corner, axis=1)) < 1e-3


def flat_square_surface(doc, build, divisions=(2, 2)):
    sketch = build.polygon_sketch(doc, [(0, 0), (100, 0), (100, 100), (0, 100)], "Square")
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    patch = tw.make_patch(boundary, divisions=divisions, pattern="grid")
    surface = tw.make_form_finding(patch, None, mode="none", steps=2)
    return surface


def test_truss_solids_groups_and_exports(doc, build, tmp_path):
    surface = flat_square_surface(doc, build)
    rod = tw.make_truss(surface, profile="rod", diameter=4.0, node_diameter=10.0,
                        group_tolerance=0.1, name="Rods")
    tube = tw.make_truss(surface, profile="tube", diameter=4.0, wall=1.0, node_diameter=10.0,
                         group_tolerance=0.1, nodes=False, name="Tubes")
    doc.recompute()
    for obj in (surface, rod, tube):
        assert obj.isValid(), obj.Status
    # 2 x 2 grid of a 100 mm square: 12 sides of 50 mm and 4 diagonals of 50 sqrt(2) mm, 9 nodes
    assert (rod.MemberCount, rod.NodeCount, rod.GroupCount) == (16, 9, 2)
    setback = np.sqrt(5.0 ** 2 - 2.0 ** 2)          # sqrt(R^2 - r^2) node sphere / rod
    cuts = [50.0 - 2 * setback, 50.0 * np.sqrt(2) - 2 * setback]
    np.testing.assert_allclose(rod.GroupLengths, cuts, atol=1e-9)
    assert list(rod.GroupCounts) == [12, 4]
    solids = rod.Shape.Solids
    assert len(solids) == 16 + 9
    members = 12 * np.pi * 2.0 ** 2 * cuts[0] + 4 * np.pi * 2.0 ** 2 * cuts[1]
    nodes = 9 * 4.0 / 3.0 * np.pi * 5.0 ** 3
    assert abs(rod.Shape.Volume - (members + nodes)) < 1e-6 * (members + nodes)
    assert rod.Status == "OK: 16 members in 2 length groups, 9 nodes"
    # a tolerance of a tenth of the cut lengths would hide a 10 % spread: said in the Status
    rod.GroupTolerance = 5.0
    doc.recompute()
    assert rod.isValid() and rod.GroupCount == 2
    median = float(np.median([cuts[0]] * 12 + [cuts[1]] * 4))
    assert rod.Status == (
        "OK: 16 members in 2 length groups, 9 nodes; warning: GroupTolerance 5 mm is "
        f"{100 * 5.0 / median:.0f} % of the median member length {median:.4g} mm: members "
        "differing by that much share a cut-list group; lower GroupTolerance")
    rod.GroupTolerance = 0.1
    doc.recompute()
    ring = np.pi * (2.0 ** 2 - 1.0 ** 2)
    assert len(tube.Shape.Solids) == 16
    assert abs(tube.Shape.Volume - ring * (12 * cuts[0] + 4 * cuts[1])) < 1e-6 * tube.Shape.Volume

    step = tw.export_step(rod, tmp_path / "rods.step")
    assert step["bytes"] > 0 and (tmp_path / "rods.step").stat().st_size == step["bytes"]
    path = tw.export_cutlist(rod, tmp_path / "rods.csv")
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [int(r["count"]) for r in rows] == [12, 4]
    np.testing.assert_allclose([float(r["length"]) for r in rows], cuts, atol=1e-6)


def test_truss_follows_the_surface_and_refuses_an_uncomputed_one(doc, build, tmp_path):
    surface = flat_square_surface(doc, build)
    truss = tw.make_truss(surface, profile="rod", diameter=4.0, node_diameter=10.0)
    doc.recompute()
    assert truss.isValid()
    z_before = truss.Shape.BoundBox.ZMax
    surface.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 250), FreeCAD.Rotation())
    doc.recompute()
    assert abs(truss.Shape.BoundBox.ZMax - z_before - 250) < 1e-9
    lonely = tw.make_truss(tw.make_form_finding(surface.Patch, None, mode="none", steps=1,
                                                name="Pending"), name="Lonely")
    try:
        tw.export_step(lonely, tmp_path / "never.step")
    except ValueError as error:
        assert "Lonely" in str(error) and "recompute" in str(error)
    else:
        raise AssertionError("export_step of an uncomputed truss must fail")
