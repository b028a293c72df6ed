"""alpha_w and v_T on small curves against hand computations (eq. 8, 28, 29, 31-33)."""

import numpy as np
import pytest

from TrussWorkbench.core.layouts.network import Curve
from TrussWorkbench.core.solvers.redistribution import CurveSweep

OMEGA = 10.0


def line(xs):
    return np.column_stack([xs, np.zeros(len(xs)), np.zeros(len(xs))]).astype(float)


def test_uniform_open_curve_hand_values():
    # h = 1, 2: L = 3, goal 1.5; alpha_1 = omega (1.5 - h_0) relaxes the segment BEHIND node 1
    S = line([0.0, 1.0, 3.0])
    sweep = CurveSweep([Curve(np.arange(3))], 3, "uniform", OMEGA)
    alpha, T = sweep.alpha(S)
    np.testing.assert_allclose(alpha, [0.0, 0.5 * OMEGA, 0.0], atol=1e-12)
    np.testing.assert_allclose(T, [[1, 0, 0]] * 3)


def test_prescribed_length_eq29_31_hand_values():
    # h = 1, 2, 3, 4, target 2: alpha_1 = omega (h_3 - h_0) (eq. 31), then omega (2 - h_j)
    S = line([0.0, 1.0, 3.0, 6.0, 10.0])
    sweep = CurveSweep([Curve(np.arange(5))], 5, "length", OMEGA, target=2.0)
    alpha, _ = sweep.alpha(S)
    np.testing.assert_allclose(alpha[:4], [0.0, 3 * OMEGA, 3 * OMEGA, 2 * OMEGA], atol=1e-12)
    assert sweep.seg_inner_prescribed.tolist() == [False, True, True, False]


def test_boundary_and_closed_curves_stay_uniform_in_length_mode():
    square = np.array([[0.0, 0, 0], [1, 0, 0], [1, 2, 0], [0, 2, 0]])
    sweep = CurveSweep([Curve(np.arange(4), closed=True, family="rings")], 4, "length",
                       OMEGA, target=5.0)
    alpha, _ = sweep.alpha(square)
    # closed: pinned alpha_0 = 0, goal L/4 = 1.5 for every segment (h = 1, 2, 1, 2)
    np.testing.assert_allclose(alpha, [0.0, 0.5 * OMEGA, 0.0, 0.5 * OMEGA], atol=1e-12)
    side = CurveSweep([Curve(np.arange(3), side=0, family="boundary")], 3, "length", OMEGA,
                      target=5.0)
    np.testing.assert_allclose(side.alpha(line([0, 1, 3]))[0], [0, 0.5 * OMEGA, 0],
                               atol=1e-12)


def test_velocity_average_at_crossing_and_boundary_rule():
    # a plus sign: horizontal 0-1-2, vertical 3-1-4 cross at vertex 1
    S = np.array([[0.0, 0, 0], [1.0, 0, 0], [3.0, 0, 0], [1.0, -1, 0], [1.0, 3, 0]])
    curves = [Curve(np.array([0, 1, 2])), Curve(np.array([3, 1, 4]))]
    sweep = CurveSweep(curves, 5, "uniform", OMEGA)
    alpha, T = sweep.alpha(S)
    v = sweep.velocity(alpha, T)
    # horizontal h = 1, 2: alpha_1 = 0.5 omega along x; vertical h = 1, 3: alpha_1 = omega
    # along y; eq. 8 averages the two
    np.testing.assert_allclose(v[1], [0.25 * OMEGA, 0.5 * OMEGA, 0.0], atol=1e-12)
    np.testing.assert_allclose(v[[0, 2, 3, 4]], 0.0, atol=1e-12)
    # now let the vertical one be a boundary curve: vertex 1 takes its velocity alone
    curves[1] = Curve(np.array([3, 1, 4]), side=0, family="boundary")
    sweep = CurveSweep(curves, 5, "uniform", OMEGA)
    v = sweep.velocity(*sweep.alpha(S))
    np.testing.assert_allclose(v[1], [0.0, OMEGA, 0.0], atol=1e-12)


