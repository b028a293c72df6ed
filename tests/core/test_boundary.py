"""Boundary sides: exact evaluation, arclength against closed forms, chaining and its errors."""

import math

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import (Side, chain_rings, chain_sides, formula_side,
                                          polyline_side)
from TrussWorkbench.core.errors import BoundaryError, ExpressionError


def example2_sides():
    """The paper's Example 2 boundary (section 4.3), in the paper's order gamma_1..gamma_4."""
    return [formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", (0, 1), "gamma1"),
            formula_side("t", "0", "0", (0, 1), "gamma2"),
            formula_side("1-0.05*(2*t-1)^2+0.05", "t", "0.25*sin(pi*t)", (0, 1), "gamma3"),
            formula_side("t", "1", "0", (0, 1), "gamma4")]


def test_helix_arclength_matches_closed_form():
    c = 0.5
    helix = formula_side("cos(t)", "sin(t)", f"{c}*t", (0, 2 * math.pi))
    speed = math.sqrt(1 + c * c)
    assert helix.length == pytest.approx(2 * math.pi * speed, rel=1e-12)
    t = np.array([0.0, 1.0, math.pi, 5.0, 2 * math.pi])
    np.testing.assert_allclose(helix.arclength(t), speed * t, rtol=1e-9, atol=1e-12)
    s = np.array([0.1, 3.0, 7.0])
    np.testing.assert_allclose(helix.parameter_at(s), s / speed, rtol=1e-9)
    np.testing.assert_allclose(helix.derivative(np.array([1.0])),
                               [[-math.sin(1.0), math.cos(1.0), c]], atol=1e-8)


def test_circle_quarter_point_and_exact_evaluation():
    circle = formula_side("cos(2*pi*t)", "sin(2*pi*t)", "0", (0, 1))
    assert circle.closed
    assert circle.length == pytest.approx(2 * math.pi, rel=1e-12)
    point = circle.evaluate(circle.parameter_at([math.pi / 2]))[0]
    np.testing.assert_allclose(point, [0.0, 1.0, 0.0], atol=1e-10)
    # whatever the parameter, the evaluated point lies on the circle to round-off
    t = circle.parameter_at(np.linspace(0, circle.length, 37))
    np.testing.assert_allclose(np.linalg.norm(circle.evaluate(t), axis=1), 1.0, atol=1e-15)


def test_non_uniform_speed_parameter_at():
    # x = t^3 on [0, 1]: arclength = t^3, so parameter_at(s) = s^(1/3)
    cubic = formula_side("t^3", "0", "0", (0, 1))
    assert cubic.length == pytest.approx(1.0, rel=1e-12)
    s = np.array([0.001, 0.125, 0.5, 0.9])
    np.testing.assert_allclose(cubic.parameter_at(s), np.cbrt(s), rtol=1e-5)
    np.testing.assert_allclose(cubic.evaluate(cubic.parameter_at(s))[:, 0], s, rtol=1e-5)


def test_polyline_is_exact_in_arclength():
    side = polyline_side([[0, 0, 0], [3, 0, 0], [3, 0, 0], [3, 4, 0]], "L")
    assert side.length == 7.0
    points = side.evaluate(side.parameter_at([1.5, 3.0, 5.0]))
    np.testing.assert_allclose(points, [[1.5, 0, 0], [3, 0, 0], [3, 2, 0]], atol=1e-15)
    assert points[0, 1] == 0.0 and points[2, 0] == 3.0        # exactly on the segments
    np.testing.assert_allclose(side.arclength([0.5]), [3.5])
    assert not side.closed
    with pytest.raises(BoundaryError, match="all points coincide"):
        polyline_side([[1, 1, 1], [1, 1, 1]], "P")
    with pytest.raises(BoundaryError, match="at least two"):
        polyline_side([[1, 1, 1]], "P")


def test_reversed_and_scaled():
    helix = formula_side("cos(t)", "sin(t)", "t", (0, 3))
    back = helix.reversed()
    t = np.linspace(0, 3, 7)
    np.testing.assert_array_equal(back.evaluate(t), helix.evaluate(3 - t))
    np.testing.assert_allclose(back.arclength(t), helix.length - helix.arclength(3 - t),
                               atol=1e-12)
    assert back.length == pytest.approx(helix.length, rel=1e-15)
    np.testing.assert_allclose(back.start, helix.end)
    big = helix.scaled(1000.0, origin=(1, 0, 0))
    np.testing.assert_allclose(big.evaluate(t), 1000 * (helix.evaluate(t) - [1, 0, 0]) + [1, 0, 0])
    assert big.length == pytest.approx(1000 * helix.length, rel=1e-14)
    with pytest.raises(BoundaryError, match="positive"):
        helix.scaled(-1)


