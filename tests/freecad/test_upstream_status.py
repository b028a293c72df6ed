"""A result whose input failed is marked failed-upstream, invalid, with the failed input in
its Status, and comes back when the input is fixed (objects/upstream.py)."""

import pytest

from conftest import FreeCAD  # noqa: F401 (puts FreeCAD on sys.path before the import below)

import TrussWorkbench as tw

CORNERS = [(0, 0, 0), (1000, 0, 400), (1000, 1000, 0), (0, 1000, 400)]


@pytest.fixture
def chain(doc):
    lines = []
    for i, (a, b) in enumerate(zip(CORNERS, CORNERS[1:] + CORNERS[:1])):
        line = doc.addObject("Part::Line", f"Side{i + 1}")
        line.X1, line.Y1, line.Z1 = a
        line.X2, line.Y2, line.Z2 = b
        lines.append(line)
    doc.recompute()
    boundary = tw.make_boundary(doc, lines)
    patch = tw.make_patch(boundary, divisions=(6, 6))
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    form = tw.make_form_finding(patch, network, steps=20)
    truss = tw.make_truss(form)
    doc.recompute()
    assert all(o.isValid() for o in doc.Objects)
    return lines, boundary, [patch, network, form, truss]


def test_a_broken_boundary_marks_every_result_downstream(doc, chain):
    lines, boundary, results = chain
    lines[0].X1 = -300.0             # one end of side 1 moves: the loop no longer closes
    doc.recompute()
    assert not boundary.isValid()
    assert boundary.Status.startswith("Error: Boundary: the loop does not close")
    reason = boundary.Status[len("Error: "):]
    for obj in results:
        assert not obj.isValid(), obj.Name
        assert obj.Status == "Failed upstream: " + reason, obj.Name


def test_fixing_the_input_brings_the_chain_back_without_solving_again(doc, chain):
    lines, boundary, results = chain
    form = results[2]
    runs = form.Runs
    lines[0].X1 = -300.0
    doc.recompute()
    doc.recompute()                   # a second recompute changes nothing
    assert not results[-1].isValid()
    lines[0].X1 = 0.0
    doc.recompute()
    assert boundary.isValid() and boundary.Status.startswith("OK")
    for obj in results:
        assert obj.isValid() and obj.Status.startswith("OK"), (obj.Name, obj.Status)
    assert form.Runs == runs          # the same geometry as before: the stored result


def test_a_patch_made_on_an_invalid_boundary_says_so(doc, chain):
    lines, boundary, _ = chain
    lines[2].X2 = 500.0
    doc.recompute()
    patch = tw.make_patch(boundary)
    doc.recompute()
    assert not patch.isValid()
    assert patch.Status.startswith("Failed upstream: Boundary: ")


def test_a_document_saved_before_error_kind_gets_it_from_the_saved_status(doc, chain, tmp_path):
    """The readers ask ErrorKind (objects.outcome), never the Status text: a document saved
    before the property existed gets it on reopening, read once from each saved Status."""
    lines, boundary, (patch, network, form, truss) = chain
    saved = {boundary: ("OK: 4 sides", ""),
             patch: ("Error: Patch: a stale error of an old release", "input"),
             form: ("Cancelled: by the user; the previous result is kept", "cancelled"),
             truss: ("Failed upstream: FormFinding: cancelled", "upstream")}
    expected = {}
    for obj, (status, kind) in saved.items():
        obj.removeProperty("ErrorKind")
        obj.Status = status
        expected[obj.Name] = kind
    network_name = network.Name
    path = str(tmp_path / "before_error_kind.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    reopened = FreeCAD.openDocument(path)
    try:
        assert {name: reopened.getObject(name).ErrorKind for name in expected} == expected
        assert reopened.getObject(network_name).ErrorKind == ""     # saved with ErrorKind
    finally:
        FreeCAD.closeDocument(reopened.Name)
