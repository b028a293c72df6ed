"""The economy step gives one answer in m and in mm (`solve` computes in the spec's units,
`run` and the GUI in mm).  Example 1 at 10 m is the case where the last digits used to decide:
the same geometry ended at 29 groups (16.8 mm off the surface) in m and 30 (0.40 mm) in mm,
before the step moved to units of its tolerance on a fixed grid.  One form finding, two
economy steps (about 10 s here)."""

import dataclasses
import os

import numpy as np
import pytest

from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.economy.step import solver_for
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def economy_at(solution, settings, mode, scale):
    """The economy step of ``solution`` with every length times ``scale``."""
    patch = dataclasses.replace(solution.patch, sides=[s.scaled(scale)
                                                       for s in solution.patch.sides])
    scaled = dataclasses.replace(settings, tolerance=settings.tolerance * scale,
                                 max_shape_change=settings.max_shape_change * scale)
    return solver_for(solution.V * scale, solution.F, solution.edges, scaled, patch,
                      solution.network, mode).run()


@pytest.fixture(scope="module")
def results():
    spec = load_spec(os.path.join(ROOT, "examples", "example1-economy.toml"))
    solution = solve_spec(spec)
    settings = spec.economy.settings()
    mode = spec.redistribution.mode
    return solution, economy_at(solution, settings, mode, 1.0), \
        economy_at(solution, settings, mode, 1000.0)


def test_m_and_mm_reach_the_same_groups(results):
    _, metres, millimetres = results
    assert metres.met and millimetres.met
    assert metres.groups_after == millimetres.groups_after <= 30
    assert np.array_equal(metres.labels, millimetres.labels)
    for key in ("max_member_deviation", "max_node_distance"):
        assert getattr(millimetres, key) / 1000.0 == \
            pytest.approx(getattr(metres, key), rel=1e-9), key


def test_m_and_mm_move_the_nodes_alike(results):
    solution, metres, millimetres = results
    span = np.ptp(solution.V, axis=0).max()
    assert np.abs(millimetres.V / 1000.0 - metres.V).max() <= 1e-12 * span
    # and the corners did not move at all
    corners = np.asarray(solution.patch.vertex_side) == -2
    assert corners.any() and np.array_equal(metres.V[corners], solution.V[corners])
