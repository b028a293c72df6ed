"""FlowSolver behaviour: boundaries, stability at the paper's printed settings, detection of
folds and unreachable lengths, progress/cancel, tolerance stop, settings checks."""

import numpy as np
import pytest

from TrussWorkbench.core.solvers import flow
from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side
from TrussWorkbench.core.errors import SolveCancelled, SolverError
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.mesh.operators import total_area
from TrussWorkbench.core.layouts.patch import diamond_patch, grid_patch

EXAMPLE2 = [("0.05*(2*t-1)^2-0.05", "t", "0.25*sin(pi*t)"), ("t", "0", "0"),
            ("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)"), ("t", "1", "0")]
EXAMPLE1 = [("0.1*(2*t-1)^2-0.1", "t", "0.05*sin(2*pi*t)+0.1*pi*t"), ("t", "0", "0"),
            ("1", "t", "0.3*sin(pi*t)"), ("t", "1", "0.1*pi-0.1*pi*t")]
DIAGONALS = ["diagonals", "antidiagonals", "boundary"]


def sides(formulas):
    return chain_sides([formula_side(x, y, z, (0, 1), f"gamma_{k + 1}")
                        for k, (x, y, z) in enumerate(formulas)])


def example2(initial="coons"):
    patch = diamond_patch(sides(EXAMPLE2), (11, 6), initial=initial)
    return patch, network_from_patch(patch, DIAGONALS)


def test_fixed_boundary_area_decreases_and_tolerance_stops():
    patch = grid_patch(sides(EXAMPLE1), (8, 8))
    V0 = patch.mesh.V.copy()
    solver = FlowSolver(patch, None, FlowSettings(time_step=6.25e-3, steps=800,
                                                  tolerance=2e-6))
    result = solver.run()
    boundary = patch.mesh.boundary_mask
    np.testing.assert_array_equal(result.V[boundary], V0[boundary])
    area = result.history["area"]
    assert np.all(np.diff(area) <= 1e-12)          # the flow decreases area
    assert result.converged and 20 < result.steps < 800
    assert result.history["area_change"][-1] < 2e-6
    assert area[-1] == pytest.approx(total_area(result.V, result.F), rel=1e-12)


def test_gliding_boundary_stays_on_its_sides_and_corners_stay():
    patch, network = example2()
    V0 = patch.mesh.V.copy()
    result = FlowSolver(patch, network, FlowSettings(
        steps=60, mode="length", omega=800.0, length=0.1)).run()
    V, side = result.V, patch.vertex_side
    moved = np.linalg.norm(V - V0, axis=1)
    assert moved[side >= 0].max() > 1e-3             # boundary vertices did glide
    np.testing.assert_array_equal(V[side == -2], V0[side == -2])
    # the sides' own equations, independent of the solver's side tables
    # chained loop order: gamma_1, gamma_4, gamma_3, gamma_2 (patch.py's side numbering)
    by_formula = {3: lambda P: np.abs(P[:, [1, 2]]).max(),                    # (t, 0, 0)
                  1: lambda P: np.abs(P[:, [1, 2]] - [1.0, 0.0]).max(),       # (t, 1, 0)
                  0: lambda P: np.abs(np.column_stack([
                      P[:, 0] - (0.05 * (2 * P[:, 1] - 1) ** 2 - 0.05),
                      P[:, 2] - 0.25 * np.sin(np.pi * P[:, 1])])).max(),
                  2: lambda P: np.abs(np.column_stack([
                      P[:, 0] - (1 - 0.05 * (2 * P[:, 1] - 1) ** 2 + 0.05),
                      P[:, 2] - 0.25 * np.sin(np.pi * P[:, 1])])).max()}
    for k, residual in by_formula.items():
        on = side == k
        assert on.sum() >= 5
        assert residual(V[on]) < 1e-9, f"side {k + 1} left its curve"


def test_printed_flow_settings_run_without_divergence():
    # omega = 800, tau = 6.25e-3 (omega tau = 5) diverges with one explicit tangential update;
    # the sub-steps (ceil(omega tau / SUBSTEP_LIMIT)) make it converge
    patch, network = example2()
    result = FlowSolver(patch, network, FlowSettings(
        steps=200, mode="length", omega=800.0, length=0.1)).run()
    assert set(result.history["substeps"][10:]) == {5}
    errors = result.history["length_error"]
    assert np.isfinite(result.V).all()
    assert errors[-1] < 0.01 and errors[-1] <= errors[20]
    assert not result.warnings


