"""Cross-section properties of round members: circular hollow (tube) and solid round (rod).

All in mm: area mm^2, second moment I mm^4, polar J mm^4, elastic modulus W = I / r mm^3.
"""

from dataclasses import dataclass

import numpy as np

from ..core.errors import TrussError


@dataclass(frozen=True)
class Section:
    """A round section: outer diameter and wall (0 for a solid rod), in mm."""
    diameter: float
    wall: float = 0.0

    def __post_init__(self):
        d, t = float(self.diameter), float(self.wall)
        if not (np.isfinite(d) and d > 0):
            raise TrussError(f"section diameter {self.diameter!r} mm gives a zero-area section; "
                             "give the members a positive diameter")
        if not (np.isfinite(t) and 0 <= t):
            raise TrussError(f"section wall {self.wall!r} mm must be zero (a rod) or positive")
        if t >= d / 2:       # a wall of half the diameter or more is a solid rod
            object.__setattr__(self, "wall", 0.0)

    @property
    def solid(self):
        return self.wall == 0.0

    @property
    def outer_radius(self):
        return 0.5 * self.diameter

    @property
    def inner_radius(self):
        return 0.0 if self.solid else self.outer_radius - self.wall

    @property
    def area(self):
        """pi (R^2 - r^2)."""
        return np.pi * (self.outer_radius ** 2 - self.inner_radius ** 2)

    @property
    def second_moment(self):
        """I = pi (R^4 - r^4) / 4 about any diameter."""
        return 0.25 * np.pi * (self.outer_radius ** 4 - self.inner_radius ** 4)

    @property
    def polar_moment(self):
        """J = 2 I (torsion constant of a round section)."""
        return 2.0 * self.second_moment

    @property
    def elastic_modulus(self):
        """W = I / R, the extreme fibre at the outer radius."""
        return self.second_moment / self.outer_radius

    @property
    def radius_of_gyration(self):
        return float(np.sqrt(self.second_moment / self.area))


def section_of_profile(kind, diameter, wall):
    """The Section of a Truss profile ("tube" with its wall, "rod" solid)."""
    if kind == "rod":
        return Section(diameter, 0.0)
    if not wall > 0:
        raise TrussError(f"tube wall {wall!r} mm gives a zero-area section; give the tube a "
                         "positive wall or use profile 'rod'")
    return Section(diameter, wall)
