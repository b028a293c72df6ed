"""Safe formula curves: arithmetic in ``t`` compiled once to a vectorized numpy function.

The text is parsed with :mod:`ast` and only a whitelist of node types is accepted: numbers, the
variable ``t``, the constants ``pi`` and ``e``, ``+ - * / **`` and ``^`` (power, as in the paper),
unary ``+``/``-``, parentheses and a fixed set of one-argument functions.  Nothing is ever passed
to ``eval`` or ``exec``: the accepted tree is turned into a closure over numpy functions.

Shapes: a compiled expression maps ``t`` (k,) float64 to (k,) float64.
"""

import ast
import math
import warnings

import numpy as np

from ..errors import ExpressionError

MAX_LENGTH = 500
MAX_DEPTH = 100
MAX_LITERAL_EXPONENT = 100.0

FUNCTIONS = {
    "sin": np.sin, "cos": np.cos, "tan": np.tan,
    "asin": np.arcsin, "acos": np.arccos, "atan": np.arctan,
    "sinh": np.sinh, "cosh": np.cosh, "tanh": np.tanh,
    "exp": np.exp, "log": np.log, "sqrt": np.sqrt, "abs": np.abs,
}
CONSTANTS = {"pi": math.pi, "e": math.e}
VARIABLE = "t"

_BINARY = {
    ast.Add: np.add, ast.Sub: np.subtract, ast.Mult: np.multiply,
    ast.Div: np.divide, ast.Pow: np.power,
}
_UNARY = {ast.USub: np.negative, ast.UAdd: np.positive}
_ALLOWED = ("numbers, t, pi, e, + - * / ** ^, parentheses and "
            + ", ".join(sorted(FUNCTIONS)))


def compile_expression(text, name="expression"):
    """Compile a formula in ``t`` to a vectorized function.

    Args:
        text: the formula, e.g. ``"0.05*(2*t-1)^2 - 0.05"``; ``^`` means power.
        name: what to call it in error messages (e.g. ``"side 1 x"``).

    Returns:
        f(t) -> (k,) float64 for t (k,) (a scalar t gives a (1,) array).  Values may be non-finite
        where the formula is undefined; use :func:`evaluate_checked` to refuse those.

    Raises:
        ExpressionError: text that is not plain arithmetic in t, naming what is not allowed.
    """
    if not isinstance(text, str):
        if isinstance(text, (int, float)) and not isinstance(text, bool):
            text = repr(float(text))
        else:
            raise ExpressionError(f"{name}: a formula must be text, got {type(text).__name__}")
    shown = _shown(text)
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"{name} {shown}: longer than {MAX_LENGTH} characters; "
                              "simplify the formula")
    if not text.strip():
        raise ExpressionError(f"{name}: the formula is empty; write an expression in t")
    if "#" in text:          # Python's parser would drop the rest of the line as a comment
        raise ExpressionError(f"{name} {shown}: '#' not allowed (a formula has no comments: "
                              "everything after it would be ignored); remove it")
    # '^' is power here; Python would read it as xor with a lower precedence than '*'.
    source = text.replace("^", "**")
    try:
        with warnings.catch_warnings():
            # "100not t" parses with a SyntaxWarning on stderr: refuse it like any bad syntax
            warnings.simplefilter("error", SyntaxWarning)
            tree = ast.parse(source.strip(), mode="eval")
    except (SyntaxError, SyntaxWarning, ValueError, RecursionError, MemoryError) as exc:
        reason = getattr(exc, "msg", None) or type(exc).__name__
        raise ExpressionError(f"{name} {shown}: not a valid formula ({reason}); "
                              f"use {_ALLOWED}") from None
    if _depth(tree.body) > MAX_DEPTH:
        raise ExpressionError(f"{name} {shown}: nested deeper than {MAX_DEPTH} levels; "
                              "simplify the formula")
    return _Compiled(_build(tree.body, name, shown), text)


def evaluate_checked(function, t, name="expression"):
    """Evaluate a compiled expression and refuse non-finite values.

    Args:
        function: a result of :func:`compile_expression`.
        t: (k,) parameters.
        name: what to call the formula in the error message.

    Returns:
        (k,) float64 values.

    Raises:
        ExpressionError: a NaN or infinite value, naming the first parameter where it happens.
    """
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    values = function(t)
    bad = ~np.isfinite(values)
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        text = getattr(function, "text", "")
        raise ExpressionError(f"{name} {_shown(text)}: not finite at t = {t[first]:.6g} "
                              f"({values[first]}); change the formula or its range")
    return values