def test_one_explicit_update_at_printed_settings_fails_and_says_so(monkeypatch):
    monkeypatch.setattr(flow, "SUBSTEP_LIMIT", 1e9)     # a single explicit update per step
    patch, network = example2()
    result = FlowSolver(patch, network, FlowSettings(steps=100, mode="uniform",
                                                     omega=800.0)).run()
    # omega tau = 5 in one update (the paper's eq. 13 as printed) oscillates: the motion cap
    # keeps the triangles from folding, the segments never settle (measured 24 %), and the
    # run says that it missed
    assert set(result.history["substeps"]) == {1}
    assert result.history["length_error"][-10:].min() > 0.1
    assert any("reached only within" in w for w in result.warnings)
    assert np.isfinite(result.V).all()
    # ... and without the cap it folds: detected, those steps redone with 2 and 4 sub-steps,
    # and the run says that it did and that it missed (measured 4.3 %)
    monkeypatch.setattr(flow, "MAX_MOVE", 1e9)
    result = FlowSolver(patch, network, FlowSettings(steps=100, mode="uniform",
                                                     omega=800.0)).run()
    assert 4 in result.history["substeps"] and 1 in result.history["substeps"]
    assert any("flipped triangles" in w for w in result.warnings)
    assert any("reached only within" in w for w in result.warnings)
    assert np.isfinite(result.V).all()


def test_a_fold_that_cannot_be_recovered_raises(monkeypatch):
    monkeypatch.setattr(flow, "SUBSTEP_LIMIT", 1e9)
    monkeypatch.setattr(flow, "MAX_MOVE", 1e9)
    patch, network = example2()
    solver = FlowSolver(patch, network, FlowSettings(steps=40, mode="uniform", omega=1e5))
    with pytest.raises(SolverError, match="flips or collapses"):
        solver.run()
    assert solver.step_index == 0 and np.isfinite(solver.V).all()


def test_unreachable_length_is_reported_not_folded():
    patch, network = example2()
    solver = FlowSolver(patch, network, FlowSettings(mode="length", omega=800.0, length=0.3))
    with pytest.raises(SolverError, match="cannot be reached"):
        solver.run()
    assert np.isfinite(solver.V).all()


def test_progress_about_every_percent_and_cancel():
    patch, network = example2()
    calls = []
    FlowSolver(patch, network, FlowSettings(steps=200, mode="uniform", omega=100.0)).run(
        progress=lambda step, steps, info: calls.append((step, steps, info)))
    assert len(calls) == 100 and calls[-1][:2] == (200, 200)
    assert {"area", "length_error"} <= set(calls[0][2])
    polls = []

    def cancel():
        polls.append(1)
        return len(polls) > 5

    solver = FlowSolver(patch, network, FlowSettings(steps=200, mode="uniform", omega=100.0))
    with pytest.raises(SolveCancelled):
        solver.run(cancel=cancel)
    assert solver.step_index == 5


@pytest.mark.parametrize("changes, message", [
    ({"model": "heat"}, "flow.model"), ({"mode": "equal"}, "redistribution.mode"),
    ({"time_step": 0.0}, "time_step"), ({"mode": "length", "omega": 10.0}, "length"),
    ({"model": "static"}, "static"),
    ({"mode": "uniform", "omega": 1e9}, r"omega \* flow.time_step = 6.25e\+06 needs")])
def test_bad_settings_are_named(changes, message):
    patch, network = example2()
    with pytest.raises(SolverError, match=message):
        FlowSolver(patch, network, FlowSettings(**changes))


def test_redistribution_needs_a_network():
    patch, _ = example2()
    with pytest.raises(SolverError, match="curve network"):
        FlowSolver(patch, None, FlowSettings(mode="uniform", omega=10.0))


@pytest.mark.parametrize("method", ["dense", "cg", "splu", "auto"])
def test_linear_solver_methods_agree(method):
    from TrussWorkbench.core.solvers.linsolve import SPDSolver
    from TrussWorkbench.core.mesh.operators import barycentric_areas, cotangent_laplacian
    from TrussWorkbench.core.layouts.sphere import sphere_patch
    mesh = sphere_patch(1).mesh
    A = (cotangent_laplacian(mesh.V, mesh.F)
         + np.diag(barycentric_areas(mesh.V, mesh.F) / 0.01)).astype(float)
    import scipy.sparse as sp
    A = sp.csr_matrix(A)
    A.sort_indices()
    B = np.random.default_rng(0).normal(size=(A.shape[0], 3))
    solver = SPDSolver(A.indptr, A.indices, method)
    X = solver.solve(A.data, B)
    np.testing.assert_allclose(A @ X, B, atol=1e-10)
    # the same pattern with new values (the flow's case), warm-started
    X2 = solver.solve(2 * A.data, B, guess=X)
    np.testing.assert_allclose(X2, X / 2, atol=1e-10)


