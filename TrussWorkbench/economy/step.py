"""The economy step of a core solve: ``economise_solution`` after the form finding.

The form-found truss triangulation itself is the surface the nodes must stay near (the same
reference in ``solve``, ``run`` and the FreeCAD Economy object, which has no finer surface).
When the solve has a finer reference (two-phase, static), the report also gives the distance
to it.
"""

import copy
import dataclasses

import numpy as np

from ..core.results import metrics
from ..core.results.report import check_finite
from .optimise import EconomySolver
from ..core.catalog import MODES


def prescribed_members(network, edges, mode):
    """(e,) bool: the members whose length the form finding prescribed (mode "length": the
    inner segments of the open inner curves, eq. 31); all False otherwise."""
    edges = np.asarray(edges, dtype=np.int64)
    mask = np.zeros(len(edges), dtype=bool)
    if network is None or not MODES[mode].length:
        return mask
    segments = metrics.curve_segments(network)
    controlled = metrics.is_length_controlled(segments, network)
    n = int(edges.max()) + 1 if len(edges) else 0
    keys = np.minimum(edges[:, 0], edges[:, 1]) * n + np.maximum(edges[:, 0], edges[:, 1])
    a, b = segments["start"][controlled], segments["end"][controlled]
    wanted = np.minimum(a, b) * n + np.maximum(a, b)
    return np.isin(keys, wanted)


def solver_for(V, F, edges, settings, patch, network, mode):
    """An EconomySolver for a form-found truss on ``patch`` (its sides and vertex_side)."""
    return EconomySolver(V, F, edges, settings,
                         vertex_side=getattr(patch, "vertex_side", None),
                         sides=getattr(patch, "sides", ()) or (),
                         prescribed=prescribed_members(network, edges, mode))


def outcome_warning(result, tolerance, max_shape_change, units=""):
    """A warning (str) when a number of groups asked for was not met, else None."""
    if result.met:
        return None
    unit = f" {units}" if units else ""
    return (f"economy.max_groups = {result.target} not met: at {result.groups_after} groups the "
            f"members deviate up to {result.max_member_deviation:.4g}{unit} from their group "
            f"(tolerance {tolerance:g}{unit}) with nodes up to {result.max_node_distance:.4g}"
            f"{unit} from the surface (max_shape_change {max_shape_change:g}{unit}); the "
            f"fewest groups both limits allow is {result.groups_met}; ask for that many or "
            f"relax economy.tolerance or economy.max_shape_change")


def with_moved_nodes(report, V, edges, network, mode, target, group_tolerance):
    """The report of a form finding updated for the economy's moved nodes V (n, 3).

    ``members`` becomes that of the moved nodes (the cut list the shop gets); ``families``,
    ``surface`` and their warnings stay those of the form finding (what the method reached:
    the economy moves the equal members apart on purpose, within the tolerance, and reports
    its own distance to the surface), and the moved nodes' family rows go to
    ``economy.families``.  Changes ``report`` in place.
    """
    report["members"] = dict(metrics.member_statistics(V, edges, group_tolerance),
                             group_tolerance=float(group_tolerance))
    economy = report.setdefault("economy", {})
    economy["families"] = metrics.family_statistics(network, V, mode, target) \
        if network is not None and MODES[mode].curves else []
    check_finite(report)
    return report


def economy_step(V, F, edges, settings, patch, network, mode, progress=None, cancel=None,
                 units=""):
    """The economy step of a form-found truss, the one both paths run (``economise_solution``
    for `solve`, the Economy object for `run` and the GUI).

    Returns:
        (EconomySolver, EconomyResult, warning: str or None when a number of groups asked for
        was not met).
    """
    solver = solver_for(V, F, edges, settings, patch, network, mode)
    result = solver.run(progress=progress, cancel=cancel)
    return solver, result, outcome_warning(result, settings.tolerance,
                                           settings.max_shape_change, units)


def add_economy(report, section, warning, V, edges, network, mode, target, group_tolerance):
    """The report of a form finding with the economy step's ``section``, its ``warning`` (or
    None) and the moved nodes V (``with_moved_nodes``): the one report of the step for both
    paths.  Changes ``report`` in place."""
    report["economy"] = dict(section)
    if warning:
        report["warnings"].append(warning)
    return with_moved_nodes(report, V, edges, network, mode, target, group_tolerance)


def economise_solution(solution, progress=None, cancel=None):
    """The solution with its nodes moved by the economy step of ``solution.spec.economy``.

    Returns:
        (Solution, EconomyResult): the report as ``with_moved_nodes`` makes it, with the
        ``economy`` section (and a warning when a number of groups was not met).
    """
    spec = solution.spec
    settings = spec.economy.settings()
    solver, result, warning = economy_step(
        solution.V, solution.F, solution.edges, settings, solution.patch, solution.network,
        spec.redistribution.mode, progress=progress, cancel=cancel, units=spec.units)
    section = result.report()
    if solution.reference is not None:
        section["max_distance_to_reference"] = float(
            solution.reference.project(result.V[solver.measured])[2].max()) \
            if solver.measured.any() else 0.0
    report = add_economy(copy.deepcopy(solution.report), section, warning, result.V,
                         solution.edges, solution.network, spec.redistribution.mode,
                         solution.target, spec.truss.group_tolerance)
    moved = dataclasses.replace(solution.result, V=result.V)
    return dataclasses.replace(solution, result=moved, report=report), result


def summary_line(report):
    """One line for the command line summary: groups before and after, the deviations."""
    e, units = report["economy"], report["units"]
    return (f"  economy: {e['groups_before']} -> {e['groups_after']} groups "
            f"({'met' if e['met'] else 'NOT met'}), members within "
            f"{e['max_member_deviation']:.4g} {units} of their group, nodes within "
            f"{e['max_node_distance']:.4g} {units} of the surface, {e['seconds']:.2f} s")
