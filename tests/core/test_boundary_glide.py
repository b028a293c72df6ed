"""The boundary family on a clipped lattice (issue 16): its nodes glide along their sides while
the diagonals are prescribed.

Measured before the fix: the large pentagon example with "boundary" added stalled at 1.04 %
(800 and 4000 steps alike, omega 800 and tau 6.25e-3: five sub-steps of omega dt = 1.0), and
was exact at omega dt 0.94 or below (core/solvers/flow.py GLIDE_SUBSTEP_LIMIT, docs/numerics.md).
Truths: the prescribed members equal the target; the boundary members, whose count per side
the lattice fixes, are equal along each side (the uniform share of the side's length).
"""

import os
from dataclasses import replace

import numpy as np
import pytest

from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.parametrize("omega", [800.0, 3200.0])
def test_the_pentagon_with_its_boundary_family_is_exact(omega):
    spec = load_spec(os.path.join(ROOT, "examples", "pentagon.toml"))
    families = ("diagonals", "antidiagonals", "boundary")
    spec = replace(spec, redistribution=replace(spec.redistribution, families=families,
                                                omega=omega))
    solution = solve_spec(spec)
    rows = {row["name"]: row for row in solution.report["families"]}
    for family in ("diagonals", "antidiagonals"):
        assert rows[family]["members"] == 88
        assert rows[family]["max_rel_dev"] < 1e-9, rows[family]
        assert abs(rows[family]["mean"] - 1.0) < 1e-9
    V = solution.V
    for curve in solution.network.curves:
        if curve.family == "boundary":
            members = np.linalg.norm(np.diff(V[curve.vertices], axis=0), axis=1)
            assert np.ptp(members) < 1e-6 * members.mean(), (curve.side, members)
