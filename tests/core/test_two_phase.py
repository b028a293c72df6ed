"""Two-phase form finding on the paper's Example 2 (section 4.3): the minimal surface on a
refined mesh, then the 11 x 6 diamond truss remeshed onto it (Table 4 lengths)."""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side
from TrussWorkbench.core.errors import SolverError
from TrussWorkbench.core.solvers.flow import FlowSettings
from TrussWorkbench.core.results.metrics import family_statistics, member_statistics
from TrussWorkbench.core.layouts.patch import diamond_patch
from TrussWorkbench.core.mesh.projection import ReferenceSurface
from TrussWorkbench.core.solvers.two_phase import minimal_surface_flow, two_phase_form_finding

FAMILIES = ["diagonals", "antidiagonals", "boundary"]


def example2_sides():
    return chain_sides([
        formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", name="gamma_1"),
        formula_side("t", "0", "0", name="gamma_2"),
        formula_side("1 - 0.05*(2*t-1)^2 + 0.05", "t", "0.25*sin(pi*t)", name="gamma_3"),
        formula_side("t", "1", "0", name="gamma_4")])


SIDES = example2_sides()


def make_patch(divisions):
    return diamond_patch(SIDES, divisions)


@pytest.fixture(scope="module")
def fine_reference():
    """An independent, finer minimal surface: the flow on the lattice refined 8 times."""
    fine = make_patch((88, 48))
    result = minimal_surface_flow(fine, FlowSettings(time_step=6.25e-3, steps=400), 1e-5)
    assert result.converged
    return ReferenceSurface(result.V, fine.mesh.F)


def settings(target):
    # the paper's Example 2: omega = 800, tau = 6.25e-3, at most 800 steps (stopping when
    # area and lengths change by less than 1e-13 per step)
    return FlowSettings(time_step=6.25e-3, steps=800, tolerance=1e-13, mode="length",
                        omega=800.0, length=target)


@pytest.mark.parametrize("target", [0.1, 0.105, 0.088])
def test_example2_two_phase_members_exact_on_the_minimal_surface(target, fine_reference):
    result = two_phase_form_finding(make_patch, (11, 6), 3, FAMILIES, settings(target))
    assert result.fine_result.converged and result.converged, result.warnings
    rows = {r["name"]: r for r in family_statistics(result.network, result.V, "length", target)}
    # the paper's 200 equal members: 100 inner diagonal and 100 inner antidiagonal segments
    assert rows["diagonals"]["members"] + rows["antidiagonals"]["members"] == 200
    for family in ("diagonals", "antidiagonals"):
        assert rows[family]["max_rel_dev"] <= 1e-9, rows[family]
    # 200 of 438 members equal (45.66 %, the paper's count)
    members = member_statistics(result.V, result.patch.mesh.edges, 1e-6)
    assert members["count"] == 438
    assert members["equal_fraction"] == pytest.approx(200 / 438)
    # the interior vertices lie on the minimal surface: within 1e-3 of the finer flow's
    interior = result.patch.vertex_side == -1
    assert fine_reference.project(result.V[interior])[2].max() < 1e-3
    # and exactly on the surface they were remeshed onto
    assert result.reference.project(result.V[interior])[2].max() < 1e-12
    # boundary vertices stay on the formula curves: gamma_1 and gamma_3 are x(y), z(y)
    V = result.V
    left, right = np.abs(V[:, 0]) < 0.2, np.abs(V[:, 0] - 1) < 0.2
    for side, x_of_y in ((0, lambda y: 0.05 * (2 * y - 1) ** 2 - 0.05),
                         (2, lambda y: 1 - 0.05 * (2 * y - 1) ** 2 + 0.05)):
        on = np.flatnonzero(result.patch.vertex_side == side)
        y = V[on, 1]
        np.testing.assert_allclose(V[on, 0], x_of_y(y), atol=1e-12)
        np.testing.assert_allclose(V[on, 2], 0.25 * np.sin(np.pi * y), atol=1e-12)
    assert left.any() and right.any()


def test_minimal_surface_flow_stops_on_the_normal_speed():
    result = minimal_surface_flow(make_patch((22, 12)), FlowSettings(time_step=6.25e-3,
                                                                     steps=400), 1e-5)
    speed = result.history["normal_speed"]
    assert result.converged and speed[-1] < 1e-5 <= speed[-2]
    assert speed[0] > 1.0                      # the Coons start is far from minimal
    # the area only decreases towards the minimal surface
    area = result.history["area"]
    assert (np.diff(area) <= 1e-12 * area[0]).all()


def test_two_phase_needs_a_redistribution_mode():
    with pytest.raises(SolverError, match="mode 'none'"):
        two_phase_form_finding(make_patch, (11, 6), 2, FAMILIES, FlowSettings())
    with pytest.raises(SolverError, match="refine"):
        two_phase_form_finding(make_patch, (11, 6), 0, FAMILIES, settings(0.1))


@pytest.mark.parametrize("minimal_surface", ["newton", "flow"])
def test_the_first_phase_is_named_by_what_ran(minimal_surface, tmp_path):
    """The report's phases and the progress messages name the first phase by its method
    (Newton on the area by default, the paper's flow with minimal_surface = "flow"), not
    "fine flow" whatever ran; Newton stops in a few iterations, the flow takes many steps."""
    import os
    from TrussWorkbench.core import pipeline
    from TrussWorkbench.spec import load_spec
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    text = open(os.path.join(root, "examples", "example2.toml")).read() \
        .replace('method = "coupled"', 'method = "two-phase"\nrefine = 2\n'
                 f'minimal_surface = "{minimal_surface}"') \
        .replace("steps = 800", "steps = 200\ntolerance = 1e-12")
    path = tmp_path / "two-phase.toml"
    path.write_text(text)
    messages = []
    report = pipeline.solve_spec(load_spec(str(path)),
                                 progress=lambda f, message: messages.append(message)).report
    fine, remesh = report["phases"]
    name = f"fine minimal surface ({minimal_surface})"
    assert (fine["name"], remesh["name"]) == (name, "remesh")
    assert fine["converged"] and (fine["steps"] <= 8) == (minimal_surface == "newton")
    first = [m for m in messages if not m.startswith(("remesh", "done"))]
    assert first and all(m.startswith(f"{name} step ") for m in first)
