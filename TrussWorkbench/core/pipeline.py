"""Spec -> sides -> patch -> network -> flow -> report: the whole headless solve in one call.

Everything stays in the spec's units; the solver scales to unit size internally.  The spec
object is duck-typed (``TrussWorkbench.spec.Spec``): the core never imports outside itself.

Shapes follow the core: V (n, 3) float64, F (m, 3) int64, edges (e, 2) int64.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from .catalog import MODES
from .errors import SolverError, SpecError, TrussError
from .layouts.bezier import bezier_patch
from .layouts.boundary import chained_boundary, formula_side, polyline_side
from .layouts.layout import check_layout_size, layout_patch, resolve_divisions
from .layouts.network import network_from_patch
from .layouts.outline_patch import settle_cell_splits
from .mesh.loops import sharpest_corners, split_closed_side, split_loop
from .mesh.projection import ReferenceSurface
from .mesh.surface_mesh import SurfaceMesh
from .results.metrics import curve_segments
from .results.report import build_report
from .solvers.flow import FlowSettings
from .solvers.minimal_surface import form_finding_solver
from .solvers.two_phase import (phase_columns, phase_router, phases, phases_report,
                                two_phase_form_finding)

if TYPE_CHECKING:        # names for the annotations only
    from collections.abc import Callable, Iterable, Sequence
    from typing import Any

    import numpy.typing as npt

    from .layouts.boundary import Side
    from .layouts.network import CurveNetwork
    from .layouts.patch import Patch

# Outside this band of the natural member length (the median inner member of the Coons start)
# a prescribed length folds the mesh: measured on Example 2 (natural 0.107), 0.065 ran and
# 0.06 folded at step 2.  Long targets meet the stricter inner-members test first (0.126).
REACHABLE_LENGTH_RATIO = (0.5, 2.0)


@dataclass
class Solution:
    """What a solve produced.

    Attributes:
        spec: the Spec solved.
        patch: the Patch (initial surface and curve families).
        network: the CurveNetwork redistributed along (None for mode "none").
        result: the FlowResult (final V in the spec's units).
        report: the report dict (docs/spec.md, "The report").
        reference: the ReferenceSurface of a static or two-phase run, else None.
        phases: FlowResults of earlier phases (two-phase: the refined flow).
        target: the member length prescribed (prescribed_length: given, or from the start),
            or None when the mode prescribes none.
    """
    spec: object
    patch: object
    network: object
    result: object
    report: dict
    reference: object = None
    phases: list = field(default_factory=list)
    target: float | None = None

    @property
    def V(self) -> npt.NDArray[np.float64]:
        return self.result.V

    @property
    def F(self) -> npt.NDArray[np.int64]:
        return self.patch.mesh.F

    @property
    def edges(self) -> npt.NDArray[np.int64]:
        return self.patch.mesh.edges


# How a solve runs (solve_route): the one answer to what a model and method mean on each path.
REMESH, TWO_PHASE, COUPLED = "remesh", "two-phase", "coupled"


def solve_route(model: str, method: str, surface_given: bool) -> str:
    """``REMESH``: the static model onto a given surface (a spec's ``[surface]``, a Remesh
    object); ``TWO_PHASE``: the two-phase method, or the static model on a boundary (a
    FormFinding), which has no surface but the minimal surface of the refined flow;
    ``COUPLED``: flow and redistribution together.  Every route but the coupled one ends by
    projecting onto a reference surface."""
    if model == "static":
        return REMESH if surface_given else TWO_PHASE
    return TWO_PHASE if method == "two-phase" else COUPLED


def spec_route(spec: Any) -> str:
    """solve_route of a spec (a static spec has its ``[surface]``)."""
    return solve_route(spec.flow.model, spec.flow.method, getattr(spec, "surface", None)
                       is not None)


def build_sides(boundary: Any) -> list[Side]:
    """The boundary spec's sides as core ``Side`` objects, chained (disk) or paired (annulus)."""
    sides = []
    for side in boundary.sides:
        if side.kind == "polyline":
            sides.append(polyline_side(np.array(side.points, dtype=np.float64), name=side.name))
        else:
            sides.append(formula_side(side.x, side.y, side.z, side.range, name=side.name))
    one_loop = False
    if boundary.topology != "annulus" and getattr(boundary, "split", None):
        # one closed curve cut into sides, or kept whole (core/mesh/loops.py)
        sides = split_closed_side(sides[0], boundary.split)
        one_loop = len(sides) == 1
    return chained_boundary(sides, boundary.topology, boundary.tolerance, one_loop=one_loop)


def make_patch(sides: Sequence[Side], topology: str, pattern: str,
               divisions: Sequence[int] | None, initial: str, spacing: float | None = None,
               lattice: str | None = None) -> Patch:
    """Dispatch to the patch maker of a pattern (core/layouts/patch.py), or to the clipped
    lattice of a
    disk that is not four-sided (core/layouts/layout.py)."""
    return layout_patch(sides, topology, pattern, divisions, initial, spacing=spacing,
                        lattice=lattice)


def resolved_mesh_spec(spec: Any, sides: Sequence[Side]) -> Any:
    """The spec with ``mesh.divisions`` set from ``mesh.spacing`` (core/layouts/layout.py) when the
    spacing is given; otherwise the spec itself."""
    mesh = spec.mesh
    spacing, lattice = getattr(mesh, "spacing", None), getattr(mesh, "lattice", None)
    if spacing is None and lattice is None and len(sides) == 4:
        return spec
    try:
        divisions = resolve_divisions(sides, spec.boundary.topology, mesh.pattern,
                                      mesh.divisions, spacing, lattice)
    except TrussError as error:
        raise SpecError(str(error)) from None
    return replace(spec, mesh=replace(mesh, divisions=divisions))


def _patch_of(spec, sides, divisions, initial=None):
    mesh = spec.mesh
    return make_patch(sides, spec.boundary.topology, mesh.pattern, divisions,
                      initial or mesh.initial, spacing=getattr(mesh, "spacing", None),
                      lattice=getattr(mesh, "lattice", None))


def build_network(patch: Patch, redistribution: Any) -> CurveNetwork | None:
    """The CurveNetwork of the chosen families, or None when nothing is redistributed."""
    if not MODES[redistribution.mode].curves:
        return None
    return network_from_patch(patch, list(redistribution.families))


def flow_settings(spec: Any, model: str | None = None, mode: str | None = None,
                  length: float | None = None) -> FlowSettings:
    """FlowSettings from the spec's [flow] and [redistribution] tables (``length``: the
    prescribed length when it was resolved, prescribed_length; else the spec's)."""
    r = spec.redistribution
    return solver_settings(model or spec.flow.model, spec.flow.time_step, spec.flow.steps,
                           spec.flow.tolerance, r.mode if mode is None else mode, r.omega,
                           r.length if length is None else length,
                           getattr(spec.flow, "minimal_surface", "newton"))


def solver_settings(model: str, time_step: float, steps: int, tolerance: float, mode: str,
                    omega: float, length: float | None,
                    minimal_surface: str = "newton") -> FlowSettings:
    """FlowSettings of a solve, whichever path gave the values (the spec's tables, or a
    FormFinding's or Remesh's properties): the mode's catalog row decides whether the solver
    receives omega and the length."""
    row = MODES[mode]
    return FlowSettings(model=model, time_step=time_step, steps=steps, tolerance=tolerance,
                        mode=mode, omega=row.weight(omega), length=row.target(length),
                        minimal_surface=minimal_surface)


def check_reachable_length(patch: Patch, network: CurveNetwork, target: float,
                           units: str = "") -> None:
    """Refuse a target length that the mesh cannot take.

    Two tests on the Coons start: (a) every length-controlled curve must hold its inner
    segments, (k - 2) target < the curve's length (eq. 31 leaves the two end segments to absorb
    the rest, so they would need a negative length); (b) the target must lie within
    REACHABLE_LENGTH_RATIO of the natural member length (the median of the controlled
    segments): beyond it the end segments dwarf the members and the mesh folds.

    Raises:
        SpecError naming the curve or the band that can be reached.
    """
    segments = curve_segments(network)
    curve = segments["curve"]
    V = patch.mesh.V
    h = np.linalg.norm(V[segments["end"]] - V[segments["start"]], axis=1)
    controlled_curve = ((np.asarray(network.side) < 0) & ~np.asarray(network.closed, dtype=bool))
    inner = ((segments["position"] >= 1) & (segments["position"] <= segments["count"] - 2)
             & controlled_curve[curve])
    if not inner.any():
        raise SpecError("redistribution.length: no curve of the chosen families has inner "
                        "segments whose length could be set; add inner families or use "
                        'mode = "uniform"')
    curve_count = len(network.offsets) - 1
    curve_length = np.bincount(curve, weights=h, minlength=curve_count)
    inner_count = np.bincount(curve[inner], minlength=curve_count)
    # target >= length / count rather than count * target >= length: no overflow at 1e308
    with np.errstate(divide="ignore"):
        per_member = curve_length / inner_count
    too_long = np.flatnonzero(controlled_curve & (inner_count > 0) & (target >= per_member))
    if too_long.size:
        worst = int(too_long[np.argmax(inner_count[too_long])])
        limit = float(np.min(curve_length[too_long] / inner_count[too_long]))
        label = _curve_label(network, worst)
        raise SpecError(f"redistribution.length = {target:g} {units} cannot be reached: curve "
                        f"{label} is about {curve_length[worst]:.4g} {units} long and its "
                        f"{inner_count[worst]} inner members alone would need "
                        f"{float(inner_count[worst]) * target:.4g}; choose a length below "
                        f"{limit:.4g} or change mesh.divisions")
    natural = float(np.median(h[inner]))
    low, high = (ratio * natural for ratio in REACHABLE_LENGTH_RATIO)
    if not low <= target <= high:
        raise SpecError(f"redistribution.length = {target:g} {units} cannot be reached on this "
                        f"mesh: its members are about {natural:.4g} {units} long; choose a "
                        f"length between {low:.4g} and {high:.4g} or change mesh.divisions")


def _curve_label(network, index):
    curves = getattr(network, "curves", None)
    if not curves:
        return f"#{index}"
    family = curves[index].family
    position = sum(1 for c in curves[:index] if c.family == family)
    return f'"{family}[{position}]"'


def solve_spec(spec: Any, progress: Callable[[float, str], object] | None = None,
               cancel: Callable[[], bool] | None = None) -> Solution:
    """Solve a validated spec with the core alone.

    Args:
        spec: a Spec (TrussWorkbench.spec.load_spec).
        progress: optional callable(fraction in [0, 1], message) called about every 1 %.
        cancel: optional callable() -> bool polled every step (SolveCancelled when true).

    Returns:
        Solution with the report in the spec's units.

    Raises:
        TrussError subclasses for bad input or a failed solve; SolveCancelled.
    """
    route = spec_route(spec)
    if route == REMESH:
        patch, reference = static_patch(spec)
        return _solve(spec, patch, reference, progress, cancel)
    spec, sides, patch = laid_out(spec)
    if route == TWO_PHASE:
        return _solve_two_phase(spec, sides, patch, progress, cancel)
    return _solve(spec, patch, None, progress, cancel)


def laid_out(spec: Any) -> tuple[Any, list[Side], Patch]:
    """(the spec with its divisions resolved, the boundary's sides, the truss patch) of a
    spec with a boundary, as the solve lays it out (mesh.spacing or mesh.divisions; the size
    limits checked before the patch is built)."""
    sides = build_sides(spec.boundary)
    spec = resolved_mesh_spec(spec, sides)
    if getattr(spec.mesh, "spacing", None) is not None:
        _check_spacing_size(spec, sides)
    return spec, sides, _patch_of(spec, sides, spec.mesh.divisions)


def _check_spacing_size(spec, sides):
    """The size limits of a layout set by mesh.spacing, before it is built (without a spacing
    the spec checked mesh.divisions when it was read)."""
    mesh, flow = spec.mesh, spec.flow
    try:
        check_layout_size(sides, spec.boundary.topology, mesh.pattern, mesh.divisions,
                          mesh.spacing, getattr(mesh, "lattice", None), flow.steps,
                          refine=flow.refine if spec_route(spec) == TWO_PHASE else None,
                          tolerance=flow.tolerance)
    except TrussError as error:
        raise SpecError(str(error)) from None


def _solve(spec, patch, reference, progress, cancel):
    network = build_network(patch, spec.redistribution)
    target = _target_length(spec, patch, network)
    settings = flow_settings(spec, length=target)
    solver = form_finding_solver(patch, network, settings, reference=reference)
    result = solver.run(progress=phase_progress(progress, "remesh" if reference else "flow"),
                        cancel=cancel)
    return _solution(spec, patch, network, result, reference, settings.model, progress, target)


def _solve_two_phase(spec, sides, patch, progress, cancel):
    """Minimal surface on the patch refined ``flow.refine`` times, then the truss patch
    remeshed statically onto it (core/solvers/two_phase.py; docs/numerics.md)."""
    network = build_network(patch, spec.redistribution)
    target = _target_length(spec, patch, network)

    def maker(divisions):
        return _patch_of(spec, sides, divisions)
    result = two_phase_form_finding(maker, spec.mesh.divisions, spec.flow.refine,
                                    list(spec.redistribution.families),
                                    flow_settings(spec, length=target),
                                    progress=_two_phase_progress(
                                        progress, spec.flow.minimal_surface), cancel=cancel)
    solution = _solution(spec, result.patch, result.network, result, result.reference,
                         spec.flow.model, progress, target)
    solution.phases = [result.fine_result]
    solution.report["phases"] = phases_report(**phase_columns(result,
                                                              spec.flow.minimal_surface))
    return solution


def spec_report(spec: Any, V: npt.NDArray[np.float64], mesh: SurfaceMesh,
                network: CurveNetwork | None, *, model: str, steps: int, seconds: float,
                warnings: Iterable[str], converged: bool, target: float | None,
                reference: ReferenceSurface | None = None,
                more: dict[str, Any] | None = None) -> dict[str, Any]:
    """The report of a solved spec (core.results.report.build_report), the one place both
    paths build it: ``solve`` from the Solution, ``run`` from the document's objects.

    Args:
        V: (n, 3) vertices in the spec's units; mesh: a SurfaceMesh with the final faces and
            members.
        network: the CurveNetwork redistributed along, or None.
        model: the model that ran ("mean-curvature" | "static").
        target: the prescribed member length (prescribed_length), or None.
        more: entries added after model, method and converged (``run``: the truss).
    """
    extra = {"model": model, "method": spec.flow.method, "converged": bool(converged)}
    extra.update(more or {})
    return build_report(
        name=spec.name, units=spec.units, V=V, F=mesh.F, edges=mesh.edges, network=network,
        mode=spec.redistribution.mode, target=target,
        group_tolerance=spec.truss.group_tolerance, steps=steps, seconds=seconds,
        reference=reference, warnings=list(warnings), extra=extra)


def _target_length(spec, patch, network):
    """The prescribed member length of the spec (prescribed_length), checked on the Coons
    start; None when its mode prescribes none."""
    def coons_start():
        if spec.mesh.initial == "origin" and patch.sides:
            return _patch_of(spec, patch.sides, spec.mesh.divisions, "coons")
        return patch
    return prescribed_length(spec.redistribution.mode, spec.redistribution.length, network,
                             coons_start, spec.units)


def prescribed_length(mode: str, length: float | None, network: CurveNetwork | None,
                      coons_start: Callable[[], Patch], units: str = "",
                      key: str = "redistribution.length", where: str = "") -> float | None:
    """The member length a solve prescribes, checked before it runs: None when the mode
    prescribes none; the mode's ``start_target`` of the Coons start when it has one (a target
    from the start geometry, core/catalog.py); else ``length``, which must be positive
    (``where`` and ``key`` name it: the spec's key, or an object and its property).  Either is
    checked for being reachable on the Coons start (``check_reachable_length``;
    ``coons_start()`` builds that patch).  The one place both paths (the pipeline, the
    FormFinding and Remesh objects) resolve and check the target.

    Raises:
        SolverError (no positive length), SpecError (not reachable).
    """
    row = MODES[mode]
    if not row.length:
        return None
    if row.start_target is None and not (length is not None and length > 0):
        raise SolverError(f"{where}mode {mode} needs a positive {key} (the target member "
                          "length)")
    start = coons_start()
    if row.start_target is not None:
        length = float(row.start_target(start.mesh.V, network))
    check_reachable_length(start, network, length, units)
    return length


def _solution(spec, patch, network, result, reference, model, progress, target):
    if not np.isfinite(result.V).all():
        raise SolverError(f"{spec.name}: the solver diverged (non-finite vertices); lower "
                          "flow.time_step or redistribution.omega")
    mesh = settle_cell_splits(patch, result.V, network).mesh
    report = spec_report(spec, result.V, mesh, network, model=model, steps=result.steps,
                         seconds=result.seconds, warnings=result.warnings,
                         converged=result.converged, target=target, reference=reference)
    if progress is not None:
        progress(1.0, "done")
    return Solution(spec, patch, network, result, report, reference, target=target)


def static_patch(
        spec: Any,
        surface_mesh: tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]] | None = None,
) -> tuple[Patch, ReferenceSurface]:
    """The truss patch on the static surface and the ReferenceSurface to project onto.

    Args:
        spec: a static Spec ([surface] bezier or file).
        surface_mesh: (V, F) of the surface when the caller has it already (a STEP face
            tessellated by FreeCAD, a mesh file already read); otherwise a mesh file is read
            through ``spec.surface.read_mesh()`` (meshing/mesh_files.py, outside the core).
    """
    surface = spec.surface
    if surface.kind == "bezier":
        patch, (V_ref, F_ref) = bezier_patch(surface.bezier, spec.mesh.divisions,
                                             pattern=spec.mesh.pattern, refine=surface.samples)
        return patch, ReferenceSurface(V_ref, F_ref, name="surface.bezier")
    if surface_mesh is None:
        if surface.kind == "step":
            raise SpecError(f"surface.file {surface.file!r} is a STEP face: it needs FreeCAD to "
                            "tessellate; use `python3 -m TrussWorkbench run` instead of `solve`")
        surface_mesh = surface.read_mesh()
    V_ref, F_ref = surface_mesh
    return mesh_patch(V_ref, F_ref, spec.mesh.pattern, spec.mesh.divisions,
                      name=f"surface.file {os.path.basename(surface.file)!r}" if surface.file
                      else "surface")


