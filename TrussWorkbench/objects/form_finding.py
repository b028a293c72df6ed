"""FormFinding: the solver run on a Patch and CurveNetwork; its Mesh is the evolved surface.

Models: mean-curvature (the paper's flow with tangential redistribution) or static (the
remeshing of section 5 onto the flow of a refined patch).  Methods: coupled (one run, the
paper) or two-phase (the flow on the patch refined ``Refine`` times, then the truss patch
remeshed statically onto that fine minimal surface).

``execute`` fingerprints what the solver would read; when nothing changed (a Placement move,
a recompute after reopening) the stored result stands and the solver does not run.  The GUI
sets ``set_progress_handler`` and calls ``request_cancel``; a cancelled run leaves the previous
result untouched.
"""

from ..core.catalog import MINIMAL_SURFACES, MODES, QT_TRANSLATE_NOOP, curve_modes
from ..core.errors import SolverError
from ..core.flow_inputs import INPUTS as FLOW_INPUTS
from ..core.layouts.outline_patch import settle_cell_splits
from ..core.pipeline import TWO_PHASE, prescribed_length, solve_route
from ..core.solvers.two_phase import phase_columns
from .base import RESULTS, BaseProxy, Prop, check_type, require_link
from .inputs import props
from .network import TYPE as NETWORK_TYPE, build_network
from .patch import TYPE as PATCH_TYPE, build_patch, check_size, divisions, patch_maker
from . import solving
from .solving import request_cancel, set_progress_handler  # noqa: F401  (the GUI's hooks)

TYPE = "TrussFormFinding"

# The phases of a two-phase solve, one entry per phase (core.solvers.two_phase.phase_columns;
# empty for a coupled one): what `run` reports as ``phases`` (two_phase.phases_report), as
# `solve` does.
PHASE_PROPERTIES = [
    Prop("App::PropertyStringList", "PhaseNames", RESULTS,
         QT_TRANSLATE_NOOP("App::Property", "The phases of a two-phase solve, in order")),
    Prop("App::PropertyIntegerList", "PhaseSteps", RESULTS,
         QT_TRANSLATE_NOOP("App::Property", "Steps (Newton iterations) of each phase")),
    Prop("App::PropertyFloatList", "PhaseSeconds", RESULTS,
         QT_TRANSLATE_NOOP("App::Property", "Solver time of each phase in seconds")),
    Prop("App::PropertyBoolList", "PhaseConverged", RESULTS,
         QT_TRANSLATE_NOOP("App::Property", "The tolerance stopped the phase")),
    Prop("App::PropertyIntegerList", "PhaseVertices", RESULTS,
         QT_TRANSLATE_NOOP("App::Property", "Vertices of the first phase's refined patch")),
]


class FormFinding(BaseProxy):
    Type = TYPE
    # the [flow] and [redistribution] inputs declared once (the panel reads their ranges)
    INPUTS = FLOW_INPUTS + solving.solver_inputs("length", 800.0)

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Patch", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The Patch to evolve")),
            Prop("App::PropertyLink", "Network", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The CurveNetwork to redistribute along (none "
                                                    "needed for mode none)")),
        ] + props(self.INPUTS) + solving.result_properties() + PHASE_PROPERTIES

    def compute(self, obj):
        patch_obj = check_type(obj, require_link(obj, "Patch", "Patch"), (PATCH_TYPE,), "Patch")
        settings = solving.settings_of(obj, "mean-curvature")
        settings.minimal_surface = str(getattr(obj, "MinimalSurface", MINIMAL_SURFACES.default))
        patch, network = _patch_and_network(obj, patch_obj, settings)
        # a FormFinding has a boundary, no surface: static means onto the refined flow's
        two_phase = solve_route(obj.Model, obj.Method, surface_given=False) == TWO_PHASE
        key = solving.patch_fingerprint(patch, network, settings, obj.Model, obj.Method,
                                        int(obj.Refine) if two_phase else 0)
        if solving.up_to_date(obj, key):
            return _summary(obj)      # the stored result's (the Status may say a failed input)
        settings.length = prescribed_length(settings.mode, settings.length, network,
                                            lambda: _coons_start(patch_obj, patch), "mm",
                                            key="Length", where=f"{obj.Label}: ")
        if two_phase:
            check_size(patch_obj, settings.steps, refine=int(obj.Refine),
                       tolerance=settings.tolerance,
                       keys={"steps": "Steps", "tolerance": "Tolerance"})
            result, reference, extra = _two_phase(obj, patch_obj, patch, network, settings)
            patch = result.patch
        else:
            result, reference = solving.run(obj, patch, network, settings), None
            extra = {}
        patch = settle_cell_splits(patch, result.V, network)   # clipped lattices only
        solving.write_results(obj, result, patch.mesh.F, network, settings, key,
                              reference=reference, **extra)
        write_phases(obj, phase_columns(result, settings.minimal_surface) if two_phase
                     else None)
        return _summary(obj)


