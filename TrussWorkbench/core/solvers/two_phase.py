"""Two-phase form finding: the minimal surface first, then the truss remeshed onto it.

Coupled flow and redistribution degrade with refinement at fixed omega and tau (docs/numerics.md,
"Coupled flow against two-phase").  Splitting the two concerns removes that coupling:

1. the minimal surface of the patch refined ``refine`` times: Newton's method on the discrete
   area with the vertices on fixed lines (core/solvers/minimal_surface.py), to its stationarity
   test;
   or, with ``settings.minimal_surface == "flow"``, the paper's mean curvature flow without
   redistribution until the normal speed of every free vertex falls below FLOW_TOLERANCE.  (A
   flowing discrete minimal surface keeps sliding its vertices tangentially, so neither the
   displacement nor the area change settles: measured on Example 2 refined 4 times, the
   relative area change per step levels off at 7e-10 and the tangential speed at 6e-4, while
   the normal speed falls from 2.3 to 2e-6, unit-size geometry, tau = 6.25e-3);
2. the coarse truss patch, started at the fine surface's points of the same (u, v), remeshed
   statically onto that fine surface (``ReferenceSurface`` of the fine result): the
   redistribution of the settings (eq. 33 for mode "length") with projection after every
   sub-step, boundary vertices gliding on their sides.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..catalog import MODES, curve_modes
from ..errors import SolveCancelled, SolverError
from .flow import FlowResult, FlowSettings, FlowSolver
from .minimal_surface import MinimalSurfaceSolver
from ..layouts.network import network_from_patch
from ..mesh.operators import vertex_normals
from ..mesh.projection import ReferenceSurface

FLOW_TOLERANCE = 1e-5       # normal speed (unit-size geometry) that ends a fine flow
FLOW_STEPS = 2000           # time steps of a fine flow at most
FINE_STEPS = 200            # Newton iterations at most (about 5 are needed)


@dataclass
class TwoPhaseResult(FlowResult):
    """A FlowResult whose ``V``, ``F``, ``steps``, ``seconds``, ``history``, ``warnings``,
    ``converged`` describe the whole run (steps and seconds of both phases, the history and
    convergence of the remeshing); the phases are kept for diagnostics."""

    patch: object = None            # the coarse truss patch (its start on the fine surface)
    network: object = None
    fine_patch: object = None
    fine_result: object = None      # FlowResult of the fine flow
    remesh_result: object = None    # FlowResult of the static remeshing
    reference: ReferenceSurface = None


def fine_surface_points(fine_patch, fine_V, uv):
    """(k, 3) points of the fine evolved surface at parameters uv (k, 2): each uv is located
    in the fine patch's parameter triangulation and its barycentric weights applied to the
    evolved positions fine_V (n_fine, 3)."""
    fine_uv = np.column_stack([np.asarray(fine_patch.uv, dtype=np.float64),
                               np.zeros(len(fine_patch.uv))])
    F = fine_patch.mesh.F
    domain = ReferenceSurface(fine_uv, F, name="fine parameter domain")
    query = np.column_stack([np.asarray(uv, dtype=np.float64), np.zeros(len(uv))])
    Q, faces, _ = domain.project(query)
    bary = domain.barycentric(Q, faces)
    return np.einsum("kc,kcd->kd", bary, fine_V[F[faces]])


def minimal_surface_flow(patch, settings, tolerance, progress=None, cancel=None):
    """Mean curvature flow (no redistribution) until the normal speed of every free vertex is
    below ``tolerance`` (unit-size geometry) or ``settings.steps`` are done -> FlowResult
    (history as FlowSolver's plus ``normal_speed``)."""
    solver = FlowSolver(patch, None, settings)
    free, tau, scale = solver.free_ids, solver.tau, solver.scale
    steps = int(settings.steps)
    every = max(1, steps // 100)
    speeds, converged = [], False
    started = time.perf_counter()
    while solver.step_index < steps:
        if cancel is not None and cancel():
            raise SolveCancelled(f"solve cancelled at fine step {solver.step_index}")
        before = solver.V
        solver.step()
        after = solver.V
        normals = vertex_normals(before, solver.F)[free]
        speed = np.abs(np.einsum("ij,ij->i", after[free] - before[free], normals)).max()
        speeds.append(speed / (scale * tau) if free.size else 0.0)
        if progress is not None and solver.step_index % every == 0:
            progress(solver.step_index, steps, {"normal_speed": speeds[-1]})
        if speeds[-1] < tolerance:
            converged = True
            break
    history = {k: np.asarray(v) for k, v in solver.history.items()}
    history["normal_speed"] = np.asarray(speeds)
    return FlowResult(V=solver.V, F=solver.F.copy(), steps=solver.step_index,
                      seconds=time.perf_counter() - started, history=history,
                      warnings=list(solver.warnings), converged=converged)


def phases(minimal_surface="newton"):
    """The two phases' labels and their share of the progress (0 to 1), for every caller
    (the report's ``phases`` and the progress messages): the first is named by what runs,
    ``minimal_surface`` "newton" (the default) or "flow"."""
    return ((f"fine minimal surface ({minimal_surface})", (0.0, 0.5)), ("remesh", (0.5, 1.0)))


def phase_router(fine, remesh):
    """progress(step, steps, info) for two_phase_form_finding that passes each step to the
    phase's own callable: the fine minimal surface's info has "decrement" (Newton) or
    "normal_speed" (the flow), the remeshing's has neither."""
    def progress(step, steps, info=None):
        fine_phase = info and ("decrement" in info or "normal_speed" in info)
        (fine if fine_phase else remesh)(step, steps, info)
    return progress


def phase_columns(result: TwoPhaseResult, minimal_surface: str = "newton",
                  ) -> dict[str, list[Any]]:
    """The phases of a two-phase result as columns, ``phases_report``'s arguments (what a
    FormFinding stores in its Phase* properties): each phase's name (``phases``), steps,
    seconds and converged; ``vertices``: the first phase's vertex count (the fine patch)
    alone."""
    runs = (result.fine_result, result.remesh_result)
    return {"names": [label for label, _ in phases(minimal_surface)],
            "steps": [int(run.steps) for run in runs],
            "seconds": [float(run.seconds) for run in runs],
            "converged": [bool(run.converged) for run in runs],
            "vertices": [int(result.fine_patch.mesh.vertex_count)]}


def phases_report(names: Sequence[str], steps: Sequence[int], seconds: Sequence[float],
                  converged: Sequence[bool], vertices: Sequence[int] = (),
                  ) -> list[dict[str, Any]]:
    """The report's ``phases`` (docs/spec.md, "The report"): one row per phase {name, steps,
    seconds, converged}, the i-th with ``vertices[i]`` while there is one (the first phase's
    fine patch).  The one builder of the list: ``solve`` passes ``phase_columns`` of its
    result, ``run`` the FormFinding's stored columns."""
    rows = []
    for index, name in enumerate(names):
        row = {"name": str(name), "steps": int(steps[index]),
               "seconds": float(seconds[index]), "converged": bool(converged[index])}
        if index < len(vertices):
            row["vertices"] = int(vertices[index])
        rows.append(row)
    return rows


def fine_minimal_surface(fine_patch, settings, fine_tolerance=None, fine_steps=None,
                         progress=None, cancel=None):
    """The first phase -> (FlowResult, warning or None): Newton on the area (the default) or
    the flow (``settings.minimal_surface == "flow"``) on the fine patch, mode "none"."""
    flow = getattr(settings, "minimal_surface", "newton") == "flow"
    tolerance = fine_tolerance if fine_tolerance is not None else \
        (FLOW_TOLERANCE if flow else 0.0)
    steps = fine_steps if fine_steps is not None else (FLOW_STEPS if flow else FINE_STEPS)
    fine_settings = FlowSettings(model="mean-curvature", time_step=settings.time_step,
                                 steps=max(int(steps), int(settings.steps)),
                                 tolerance=tolerance, mode="none",
                                 reference_length=settings.reference_length,
                                 minimal_surface="flow" if flow else "newton")
    if flow:
        result = minimal_surface_flow(fine_patch, fine_settings, tolerance, progress, cancel)
        if result.converged:
            return result, None
        return result, (f"the fine flow did not slow to a normal speed of {tolerance:g} in "
                        f"{result.steps} steps; raise flow.time_step, or flow.steps above "
                        f"{result.steps}")
    result = MinimalSurfaceSolver(fine_patch, fine_settings).solve(progress, cancel)
    # its own warning (the stationarity missed) names the fix
    return result, None


def two_phase_form_finding(make_patch, divisions, refine, families, settings,
                           fine_tolerance=None, fine_steps=None, progress=None, cancel=None):
    """Minimal surface on a refined mesh, then the truss remeshed statically onto it.

    Args:
        make_patch: callable(divisions (n, m)) -> Patch (same sides and pattern at any size).
        divisions: (n, m) of the truss patch.
        refine: the fine patch has (refine n, refine m) divisions (>= 1).
        families: the network's family names on the truss patch.
        settings: FlowSettings of the truss phase (mode, omega, length, time_step, steps,
            tolerance); its model is ignored (the remeshing is static); its
            ``minimal_surface`` chooses the first phase ("newton" | "flow", the flow with the
            same time step and mode "none").
        fine_tolerance: the first phase's tolerance: Newton's relative decrement (None: its
            default), or for the flow the largest normal speed |dS/dt . N| of a free vertex
            (unit-size geometry; None: FLOW_TOLERANCE).
        fine_steps: most iterations (None: FINE_STEPS) or flow steps (FLOW_STEPS) of the first
            phase (raised to settings.steps when that is more).
        progress, cancel: as FlowSolver.run (called for both phases in turn).

    Returns:
        TwoPhaseResult.

    Raises:
        SolverError: refine < 1, or a redistribution mode "none" (nothing to remesh).
    """
    refine = int(refine)
    if refine < 1:
        raise SolverError(f"flow.refine {refine} must be an integer >= 1")
    if not MODES[settings.mode].curves:
        raise SolverError(f"two-phase form finding with redistribution.mode '{settings.mode}' "
                          f"is the plain flow; choose mode {curve_modes(chr(39))}")
    n, m = (int(d) for d in divisions)
    started = time.perf_counter()
    fine_patch = make_patch((refine * n, refine * m))
    fine_result, unsettled = fine_minimal_surface(fine_patch, settings, fine_tolerance,
                                                  fine_steps, progress, cancel)
    reference = ReferenceSurface(fine_result.V, fine_patch.mesh.F,
                                 name="refined minimal surface")

    patch = make_patch((n, m))
    interior = patch.vertex_side == -1
    V = patch.mesh.V.copy()
    V[interior] = fine_surface_points(fine_patch, fine_result.V, patch.uv[interior])
    patch.mesh = patch.mesh.with_vertices(V)
    network = network_from_patch(patch, families)
    remesh_settings = FlowSettings(model="static", time_step=settings.time_step,
                                   steps=settings.steps, tolerance=settings.tolerance,
                                   mode=settings.mode, omega=settings.omega,
                                   length=settings.length,
                                   reference_length=settings.reference_length)
    remesh_result = FlowSolver(patch, network, remesh_settings,
                               reference=reference).run(progress, cancel)
    warnings = list(fine_result.warnings) + list(remesh_result.warnings)
    if unsettled:
        warnings.append(unsettled)
    return TwoPhaseResult(
        V=remesh_result.V, F=remesh_result.F, steps=fine_result.steps + remesh_result.steps,
        seconds=time.perf_counter() - started, history=remesh_result.history,
        warnings=warnings, converged=remesh_result.converged, patch=patch, network=network,
        fine_patch=fine_patch, fine_result=fine_result, remesh_result=remesh_result,
        reference=reference)
