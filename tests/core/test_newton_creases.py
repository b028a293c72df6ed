"""Newton's minimal surface on a start with a crease (issue 22 item 13).

A 4 m square vault whose two polyline sides are tents rising 1 m: its Coons start is a ridge
(z = 1 - |y - 2| / 2), the ridge row's normals vertical and its neighbours' tilted towards it
as the ridge sags, so the lines Newton moves the vertices on meet 2.5 cells below the ridge.
The old line search (no face below 1e-10 of its start area) crept there: at 16 x 16 two nodes
met (shortest member 2.8e-11 m), the area stalled at 16.9676 against the flow's 16.9528, and
the only warning spoke of rings too far apart.  Now the step that would turn a triangle over
is refused, the flow runs from the start and Newton finishes from its surface, with a warning.
"""

import numpy as np
import pytest

from TrussWorkbench.core import pipeline
from TrussWorkbench.core.errors import SolverError
from TrussWorkbench.core.layouts.boundary import formula_side
from TrussWorkbench.core.layouts.patch import annulus_patch
from TrussWorkbench.core.solvers.flow import FlowSettings
from TrussWorkbench.core.solvers.minimal_surface import MinimalSurfaceSolver
from TrussWorkbench.spec import load_spec

TENT = """\
name = "tent-{n}-{method}"
units = "m"
[boundary]
[[boundary.sides]]
points = [[0, 0, 0], [4, 0, 0]]
[[boundary.sides]]
points = [[4, 0, 0], [4, 2, 1], [4, 4, 0]]
[[boundary.sides]]
points = [[4, 4, 0], [0, 4, 0]]
[[boundary.sides]]
points = [[0, 4, 0], [0, 2, 1], [0, 0, 0]]
[mesh]
divisions = [{n}, {n}]
pattern = "grid"
[flow]
steps = 800
minimal_surface = "{method}"
[redistribution]
mode = "none"
"""

FALLBACK = "Newton's method stopped at iteration"


def tent_spec(tmp_path, n, method):
    path = tmp_path / f"tent-{n}-{method}.toml"
    path.write_text(TENT.format(n=n, method=method))
    return load_spec(str(path))


def tent_patch(spec):
    sides = pipeline.build_sides(spec.boundary)
    spec = pipeline.resolved_mesh_spec(spec, sides)
    return pipeline._patch_of(spec, sides, spec.mesh.divisions), pipeline.flow_settings(spec)


def edges_of(F):
    E = np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(E, axis=0, return_inverse=True)


def shape(V, F):
    """(area, shortest edge, smallest cosine between the normals of two faces sharing an edge)."""
    a, b, c = (V[F[:, k]] for k in range(3))
    n = np.cross(b - a, c - a)
    size = np.linalg.norm(n, axis=1)
    unit = n / size[:, None]
    E, owner = edges_of(F)
    shortest = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).min()
    faces = np.repeat(np.arange(len(F)), 3)[np.argsort(owner.ravel(), kind="stable")]
    counts = np.bincount(owner.ravel(), minlength=len(E))
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    inner = counts == 2
    first, second = faces[starts[inner]], faces[starts[inner] + 1]
    cosine = np.einsum("ij,ij->i", unit[first], unit[second]).min()
    return 0.5 * float(size.sum()), float(shortest), float(cosine)