POLE_SAMPLES = 4097
POLE_RATIO = 100.0
REFINE_SAMPLES = 129         # per bracket and round: the step shrinks 64 times a round
REFINE_ROUNDS = 5            # 64^5 ~ 1e9: down to about 2e-13 of the range
GROWTH_KEPT = 0.25           # a bounded peak's growth shrinks >= 64 times a round (a kink's)
GROWTH_NOISE = 1e-9          # growth below this share of |f| is round-off


def check_no_pole(function, t_range, name="expression"):
    """Refuse a formula with a pole inside its range that the samples step over; such a side
    would otherwise fail later with a message about its ends, or bend the truss over a spike.

    Two tests on POLE_SAMPLES points:

    - a sign change between two large values (both above POLE_RATIO times the median |f|):
      an odd pole, 0.001/(t - 0.3001) on [0, 1];
    - |f| growing without bound between the samples, an even pole (1/((t-0.3)*(t-0.3)),
      which keeps its sign) or any other singularity (log(abs(t - 0.3))): every local
      maximum of |f| is refined REFINE_ROUNDS times around its largest value.  Near a
      bounded peak the growth from one round to the next shrinks at least 64 times (by the
      step ratio for a kink, its square for a smooth peak) and soon is round-off; near a pole
      of order p it grows 64^p times a round, near a logarithm it stays the same.  So a
      growth that still exceeds GROWTH_NOISE of |f| in the last round and kept at least
      GROWTH_KEPT of itself over the last two rounds is a pole.

    Raises:
        ExpressionError: naming the parameters the pole lies between or near.
    """
    t0, t1 = float(t_range[0]), float(t_range[1])
    t = np.linspace(t0, t1, POLE_SAMPLES)
    with np.errstate(all="ignore"):
        values = evaluate_checked(function, t, name)
    text = getattr(function, "text", "")
    scale = float(np.median(np.abs(values)))
    if scale > 0:
        big = np.abs(values) > POLE_RATIO * scale
        jump = np.flatnonzero(big[:-1] & big[1:] & (np.sign(values[:-1]) != np.sign(values[1:])))
        if jump.size:
            k = int(jump[0])
            raise ExpressionError(f"{name} {_shown(text)}: a pole between t = {t[k]:.6g} and "
                                  f"t = {t[k + 1]:.6g} (it jumps from {values[k]:.3g} to "
                                  f"{values[k + 1]:.3g}); change the formula or its range")
    _check_bounded_peaks(function, t, np.abs(values), name, text)


def _check_bounded_peaks(function, t, size, name, text):
    """The second test of check_no_pole: refine every local maximum of |f| (``size`` on the
    samples ``t``) and refuse one that grows without bound."""
    peaks = np.flatnonzero((size[1:-1] > size[:-2]) & (size[1:-1] >= size[2:])) + 1
    if not peaks.size:
        return
    t0, t1 = t[0], t[-1]
    centre, step = t[peaks], np.full(peaks.size, t[1] - t[0])
    largest = [size[peaks]]
    fractions = np.linspace(-1.0, 1.0, REFINE_SAMPLES)
    rows = np.arange(peaks.size)
    for _ in range(REFINE_ROUNDS):
        grid = np.clip(centre[:, None] + step[:, None] * fractions[None, :], t0, t1)
        with np.errstate(all="ignore"):
            refined = np.abs(function(grid.ravel())).reshape(grid.shape)
        bad = ~np.isfinite(refined)
        if bad.any():
            where = float(grid[bad][0])
            raise ExpressionError(f"{name} {_shown(text)}: not finite at t = {where:.6g} "
                                  "(a pole between the sample points); change the formula or "
                                  "its range")
        best = np.argmax(refined, axis=1)
        centre, step = grid[rows, best], step * (2.0 / (REFINE_SAMPLES - 1))
        largest.append(np.maximum(refined[rows, best], largest[-1]))
    growth = np.diff(np.array(largest), axis=0)
    unbounded = (growth[-1] > GROWTH_NOISE * largest[-1]) & \
        (growth[-1] >= GROWTH_KEPT * growth[-2]) & (growth[-2] >= GROWTH_KEPT * growth[-3])
    if unbounded.any():
        k = int(np.flatnonzero(unbounded)[np.argmax(largest[-1][unbounded])])
        raise ExpressionError(
            f"{name} {_shown(text)}: a pole near t = {centre[k]:.6g} (its values grow without "
            f"bound between the sample points: |f| = {largest[0][k]:.3g} at the nearest "
            f"sample, {largest[-1][k]:.3g} within {step[k]:.1e} of the pole); change the "
            "formula or its range so that it avoids the pole")


