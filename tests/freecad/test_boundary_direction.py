"""Boundary.Reversed runs the loop the other way (issue 12, point 4): side 1 keeps its place,
the side before it becomes side 2, and everything downstream stays valid.  Checked against
the geometry: the same four lines bound the same Coons grid (the same points), whose triangles
now face the other way."""

import numpy as np

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()
import Part  # noqa: E402

import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench.document import geometry  # noqa: E402

CORNERS = [(0, 0, 0), (1000, 0, 400), (1000, 1000, 0), (0, 1000, 400)]


def four_lines(doc, prefix):
    lines = []
    for k in range(4):
        line = doc.addObject("Part::Feature", f"{prefix}{k + 1}")
        line.Shape = Part.makeLine(FreeCAD.Vector(*CORNERS[k]),
                                   FreeCAD.Vector(*CORNERS[(k + 1) % 4]))
        lines.append(line)
    return lines


def chain(doc, reverse):
    boundary = tw.make_boundary(doc, four_lines(doc, "B" if reverse else "F"), reverse=reverse,
                                name="Reversed" if reverse else "Forward")
    patch = tw.make_patch(boundary, divisions=(4, 2))
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    form = tw.make_form_finding(patch, network, mode="uniform", omega=20.0, steps=20)
    doc.recompute()
    for obj in (boundary, patch, network, form):
        assert obj.isValid() and obj.Status.startswith("OK"), (obj.Name, obj.Status)
    return boundary, patch, form


def mean_normal(mesh_feature):
    V, F = geometry.mesh_arrays(mesh_feature.Mesh)
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    normal = np.cross(b - a, c - a).sum(axis=0)
    return normal / np.linalg.norm(normal)


def test_reversed_swaps_sides_2_and_4_and_flips_the_surface(doc):
    forward, forward_patch, forward_form = chain(doc, reverse=False)
    backward, backward_patch, backward_form = chain(doc, reverse=True)
    assert list(forward.SideNames) == ["F1", "F2", "F3", "F4"]
    assert list(backward.SideNames) == ["B1", "B4", "B3", "B2"]
    # side 1 runs the other way: the loop now starts at L1's far end
    assert geometry.as_array(forward.CornerPoints).tolist() == [list(map(float, c))
                                                                for c in CORNERS]
    assert geometry.as_array(backward.CornerPoints).tolist() == [
        list(map(float, c)) for c in [CORNERS[1], CORNERS[0], CORNERS[3], CORNERS[2]]]
    # the same four lines bound the same grid points; the triangles face the other way
    points = [np.sort(np.round(geometry.mesh_arrays(p.Mesh)[0], 6).view("f8,f8,f8"), axis=0)
              for p in (forward_patch, backward_patch)]
    assert forward_patch.VertexCount == backward_patch.VertexCount == 15
    assert np.array_equal(points[0], points[1])
    assert np.dot(mean_normal(forward_patch), mean_normal(backward_patch)) < -0.99
    assert np.dot(mean_normal(forward_form), mean_normal(backward_form)) < -0.99
    assert abs(forward_form.Area.Value - backward_form.Area.Value) < \
        1e-6 * forward_form.Area.Value


def test_reversed_survives_save_and_reopen(doc, tmp_path):
    boundary, _, _ = chain(doc, reverse=True)
    path = str(tmp_path / "reversed.FCStd")
    doc.saveAs(path)
    reopened = FreeCAD.openDocument(path)
    try:
        again = reopened.getObject(boundary.Name)
        assert again.Reversed is True
        again.touch()
        reopened.recompute()
        assert again.isValid() and list(again.SideNames) == ["B1", "B4", "B3", "B2"]
    finally:
        FreeCAD.closeDocument(reopened.Name)
