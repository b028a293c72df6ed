"""What FormFinding and Remesh share: the solver settings and result properties, the progress
and cancel hooks, the input fingerprint that keeps a Placement change from rerunning the
solver, and writing a FlowResult into properties.

Results are stored exactly: the evolved vertices in a PropertyVectorList (doubles; the Mesh
property keeps float32 points) and the faces in the Mesh property (indices are kept).
"""

import contextlib
import hashlib

import numpy as np

import FreeCAD

from ..document import geometry
from ..core.catalog import MODES, QT_TRANSLATE_NOOP, check_time_step
from ..core.errors import SolveCancelled, TrussError
from ..core.mesh.operators import edge_lengths, total_area
from ..core.results.metrics import family_statistics
from ..core.pipeline import phase_progress, solver_settings
from ..core.solvers.minimal_surface import form_finding_solver
from .base import RESULTS, Prop
from .inputs import read_object
from ..core.flow_inputs import redistribution_inputs
from ..core.mesh.surface_mesh import SurfaceMesh
from ..core.solvers.two_phase import phase_router, phases, two_phase_form_finding

SOLVER_VERSION = "2"      # part of the fingerprint: bump when the solver's output changes

_cancel = {"requested": False}


class SolveListener:
    """What hears the solves the document objects run: one interface for progress, cancel and
    results, installed with ``listening`` or ``set_listener`` (nothing is monkeypatched).

    ``progress(obj, fraction, message)`` about every 1 % of a solve (the default: a Console
    line every 10 %); ``cancelled()`` asked at every step (``request_cancel`` also stops the
    solve); ``finished(obj, result)`` after each FlowResult / TwoPhaseResult of ``run`` and
    ``run_two_phase`` (the ``run`` command collects the histories there)."""

    def progress(self, obj, fraction, message):
        _console_progress(obj, fraction, message)

    def cancelled(self):
        return False

    def finished(self, obj, result):
        pass


class _HandlerListener(SolveListener):
    def __init__(self, handler):
        self.handler = handler

    def progress(self, obj, fraction, message):
        self.handler(obj, fraction, message)


_listener = {"current": SolveListener()}


def set_listener(listener):
    """Install ``listener`` (a SolveListener; None: the default); returns the previous one."""
    previous = _listener["current"]
    _listener["current"] = listener if listener is not None else SolveListener()
    return previous


@contextlib.contextmanager
def listening(listener):
    """``listener`` for the duration of the block, the previous one restored after."""
    previous = set_listener(listener)
    try:
        yield listener
    finally:
        set_listener(previous)


def set_progress_handler(handler):
    """Install ``handler(obj, fraction, message)`` called about every 1 % of a solve (the GUI's
    progress bar; it may process events so that a Cancel button can call request_cancel).
    None restores the default: a Console message every 10 %."""
    set_listener(_HandlerListener(handler) if handler is not None else None)


def request_cancel():
    """Ask the running solve to stop; its object keeps its previous result."""
    _cancel["requested"] = True


def solver_inputs(mode, omega):
    """The [redistribution] rows FormFinding and Remesh share (core/flow_inputs.py), with the
    object's default mode and omega."""
    return redistribution_inputs(mode, omega)