def test_formula_side_errors():
    with pytest.raises(ExpressionError, match=r"gamma2 y '1/t': not finite at t = 0"):
        formula_side("t", "1/t", "0", (0, 1), "gamma2")
    with pytest.raises(BoundaryError, match="range"):
        formula_side("t", "0", "0", (1, 0), "s")
    with pytest.raises(BoundaryError, match="zero length"):
        formula_side("1", "2", "3", (0, 1), "s")
    with pytest.raises(ExpressionError, match="the name 'u'"):
        formula_side("u", "0", "0", (0, 1), "s")
    # finite, but squared distances would overflow
    with pytest.raises(BoundaryError, match="side 2: coordinates up to 1e\\+200 are too large"):
        formula_side("1e200*t", "0", "0", (0, 1), "side 2")
    with pytest.raises(BoundaryError, match="too large"):
        polyline_side([[0, 0, 0], [0, 0, -1e101]], "side 3")


def test_chain_in_given_order_keeps_side_one():
    loop = chain_sides(example2_sides())
    corners = [side.start for side in loop] + [loop[-1].end]
    np.testing.assert_allclose(corners, [[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0], [0, 0, 0]],
                               atol=1e-15)
    assert [side.name for side in loop] == ["gamma1", "gamma4", "gamma3", "gamma2"]


def test_chaining_shuffled_reversed_sides_reproduces_the_loop():
    g1, g2, g3, g4 = example2_sides()
    reference = chain_sides([g1, g2, g3, g4])
    shuffled = chain_sides([g1, g3.reversed(), g2, g4.reversed()])
    t = np.linspace(0, 1, 11)
    for a, b in zip(reference, shuffled):
        np.testing.assert_allclose(a.evaluate(t), b.evaluate(t), atol=1e-15)
    # a reversed first side keeps its own direction: the whole loop runs the other way
    backwards = chain_sides([g1.reversed(), g4, g2, g3])
    np.testing.assert_allclose(backwards[1].evaluate(t), g2.evaluate(t), atol=1e-15)


def test_gap_error_names_both_ends_and_the_gap():
    g1, g2, g3, _ = example2_sides()
    short = formula_side("t", "1.2", "0", (0, 1), "top")
    with pytest.raises(BoundaryError) as caught:
        chain_sides([g1, g2, g3, short])
    message = str(caught.value)
    assert "end of side 1 (gamma1) at (0, 1, 3.06162e-17)" in message
    assert "start of side 4 (top) at (0, 1.2, 0)" in message
    assert "are 0.2 apart" in message
    # an explicit tolerance accepts a gap below it
    near = formula_side("t", "1+1e-4", "0", (0, 1), "near")
    loop = chain_sides([g1, g2, g3, near], tolerance=1e-3)
    assert loop[1].name == "near"


def test_loop_that_does_not_close_and_wrong_counts():
    a = polyline_side([[0, 0, 0], [1, 0, 0]])
    b = polyline_side([[1, 0, 0], [1, 1, 0]])
    c = polyline_side([[1, 1, 0], [0, 1, 0]])
    d = polyline_side([[0, 1, 0], [0, 0.5, 0]])
    with pytest.raises(BoundaryError, match=r"does not close.*end of side 4 at \(0, 0.5, 0\).*"
                                            r"start of side 1 at \(0, 0, 0\).*0.5 apart"):
        chain_sides([a, b, c, d])
    with pytest.raises(BoundaryError, match="exactly 4 sides, got 3"):
        chain_sides([a, b, c])
    with pytest.raises(BoundaryError, match="exactly 4 sides, got 5"):
        chain_sides([a, b, c, d, d])
    ring = formula_side("cos(2*pi*t)", "sin(2*pi*t)", "0", (0, 1))
    with pytest.raises(BoundaryError, match="side 2 is closed"):
        chain_sides([a, ring, b, c])


def test_crossing_sides_are_refused():
    bowtie = [polyline_side([[0, 0, 0], [1, 1, 0]]), polyline_side([[1, 1, 0], [1, 0, 0]]),
              polyline_side([[1, 0, 0], [0, 1, 0]]), polyline_side([[0, 1, 0], [0, 0, 0]])]
    with pytest.raises(BoundaryError, match="side 1 and side 3 cross"):
        chain_sides(bowtie)
    # a side that crosses itself
    loopy = polyline_side([[0, 0, 0], [0.6, 0.8, 0], [0.6, 0.2, 0], [0.2, 0.5, 0], [1, 0.5, 0],
                           [1, 0, 0]])
    square = [polyline_side([[1, 0, 0], [1, -1, 0]]), polyline_side([[1, -1, 0], [0, -1, 0]]),
              polyline_side([[0, -1, 0], [0, 0, 0]])]
    with pytest.raises(BoundaryError, match="side 1 crosses itself"):
        chain_sides([loopy] + square)


