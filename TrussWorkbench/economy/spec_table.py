"""The spec's [economy] table (read by spec.parse_spec through its typed reader)."""

from dataclasses import dataclass
from .optimise import EconomySettings
from ..spec_reader import is_finite, short_repr


@dataclass(frozen=True)
class EconomySpec:
    """[economy] in the spec's units.

    Attributes:
        max_groups: "auto" (the fewest both limits allow) or a whole number >= 1.
        tolerance: every member within +-tolerance of its group's cut length (default
            truss.group_tolerance / 2: the cut list's window).
        max_shape_change: every node within this distance of the form-found surface (default
            truss.group_tolerance).
        symmetry: detect and keep the boundary's mirror and rotation symmetries.
        exact_prescribed: the prescribed members (mode length) keep their exact length; by
            default they stay in one group cut to the prescribed length, within the tolerance.
    """
    max_groups: object
    tolerance: float
    max_shape_change: float
    symmetry: bool = True
    exact_prescribed: bool = False

    def settings(self):
        """The core's EconomySettings."""
        return EconomySettings(self.max_groups, self.tolerance, self.max_shape_change,
                               self.symmetry, self.exact_prescribed)


KEYS = ("max_groups", "tolerance", "max_shape_change", "symmetry", "exact_prescribed")


def economy_spec(table, where, truss, reader_class):
    """EconomySpec of the [economy] table (None when the spec has none).

    Args:
        table: the parsed table or None; where: the spec's name for messages.
        truss: the TrussSpec (its group_tolerance gives the defaults).
        reader_class: spec._Reader (typed access; every error names the key).
    """
    if table is None:
        return None
    reader = reader_class(table, "economy", where, KEYS)
    max_groups = reader.raw("max_groups", "auto")
    if max_groups != "auto" and (isinstance(max_groups, bool) or not isinstance(max_groups, int)
                                 or not is_finite(max_groups) or max_groups < 1):
        reader.fail(f'economy.max_groups must be "auto" or a whole number >= 1, got '
                    f"{short_repr(max_groups)}")
    tolerance = reader.number("tolerance", truss.group_tolerance / 2, positive=True)
    max_shape_change = reader.number("max_shape_change", truss.group_tolerance, minimum=0.0)
    flags = {}
    for key, default in (("symmetry", True), ("exact_prescribed", False)):
        value = reader.raw(key, default)
        if not isinstance(value, bool):
            reader.fail(f"economy.{key} must be true or false, got {short_repr(value)}")
        flags[key] = value
    return EconomySpec(max_groups, tolerance, max_shape_change, **flags)