def test_static_model_at_printed_settings_on_a_cylinder():
    """Section 5: omega = 1500, tau = 3.125e-3, 150 steps, projection after every step.  A
    quarter cylinder x^2 + y^2 = 1 drawn with boundary nodes at equal *parameter* of
    non-uniformly parametrised sides: the static remeshing makes every row and column uniform
    and keeps every vertex on the cylinder (the reference's chordal error is 7.5e-5)."""
    from TrussWorkbench.core.mesh.projection import ReferenceSurface
    phi, z = np.meshgrid(np.linspace(0, np.pi / 2, 129), np.linspace(0, 1, 33), indexing="ij")
    V_ref = np.column_stack([np.cos(phi).ravel(), np.sin(phi).ravel(), z.ravel()])
    ids = np.arange(V_ref.shape[0]).reshape(phi.shape)
    a, b, c, d = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), \
        ids[:-1, 1:].ravel()
    F_ref = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    quarter = "0.5*pi*t^2"        # non-uniform in arc length
    formulas = [("1", "0", "t^3"), (f"cos({quarter})", f"sin({quarter})", "1"),
                ("0", "1", "1-t^2"), ("cos(0.5*pi*(1-t)^2)", "sin(0.5*pi*(1-t)^2)", "0")]
    patch = grid_patch(sides(formulas), (8, 6), spacing="parameter")
    network = network_from_patch(patch, ["rows", "columns", "boundary"])
    settings = FlowSettings(model="static", time_step=3.125e-3, steps=150, mode="uniform",
                            omega=1500.0)
    solver = FlowSolver(patch, network, settings, reference=ReferenceSurface(V_ref, F_ref))
    before = solver.sweep.segment_lengths(patch.mesh.V)
    result = solver.run()
    sweep = solver.sweep
    h = sweep.segment_lengths(result.V)
    mean = np.add.reduceat(h, sweep.first_seg_of_curve) / sweep.seg_count
    deviation = np.abs(h / mean[sweep.seg_curve] - 1)
    spread_before = np.abs(before / (np.add.reduceat(before, sweep.first_seg_of_curve)
                                     / sweep.seg_count)[sweep.seg_curve] - 1).max()
    assert spread_before > 0.3 and deviation.max() < 2e-3
    # ceil(1500 * 3.125e-3) = 5 sub-steps; the far-off start folds once in the first step,
    # which is redone with 10 (kept for 20 steps), and the result says so
    assert set(result.history["substeps"]) == {5, 10}
    assert result.warnings == ["the tangential motion flipped triangles in 1 step(s) (first "
                               "at step 1); they were redone with up to 10 sub-steps"]
    radius = np.linalg.norm(result.V[:, :2], axis=1)
    assert np.abs(radius - 1).max() < 1e-4


@pytest.mark.parametrize("method, lu_limit", [("dense", 0), ("splu", 0), ("cg", 10000),
                                              ("cg", 0)])
def test_factorised_solve_matches_the_one_shot_solve(method, lu_limit, monkeypatch):
    """FreeBlockSystem.factorize (one factorisation for the sub-steps) against solve()."""
    from TrussWorkbench.core.solvers import linsolve
    monkeypatch.setattr(linsolve, "FACTOR_LIMIT", lu_limit)
    from TrussWorkbench.core.mesh.operators import cotangent_weights_from, face_geometry
    patch, _ = example2()
    mesh = patch.mesh
    free = np.flatnonzero(~mesh.boundary_mask)
    system = linsolve.FreeBlockSystem(mesh.F, mesh.vertex_count, free)
    system.solver = linsolve.SPDSolver(system.solver.indptr, system.solver.indices, method)
    edges, A2, _ = face_geometry(mesh.V, mesh.F)
    w = cotangent_weights_from(edges, A2)
    M = np.bincount(mesh.F.ravel(), np.repeat(A2 / 6.0, 3), mesh.vertex_count)
    solve = system.factorize(w, M, 1e-3)
    for shift in (0.0, 0.01):
        B = mesh.V + shift
        expected = system.solve(w, M, 1e-3, B)
        # factorize works on positions in system.order (free vertices first)
        solved = solve(B[system.order])[system.rank]
        assert np.abs(solved - expected).max() < 1e-9
        assert np.abs(expected[free] - B[free]).max() > 1e-6    # the solve did something


def test_free_laplacian_equals_the_cotangent_laplacian_on_free_rows():
    """FreeBlockSystem's assembled free block (plus the free-to-fixed edges) against the
    independent coo assembly of operators.cotangent_laplacian, on the curved Example 2 mesh
    moved off its plane."""
    from TrussWorkbench.core.solvers.linsolve import FreeBlockSystem
    from TrussWorkbench.core.mesh.operators import (cotangent_laplacian, cotangent_weights_from,
                                               face_geometry)
    patch, _ = example2()
    mesh = patch.mesh
    V = mesh.V + 0.01 * np.sin(7.0 * mesh.V[:, [1, 2, 0]])
    free = np.flatnonzero(~mesh.boundary_mask)
    system = FreeBlockSystem(mesh.F, mesh.vertex_count, free)
    edges, A2, _ = face_geometry(V, mesh.F)
    w = cotangent_weights_from(edges, A2)
    LX = system.free_laplacian_times(w, system.stiffness(w), V[system.order])
    expected = (cotangent_laplacian(V, mesh.F) @ V)[free]
    assert np.abs(expected).max() > 1e-3                 # curved: L V is not zero
    assert np.abs(LX - expected).max() < 1e-13
    assert np.array_equal(system.order[system.rank], np.arange(mesh.vertex_count))
    assert np.array_equal(system.order[:len(free)], free)
