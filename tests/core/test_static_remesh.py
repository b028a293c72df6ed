"""Static remeshing (paper section 5): beta = 0, eq. 33 with omega = 1500, tau = 3.125e-3,
150 steps, projection onto the reference triangulation after every step, on a free-form roof
given by a 9 x 5 Bezier net (the paper's net size; its coordinates are not printed)."""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.bezier import BezierSurface, bezier_patch
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.results.metrics import family_statistics
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.mesh.operators import edge_lengths, face_normals
from TrussWorkbench.core.mesh.projection import ReferenceSurface


def roof_net():
    """A 2 x 1 free-form roof: a long arch with a wave across it and a skewed plan."""
    i = np.arange(9)[:, None] / 8.0
    j = np.arange(5)[None, :] / 4.0
    x = 2.0 * i + 0.0 * j
    y = j + 0.05 * np.sin(np.pi * i)
    z = 0.35 * np.sin(np.pi * i) + 0.12 * np.cos(2 * np.pi * j) * np.cos(2 * np.pi * i) \
        + 0.05 * j
    return np.stack([x, y, z], axis=-1)


def remesh(pattern, divisions, families, target, steps=150):
    patch, (V_ref, F_ref) = bezier_patch(BezierSurface(roof_net()), divisions, pattern,
                                         refine=8)
    reference = ReferenceSurface(V_ref, F_ref)
    network = network_from_patch(patch, families)
    settings = FlowSettings(model="static", time_step=3.125e-3, steps=steps, mode="length",
                            omega=1500.0, length=target)
    V0 = patch.mesh.V.copy()
    result = FlowSolver(patch, network, settings, reference=reference).run()
    return patch, network, reference, V0, result


CASES = [("grid", (16, 8), ["rows", "columns", "boundary"], 0.13, 98 + 90),
         ("diamond", (11, 6), ["diagonals", "antidiagonals", "boundary"], 0.13, 200)]


@pytest.mark.parametrize("pattern, divisions, families, target, inner", CASES)
def test_static_remeshing_makes_inner_members_exact_and_keeps_vertices_on_the_surface(
        pattern, divisions, families, target, inner):
    patch, network, reference, V0, result = remesh(pattern, divisions, families, target)
    assert result.steps == 150
    before = {row["name"]: row for row in family_statistics(network, V0, "length", target)}
    after = {row["name"]: row for row in family_statistics(network, result.V, "length", target)}
    inner_families = [f for f in families if f != "boundary"]
    # the start is far from the target (the test exercises the redistribution) ...
    assert max(before[f]["max_rel_dev"] for f in inner_families) > 0.03
    # ... and after 150 steps every inner member has the prescribed length to 1e-9
    assert sum(after[f]["members"] for f in inner_families) == inner
    for family in inner_families:
        assert after[family]["max_rel_dev"] < 1e-9, (family, after[family])
    # boundary curves (fixed total length) are uniform within each curve
    assert after["boundary"]["target"] is None
    assert after["boundary"]["max_rel_dev"] < 1e-9
    # the same lengths measured independently on the mesh edges of the inner segments
    E = patch.mesh.edges
    lengths = edge_lengths(result.V, E)
    inner_ids = network.nodes[network.segments[network.inner_segment]]
    keys = np.sort(inner_ids, axis=1)
    where = np.searchsorted(E[:, 0] * len(V0) + E[:, 1], keys[:, 0] * len(V0) + keys[:, 1])
    np.testing.assert_allclose(lengths[where], target, rtol=1e-9, atol=0)
    # every vertex (interior: projected, boundary: gliding on the reference's boundary
    # polyline) lies on the reference triangulation
    Q, faces, distance = reference.project(result.V)
    assert distance.max() < 1e-12
    # and the vertices really moved along the surface, without folding the mesh
    assert np.abs(result.V - V0).max() > 0.01
    normals_before, normals_after = face_normals(V0, patch.mesh.F), face_normals(result.V,
                                                                                 patch.mesh.F)
    assert np.einsum("ij,ij->i", normals_before, normals_after).min() > 0.5


def test_lengths_reach_1e_9_well_before_150_steps():
    _, _, _, _, result = remesh("diamond", (11, 6), ["diagonals", "antidiagonals", "boundary"],
                                0.125, steps=60)
    error = result.history["length_error"]
    first = int(np.argmax(error < 1e-9)) + 1
    assert error[-1] < 1e-9 and first <= 60
    assert error[0] > 1e-3          # not already there after one step
