"""The errors a user can meet, one class per kind of bad input.

Every message names the object that is wrong and says how to fix it; the CLI prints it as one
line and FreeCAD objects put it in their ``Status``.  All derive from ``TrussError`` so callers
catch one class.
"""


class TrussError(ValueError):
    """Bad input: the message names the object and the fix."""


class ExpressionError(TrussError):
    """A formula is not plain arithmetic in t."""


class BoundaryError(TrussError):
    """Boundary sides that do not form the required closed loop(s)."""


class MeshError(TrussError):
    """A triangle mesh that is degenerate, non-manifold or has invalid faces."""


class NetworkError(TrussError):
    """A curve network that breaks the paper's rules (a node on three curves, ...)."""


class SpecError(TrussError):
    """A spec file that is not valid TOML or has wrong keys, types or values."""


class SolverError(TrussError):
    """The solver could not reach a valid result (folded mesh, unreachable length, NaN)."""


class SolveCancelled(Exception):
    """The user cancelled a running solve; not an error of the input."""


class Interrupted(KeyboardInterrupt):
    """SIGINT (Ctrl-C) or SIGTERM as the command line handles them (``cli.main``): a
    KeyboardInterrupt, so that SIGTERM takes Ctrl-C's clean cancel path everywhere; ``signum``
    says which signal (the exit code is 128 + signum: 130, 143)."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = int(signum)


def one_line(error):
    """The message of ``error`` on one line (runs of whitespace and newlines made one space),
    or its class name when it has none: what the CLI prints and an object's ``Status`` holds."""
    return " ".join(str(error).split()) or type(error).__name__
