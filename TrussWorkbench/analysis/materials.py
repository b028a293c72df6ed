"""Material presets: structural steels after EN 10025-2 (fy for t <= 16 mm) and an aluminium
alloy (EN AW-6061 T6 after EN 1999-1-1).  E, G and fy in MPa, density in kg/m^3, the
coefficient of linear thermal expansion in 1/K (EN 1993-1-1 3.2.6: 12e-6 for steel; EN
1999-1-1 3.2.5: 23e-6 for aluminium)."""

from dataclasses import dataclass

import numpy as np

from ..core.errors import TrussError


@dataclass(frozen=True)
class Material:
    name: str
    E: float          # Young's modulus, MPa
    G: float          # shear modulus, MPa
    density: float    # kg/m^3
    fy: float         # yield strength, MPa
    thermal_expansion: float = 12e-6   # 1/K

    def __post_init__(self):
        for key in ("E", "G", "fy"):
            value = getattr(self, key)
            if not (np.isfinite(value) and value > 0):
                raise TrussError(f"material {self.name}: {key} = {value!r} MPa must be positive")
        if not (np.isfinite(self.density) and self.density >= 0):
            raise TrussError(f"material {self.name}: density = {self.density!r} kg/m^3 must be "
                             "zero or more")
        if not (np.isfinite(self.thermal_expansion) and self.thermal_expansion > 0):
            raise TrussError(f"material {self.name}: thermal_expansion = "
                             f"{self.thermal_expansion!r} 1/K must be positive")


# EN 1993-1-1 3.2.6: E = 210000, G = 81000 MPa; steel 7850 kg/m^3 (EN 1991-1-1 Table A.4)
PRESETS = {
    "S235": Material("S235", 210000.0, 81000.0, 7850.0, 235.0),
    "S275": Material("S275", 210000.0, 81000.0, 7850.0, 275.0),
    "S355": Material("S355", 210000.0, 81000.0, 7850.0, 355.0),
    # EN AW-6061 T6: E = 70000, G = 27000 MPa, fo = 240 MPa (EN 1999-1-1 Table 3.2b)
    "aluminium": Material("aluminium", 70000.0, 27000.0, 2700.0, 240.0, 23e-6),
}
MATERIAL_NAMES = tuple(PRESETS) + ("custom",)


def material(name, E=None, G=None, density=None, fy=None, thermal_expansion=None):
    """A preset by name, with any of E, G, density, fy, thermal_expansion overriding it;
    "custom" needs the first four (its thermal expansion is steel's unless given)."""
    if name == "custom":
        missing = [k for k, v in (("E", E), ("G", G), ("density", density), ("fy", fy))
                   if v is None]
        if missing:
            raise TrussError(f"material custom needs {', '.join(missing)}; give them or choose "
                             f"one of {', '.join(PRESETS)}")
        return Material("custom", float(E), float(G), float(density), float(fy),
                        12e-6 if thermal_expansion is None else float(thermal_expansion))
    if name not in PRESETS:
        raise TrussError(f"material {name!r} is unknown; choose one of "
                         f"{', '.join(MATERIAL_NAMES)}")
    base = PRESETS[name]
    return Material(base.name, float(base.E if E is None else E), float(base.G if G is None else G),
                    float(base.density if density is None else density),
                    float(base.fy if fy is None else fy),
                    float(base.thermal_expansion if thermal_expansion is None
                          else thermal_expansion))
