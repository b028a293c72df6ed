"""FormFinding with mode none in a real document: Newton on the area by default (it stops by
itself and says so), the paper's flow with MinimalSurface = flow, both against the core; an
old document without the property gets it on restore."""

import numpy as np

import TrussWorkbench as tw
from TrussWorkbench.core.layouts.boundary import chain_sides, polyline_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.solvers.minimal_surface import MinimalSurfaceSolver
from TrussWorkbench.core.layouts.patch import grid_patch
from TrussWorkbench.document.geometry import as_array

# the skew quadrilateral of issue 13 at 1 m: Surface Evolver's converged area 1.0514819764 m^2
CORNERS = [(0, 0, 0), (1000, 0, 400), (1000, 1000, 0), (0, 1000, 400)]


def skew_surface(doc, build, **settings):
    lines = [build.line_sketch(doc, CORNERS[k], CORNERS[(k + 1) % 4], f"S{k}")
             for k in range(4)]
    doc.recompute()
    boundary = tw.make_boundary(doc, lines)
    patch = tw.make_patch(boundary, divisions=(16, 16), pattern="grid")
    surface = tw.make_form_finding(patch, None, mode="none", **settings)
    doc.recompute()
    for obj in (boundary, patch, surface):
        assert obj.isValid() and obj.Status.startswith("OK"), (obj.Label, obj.Status)
    return surface


def core_patch():
    corners = np.array(CORNERS, dtype=float)
    return grid_patch(chain_sides([polyline_side(np.array([corners[k], corners[(k + 1) % 4]]))
                                   for k in range(4)]), (16, 16))


def test_mode_none_is_newton_and_converges(doc, build):
    surface = skew_surface(doc, build)
    assert surface.MinimalSurface == "newton"
    assert surface.Converged and surface.StepsTaken <= 5 and list(surface.Warnings) == []
    # 16 x 16 cells: the discretisation error is +3.6e-4 of Evolver's converged area
    assert abs(surface.Area.Value / 1.0514819764e6 - 1 - 3.6e-4) < 1e-5
    core = MinimalSurfaceSolver(core_patch()).solve()
    np.testing.assert_allclose(as_array(surface.Vertices), core.V, atol=1e-6)


def test_minimal_surface_flow_runs_the_paper_s_flow_and_warns(doc, build):
    surface = skew_surface(doc, build, minimal_surface="flow", steps=30, tolerance=1e-12)
    assert surface.StepsTaken == 30 and not surface.Converged
    assert any("did not settle" in w for w in surface.Warnings)
    core = FlowSolver(core_patch(), None, FlowSettings(steps=30, tolerance=1e-12)).run()
    np.testing.assert_allclose(as_array(surface.Vertices), core.V, atol=1e-6)


def test_too_few_newton_iterations_are_a_warning(doc, build):
    surface = skew_surface(doc, build, steps=1)
    assert surface.StepsTaken == 1 and not surface.Converged
    assert "stationarity tolerance" in surface.Warnings[0]
    assert "warning" in surface.Status


def test_an_old_document_gets_the_property_on_restore(doc, build, tmp_path):
    import FreeCAD
    surface = skew_surface(doc, build)
    surface.removeProperty("MinimalSurface")
    object_name = surface.Name
    path = str(tmp_path / "old.FCStd")
    doc.saveAs(path)
    name = doc.Name
    FreeCAD.closeDocument(name)
    reopened = FreeCAD.openDocument(path)
    try:
        restored = reopened.getObject(object_name)
        assert restored.MinimalSurface == "newton"
        assert restored.Converged       # the stored result stands
    finally:
        FreeCAD.closeDocument(reopened.Name)
