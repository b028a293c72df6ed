"""Parametric behaviour: edits propagate, Placement moves never rerun the solver, save/reopen
keeps every input and result bit for bit, cancel keeps the previous result."""

import numpy as np
import pytest

import FreeCAD

import TrussWorkbench as tw
from TrussWorkbench.document.geometry import as_array, mesh_arrays
from TrussWorkbench.objects import form_finding

CHAIN = ("Boundary", "Patch", "CurveNetwork", "FormFinding", "Truss")


def make_chain(doc, build, steps=25):
    """A skew quadrilateral whose side 1 is a kinked two-segment sketch (its middle point is what
    the edit test moves), the other sides single-line sketches."""
    A, B, C, D = (0, 0, 0), (10, 0, 0), (10, 10, 4), (0, 10, 0)
    kinked = doc.addObject("Sketcher::SketchObject", "Kinked")
    import Part
    # In the plane z = 0: A -> (5, -2) -> B.
    kinked.addGeometry(Part.LineSegment(FreeCAD.Vector(*A), FreeCAD.Vector(5, -2, 0)))
    kinked.addGeometry(Part.LineSegment(FreeCAD.Vector(5, -2, 0), FreeCAD.Vector(*B)))
    others = [build.line_sketch(doc, B, C, "S2"), build.line_sketch(doc, C, D, "S3"),
              build.line_sketch(doc, D, A, "S4")]
    doc.recompute()
    boundary = tw.make_boundary(doc, [kinked] + others)
    patch = tw.make_patch(boundary, divisions=(4, 4), pattern="grid")
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    surface = tw.make_form_finding(patch, network, mode="uniform", omega=20, steps=steps)
    truss = tw.make_truss(surface, profile="rod", diameter=0.2, node_diameter=0.6,
                          group_tolerance=0.01)
    doc.recompute()
    for obj in (boundary, patch, network, surface, truss):
        assert obj.isValid(), obj.Status
    return kinked, boundary, patch, network, surface, truss


def test_editing_a_sketch_reruns_the_chain_and_changes_the_surface(doc, build):
    kinked, boundary, patch, network, surface, truss = make_chain(doc, build)
    before = as_array(surface.Vertices)
    points_before = as_array(boundary.SidePoints)
    # Sketcher's movePoint is moveGeometry from FreeCAD 1.1 on
    move = getattr(kinked, "moveGeometry", None) or kinked.movePoint
    move(0, 2, FreeCAD.Vector(5, -4, 0))
    move(1, 1, FreeCAD.Vector(5, -4, 0))
    doc.recompute()
    assert surface.isValid() and truss.isValid(), surface.Status
    assert surface.Runs == 2
    after = as_array(surface.Vertices)
    assert not np.array_equal(as_array(boundary.SidePoints), points_before)
    assert np.abs(after - before).max() > 0.1
    # the moved kink is now a boundary vertex of the evolved surface's side 1 polyline
    assert np.min(np.linalg.norm(as_array(boundary.SidePoints) - (5, -4, 0), axis=1)) < 1e-12


def test_moving_a_placement_never_reruns_the_solver(doc, build):
    *_, patch, network, surface, truss = make_chain(doc, build)
    V = as_array(surface.Vertices)
    box = truss.Shape.BoundBox
    runs = surface.Runs
    surface.Placement = FreeCAD.Placement(FreeCAD.Vector(100, 0, 50), FreeCAD.Rotation())
    doc.recompute()
    assert surface.isValid() and surface.Runs == runs
    assert np.array_equal(as_array(surface.Vertices), V)
    shown, _ = mesh_arrays(surface.Mesh)
    np.testing.assert_allclose(shown, V + (100, 0, 50), atol=1e-3)   # float32 display mesh
    moved = truss.Shape.BoundBox
    assert abs(moved.XMin - box.XMin - 100) < 1e-6 and abs(moved.ZMax - box.ZMax - 50) < 1e-6
    # the patch's Placement moves its display only; the solver still does not run
    patch.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 30, 0), FreeCAD.Rotation())
    doc.recompute()
    assert surface.isValid() and surface.Runs == runs
    assert np.array_equal(as_array(surface.Vertices), V)
    # a real input change does run it
    surface.Steps = surface.Steps + 1
    doc.recompute()
    assert surface.Runs == runs + 1 and surface.StepsTaken == 26


def _snapshot(obj):
    values = {}
    for name in obj.PropertiesList:
        # "_" names are FreeCAD's own hidden book-keeping (1.1 adds _ElementMapVersion on save)
        if name in ("Proxy", "Shape", "Mesh", "ExpressionEngine", "Label2") or \
                name.startswith("_"):
            continue
        value = getattr(obj, name)
        if hasattr(value, "Name") and hasattr(value, "TypeId"):
            value = value.Name
        elif isinstance(value, list) and value and isinstance(value[0], tuple) and \
                hasattr(value[0][0], "Name"):
            value = [(o.Name, tuple(s)) for o, s in value]
        elif isinstance(value, list) and value and isinstance(value[0], FreeCAD.Vector):
            value = as_array(value).tobytes()
        elif isinstance(value, (FreeCAD.Placement, FreeCAD.Vector)):
            value = repr(value)
        elif hasattr(value, "Value") and hasattr(value, "Unit"):
            value = value.Value
        values[name] = value
    return values


