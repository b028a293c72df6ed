"""MinimalSurfaceSolver (core/solvers/minimal_surface.py) against independent truth: finite
differences of the area, the catenoid's analytic area, and Surface Evolver on the two
boundaries of issue 13 (its converged reference areas, and its linear-element error at the same
vertex count).

Surface Evolver 2.70 (Debian evolver-nox), linear elements on the same lattice (two triangles
refined 5 or 6 times, ``benchmarks/bench_minimal.py``), relative area error against the
reference: Example 2 -2.498e-5 (1089 vertices), -6.206e-6 (4225); skew quadrilateral
+9.050e-5, +2.263e-5.  This solver, same counts: -1.658e-5, -4.102e-6; +9.025e-5, +2.256e-5.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side, polyline_side
from TrussWorkbench.core.errors import SolveCancelled, SolverError
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.solvers.minimal_surface import (MinimalSurfaceSolver, _face_terms,
                                                 form_finding_solver, solve_minimal_surface)
from TrussWorkbench.core.mesh.operators import face_normals, total_area
from TrussWorkbench.core.layouts.patch import annulus_patch, grid_patch
from TrussWorkbench.core.layouts.sphere import sphere_patch

# Surface Evolver converged to 9+ digits (quadratic elements, Richardson extrapolation; issue 13)
EVOLVER_AREA = {"example2": 1.1472259689, "skew": 1.0514819764}
# Surface Evolver's linear elements at the same vertex count (relative error, see above)
EVOLVER_LINEAR = {("example2", 1089): -2.498e-5, ("example2", 4225): -6.206e-6,
                  ("skew", 1089): 9.050e-5, ("skew", 4225): 2.263e-5}
SKEW_CORNERS = np.array([(0, 0, 0), (1, 0, 0.4), (1, 1, 0), (0, 1, 0.4)], dtype=float)


def example2_sides():
    return chain_sides([
        formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", name="gamma_1"),
        formula_side("t", "0", "0", name="gamma_2"),
        formula_side("1 - 0.05*(2*t-1)^2 + 0.05", "t", "0.25*sin(pi*t)", name="gamma_3"),
        formula_side("t", "1", "0", name="gamma_4")])


def skew_sides():
    return chain_sides([polyline_side(np.array([SKEW_CORNERS[k], SKEW_CORNERS[(k + 1) % 4]]))
                        for k in range(4)])


SIDES = {"example2": example2_sides, "skew": skew_sides}


def smallest_angle(V, F):
    """Degrees: the smallest corner angle of the triangulation."""
    smallest = 180.0
    for k in range(3):
        a = V[F[:, (k + 1) % 3]] - V[F[:, k]]
        b = V[F[:, (k + 2) % 3]] - V[F[:, k]]
        cosine = np.einsum("ij,ij->i", a, b) / np.linalg.norm(a, axis=1) / \
            np.linalg.norm(b, axis=1)
        smallest = min(smallest, float(np.degrees(np.arccos(np.clip(cosine, -1, 1))).min()))
    return smallest


def test_gradient_and_hessian_are_the_area_derivatives():
    """_face_terms' gradient and Hessian (G + S) in the line parameters against central
    differences of the area of a random bumpy patch along random lines."""
    rng = np.random.default_rng(7)
    patch = grid_patch(skew_sides(), (3, 3))
    X = patch.mesh.V + 0.05 * rng.standard_normal(patch.mesh.V.shape)
    F = patch.mesh.F
    D = rng.standard_normal(X.shape)
    D /= np.linalg.norm(D, axis=1, keepdims=True)
    n = len(X)
    area, g_face, G, S = _face_terms(X, D, F)
    gradient = np.bincount(F.ravel(), g_face.ravel(), n)
    hessian = np.zeros((n, n))
    np.add.at(hessian, (F[:, :, None], F[:, None, :]), G + S)

    def area_at(t):
        return total_area(X + t[:, None] * D, F)
    assert area == pytest.approx(area_at(np.zeros(n)), rel=1e-14)
    h = 1e-5
    eye = np.eye(n)
    numeric = np.array([(area_at(h * e) - area_at(-h * e)) / (2 * h) for e in eye])
    np.testing.assert_allclose(gradient, numeric, atol=1e-9)
    numeric_hessian = np.array([[(area_at(h * (a + b)) - area_at(h * (a - b))
                                  - area_at(h * (b - a)) + area_at(-h * (a + b))) / (4 * h * h)
                                 for b in eye] for a in eye])
    np.testing.assert_allclose(hessian, numeric_hessian, atol=2e-5)
    # G alone is positive semidefinite (a Gram matrix per face)
    gram = np.zeros((n, n))
    np.add.at(gram, (F[:, :, None], F[:, None, :]), G)
    assert np.linalg.eigvalsh(gram).min() > -1e-12


def minimal_annulus(around):
    rings = [formula_side("cos(2*pi*t)", "sin(2*pi*t)", "-0.5", (0, 1), "ring 1"),
             formula_side("cos(2*pi*t)", "sin(2*pi*t)", "0.5", (0, 1), "ring 2")]
    patch = annulus_patch(rings, (around, around // 4))
    return patch, MinimalSurfaceSolver(patch).solve()


def test_catenoid_area_second_order_and_the_waist():
    """The catenoid between unit rings at z = -/+ 0.5 (area 5.991797, waist c = 0.848338,
    tests/core/test_catenoid.py): the same errors as the flow's (2.000e-2, 5.257e-3,
    1.329e-3 relative), in five Newton iterations each."""
    c = brentq(lambda c: c * np.cosh(0.5 / c) - 1.0, 0.5, 1.0)
    area = np.pi * c * (1.0 + c * np.sinh(1.0 / c))
    errors = []
    for around in (8, 16, 32):
        patch, result = minimal_annulus(around)
        assert result.converged and result.warnings == [] and result.steps <= 8
        discrete = total_area(result.V, result.F)
        assert discrete < area
        errors.append((area - discrete) / area)
    np.testing.assert_allclose(errors, [2.000e-2, 5.257e-3, 1.329e-3], rtol=2e-3)
    assert (np.log2(np.array(errors[:-1]) / np.array(errors[1:])) > 1.9).all()
    waist = np.abs(result.V[:, 2]) < 1e-9
    np.testing.assert_allclose(np.linalg.norm(result.V[waist, :2], axis=1), c, rtol=2e-3)


@pytest.mark.parametrize("name", ["example2", "skew"])
def test_area_within_surface_evolvers_linear_error(name):
    """Grids of 32 x 32 and 64 x 64 cells (1089, 4225 vertices): the area error against
    Evolver's converged area is at most Evolver's own linear error at that vertex count, has
    its sign, and falls at second order; the run says it converged."""
    errors = []
    for cells in (32, 64):
        patch = grid_patch(SIDES[name](), (cells, cells))
        result = MinimalSurfaceSolver(patch).solve()
        assert result.converged and result.warnings == []
        assert result.history["decrement"][-1] < 1e-12 and result.steps <= 8
        error = total_area(result.V, result.F) / EVOLVER_AREA[name] - 1
        evolver = EVOLVER_LINEAR[(name, len(result.V))]
        assert np.sign(error) == np.sign(evolver) and abs(error) <= abs(evolver), (error,
                                                                                   evolver)
        errors.append(error)
    assert 1.9 < np.log2(errors[0] / errors[1]) < 2.1


def test_skew_quadrilateral_centre_height_tends_to_the_exact_value():
    """By symmetry the exact minimal surface passes through (0.5, 0.5, 0.2); the discrete one
    (its lattice diagonal breaks one symmetry) within O(h^2): 3.3e-6, then 8.6e-7."""
    offsets = []
    for cells in (16, 32):
        patch = grid_patch(skew_sides(), (cells, cells))
        result = MinimalSurfaceSolver(patch).solve()
        centre = int(np.argmin(np.linalg.norm(patch.uv - 0.5, axis=1)))
        np.testing.assert_allclose(result.V[centre, :2], 0.5, atol=1e-12)
        offsets.append(abs(result.V[centre, 2] - 0.2))
    assert offsets[1] < 1.2e-6 and offsets[0] / offsets[1] > 3.5


@pytest.mark.parametrize("name", ["example2", "skew"])
def test_a_hundred_times_longer_run_does_not_drift_or_fold(name):
    """After convergence, 100 times the needed iterations (a tolerance no run can meet) change
    the area by less than 1e-9 relative, keep every triangle's orientation and the smallest
    angle above 20 degrees; the run reports that it missed the tolerance."""
    patch = grid_patch(SIDES[name](), (16, 16))
    settled = MinimalSurfaceSolver(patch).solve()
    long = MinimalSurfaceSolver(patch, FlowSettings(steps=100 * settled.steps,
                                                    tolerance=1e-300)).solve()
    assert long.steps == 100 * settled.steps and not long.converged
    assert len(long.warnings) == 1 and "did not reach the stationarity tolerance" in \
        long.warnings[0] and "flow.steps" in long.warnings[0]
    F = patch.mesh.F
    area = total_area(settled.V, F)
    assert abs(total_area(long.V, F) - area) < 1e-9 * area
    assert smallest_angle(long.V, F) > 20.0
    start = face_normals(patch.mesh.V, F)
    assert (np.einsum("ij,ij->i", face_normals(long.V, F), start) > 0).all()
    np.testing.assert_allclose(long.V, settled.V, atol=1e-9)


def test_too_few_iterations_warn_and_are_not_converged():
    patch = grid_patch(example2_sides(), (16, 16))
    result = solve_minimal_surface(patch, FlowSettings(steps=2))
    assert result.steps == 2 and not result.converged
    assert "raise flow.steps above 2" in result.warnings[0]
    assert (np.diff(result.history["area"]) < 0).all()


def test_the_paper_s_zero_start_begins_at_the_harmonic_map():
    """S = 0 (every interior vertex at the origin): the start becomes the harmonic map of the
    boundary and Newton converges from there to the same minimal surface within the
    discretisation error (the vertices sit elsewhere tangentially)."""
    coons = MinimalSurfaceSolver(grid_patch(example2_sides(), (16, 16))).solve()
    patch = grid_patch(example2_sides(), (16, 16), initial="origin")
    assert np.abs(patch.mesh.V[patch.mesh.boundary_mask == 0]).max() == 0
    origin = MinimalSurfaceSolver(patch).solve()
    assert origin.converged
    a, b = total_area(coons.V, coons.F), total_area(origin.V, origin.F)
    assert abs(a - b) / a < 1e-4 and abs(b / EVOLVER_AREA["example2"] - 1) < 1e-4


def test_a_planar_boundary_is_solved_at_once():
    """A plane is a minimal surface: the Coons start already is, nothing moves."""
    square = np.array([(0, 0, 0), (2, 0, 0), (2, 2, 0), (0, 2, 0)], dtype=float)
    sides = chain_sides([polyline_side(np.array([square[k], square[(k + 1) % 4]]))
                         for k in range(4)])
    patch = grid_patch(sides, (4, 4))
    result = solve_minimal_surface(patch)
    assert result.converged and result.steps == 1
    np.testing.assert_array_equal(result.V, patch.mesh.V)


def test_scale_and_units_do_not_change_the_shape():
    patch = grid_patch(skew_sides(), (8, 8))
    big = grid_patch([side.scaled(1000.0) for side in skew_sides()], (8, 8))
    small, large = (MinimalSurfaceSolver(p).solve() for p in (patch, big))
    assert small.steps == large.steps
    np.testing.assert_allclose(large.V / 1000.0, small.V, atol=1e-12)


def test_cancel_and_refusals():
    patch = grid_patch(skew_sides(), (4, 4))
    with pytest.raises(SolveCancelled):
        MinimalSurfaceSolver(patch).solve(cancel=lambda: True)
    seen = []
    MinimalSurfaceSolver(patch).solve(progress=lambda k, steps, info: seen.append((k, info)))
    assert seen and set(seen[-1][1]) == {"area", "decrement"}
    with pytest.raises(SolverError, match="closed"):
        MinimalSurfaceSolver(sphere_patch(1).mesh)
    with pytest.raises(SolverError, match="minimal_surface"):
        form_finding_solver(patch, None, FlowSettings(minimal_surface="magic"))


def test_the_flow_stays_where_its_time_evolution_is_asked_for():
    """form_finding_solver: Newton for a pure minimal surface, the paper's flow with
    minimal_surface 'flow' (bit-identical to FlowSolver) and whenever something is
    redistributed."""
    patch = grid_patch(skew_sides(), (6, 6))
    assert isinstance(form_finding_solver(patch), MinimalSurfaceSolver)
    settings = FlowSettings(steps=30, minimal_surface="flow")
    flow = form_finding_solver(patch, None, settings)
    assert isinstance(flow, FlowSolver)
    np.testing.assert_array_equal(flow.run().V, FlowSolver(patch, None, settings).run().V)


def test_a_flow_that_misses_its_tolerance_says_so():
    patch = grid_patch(skew_sides(), (6, 6))
    result = FlowSolver(patch, None, FlowSettings(steps=5, tolerance=1e-12)).run()
    assert not result.converged
    assert any("did not settle to flow.tolerance" in w for w in result.warnings)


SKEW_SPEC = """\
name = "skew"
units = "mm"
[boundary]
[[boundary.sides]]
points = [[0, 0, 0], [1000, 0, 400]]
[[boundary.sides]]
points = [[1000, 0, 400], [1000, 1000, 0]]
[[boundary.sides]]
points = [[1000, 1000, 0], [0, 1000, 400]]
[[boundary.sides]]
points = [[0, 1000, 400], [0, 0, 0]]
[mesh]
divisions = [32, 32]
pattern = "grid"
[flow]
steps = {steps}
{extra}
[redistribution]
mode = "none"
"""


def solve_cli(tmp_path, steps, extra=""):
    import json
    import os
    import subprocess
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    spec = tmp_path / f"skew-{steps}.toml"
    spec.write_text(SKEW_SPEC.format(steps=steps, extra=extra))
    report = tmp_path / f"skew-{steps}.json"
    done = subprocess.run(["/usr/bin/python3", "-m", "TrussWorkbench", "solve", str(spec),
                           "--quiet", "--report", str(report)], cwd=root, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(report.read_text()), done.stderr


def test_mode_none_spec_converges_and_an_unmet_tolerance_is_reported(tmp_path):
    """`solve` with mode none: Newton; converged at the default 800 steps (Evolver's area to
    its linear error at 1089 vertices, in mm^2), and with 2 steps `converged: false` with the
    warning in the report and on stderr.  With flow.minimal_surface = "flow" the paper's
    flow runs (and, with a tolerance it cannot meet in 20 steps, says so too)."""
    report, stderr = solve_cli(tmp_path, 800)
    assert report["converged"] is True and report["warnings"] == [] and stderr == ""
    assert report["solver"]["steps"] <= 8
    error = report["surface"]["area"] / (EVOLVER_AREA["skew"] * 1e6) - 1
    assert 0 < error <= EVOLVER_LINEAR[("skew", 1089)]
    report, stderr = solve_cli(tmp_path, 2)
    assert report["converged"] is False and report["solver"]["steps"] == 2
    assert len(report["warnings"]) == 1 and "stationarity tolerance" in report["warnings"][0]
    assert f"warning: {report['warnings'][0]}" in stderr
    report, stderr = solve_cli(tmp_path, 20, 'tolerance = 1e-13\nminimal_surface = "flow"')
    assert report["converged"] is False and report["solver"]["steps"] == 20
    assert "did not settle to flow.tolerance" in stderr


def test_the_spec_key_is_checked():
    import tomllib
    from TrussWorkbench.core.errors import SpecError
    from TrussWorkbench.spec import parse_spec
    text = SKEW_SPEC.format(steps=10, extra='minimal_surface = "{}"')
    assert parse_spec(tomllib.loads(text.format("flow"))).flow.minimal_surface == "flow"
    assert parse_spec(tomllib.loads(SKEW_SPEC.format(steps=10, extra=""))) \
        .flow.minimal_surface == "newton"
    with pytest.raises(SpecError, match="minimal_surface must be one of newton, flow"):
        parse_spec(tomllib.loads(text.format("magic")))
    coupled = text.format("flow").replace('mode = "none"', 'mode = "uniform"\nomega = 100\n'
                                          'families = ["rows"]')
    with pytest.raises(SpecError, match="flow.minimal_surface chooses"):
        parse_spec(tomllib.loads(coupled))
