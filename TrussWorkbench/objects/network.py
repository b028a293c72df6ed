"""CurveNetwork: the curve families of a Patch the solver redistributes along.

Validated by ``core.layouts.network.network_from_patch`` (a node on three curves, crossing
curves with
parallel tangents, ...); its Shape shows the curves as polylines on the patch's initial surface.
"""

import numpy as np

from ..core.catalog import QT_TRANSLATE_NOOP
from ..core.layouts.network import network_from_patch
from ..document import geometry
from .base import RESULTS, BaseProxy, Prop, check_type, require_link
from .patch import TYPE as PATCH_TYPE, build_patch

TYPE = "TrussCurveNetwork"


class CurveNetwork(BaseProxy):
    Type = TYPE

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Patch", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The Patch whose curve families to use")),
            Prop("App::PropertyStringList", "Families", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "Families to redistribute along: rows, "
                                                    "columns, diagonals, antidiagonals, boundary "
                                                    "(grid/diamond); rings, meridians, boundary "
                                                    "(annulus)")),
            Prop("App::PropertyInteger", "CurveCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Curves in the network")),
            Prop("App::PropertyInteger", "NodeCount", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Curve nodes (a crossing counts once per "
                                                    "curve)")),
        ]

    def compute(self, obj):
        patch, network = build_network(obj)
        V = patch.mesh.V
        polylines = [(V[np.asarray(curve.vertices)], bool(curve.closed))
                     for curve in network.curves]
        obj.Shape = geometry.polylines_compound(polylines)
        obj.CurveCount = len(network.curves)
        obj.NodeCount = int(len(network.nodes))
        return f"OK: {len(network.curves)} curves of {', '.join(obj.Families)}"


def build_network(obj, patch=None):
    """(core Patch, core CurveNetwork) of a CurveNetwork object; ``patch`` overrides the Patch
    object's own (a refined or restarted patch with the same families)."""
    patch_obj = check_type(obj, require_link(obj, "Patch", "Patch"), (PATCH_TYPE,), "Patch")
    if patch is None:
        patch = build_patch(patch_obj)
    return patch, network_from_patch(patch, list(obj.Families), name=obj.Label)