def test_rings_are_oriented_alike():
    lower = formula_side("cos(2*pi*t)", "sin(2*pi*t)", "-0.5", (0, 1), "lower")
    upper = formula_side("2*cos(2*pi*t)", "-2*sin(2*pi*t)", "0.5", (0, 1), "upper")
    rings = chain_rings([lower, upper])
    assert rings[0] is lower
    quarter = rings[1].evaluate([0.25])[0]       # reversed: now counter-clockwise like lower
    np.testing.assert_allclose(quarter, [0.0, 2.0, 0.5], atol=1e-12)
    same = chain_rings([lower, rings[1]])
    assert same[1] is rings[1]


def test_ring_errors():
    lower = formula_side("cos(2*pi*t)", "sin(2*pi*t)", "0", (0, 1), "lower")
    arc = formula_side("cos(pi*t)", "sin(pi*t)", "1", (0, 1), "arc")
    with pytest.raises(BoundaryError, match=r"ring 2 \(arc\) is not closed"):
        chain_rings([lower, arc])
    with pytest.raises(BoundaryError, match="exactly 2 closed rings, got 1"):
        chain_rings([lower])
    crossing = formula_side("1+0.5*cos(2*pi*t)", "0.5*sin(2*pi*t)", "0", (0, 1), "other")
    with pytest.raises(BoundaryError, match="cross"):
        chain_rings([lower, crossing])


def test_custom_side_from_a_function():
    side = Side(lambda t: np.stack([t, t * t, 0 * t], axis=-1), 0.0, 2.0, "parabola")
    exact = math.sqrt(17) + math.asinh(4) / 4      # integral of sqrt(1 + 4t^2) over [0, 2]
    assert side.length == pytest.approx(exact, rel=1e-12)


def test_generous_gap_tolerance_does_not_make_a_straight_side_cross_itself():
    # chords two apart on a 10-long side are 10/64 apart: a 1.0 gap tolerance once flagged them
    square = [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0], [0, 0, 0]]
    sides = [polyline_side(square[k:k + 2], f"s{k}") for k in range(4)]
    assert len(chain_sides(sides, tolerance=1.0)) == 4


def test_equal_turns_rank_by_index_whatever_the_rounding():
    """The tie rule, not the rounding: the same fan turned about the z axis (which changes every
    angle's last bits) and equal turns perturbed by 1e-13 rank the same way everywhere."""
    from TrussWorkbench.core.mesh.loops import rank_turns, sharpest_corners
    assert list(rank_turns(np.array([0.1, 0.3, 0.1, 0.3 + 1e-13, 0.1 - 1e-13, 0.2]))) == \
        [1, 3, 5, 0, 2, 4]
    assert list(rank_turns(np.array([0.3, 0.2, 0.1]))) == [0, 1, 2]
    arc = np.radians([0, 10, 20, 30, 40])
    for turn in np.linspace(0.0, 2 * np.pi, 97):
        fan = np.column_stack([np.cos(arc + turn), np.sin(arc + turn), np.zeros(5)])
        assert sharpest_corners(fan, 4) == [0, 1, 2, 4], turn


def test_loop_corners_sharp_smooth_and_too_few():
    """core/mesh/loops.py: a square's four corners; a 36-gon with one vertex pushed out is cut into
    four equal arcs from that spike; an arc whose equal arcs collide falls back to the sharpest
    turns; three points cannot make four sides."""
    from TrussWorkbench.core.mesh.loops import sharpest_corners, split_loop
    square = np.array([[0, 0, 0], [0.5, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    assert sharpest_corners(square, 4) == [0, 2, 3, 4]
    assert [len(p) for p in split_loop(square, [0, 2, 3, 4])] == [3, 2, 2, 2]
    angle = 2 * np.pi * np.arange(36) / 36
    circle = np.column_stack([np.cos(angle), np.sin(angle), np.zeros(36)])
    circle[5] *= 1.2
    assert sharpest_corners(circle, 4) == [5, 14, 23, 32]
    # a 40 degree arc closed by its chord: two equal-arc ends fall on one vertex (picks 0, 2,
    # 4), so the four sharpest turns are taken instead: both chord ends, then of the three
    # equal 10 degree turns at 1, 2, 3 the two of lowest index
    arc = np.radians([0, 10, 20, 30, 40])
    fan = np.column_stack([np.cos(arc), np.sin(arc), np.zeros(5)])
    assert sharpest_corners(fan, 4) == [0, 1, 2, 4]
    with pytest.raises(BoundaryError, match="dome: the boundary loop has 3 vertices; 4 sides "
                                            "need at least 4"):
        sharpest_corners(square[:3], 4, name="dome")
