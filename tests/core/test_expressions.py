"""The formula evaluator: values by hand, and every refused construct refused with its name."""

import math

import numpy as np
import pytest

from TrussWorkbench.core.errors import ExpressionError, TrussError
from TrussWorkbench.core.layouts.expressions import compile_expression, evaluate_checked


def test_paper_example2_side_at_hand_values():
    f = compile_expression("0.05*(2*t-1)^2 - 0.05", "gamma1 x")
    # t = 0: 0.05*1 - 0.05 = 0; t = 0.5: 0 - 0.05; t = 1: 0.05 - 0.05 = 0
    np.testing.assert_allclose(f(np.array([0.0, 0.5, 1.0])), [0.0, -0.05, 0.0], atol=1e-17)


def test_caret_is_power_with_power_precedence():
    f = compile_expression("2*t^2 + 1")
    assert f(np.array([3.0]))[0] == 19.0           # xor precedence would give 2*3 ^ 3 = 5
    assert compile_expression("-t^2")(np.array([3.0]))[0] == -9.0
    assert compile_expression("2^3^2")(np.array([0.0]))[0] == 512.0   # right associative
    assert compile_expression("t**-1")(np.array([4.0]))[0] == 0.25


def test_functions_and_constants():
    t = np.array([0.3, 1.7])
    f = compile_expression("sin(pi*t) + cos(t) - tan(t/4) + exp(-t) + log(1+t) + sqrt(t)"
                           " + sinh(t) - cosh(t) + tanh(t) + abs(-t) + e + asin(t/2) + acos(t/2)"
                           " + atan(t)")
    expected = (np.sin(np.pi * t) + np.cos(t) - np.tan(t / 4) + np.exp(-t) + np.log(1 + t)
                + np.sqrt(t) + np.sinh(t) - np.cosh(t) + np.tanh(t) + t + math.e
                + np.arcsin(t / 2) + np.arccos(t / 2) + np.arctan(t))
    np.testing.assert_allclose(f(t), expected, rtol=1e-15)


def test_constant_broadcasts_and_numbers_accepted():
    assert compile_expression("0")(np.zeros(4)).shape == (4,)
    np.testing.assert_array_equal(compile_expression(2.5)(np.zeros(3)), [2.5, 2.5, 2.5])
    assert compile_expression(" +t ", "x")(np.array([2.0]))[0] == 2.0


@pytest.mark.parametrize("text, what", [
    ("__import__('os')", "the function '__import__'"),
    ("t.real", "attribute access"),
    ("t[0]", "subscripts"),
    ("lambda: 1", "lambda"),
    ("[t for t in (1,)]", "comprehensions"),
    ("'a'", "the constant 'a'"),
    ("x + 1", "the name 'x'"),
    ("sin", "the name 'sin'"),
    ("foo(t)", "the function 'foo'"),
    ("sin(t, t)", "other than one argument"),
    ("t if t else 1", "if/else"),
    ("t < 1", "comparisons"),
    ("t ** 101", "an exponent of 101"),
    ("t ^ -200", "an exponent of -200"),
    ("t // 2", "FloorDiv"),
    ("t % 2", "Mod"),
    ("(t, t)", "tuples"),
    ("not t", "Not"),
])
def test_refused_constructs_are_named(text, what):
    with pytest.raises(ExpressionError) as caught:
        compile_expression(text, "side 2 z")
    message = str(caught.value)
    assert message.startswith("side 2 z")
    assert what in message
    assert "\n" not in message


def test_limits_length_depth_and_syntax():
    with pytest.raises(ExpressionError, match="longer than 500"):
        compile_expression("t" + "+t" * 300, "x")
    with pytest.raises(ExpressionError, match="nested deeper than"):
        compile_expression("-" * 150 + "t", "x")
    with pytest.raises(ExpressionError, match="not a valid formula"):
        compile_expression("2*(t", "x")
    with pytest.raises(ExpressionError, match="empty"):
        compile_expression("  ", "x")
    with pytest.raises(ExpressionError, match="must be text"):
        compile_expression(["t"], "x")
    assert issubclass(ExpressionError, TrussError)


def test_no_python_evaluation_of_names():
    # a name that would be a Python builtin is refused, not looked up
    for text in ("open", "print(t)", "globals()", "t.__class__"):
        with pytest.raises(ExpressionError):
            compile_expression(text, "x")


def test_non_finite_values_are_an_error_naming_the_parameter():
    f = compile_expression("1/t", "side 3 y")
    assert np.isinf(f(np.array([0.0]))[0])            # raw evaluation does not raise
    with pytest.raises(ExpressionError, match=r"side 3 y '1/t': not finite at t = 0\b"):
        evaluate_checked(f, np.linspace(0.0, 1.0, 5), "side 3 y")
    huge = compile_expression("9^9^9", "x")           # float overflow, never a Python bigint
    with pytest.raises(ExpressionError, match="not finite"):
        evaluate_checked(huge, [0.0], "x")
    np.testing.assert_allclose(evaluate_checked(f, [2.0, 4.0]), [0.5, 0.25])