class _Compiled:
    """A compiled formula: callable on arrays, remembers its text."""

    __slots__ = ("_function", "text")

    def __init__(self, function, text):
        self._function = function
        self.text = text

    def __call__(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        with np.errstate(all="ignore"):
            values = self._function(t)
        return np.broadcast_to(np.asarray(values, dtype=np.float64), t.shape).copy()

    def __repr__(self):
        return f"<expression {self.text!r}>"


def _shown(text):
    text = str(text)
    return repr(text if len(text) <= 60 else text[:57] + "...")


def _depth(node):
    """Depth of the expression tree (iterative: a deep tree must not overflow the stack)."""
    deepest, stack = 0, [(node, 1)]
    while stack:
        current, level = stack.pop()
        deepest = max(deepest, level)
        stack.extend((child, level + 1) for child in ast.iter_child_nodes(current))
    return deepest


def _refuse(name, shown, what):
    raise ExpressionError(f"{name} {shown}: {what} not allowed; use only {_ALLOWED}")


def _literal_value(node):
    """The value of a number literal, possibly signed, else None."""
    sign = 1.0
    while isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        sign = -sign if isinstance(node.op, ast.USub) else sign
        node = node.operand
    if isinstance(node, ast.Constant) and _is_number(node.value):
        return sign * _as_float(node.value)
    return None


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _as_float(value):
    """A literal as a float; inf for an integer literal beyond float range (10**309 and up)."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _build(node, name, shown):
    """Turn an accepted node into a function of t; refuse anything else."""
    if isinstance(node, ast.Constant):
        if not _is_number(node.value):
            _refuse(name, shown, f"the constant {node.value!r}")
        value = _as_float(node.value)
        if not math.isfinite(value):
            _refuse(name, shown, "a number beyond the floating-point range")
        return lambda t: value
    if isinstance(node, ast.Name):
        if node.id == VARIABLE:
            return lambda t: t
        if node.id in CONSTANTS:
            value = CONSTANTS[node.id]
            return lambda t: value
        _refuse(name, shown, f"the name '{node.id}' (only t, pi, e)")
    if isinstance(node, ast.BinOp):
        operator = _BINARY.get(type(node.op))
        if operator is None:
            _refuse(name, shown, f"the operator {type(node.op).__name__}")
        if isinstance(node.op, ast.Pow):
            exponent = _literal_value(node.right)
            if exponent is not None and abs(exponent) > MAX_LITERAL_EXPONENT:
                _refuse(name, shown, f"an exponent of {exponent:g} (at most "
                        f"{MAX_LITERAL_EXPONENT:g} in size)")
        left, right = _build(node.left, name, shown), _build(node.right, name, shown)
        return lambda t: operator(left(t), right(t))
    if isinstance(node, ast.UnaryOp):
        operator = _UNARY.get(type(node.op))
        if operator is None:
            _refuse(name, shown, f"the operator {type(node.op).__name__}")
        operand = _build(node.operand, name, shown)
        return lambda t: operator(operand(t))
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name):
            _refuse(name, shown, "calling anything but a named function")
        function = FUNCTIONS.get(node.func.id)
        if function is None:
            _refuse(name, shown, f"the function '{node.func.id}'")
        if node.keywords or len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
            _refuse(name, shown, f"calling {node.func.id} with other than one argument")
        argument = _build(node.args[0], name, shown)
        return lambda t: function(argument(t))
    what = {
        ast.Attribute: "attribute access", ast.Subscript: "subscripts",
        ast.Lambda: "lambda", ast.ListComp: "comprehensions",
        ast.GeneratorExp: "comprehensions", ast.SetComp: "comprehensions",
        ast.DictComp: "comprehensions", ast.Compare: "comparisons", ast.BoolOp: "and/or",
        ast.IfExp: "if/else", ast.Tuple: "tuples", ast.List: "lists",
        ast.NamedExpr: "assignment", ast.JoinedStr: "strings",
    }.get(type(node), type(node).__name__)
    _refuse(name, shown, what)