def test_velocity_gather_on_some_vertices_is_eq8():
    """VelocityGather (the flow's one csr product per sub-step) on a subset of vertices against
    the hand value of the plus sign (vertex 1: the mean of the two curves' speeds) scaled by
    dt, and against CurveSweep.velocity on the rest."""
    S = np.array([[0.0, 0, 0], [1.0, 0, 0], [3.0, 0, 0], [1.0, -1, 0], [1.0, 3, 0]])
    sweep = CurveSweep([Curve(np.array([0, 1, 2])), Curve(np.array([3, 1, 4]))], 5,
                       "uniform", OMEGA)
    alpha, T = sweep.alpha(S)
    gather = sweep.velocity_map(np.array([4, 1]))      # any order: rows follow the ids given
    np.testing.assert_allclose(gather.set(T, 0.1)(alpha),
                               [[0.0, 0.0, 0.0], [0.025 * OMEGA, 0.05 * OMEGA, 0.0]], atol=1e-12)
    rng = np.random.default_rng(3)
    alpha, T = rng.normal(size=alpha.shape), rng.normal(size=T.shape)
    ids = np.array([0, 1, 3])
    np.testing.assert_allclose(sweep.velocity_map(ids).set(T)(alpha),
                               sweep.velocity(alpha, T)[ids], atol=1e-14)


def test_beta_tilde_sign_from_plus_delta_s():
    # a circle of radius rho moving inward at speed c (v = Delta S points inward on a
    # shrinking sphere): its length falls at 2 pi c, so by eq. 5 beta~ = +c / rho
    k, rho, c = 64, 0.6, 1.3
    phi = 2 * np.pi * np.arange(k) / k
    S = np.column_stack([rho * np.cos(phi), rho * np.sin(phi), np.zeros(k)])
    normals = np.tile([0.0, 0.0, 1.0], (k, 1))
    DS = -c * S / rho
    sweep = CurveSweep([Curve(np.arange(k), closed=True)], k, "uniform", OMEGA)
    beta = sweep.beta_segments(S, normals, DS)
    np.testing.assert_allclose(beta, c / rho, rtol=2e-3)
    # uniform circle: the mean of beta~ cancels, no tangential motion
    np.testing.assert_allclose(sweep.alpha(S, beta_mid=beta)[0], 0.0, atol=1e-10)


@pytest.mark.parametrize("omega_dt", [0.5, 0.9, 1.2])
def test_static_relaxation_converges_with_h_behind(omega_dt):
    # eq. 32 by explicit Euler: segment lengths relax to L / n (the h_(j-1) recursion)
    rng = np.random.default_rng(1)
    xs = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 2.0, 12))])
    S = line(xs)
    sweep = CurveSweep([Curve(np.arange(len(xs)))], len(xs), "uniform", OMEGA)
    dt = omega_dt / OMEGA
    for _ in range(200):
        S = S + dt * sweep.velocity(*sweep.alpha(S))
    h = sweep.segment_lengths(S)
    np.testing.assert_allclose(h, xs[-1] / 12, rtol=1e-9)
    assert S[0, 0] == 0.0 and S[-1, 0] == pytest.approx(xs[-1], abs=1e-12)


def test_static_prescribed_relaxation_reaches_target():
    xs = np.array([0.0, 0.3, 1.5, 2.0, 3.1, 3.5, 5.0])
    S = line(xs)
    sweep = CurveSweep([Curve(np.arange(7))], 7, "length", OMEGA, target=0.7)
    for _ in range(300):
        alpha, T = sweep.alpha(S)
        v = sweep.velocity(alpha, T)
        v[-1] = 0.0      # the last node sits on a boundary
        S = S + 0.08 * v
    h = sweep.segment_lengths(S)
    np.testing.assert_allclose(h[1:-1], 0.7, rtol=1e-9)
    # first and last segments share what is left: (5 - 4 * 0.7) / 2
    np.testing.assert_allclose(h[[0, -1]], 1.1, rtol=1e-9)


def test_short_curve_is_rejected():
    from TrussWorkbench.core.errors import NetworkError
    with pytest.raises(NetworkError, match="fewer than two"):
        CurveSweep([Curve(np.array([0]))], 3, "uniform", OMEGA)