def mesh_patch(V_ref: npt.NDArray[np.float64], F_ref: npt.NDArray[np.int64], pattern: str,
               divisions: Sequence[int], name: str = "surface",
               error: type[TrussError] = SpecError) -> tuple[Patch, ReferenceSurface]:
    """A truss patch spanning a triangle mesh with one boundary loop (``solve``'s
    ``[surface] file`` and the Remesh object of a mesh feature).

    The loop is split at its four sharpest corners into polyline sides (they run through the
    mesh's own boundary vertices, so gliding boundary nodes stay on it); the Coons start is
    projected onto the mesh.  ``error``: the TrussError class of a mesh that is not a disk.

    Returns:
        (Patch, ReferenceSurface).
    """
    mesh = SurfaceMesh(V_ref, F_ref, name=name)
    loops = mesh.boundary_loops()
    if len(loops) != 1:
        raise error(f"{name}: a surface to remesh needs exactly one boundary loop (a disk), "
                        f"it has {len(loops)}; cut it open or fill the holes")
    loop = mesh.V[loops[0]]
    corners = sharpest_corners(loop, 4, name)
    sides = [polyline_side(points, name=f"{name} side {k + 1}")
             for k, points in enumerate(split_loop(loop, corners))]
    reference = ReferenceSurface(mesh.V, mesh.F, name=name)
    patch = make_patch(sides, "disk", pattern, divisions, "coons")
    inner = ~patch.mesh.boundary_mask
    V = patch.mesh.V.copy()
    V[inner] = reference.project(V[inner])[0]
    patch.mesh = patch.mesh.with_vertices(V)
    return patch, reference


