"""The document objects refuse a problem too large before building it (issue 10): the same
limits as the spec (core/layouts/limits.py), the constrained ranges the spec has (DivisionsU at most
2000, Refine at most 16, Steps at most 1e6), and a saved file beyond a range is clamped on
restore (FreeCAD saves a constrained property's value, not its range)."""

import os
import re
import zipfile

import FreeCAD

import TrussWorkbench as tw

SIDES = [[[0, 0, 0], [1000, 0, 0]], [[1000, 0, 0], [1000, 1000, 0]],
         [[1000, 1000, 0], [0, 1000, 0]], [[0, 1000, 0], [0, 0, 0]]]


def test_divisions_beyond_the_limit_are_refused_before_building(doc):
    boundary = tw.make_boundary(doc, SIDES)
    patch = tw.make_patch(boundary, divisions=(4, 4))
    patch.DivisionsU = 10000                      # the property's range clamps it
    assert patch.DivisionsU == 2000
    patch.DivisionsV = 2000
    doc.recompute()
    assert not patch.isValid()
    assert patch.Status == (
        "Error: Patch: DivisionsU/DivisionsV [2000, 2000] make about 4,004,001 vertices (about "
        "16.0 GB of memory), more than the limit of 500,000; use at most about 706 x 706 "
        "divisions"), patch.Status


def test_a_two_phase_refinement_beyond_the_limit_is_refused(doc):
    boundary = tw.make_boundary(doc, SIDES)
    patch = tw.make_patch(boundary, divisions=(200, 200))
    network = tw.make_network(patch, families=["rows", "columns"])
    flow = tw.make_form_finding(patch, network, mode="uniform", omega=100, steps=5,
                                method="two-phase")
    flow.Refine = 64
    assert flow.Refine == 16
    doc.recompute()
    assert patch.isValid(), patch.Status
    assert not flow.isValid()
    assert "refined 16 times (Refine) make about 10,246,401 vertices" in flow.Status, \
        flow.Status


def test_a_restored_value_beyond_its_range_is_clamped(doc, tmp_path):
    boundary = tw.make_boundary(doc, SIDES)
    patch = tw.make_patch(boundary, divisions=(3, 3))
    flow = tw.make_form_finding(patch, None, mode="none", steps=5, name="Flow")
    doc.recompute()
    assert flow.isValid(), flow.Status
    saved = str(tmp_path / "saved.FCStd")
    doc.saveAs(saved)
    edited = str(tmp_path / "edited.FCStd")
    with zipfile.ZipFile(saved) as source, zipfile.ZipFile(edited, "w") as target:
        for item in source.infolist():
            data = source.read(item.filename)
            if item.filename == "Document.xml":
                text = data.decode("utf-8")
                steps = (r'(<Property name="Steps" type="App::PropertyIntegerConstraint"'
                         r'[^>]*>\s*<Integer value=")5(")')
                text, count = re.subn(steps, r"\g<1>999999999\g<2>", text)
                assert count == 1
                data = text.encode("utf-8")
            target.writestr(item, data)
    reopened = FreeCAD.openDocument(edited)
    try:
        assert reopened.getObject("Flow").Steps == 1_000_000
    finally:
        FreeCAD.closeDocument(reopened.Name)
    assert os.path.getsize(edited) > 0


def test_a_reference_triangulation_beyond_the_limit_is_refused(doc):
    import Part
    face = doc.addObject("Part::Feature", "Face")
    face.Shape = Part.makePlane(1000, 1000)
    remesh = tw.make_remesh((face, ["Face1"]), divisions=(4, 4), steps=3)
    remesh.ReferenceDivisions = 4096
    doc.recompute()
    assert not remesh.isValid()
    assert "ReferenceDivisions [4096, 4096] make about 16,785,409 vertices" in remesh.Status, \
        remesh.Status
    remesh.ReferenceDivisions = 64
    doc.recompute()
    assert remesh.isValid(), remesh.Status