@pytest.mark.parametrize("n", [16, 30])
def test_the_tent_vault_keeps_its_nodes_apart_and_its_area_at_most_the_flow_s(tmp_path, n):
    """No member shorter than 0.3 x the flow's shortest, no triangle turned against its
    neighbours, the area within 1e-3 (relative) of the flow's or below, and the warning in the
    report exactly when Newton fell back (16 x 16: before the fix 16.9676 m^2 and 2.8e-11 m,
    now 16.95285 and 0.1406, the flow 16.95285 and 0.1406)."""
    newton = pipeline.solve_spec(tent_spec(tmp_path, n, "newton"))
    flow = pipeline.solve_spec(tent_spec(tmp_path, n, "flow"))
    area, shortest, cosine = shape(newton.V, newton.F)
    flow_area, flow_shortest, _ = shape(flow.V, flow.F)
    assert shortest >= 0.3 * flow_shortest, (shortest, flow_shortest)
    assert cosine > 0, "a triangle turned over against its neighbour"
    assert area <= flow_area * (1 + 1e-3), (area, flow_area)
    assert abs(newton.report["surface"]["area"] - area) <= 1e-9 * area
    # the warning iff the fallback: the solver on the same patch says whether it fell back
    patch, settings = tent_patch(tent_spec(tmp_path, n, "newton"))
    solver = MinimalSurfaceSolver(patch, settings)
    result = solver.solve()
    assert solver.refused is not None
    np.testing.assert_array_equal(result.V, newton.V)
    assert newton.report["warnings"] == result.warnings
    assert len(result.warnings) == 1 and result.warnings[0].startswith(FALLBACK)
    assert "the mean curvature flow found the surface instead" in result.warnings[0]
    assert "rings too far apart" not in result.warnings[0]
    assert result.converged and newton.report["converged"] is True
    assert flow.report["warnings"] == []


def test_no_fallback_and_no_warning_where_the_lines_do_not_meet():
    """The skew quadrilateral's Newton run (test_minimal_surface's) never meets the guard."""
    sides = [formula_side("t", "0", "0.4*t", (0, 1), "s1"),
             formula_side("1", "t", "0.4*(1-t)", (0, 1), "s2"),
             formula_side("1-t", "1", "0.4*t", (0, 1), "s3"),
             formula_side("0", "1-t", "0.4*(1-t)", (0, 1), "s4")]
    patch = pipeline.make_patch(sides, "disk", "grid", (16, 16), "coons")
    solver = MinimalSurfaceSolver(patch)
    result = solver.solve()
    assert solver.refused is None and result.warnings == [] and result.converged
    assert result.steps <= 8


def test_the_fallback_s_progress_stays_in_the_first_phase(tmp_path):
    """During the flow every progress call carries "decrement" (two_phase.phase_router sends
    those to the fine minimal surface, not to the remeshing)."""
    patch, settings = tent_patch(tent_spec(tmp_path, 16, "newton"))
    seen = []
    MinimalSurfaceSolver(patch, settings).solve(
        progress=lambda step, steps, info: seen.append(info))
    assert len(seen) >= 100 and all("decrement" in info and "area" in info for info in seen)


def test_without_fallback_the_last_sound_iterate_is_returned_with_the_refusal(tmp_path):
    patch, settings = tent_patch(tent_spec(tmp_path, 16, "newton"))
    solver = MinimalSurfaceSolver(patch, settings, fallback=False)
    result = solver.solve()
    assert solver.refused is not None and not result.converged
    assert len(result.warnings) == 1 and result.warnings[0].startswith(FALLBACK)
    assert result.warnings[0].endswith("the result is the last iterate before it")
    area, shortest, cosine = shape(result.V, result.F)
    assert cosine > 0 and shortest > 0.1


def test_rings_too_far_apart_are_an_error_not_a_pinched_mesh():
    """Two unit rings 1.4 apart span no catenoid (beyond 1.3255): Newton's lines meet at the
    axis, and the flow pinches the neck too.  The old solver returned a mesh with nodes
    2e-11 apart after 800 iterations; now one SolverError says what happened."""
    rings = [formula_side("cos(2*pi*t)", "sin(2*pi*t)", "-0.7", (0, 1), "ring 1"),
             formula_side("cos(2*pi*t)", "sin(2*pi*t)", "0.7", (0, 1), "ring 2")]
    patch = annulus_patch(rings, (32, 8))
    with pytest.raises(SolverError, match=r"Newton's method stopped at iteration \d+: .*"
                                          r"rings too far apart.*the mean curvature flow "
                                          r"from the start failed too"):
        MinimalSurfaceSolver(patch, FlowSettings(steps=800)).solve()
