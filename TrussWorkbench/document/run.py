"""`run SPEC --out DIR`: the spec built as a real FreeCAD document through the make_* API (the
objects the GUI makes), recomputed, saved and exported.

Writes DIR/<name>.FCStd, <name>.step, <name>-cutlist.csv, <name>-nodes.csv, <name>.png,
<name>-convergence.png, <name>.ifc (when IfcOpenShell is installed) and <name>-report.json;
with [analysis] also <name>-analysis.csv, <name>-reactions.csv and <name>-analysis.png.  The
document and the IFC file are in mm (FreeCAD's unit); the report, cut list, node schedule and
picture are in the spec's units.
"""

import contextlib
import os
import signal
import threading

import numpy as np

from . import make  # first: it makes FreeCAD importable (ensure_freecad) for what follows
from . import geometry
from ..core.catalog import MODES, PATTERNS
from ..core.errors import Interrupted, SolveCancelled, SolverError, TrussError, one_line
from ..core.pipeline import COUPLED, REMESH, spec_report, spec_route
from ..core.solvers.two_phase import phases_report
from ..core.results.report import report_json
from .freecad_path import ensure_freecad
from ..output import OutputSet, spec_inputs, verify_fcstd
from ..analysis.check import INPUTS as ANALYSIS_INPUTS
from ..analysis.outputs import add_analysis, write_analysis_files
from ..core.flow_inputs import (INPUTS as FLOW_INPUTS, REDISTRIBUTION_INPUTS,
                                REMESH_INPUTS as REMESH_FLOW_INPUTS)
from ..core.inputs import keywords
from ..core.layouts.network import network_from_patch
from ..core.mesh.surface_mesh import SurfaceMesh
from ..economy.step import add_economy
from ..fabrication.ifc_export import write_set_ifc
from ..fabrication.members import truss_section
from ..fabrication.outputs import write_outputs
from ..objects import solving
from ..objects.economy import report_section as economy_section
from ..objects.form_finding import phase_columns_of
from ..objects.network import build_network
from ..objects.remesh import build_remesh_patch
from ..objects.solving import request_cancel, vertices_and_faces
from ..objects import outcome
from ..objects.structural_check import TYPE as STRUCTURAL_CHECK_TYPE, check_of
from ..objects.truss import fabrication_of


def run_spec(spec, out, progress=None):
    """Build, recompute, save and export the document of ``spec``.

    Args:
        spec: a Spec (spec.load_spec).
        out: the output folder (created).
        progress: optional callable(fraction, message).

    Returns:
        (files: dict label -> path, report: dict).

    Raises:
        TrussError: bad input or an object that failed (its Status).  Interrupted (a
        KeyboardInterrupt) on Ctrl-C or SIGTERM.
    """
    FreeCAD = ensure_freecad()
    with OutputSet(out, spec.name, spec_inputs(spec)) as outputs:
        return _run_in(FreeCAD, make, solving, spec, outputs, progress)


def _run_in(FreeCAD, make, solving, spec, outputs, progress):
    doc = FreeCAD.newDocument(_document_name(spec.name))
    try:
        surface, network_obj = build_document(doc, spec)
        shape = surface
        if spec.economy is not None:       # the Truss on the moved nodes (objects/economy.py)
            shape = make.make_economy(surface, **spec.economy.keywords(spec.mm_per_unit))
        truss = make.make_truss(shape, **spec.truss.keywords(spec.mm_per_unit))
        if spec.analysis is not None:
            make.make_structural_check(truss, **keywords(spec.analysis, ANALYSIS_INPUTS))
        histories = []
        with _interruptible() as interrupted, \
                solving.listening(_RunListener(progress, histories)):
            doc.recompute()
        if interrupted():
            raise Interrupted(interrupted())
        _check_objects(doc)
        files = write_files(doc, spec, outputs, surface, network_obj, truss, histories)
        if progress is not None:
            progress(1.0, "document saved, files written")
        return files, files.pop("_report")
    finally:
        FreeCAD.closeDocument(doc.Name)


