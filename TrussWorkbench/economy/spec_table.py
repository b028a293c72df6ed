"""The economy step's inputs, declared once (core/inputs.py), and the spec's [economy] table
read by them: the spec reader, the Economy object's properties and make_economy's keywords
come from INPUTS.

    max_groups: "auto" (the fewest both limits allow) or a whole number >= 1.
    tolerance: every member within +-tolerance of its group's cut length (default
        truss.group_tolerance / 2: the cut list's window).
    max_shape_change: every node within this distance of the form-found surface (default
        truss.group_tolerance).
    symmetry: detect and keep the boundary's mirror and rotation symmetries.
    exact_prescribed: the prescribed members (mode length) keep their exact length; by
        default they stay in one group cut to the prescribed length, within the tolerance.
"""

from ..core.inputs import Input, keywords, read_table, settings_class
from .optimise import EconomySettings

# Lengths in mm (a spec's are converted to be checked): a tolerance below a micron or a shape
# change beyond a kilometre is a typing error, and squares of 1e300 overflowed the step.
INPUTS = (
    Input("max_groups", "MaxGroups", "groups", "auto",
          "Cut-list groups to reach; 0: auto, the fewest both limits allow", low=1,
          high=100000),
    Input("tolerance", "Tolerance", "length", 2.5,
          "Every member within +- this of its group's cut length (the Truss's GroupTolerance "
          "is the window: twice this)", low=1e-3, high=1e5, unit="mm"),
    Input("max_shape_change", "MaxShapeChange", "length", 5.0,
          "Every inner node within this distance of the form-found surface", low=0.0,
          high=1e6, unit="mm"),
    Input("symmetry", "Symmetry", "flag", True,
          "Keep the boundary's mirror and rotation symmetries"),
    Input("exact_prescribed", "ExactPrescribed", "flag", False,
          "Members of prescribed length (mode length) keep it exactly; otherwise they stay in "
          "one group cut to that length"),
)
KEYS = tuple(inp.key for inp in INPUTS)


class EconomySpec(settings_class("EconomySpecFields", INPUTS)):
    """[economy] in the spec's units (one field per row of INPUTS)."""

    def settings(self):
        """The core's EconomySettings."""
        return EconomySettings(**vars(self))

    def keywords(self, mm_per_unit):
        """make_economy's keywords (lengths in mm)."""
        return keywords(self, INPUTS, mm_per_unit)


def economy_spec(table, where, truss, mm_per_unit=1.0, unit="mm"):
    """EconomySpec of the [economy] table (None when the spec has none).

    Args:
        table: the parsed table or None; where: the spec's name for messages.
        truss: the TrussSpec (its group_tolerance gives the defaults), in the spec's units.
        mm_per_unit, unit: the spec's units (the ranges are in mm).
    """
    if table is None:
        return None
    defaults = {"tolerance": truss.group_tolerance / 2,
                "max_shape_change": truss.group_tolerance}
    return EconomySpec(**read_table(table, INPUTS, "economy", where, mm_per_unit, unit,
                                    defaults_given=defaults))
