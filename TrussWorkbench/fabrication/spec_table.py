"""The spec's [truss] table, declared once (core/inputs.py): the spec reader, the Truss object's
properties, make_truss's keywords and the run's mapping come from INPUTS.

    profile = tube | rod [tube]; diameter [20 mm]; wall [2 mm, at most a tenth of a given
    diameter; tube only]; node_diameter [50 mm, at least 2.5 x diameter]; group_tolerance
    [0.5 mm]

Lengths are in mm in the rows (a spec's are converted to be checked).  What is not one value's
range stays in fabrication.members.check_sizes, the one check of how the sizes relate (a wall
below half the diameter, nodes larger than the members), run by the spec reader and the Truss.
"""

from ..core.catalog import PROFILES, QT_TRANSLATE_NOOP, TRUSS_DEFAULTS
from ..core.errors import SpecError, TrussError
from ..core.inputs import Input, is_finite, keywords, read_table, settings_class
from .members import MAX_SIZE_MM, MIN_SIZE_MM, check_sizes


def _t(text):
    return QT_TRANSLATE_NOOP("App::Property", text)


# Member and node sizes between a micron (FreeCAD's solids fail below) and a kilometre
# (setbacks overflow far above any structure).  A group tolerance has no useful upper bound of
# its own: one near the member length is warned about by the cut list (coarse_grouping), and
# 1e300 m is taken with that warning, as the troubleshooting page documents
# (huge_group_tolerance.toml); GROUP_TOLERANCE_MAX_MM keeps it, refusing only the overflow.
GROUP_TOLERANCE_MAX_MM = 1e306
INPUTS = (
    Input("profile", "Profile", "choice", PROFILES.default, PROFILES.tooltip(),
          choices=PROFILES.names),
    Input("diameter", "Diameter", "length", TRUSS_DEFAULTS.diameter,
          _t("Outer diameter of the members"), low=MIN_SIZE_MM, high=MAX_SIZE_MM, unit="mm"),
    Input("wall", "Wall", "length", TRUSS_DEFAULTS.wall, _t("Wall thickness of a tube"),
          low=MIN_SIZE_MM, high=MAX_SIZE_MM, unit="mm"),
    Input("node_diameter", "NodeDiameter", "length", TRUSS_DEFAULTS.node_diameter,
          _t("Diameter of the node spheres"), low=MIN_SIZE_MM, high=MAX_SIZE_MM, unit="mm"),
    Input("group_tolerance", "GroupTolerance", "length", TRUSS_DEFAULTS.group_tolerance,
          _t("Members closer in length than this share a cut-list group"), low=0.0,
          open_low=True, high=GROUP_TOLERANCE_MAX_MM, unit="mm"),
)
KEYS = tuple(inp.key for inp in INPUTS)
ROD_SKIPS = ("wall",)          # a rod has no wall: neither read nor checked


class TrussSpec(settings_class("TrussSpecFields", INPUTS)):
    """[truss] in the spec's units (one field per row of INPUTS; a rod's wall is None)."""

    def keywords(self, mm_per_unit):
        """make_truss's keywords (lengths in mm); a rod's wall is left out."""
        return {key: value for key, value in keywords(self, INPUTS, mm_per_unit).items()
                if value is not None}


def truss_spec(table, where, mm_per_unit=1.0, unit="mm"):
    """TrussSpec of the [truss] table (its defaults when there is none).

    The wall's and the node diameter's defaults follow a given diameter (a tenth of it at
    most, 2.5 times it at least); then check_sizes checks how the sizes relate.
    """
    table = table or {}
    if table.get("profile") == "rod" and "wall" in table:
        raise SpecError(f'{where}: truss.wall is only used with profile = "tube"; remove it')
    base = {key: value / mm_per_unit for key, value in TRUSS_DEFAULTS.as_dict().items()}
    defaults = dict(base)
    given = table.get("diameter")
    if is_finite(given):            # a bad one is refused by read_table
        defaults["wall"] = min(base["wall"], 0.1 * given)
        defaults["node_diameter"] = max(base["node_diameter"], 2.5 * given)
    if table.get("profile") == "rod":
        del defaults["wall"]
    values = read_table(table, INPUTS, "truss", where, mm_per_unit, unit,
                        defaults_given=defaults)
    if values["profile"] == "rod":
        values["wall"] = None
    try:
        check_sizes(values["profile"], values["diameter"], values["wall"],
                    values["node_diameter"], mm_per_unit, unit)
    except TrussError as error:
        raise SpecError(f"{where}: {error}") from None
    return TrussSpec(**values)
