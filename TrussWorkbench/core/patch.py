"""Structured patches: the triangulation of a parameter domain, its curve families and its
initial surface.  (Patch is defined here; the makers follow docs/contracts.md.)"""

from dataclasses import dataclass, field

import numpy as np

from .mesh import SurfaceMesh


@dataclass
class Patch:
    """A triangulated patch with its curve families.

    Attributes:
        mesh: the initial surface.
        uv: (n, 2) parameter-domain coordinates.
        families: family name -> list[Curve]; "boundary" holds one Curve per side.
        sides: list[Side] in loop order (empty for a closed surface).
        side_parameter: (n,) parameter on its side for boundary vertices, nan inside.
        vertex_side: (n,) side index of a boundary vertex, -1 inside, -2 on a corner.
        topology: "disk" | "annulus" | "sphere".
        pattern: "grid" | "diamond" | "annulus" | "latlong".
    """

    mesh: SurfaceMesh
    uv: np.ndarray
    families: dict
    sides: list = field(default_factory=list)
    side_parameter: np.ndarray = None
    vertex_side: np.ndarray = None
    topology: str = "disk"
    pattern: str = "grid"