def phase_progress(progress: Callable[[float, str], None] | None, label: str,
                   span: tuple[float, float] = (0.0, 1.0),
                   ) -> Callable[[int, int, dict | None], None] | None:
    """Map the solver's progress(step, steps, info) to progress(fraction, message), the
    fraction within ``span`` (the one mapper: the headless pipeline and the objects' solves)."""
    if progress is None:
        return None
    low, high = span

    def report(step, steps, info=None):
        fraction = low + (high - low) * (step / max(steps, 1))
        details = ""
        if info:
            shown = [f"{k} {v:.3g}" for k, v in info.items()
                     if isinstance(v, (int, float, np.floating)) and k != "step"]
            details = ", ".join(shown[:3])
        progress(fraction, f"{label} step {step}/{steps}" + (f" ({details})" if details else ""))
    return report


def _two_phase_progress(progress, minimal_surface):
    """The two phases report in turn: the fine minimal surface (its info has "decrement", or
    "normal_speed" from the flow) is the first half of the progress, the remeshing the second."""
    if progress is None:
        return None
    return phase_router(*(phase_progress(progress, label, span)
                          for label, span in phases(minimal_surface)))


__all__ = ["Solution", "solve_spec", "prescribed_length", "build_sides", "make_patch",
           "build_network",
           "flow_settings", "check_reachable_length", "static_patch", "mesh_patch",
           "spec_report", "solver_settings", "solve_route",
           "spec_route", "phase_progress",
           "REMESH", "TWO_PHASE", "COUPLED"]