def result_properties():
    return [
        Prop("App::PropertyVectorList", "Vertices", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Evolved vertices, exact doubles in the object's "
                                                "own coordinates")),
        Prop("App::PropertyArea", "Area", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Area of the evolved surface")),
        Prop("App::PropertyInteger", "StepsTaken", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Time steps the solver took")),
        Prop("App::PropertyFloat", "Seconds", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Solver time in seconds")),
        Prop("App::PropertyBool", "Converged", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "The tolerance stopped the solver")),
        Prop("App::PropertyInteger", "Runs", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "How many times the solver ran"), 0),
        Prop("App::PropertyStringList", "Warnings", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "What the run missed (lengths not reached, ...)")),
        Prop("App::PropertyLength", "LengthsMin", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Shortest member (mesh edge)")),
        Prop("App::PropertyLength", "LengthsMax", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Longest member")),
        Prop("App::PropertyLength", "LengthsMean", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Mean member length")),
        Prop("App::PropertyStringList", "FamilyNames", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Curve families, in order")),
        Prop("App::PropertyIntegerList", "FamilyMembers", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Members whose length the method sets, per family"),
             ),
        Prop("App::PropertyFloatList", "FamilyMin", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Shortest of them (mm)")),
        Prop("App::PropertyFloatList", "FamilyMax", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Longest of them (mm)")),
        Prop("App::PropertyFloatList", "FamilyMean", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Their mean (mm)")),
        Prop("App::PropertyFloatList", "FamilyMaxRelDev", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Largest relative deviation from the target (or "
                                                "the curve's mean)")),
        Prop("App::PropertyLength", "TargetLength", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "The member length the mode prescribed (the "
                                                "Length, or the one the start gave); 0: none")),
        Prop("App::PropertyLength", "MaxDistance", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Largest distance of a vertex from the reference "
                                                "surface (static, two-phase)")),
        Prop("App::PropertyString", "InputHash", RESULTS,
             QT_TRANSLATE_NOOP("App::Property", "Fingerprint of the solver's inputs (unchanged: "
                                                "no rerun)"), hidden=True),
    ]


def settings_of(obj, model):
    """The SolverSettings of a FormFinding or Remesh; its flow properties (the proxy's INPUTS)
    are checked as the spec's [flow] keys are, the time step by its own limit first."""
    mode = obj.Mode
    check_time_step(float(obj.TimeStep), f"{obj.Label}: TimeStep")   # the spec's limit
    read_object(obj, obj.Proxy.INPUTS)
    row = MODES[mode]
    if row.curves and not float(obj.Omega) > 0:
        # the spec refuses omega <= 0 too: with omega 0 nothing is redistributed, silently
        raise TrussError(f"{obj.Label}: Omega must be positive for Mode {mode} (the paper "
                         "uses 800); raise Omega or set Mode to none")
    return solver_settings(model, float(obj.TimeStep), int(obj.Steps), float(obj.Tolerance),
                           mode, float(obj.Omega), float(obj.Length.Value))


def fingerprint(*parts):
    """sha256 of arrays, strings and numbers, in order."""
    digest = hashlib.sha256(SOLVER_VERSION.encode())
    for part in parts:
        if isinstance(part, np.ndarray):
            digest.update(str(part.dtype).encode() + str(part.shape).encode())
            digest.update(np.ascontiguousarray(part).tobytes())
        else:
            digest.update(repr(part).encode())
        digest.update(b"|")
    return digest.hexdigest()


def patch_fingerprint(patch, network, settings, *extra):
    """Everything the solver reads of a patch: mesh, uv, sides (sampled), network, settings."""
    fractions = np.linspace(0.0, 1.0, 65)
    sides = [side.points_at_fractions(fractions)[0] for side in (patch.sides or [])]
    parts = [patch.mesh.V, patch.mesh.F, np.asarray(patch.uv, dtype=np.float64)] + sides
    if patch.side_parameter is not None:
        parts.append(np.asarray(patch.side_parameter, dtype=np.float64))
    if network is not None:
        parts += [np.asarray(network.nodes), np.asarray(network.offsets),
                  np.asarray(network.closed), np.asarray(network.side)]
    parts.append(sorted(vars(settings).items()))
    return fingerprint(*parts, *extra)


def up_to_date(obj, key):
    """True when the stored results were made from inputs with this fingerprint."""
    return obj.InputHash == key and len(obj.Vertices) > 0


def run(obj, patch_or_mesh, network, settings, reference=None, label="flow"):
    """One solver run (core.solvers.minimal_surface.form_finding_solver: Newton on the area for mode
    none, the flow otherwise) with the progress and cancel hooks -> FlowResult."""
    progress, cancel = hooks(obj, label)
    solver = form_finding_solver(patch_or_mesh, network, settings, reference=reference)
    result = cancellable(lambda: solver.run(progress=progress, cancel=cancel))
    _listener["current"].finished(obj, result)
    return result


def run_two_phase(obj, make_patch, divisions, refine, families, settings):
    """core.solvers.two_phase.two_phase_form_finding with the hooks: the fine minimal surface
    reports the first half of the progress, the remeshing the second -> TwoPhaseResult."""
    labels = phases(getattr(settings, "minimal_surface", "newton"))
    (fine, _), (remesh, cancel) = (hooks(obj, label, span) for label, span in labels)
    progress = phase_router(fine, remesh)
    result = cancellable(lambda: two_phase_form_finding(
        make_patch, divisions, refine, families, settings, progress=progress, cancel=cancel))
    _listener["current"].finished(obj, result)
    return result


def hooks(obj, label, span=(0.0, 1.0)):
    """(progress(step, steps, info), cancel()) for a solver, routed to the handler; a new
    solve forgets an old cancel request."""
    if span[0] == 0.0:
        _cancel["requested"] = False
    listener = _listener["current"]
    progress = phase_progress(lambda fraction, message: listener.progress(obj, fraction, message),
                              label, span)

    def cancel():
        return _cancel["requested"] or listener.cancelled()

    return progress, cancel


def report_progress(obj, fraction, message):
    """Tell the installed progress handler (``set_progress_handler``), or the Console."""
    _listener["current"].progress(obj, fraction, message)


def cancellable(solve):
    try:
        return solve()
    except SolveCancelled:
        _cancel["requested"] = False
        raise


_shown_tenths = {}


def _console_progress(obj, fraction, message):
    """The default handler: one Console line per tenth of the solve."""
    tenth = int(10 * fraction + 1e-9)
    if _shown_tenths.get(obj.Name) == tenth:
        return
    _shown_tenths[obj.Name] = tenth
    FreeCAD.Console.PrintMessage(f"{obj.Label}: {100 * fraction:.0f} %: {message}\n")


def write_results(obj, result, F, network, settings, key, reference=None, seconds=None,
                  steps=None, warnings=()):
    """Store a FlowResult: Vertices, Mesh, statistics, fingerprint; Runs counts up."""
    V = np.asarray(result.V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    obj.Vertices = geometry.vectors(V)
    obj.Mesh = geometry.make_mesh(V, F, obj.Placement)
    obj.Area = float(total_area(V, F))
    obj.StepsTaken = int(result.steps if steps is None else steps)
    # A PropertyFloat is saved with 15 digits: microseconds keep the value exact on reopen.
    obj.Seconds = round(float(result.seconds if seconds is None else seconds), 6)
    obj.Converged = bool(result.converged)
    obj.Warnings = list(warnings) + list(result.warnings)
    lengths = edge_lengths(V, SurfaceMesh(V, F, validate=False).edges)
    obj.LengthsMin, obj.LengthsMax = float(lengths.min()), float(lengths.max())
    obj.LengthsMean = float(lengths.mean())
    rows = family_statistics(network, V, settings.mode, settings.length) if network else []
    obj.FamilyNames = [r["name"] for r in rows]
    obj.FamilyMembers = [int(r["members"]) for r in rows]
    obj.FamilyMin = [float(r["min"]) for r in rows]
    obj.FamilyMax = [float(r["max"]) for r in rows]
    obj.FamilyMean = [float(r["mean"]) for r in rows]
    obj.FamilyMaxRelDev = [float(r["max_rel_dev"]) for r in rows]
    obj.MaxDistance = float(reference.project(V)[2].max()) if reference is not None else 0.0
    obj.TargetLength = float(settings.length) if settings.length is not None else 0.0
    obj.InputHash = key
    obj.Runs = obj.Runs + 1


def vertices_and_faces(obj):
    """(V (n,3) float64 exact, F (m,3) int64) of a FormFinding/Remesh result, in document
    coordinates (its Placement applied); any other Mesh feature gives its float32 mesh."""
    if "Vertices" in obj.PropertiesList and len(obj.Vertices):
        V = geometry.as_array(obj.Vertices)
        _, F = geometry.mesh_arrays(obj.Mesh)
        matrix = obj.Placement.toMatrix()
        if not matrix.isUnity():
            A = np.array(matrix.A).reshape(4, 4)
            V = V @ A[:3, :3].T + A[:3, 3]
        return V, F
    return geometry.mesh_arrays(obj.Mesh)