def build_document(doc, spec):
    """The parametric chain of ``spec`` in ``doc`` -> (solver object, CurveNetwork or None)."""
    k = spec.mm_per_unit
    r = spec.redistribution
    redistribution = keywords(r, REDISTRIBUTION_INPUTS, k)    # mode none: omega 0, no length
    if spec_route(spec) == REMESH:
        source = _surface_source(doc, spec)
        surface = make.make_remesh(
            source, divisions=spec.mesh.divisions, pattern=spec.mesh.pattern,
            families=list(r.families), reference_divisions=_reference_divisions(spec),
            **redistribution,
            **keywords(spec.flow, REMESH_FLOW_INPUTS))
        return surface, None
    items = []
    for side in spec.boundary.sides:
        if side.kind == "polyline":
            items.append([[c * k for c in p] for p in side.points])
        else:
            items.append({"x": side.x, "y": side.y, "z": side.z, "range": list(side.range)})
    boundary = make.make_boundary(doc, items, topology=spec.boundary.topology,
                                  tolerance=(spec.boundary.tolerance or 0.0) * k,
                                  formula_scale=k, sides=spec.boundary.split or 0)
    spacing = spec.mesh.spacing * k if spec.mesh.spacing else None
    patch = make.make_patch(boundary, divisions=spec.mesh.divisions or (10, 10),
                            pattern=spec.mesh.pattern, initial=spec.mesh.initial,
                            spacing=spacing, lattice=spec.mesh.lattice or "structured")
    network = None
    mode = MODES[r.mode]
    if mode.curves:
        network = make.make_network(patch, families=list(r.families))
    surface = make.make_form_finding(
        patch, network, **redistribution, **keywords(spec.flow, FLOW_INPUTS))
    return surface, network


def _reference_divisions(spec):
    per_division = PATTERNS[spec.mesh.pattern].steps_per_division
    return int(max(16, min(512, spec.surface.samples * per_division * max(spec.mesh.divisions))))


def _surface_source(doc, spec):
    """The static surface as a document object: a Bezier face, a STEP face or a mesh."""
    import Part    # OCC: heavy, only for a Bezier or STEP source
    FreeCAD = ensure_freecad()
    surface, k = spec.surface, spec.mm_per_unit
    if surface.kind == "bezier":
        # Remesh maps a face's (u, v) to the patch's (v, u), core/layouts/bezier.py takes the spec's
        # rows as u: the face gets the transposed net so that both read divisions alike.
        net = np.asarray(surface.bezier, dtype=np.float64).transpose(1, 0, 2) * k
        bezier = Part.BezierSurface()
        bezier.increase(net.shape[0] - 1, net.shape[1] - 1)
        for i in range(net.shape[0]):
            for j in range(net.shape[1]):
                bezier.setPole(i + 1, j + 1, FreeCAD.Vector(*net[i, j]))
        feature = doc.addObject("Part::Feature", "BezierSurface")
        feature.Shape = bezier.toShape()
        return feature
    if surface.kind == "step":
        try:
            shape = Part.read(surface.file)      # STEP carries its own unit; FreeCAD gives mm
        except Exception as error:               # Part.OCCError, FreeCAD's Base.FreeCADError
            raise TrussError(f"surface.file {os.path.basename(surface.file)!r}: not a readable "
                             f"STEP file ({one_line(error)[:120]}); export the face "
                             "again as STEP (AP203/AP214)") from None
        if len(shape.Faces) != 1:
            raise TrussError(f"surface.file {surface.file!r} has {len(shape.Faces)} faces; "
                             "export the one face to remesh")
        feature = doc.addObject("Part::Feature", "SurfaceFace")
        feature.Shape = shape.Faces[0]
        return feature
    V, F = surface.read_mesh()
    feature = doc.addObject("Mesh::Feature", "SurfaceMesh")
    feature.Mesh = geometry.make_mesh(np.asarray(V) * k, F)
    return feature


def _fem_handoff(doc):
    """[analysis] fem = true: the check's FEM Analysis (document/fem_handoff.py) -> its
    summary for the report, else None."""
    check = next((obj for obj in doc.Objects if getattr(getattr(obj, "Proxy", None), "Type", "")
                  == STRUCTURAL_CHECK_TYPE), None)
    if check is None or not check.SendToFem:
        return None
    from . import fem_handoff      # FEM's modules: only when asked for
    return fem_handoff.describe(fem_handoff.make_fem_analysis(check))


