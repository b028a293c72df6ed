"""Curves over mesh vertices and the validated curve network the solver redistributes along.

(Curve is defined here; CurveNetwork and network_from_patch follow docs/contracts.md.)
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Curve:
    """A mesh curve: consecutive vertices joined by mesh edges.

    Attributes:
        vertices: (k,) int64 vertex ids in order along the curve.
        closed: the last vertex connects back to the first.
        family: the family it came from ("rows", "diagonals", "boundary", ...).
        side: index of the boundary side it lies on, -1 for an inner curve.
    """

    vertices: np.ndarray
    closed: bool = False
    family: str = ""
    side: int = -1
