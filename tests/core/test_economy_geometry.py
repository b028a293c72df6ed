"""The economy step's geometry: node motion (sliders on their curves), the analytic Jacobian
against finite differences, and the symmetries of the demo's boundary."""

import os

import numpy as np
import pytest

from TrussWorkbench.core.mesh.operators import edge_lengths
from TrussWorkbench.core.pipeline import build_sides, make_patch
from TrussWorkbench.economy import geometry, symmetry
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def coons_patch(name, divisions=None):
    spec = load_spec(os.path.join(ROOT, "examples", name))
    return make_patch(build_sides(spec.boundary), spec.boundary.topology, spec.mesh.pattern,
                      divisions or spec.mesh.divisions, "coons")


@pytest.fixture(scope="module")
def demo_patch():
    return coons_patch("demo.toml")


def test_sliders_stay_on_their_side_curves(demo_patch):
    motion = geometry.NodeMotion(demo_patch.mesh.V, demo_patch.vertex_side, demo_patch.sides)
    rng = np.random.default_rng(3)
    u = rng.normal(scale=0.05, size=(motion.count, 3))          # 5 cm slides on a 10 m roof
    taylor, _ = motion.positions(u)
    exact, _ = motion.positions(u, exact=True)
    sliders = motion.kind == geometry.SLIDER
    assert sliders.sum() == 44 and (motion.kind == geometry.FIXED).sum() == 4
    # the cubic Taylor polynomial is the curve to far below a micrometre
    assert np.abs(taylor - exact).max() < 1e-7
    # exact points lie on the side curve: the closest of 20001 samples is within the sampling
    for index, side in enumerate(demo_patch.sides):
        mine = np.flatnonzero(motion.side_of == index)
        samples, _ = side.points_at_fractions(np.linspace(0, 1, 20001))
        gap = np.linalg.norm(exact[mine, None] - samples[None], axis=2).min(axis=1)
        assert gap.max() < side.length / 20000
    # corners do not move, inner nodes move by u
    fixed = motion.kind == geometry.FIXED
    assert np.array_equal(exact[fixed], motion.V0[fixed])
    inner = motion.kind == geometry.INNER
    assert np.allclose(exact[inner], motion.V0[inner] + u[inner], atol=1e-15)


def test_length_jacobian_matches_finite_differences(demo_patch):
    motion = geometry.NodeMotion(demo_patch.mesh.V, demo_patch.vertex_side, demo_patch.sides)
    edges = demo_patch.mesh.edges
    rng = np.random.default_rng(5)
    u = rng.normal(scale=0.01, size=(motion.count, 3))
    X, W = motion.positions(u)
    J = geometry.length_jacobian(X, W, edges, scale=1.0).toarray()
    h = 1e-6
    columns = rng.choice(3 * motion.count, 40, replace=False)
    for column in columns:
        du = np.zeros(3 * motion.count)
        du[column] = h
        plus = edge_lengths(motion.positions(u + du.reshape(-1, 3))[0], edges)
        minus = edge_lengths(motion.positions(u - du.reshape(-1, 3))[0], edges)
        assert np.allclose(J[:, column], (plus - minus) / (2 * h), atol=1e-7)


def test_normal_jacobian_is_the_normal_through_the_motion(demo_patch):
    motion = geometry.NodeMotion(demo_patch.mesh.V, demo_patch.vertex_side, demo_patch.sides)
    X, W = motion.positions(np.zeros((motion.count, 3)))
    normals = np.tile([0.0, 0.6, 0.8], (motion.count, 1))
    J = geometry.normal_jacobian(normals, W, scale=2.0).toarray()
    inner = np.flatnonzero(motion.kind == geometry.INNER)[0]
    assert J[inner, 3 * inner:3 * inner + 3] == pytest.approx([0.0, 0.3, 0.4])
    corner = np.flatnonzero(motion.kind == geometry.FIXED)[0]
    assert not J[corner].any()


def test_demo_has_two_mirrors_and_a_half_turn(demo_patch):
    motion = geometry.NodeMotion(demo_patch.mesh.V, demo_patch.vertex_side, demo_patch.sides)
    found = symmetry.detect_symmetry(motion.V0, demo_patch.mesh.edges, motion.kind,
                                     motion.tangent)
    assert found.order == 4
    assert sorted(found.names()) == ["mirror", "mirror", "rotation 180"]
    # every map sends the nodes onto the nodes
    for R, perm in zip(found.rotations, found.permutations):
        image = (motion.V0 - found.centre) @ R.T + found.centre
        assert np.abs(image - motion.V0[perm]).max() < 1e-9


def test_example1_has_no_symmetry():
    patch = coons_patch("example1.toml")
    motion = geometry.NodeMotion(patch.mesh.V, patch.vertex_side, patch.sides)
    found = symmetry.detect_symmetry(motion.V0, patch.mesh.edges, motion.kind, motion.tangent)
    assert found.order == 1


def test_symmetric_basis_is_orthonormal_symmetric_and_allowed(demo_patch):
    motion = geometry.NodeMotion(demo_patch.mesh.V, demo_patch.vertex_side, demo_patch.sides)
    found = symmetry.detect_symmetry(motion.V0, demo_patch.mesh.edges, motion.kind,
                                     motion.tangent)
    B = symmetry.symmetric_basis(found, motion.projectors())
    assert np.allclose((B.T @ B).toarray(), np.eye(B.shape[1]), atol=1e-12)
    # 115 free inner nodes (3 each) and 44 sliders (1 each) = 389 unknowns without symmetry;
    # the group of order 4 leaves about a quarter of them
    full = symmetry.symmetric_basis(symmetry.identity(motion.count), motion.projectors())
    assert full.shape[1] == 3 * 115 + 44
    assert 389 / 4 <= B.shape[1] <= 389 / 4 + 10
    u = (B @ np.random.default_rng(1).normal(size=B.shape[1])).reshape(-1, 3)
    for R, perm in zip(found.rotations, found.permutations):
        assert np.allclose(u[perm], u @ R.T, atol=1e-12)
    sliders = motion.kind == geometry.SLIDER
    along = np.einsum("ij,ij->i", u[sliders], motion.tangent[sliders])
    assert np.allclose(u[sliders], along[:, None] * motion.tangent[sliders], atol=1e-12)
    assert not u[motion.kind == geometry.FIXED].any()


def test_the_step_reports_progress_and_stops_when_cancelled(demo_patch):
    from TrussWorkbench.core.errors import SolveCancelled
    from TrussWorkbench.economy.optimise import EconomySettings, EconomySolver
    mesh = demo_patch.mesh
    solver = EconomySolver(mesh.V, mesh.F, mesh.edges, EconomySettings("auto", 0.0025, 0.005),
                           demo_patch.vertex_side, demo_patch.sides)
    calls = []
    with pytest.raises(SolveCancelled):
        solver.run(progress=lambda fraction, message: calls.append((fraction, message)),
                   cancel=lambda: len(calls) >= 2)
    assert len(calls) == 2 and calls[0][1].startswith("economy: ")
    assert 0.0 < calls[0][0] < calls[1][0] < 1.0