def _patch_and_network(obj, patch_obj, settings):
    network_obj = obj.Network
    if network_obj is None:
        if MODES[settings.mode].curves:
            raise SolverError(f"{obj.Label}: mode {settings.mode} needs a CurveNetwork; link one "
                              "in Network or set Mode to none")
        return build_patch(patch_obj), None
    check_type(obj, require_link(obj, "Network", "CurveNetwork"), (NETWORK_TYPE,),
               "CurveNetwork")
    if network_obj.Patch != patch_obj:
        raise SolverError(f"{obj.Label}: the CurveNetwork {network_obj.Label} belongs to "
                          f"another patch; link the network of {patch_obj.Label}")
    patch, network = build_network(network_obj)
    return patch, network


def _coons_start(patch_obj, patch):
    return patch if patch_obj.Initial == "coons" else build_patch(patch_obj, initial="coons")


def _two_phase(obj, patch_obj, patch, network, settings):
    """core.solvers.two_phase: the minimal surface on the patch refined ``Refine`` times, then
    the truss
    patch remeshed statically onto it (the same call as ``python3 -m TrussWorkbench solve``)."""
    if not MODES[settings.mode].curves:
        raise SolverError(f"{obj.Label}: the two-phase method remeshes along a network; set "
                          f"Mode to {curve_modes('')}")
    result = solving.run_two_phase(obj, patch_maker(patch_obj), divisions(patch_obj),
                                   int(obj.Refine), list(obj.Network.Families), settings)
    extra = {"warnings": []}
    return result, result.reference, extra


def write_phases(obj, columns):
    """Store ``phase_columns`` of a two-phase result (None: a coupled solve, no phases)."""
    columns = columns or {"names": [], "steps": [], "seconds": [], "converged": [],
                          "vertices": []}
    obj.PhaseNames = list(columns["names"])
    obj.PhaseSteps = [int(n) for n in columns["steps"]]
    # microseconds, as Seconds: the value a reopened document gives back
    obj.PhaseSeconds = [round(float(t), 6) for t in columns["seconds"]]
    obj.PhaseConverged = [bool(c) for c in columns["converged"]]
    obj.PhaseVertices = [int(n) for n in columns["vertices"]]


def phase_columns_of(obj):
    """The stored phases as ``core.solvers.two_phase.phases_report``'s arguments, or None when the
    object has none (a coupled solve, a Remesh, or a document saved before they were stored
    and not solved since)."""
    if not list(getattr(obj, "PhaseNames", None) or []):
        return None
    return {"names": list(obj.PhaseNames), "steps": list(obj.PhaseSteps),
            "seconds": list(obj.PhaseSeconds), "converged": list(obj.PhaseConverged),
            "vertices": list(obj.PhaseVertices)}


def _summary(obj):
    text = (f"OK: {obj.StepsTaken} steps in {obj.Seconds:.2f} s, area "
            f"{obj.Area.Value:.6g} mm^2, members {obj.LengthsMin.Value:.6g}..."
            f"{obj.LengthsMax.Value:.6g} mm")
    if obj.Warnings:
        text += f"; {len(obj.Warnings)} warning(s): {obj.Warnings[0]}"
    return text