def write_files(doc, spec, outputs, surface, network_obj, truss, histories):
    """Save the document and write every output into ``outputs`` (an output.OutputSet,
    committed here once all are complete); returns label -> final path (+ "_report")."""
    k = spec.mm_per_unit
    fem = _fem_handoff(doc)       # in the saved document
    doc.saveAs(outputs.path("document"))
    verify_fcstd(outputs.path("document"))
    fab = fabrication_of(truss).scaled(1.0 / k)
    history = _merged_history(histories)
    written = write_outputs(fab, outputs.paths(), spec.name, history=history, step=True,
                            scale=k)
    V_mm, F = vertices_and_faces(surface)
    network = None
    if network_obj is not None:
        network = build_network(network_obj)[1]
    elif MODES[spec.redistribution.mode].curves and spec_route(spec) == REMESH:
        patch = build_remesh_patch(surface)[0]
        network = network_from_patch(patch, list(spec.redistribution.families))
    mesh = SurfaceMesh(V_mm / k, F, name=surface.Label)
    target = _target(spec, surface)
    phases = phase_columns_of(surface)     # a two-phase FormFinding's, as `solve` has them
    report = spec_report(
        spec, mesh.V, mesh, network, model=spec.flow.model, steps=surface.StepsTaken,
        seconds=surface.Seconds, warnings=surface.Warnings, converged=surface.Converged,
        target=target, more={"phases": phases_report(**phases)} if phases else None)
    report["surface"]["max_distance_to_reference"] = float(surface.MaxDistance.Value) / k
    report["surface"]["reference"] = "none" if spec_route(spec) == COUPLED else "projection"
    if spec.economy is not None:       # the members (cut list) of the moved nodes
        economy = truss.Surface
        add_economy(report, economy_section(economy, k), next(iter(economy.Warnings), None),
                    vertices_and_faces(economy)[0] / k, mesh.edges, network,
                    spec.redistribution.mode, target, spec.truss.group_tolerance)
    check = next((obj for obj in doc.Objects if getattr(getattr(obj, "Proxy", None), "Type", "")
                  == STRUCTURAL_CHECK_TYPE), None)
    result = None
    if check is not None:
        result = check_of(check)            # the object's own inputs: the numbers it shows
        add_analysis(report, result, k)
        write_analysis_files(result, fab.nodes.V, outputs.paths(), spec.name, k)
    write_set_ifc(fab, outputs.paths(), spec.name, k, result, report["warnings"])
    if fem is not None:
        report["fem"] = fem
    # after economy and analysis, as `solve --out` has it; the STEP file's size is run's own
    report["truss"] = dict(truss_section(fab), step_bytes=int(written["step"]["bytes"]))
    report["files"] = dict(outputs.staged(), report=outputs.final("report"))
    with open(outputs.path("report"), "w", encoding="utf-8") as stream:
        stream.write(report_json(report))
    files = outputs.commit()
    files["_report"] = report
    return files


def _target(spec, surface):
    """The prescribed length in the spec's units: the spec's own when it gives one (exact, as
    `solve` reports it), else the one the solver object resolved from the start."""
    row = MODES[spec.redistribution.mode]
    if not row.length:
        return None
    if row.takes_length:
        return spec.redistribution.length
    return float(surface.TargetLength.Value) / spec.mm_per_unit


def _check_objects(doc):
    """Raise the first failed object's Status (objects raise in execute, recompute swallows)."""
    for obj in doc.Objects:
        kind = outcome.kind_of(obj)           # objects/base.py stores what failed
        if kind == outcome.CANCELLED:
            raise SolveCancelled(getattr(obj, "Status", ""))
        if not obj.isValid() or "Invalid" in obj.State:
            message = outcome.message_of(obj)
            if kind == outcome.INTERNAL:
                # an exception that is not bad input: an internal error (exit 1), not the
                # user's (exit 2)
                raise RuntimeError(f"{obj.Label}: {message}")
            message = message or "failed to recompute"
            raise SolverError(message if message.startswith(f"{obj.Label}:")
                              else f"{obj.Label}: {message}")


def _merged_history(histories):
    """The solver histories of the recompute, concatenated (two-phase: flow, then remesh)."""
    if not histories:
        return None
    keys = set.intersection(*(set(h) for h in histories))
    merged = {key: np.concatenate([np.asarray(h[key], dtype=np.float64) for h in histories])
              for key in keys}
    return merged or None


class _RunListener(solving.SolveListener):
    """Progress to ``progress`` (or the Console); every solver history of the recompute kept
    (the document stores none; a two-phase result's history is the remeshing's)."""

    def __init__(self, progress, histories):
        self.report, self.histories = progress, histories

    def progress(self, obj, fraction, message):
        if self.report is None:
            return super().progress(obj, fraction, message)
        self.report(fraction, f"{obj.Label}: {message}")

    def finished(self, obj, result):
        self.histories.append(dict(result.history))


@contextlib.contextmanager
def _interruptible():
    """Ctrl-C or SIGTERM during the recompute asks the solver (or ccx) to stop: FreeCAD would
    swallow the KeyboardInterrupt a Python handler raises inside an object's execute.  Yields
    interrupted() -> the signal's number or 0; the caller raises Interrupted after the
    recompute.  Only a handler that is Python's (the CLI's, or Python's own for SIGINT) is
    replaced, and only in the main thread: a signal left to the system (SIGTERM inside FreeCAD)
    keeps its action."""
    hit = []

    def handler(signum, _frame):
        hit.append(signum)
        request_cancel()

    previous = {}
    if threading.current_thread() is threading.main_thread():
        for signum in (signal.SIGINT, signal.SIGTERM):
            if callable(signal.getsignal(signum)):
                previous[signum] = signal.signal(signum, handler)
    try:
        yield lambda: hit[0] if hit else 0
    finally:
        for signum, old in previous.items():
            signal.signal(signum, old)


def _document_name(name):
    cleaned = "".join(c if c.isalnum() else "_" for c in name)
    return cleaned if cleaned[:1].isalpha() else f"T{cleaned}"
