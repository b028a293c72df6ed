"""Economy: the form-found nodes moved a little so that the members need fewer cut lengths.

Its own object between the solver (FormFinding or Remesh) and the Truss, rather than options
of the Truss: it has its own inputs and results (groups before and after, deviations), a solve
that takes seconds with progress and cancel, and a mesh of its own that the Truss, the cut
list, the node schedule, STEP and the pictures all read like any other surface.  Unlinking it
(Truss.Surface back to the solver) shows the truss without it.

The nodes move in the solver's own coordinates (its Vertices, where the boundary sides are):
inner nodes in 3-D, boundary nodes along their side curves, corners fixed (economy/).
"""

import numpy as np

from ..document import geometry
from ..core.catalog import MODES
from ..core.errors import TrussError
from ..core.layouts.network import network_from_patch
from ..core.mesh.surface_mesh import SurfaceMesh
from ..economy.optimise import EconomySettings
from ..economy.spec_table import INPUTS
from ..economy.step import economy_step
from . import solving
from .base import RESULTS, BaseProxy, Prop, check_type, require_link
from .inputs import props, read_object
from .network import build_network
from .patch import build_patch
from .form_finding import TYPE as FORM_FINDING_TYPE
from .remesh import TYPE as REMESH_TYPE, build_remesh_patch

TYPE = "TrussEconomy"
SOURCE_TYPES = (FORM_FINDING_TYPE, REMESH_TYPE)


class Economy(BaseProxy):
    Type = TYPE
    INPUTS = INPUTS            # the inputs declared once (the panel reads their ranges)

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Surface", "Inputs",
                 "The FormFinding or Remesh result whose nodes move"),
        ] + props(INPUTS) + [
            Prop("App::PropertyVectorList", "Vertices", RESULTS,
                 "The moved nodes, exact doubles in the object's own coordinates"),
            Prop("App::PropertyInteger", "GroupsBefore", RESULTS,
                 "Fewest groups within the tolerance before the step"),
            Prop("App::PropertyInteger", "GroupsAfter", RESULTS, "Groups after the step"),
            Prop("App::PropertyInteger", "GroupsMet", RESULTS,
                 "Fewest groups at which both limits held"),
            Prop("App::PropertyBool", "Met", RESULTS, "Both limits hold at GroupsAfter"),
            Prop("App::PropertyLength", "MaxMemberDeviation", RESULTS,
                 "Largest distance of a member's length from its group's cut length"),
            Prop("App::PropertyLength", "MaxNodeDistance", RESULTS,
                 "Largest distance of an inner node from the form-found surface"),
            Prop("App::PropertyInteger", "SymmetryOrder", RESULTS,
                 "Symmetries kept (1: none found)"),
            Prop("App::PropertyFloat", "SmallestAngle", RESULTS,
                 "Smallest triangle angle after the step (degrees)"),
            Prop("App::PropertyInteger", "Flipped", RESULTS,
                 "Triangles whose normal turned against the form-found surface's"),
            Prop("App::PropertyFloat", "Seconds", RESULTS, "Time of the step"),
            Prop("App::PropertyStringList", "Warnings", RESULTS,
                 "What the step missed (a number of groups asked for and not met)"),
            Prop("App::PropertyString", "InputHash", RESULTS,
                 "Fingerprint of the step's inputs (unchanged: no rerun)", hidden=True),
        ]

    def compute(self, obj):
        source = check_type(obj, require_link(obj, "Surface", "surface"), SOURCE_TYPES,
                            "FormFinding or Remesh")
        if not len(source.Vertices):
            raise TrussError(f"{obj.Label}: {source.Label} has no result yet; recompute it")
        V = geometry.as_array(source.Vertices)
        _, F = geometry.mesh_arrays(source.Mesh)
        settings = settings_of(obj)
        key = solving.fingerprint(V, F, sorted(vars(settings).items()), source.Mode)
        if obj.InputHash == key and len(obj.Vertices):
            # the stored results are this input's: their status, never a stale Status (an
            # error of an input that has been set back since)
            return status_of(obj)
        patch, network = patch_and_network(source)
        edges = SurfaceMesh(V, F, name=source.Label).edges
        step, cancel = solving.hooks(obj, "economy")
        _, result, warning = solving.cancellable(lambda: economy_step(
            V, F, edges, settings, patch, network, source.Mode,
            progress=lambda fraction, message: step(int(1000 * fraction), 1000),
            cancel=cancel, units="mm"))
        write_results(obj, result, F, key)
        obj.Warnings = [warning] if warning else []
        return status_of(obj)


def status_of(obj):
    """The Status line of the stored results."""
    status = (f"OK: {obj.GroupsBefore} -> {obj.GroupsAfter} groups within +-"
              f"{obj.Tolerance.Value:g} mm, members within {obj.MaxMemberDeviation.Value:.3g}"
              f" mm, nodes within {obj.MaxNodeDistance.Value:.3g} mm of the surface, "
              f"{obj.Seconds:.2f} s")
    return "; warning: ".join([status] + list(obj.Warnings))


def settings_of(obj):
    """The EconomySettings of the object's properties (mm), checked as the spec's [economy]
    keys are (economy.spec_table.INPUTS)."""
    return EconomySettings(**read_object(obj, INPUTS))


def patch_and_network(source):
    """(core Patch with the sides and vertex_side, CurveNetwork or None) of the solver."""
    if source.Proxy.Type == REMESH_TYPE:
        patch = build_remesh_patch(source)[0]
        network = network_from_patch(patch, list(source.Families), name=source.Label) \
            if MODES[source.Mode].curves else None
        return patch, network
    if source.Network is not None and MODES[source.Mode].curves:
        return build_network(source.Network)
    return build_patch(source.Patch), None


def write_results(obj, result, F, key):
    V = np.asarray(result.V, dtype=np.float64)
    obj.Vertices = geometry.vectors(V)
    obj.Mesh = geometry.make_mesh(V, np.asarray(F, dtype=np.int64), obj.Placement)
    obj.GroupsBefore, obj.GroupsAfter = int(result.groups_before), int(result.groups_after)
    obj.GroupsMet, obj.Met = int(result.groups_met), bool(result.met)
    obj.MaxMemberDeviation = float(result.max_member_deviation)
    obj.MaxNodeDistance = float(result.max_node_distance)
    obj.SymmetryOrder = int(result.symmetry_order)
    obj.SmallestAngle = float(result.smallest_angle)
    obj.Flipped = int(result.flipped)
    obj.Seconds = round(float(result.seconds), 6)
    obj.InputHash = key


def report_section(obj, mm_per_unit=1.0):
    """The report's ``economy`` section of an Economy object, lengths in spec units."""
    k = float(mm_per_unit)
    return {"groups_before": int(obj.GroupsBefore), "groups_after": int(obj.GroupsAfter),
            "max_member_deviation": float(obj.MaxMemberDeviation.Value) / k,
            "max_node_distance": float(obj.MaxNodeDistance.Value) / k, "met": bool(obj.Met),
            "max_groups": int(obj.MaxGroups) or "auto", "groups_met": int(obj.GroupsMet),
            "symmetry_order": int(obj.SymmetryOrder),
            "smallest_angle": float(obj.SmallestAngle), "flipped": int(obj.Flipped),
            "seconds": float(obj.Seconds)}