def test_save_reopen_keeps_inputs_and_results_and_recomputes_identically(doc, build, tmp_path):
    kinked, *chain = make_chain(doc, build)
    snapshots = {obj.Name: _snapshot(obj) for obj in chain}
    faces = mesh_arrays(chain[3].Mesh)[1]
    solids = len(chain[4].Shape.Solids)
    surface_name, truss_name = chain[3].Name, chain[4].Name
    path = str(tmp_path / "chain.FCStd")
    doc.saveAs(path)
    name = doc.Name
    FreeCAD.closeDocument(name)
    reopened = FreeCAD.openDocument(path)
    try:
        for obj_name, before in snapshots.items():
            obj = reopened.getObject(obj_name)
            assert obj.isValid()
            after = _snapshot(obj)
            assert after.keys() == before.keys()
            for key in before:
                assert after[key] == before[key], (obj_name, key)
        surface = reopened.getObject(surface_name)
        assert "ReadOnly" in surface.getEditorMode("Vertices")
        assert "Hidden" in surface.getEditorMode("InputHash")
        assert np.array_equal(mesh_arrays(surface.Mesh)[1], faces)
        assert len(reopened.getObject(truss_name).Shape.Solids) == solids
        V = as_array(surface.Vertices)
        runs = surface.Runs
        # A plain recompute keeps the stored result; a forced one reruns the solver and gives
        # the same vertices bit for bit.
        surface.touch()
        reopened.recompute()
        assert surface.Runs == runs
        surface.InputHash = ""
        surface.touch()
        reopened.recompute()
        assert surface.isValid(), surface.Status
        assert surface.Runs == runs + 1
        assert np.array_equal(as_array(surface.Vertices), V)
    finally:
        FreeCAD.closeDocument(reopened.Name)


def test_progress_handler_and_cancel_keep_the_previous_result(doc, build):
    *_, surface, truss = make_chain(doc, build)
    fractions = []
    form_finding.set_progress_handler(lambda obj, fraction, message: fractions.append(fraction))
    try:
        surface.Steps = 40
        doc.recompute()
        assert surface.isValid() and surface.StepsTaken == 40
        assert fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
        V, runs = as_array(surface.Vertices), surface.Runs

        def cancel_at_once(obj, fraction, message):
            form_finding.request_cancel()
        form_finding.set_progress_handler(cancel_at_once)
        surface.Steps = 60
        doc.recompute()
        assert not surface.isValid()
        assert surface.Status.startswith("Cancelled") and "previous result is kept" in \
            surface.Status
        assert surface.Runs == runs and surface.StepsTaken == 40
        assert np.array_equal(as_array(surface.Vertices), V)
        form_finding.set_progress_handler(None)
        doc.recompute()   # the next recompute runs to the end again
        assert surface.isValid() and surface.StepsTaken == 60 and surface.Runs == runs + 1
    finally:
        form_finding.set_progress_handler(None)


def test_property_groups_read_only_results_and_stateless_proxies(doc, build):
    *_, boundary, patch, network, surface, truss = make_chain(doc, build, steps=3)
    for obj in (boundary, patch, network, surface, truss):
        groups = {name: obj.getGroupOfProperty(name) for name in obj.PropertiesList}
        ours = {n: g for n, g in groups.items() if g in ("Inputs", "Solver", "Results")}
        assert "Status" in ours and ours["Status"] == "Results"
        for name, group in ours.items():
            mode = obj.getEditorMode(name)
            if group == "Results":
                assert "ReadOnly" in mode or "Hidden" in mode, (obj.Name, name, mode)
            else:
                assert "ReadOnly" not in mode, (obj.Name, name, mode)
        # no data in Python objects: the proxy is the only PropertyPythonObject, and stateless
        python = [n for n in obj.PropertiesList if obj.getTypeIdOfProperty(n) ==
                  "App::PropertyPythonObject"]
        assert python == ["Proxy"]
        assert obj.Proxy.dumps() is None and obj.Proxy.__getstate__() is None
        assert obj.Proxy.loads(None) is None
    assert surface.getTypeIdOfProperty("Length") == "App::PropertyLength"
    assert surface.getTypeIdOfProperty("Vertices") == "App::PropertyVectorList"
    assert set(surface.getEnumerationsOfProperty("Mode")) == {"none", "uniform", "length",
                                                              "length-start-mean"}
    assert surface.getGroupOfProperty("Omega") == "Solver"
    assert patch.getGroupOfProperty("DivisionsU") == "Inputs"
