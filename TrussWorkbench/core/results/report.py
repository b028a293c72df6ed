"""The run report (docs/spec.md, "The report"): a JSON-ready dict of plain numbers, lists and
strings.

Lengths and areas are in the spec's units (the caller passes V in them).  Every number must be
finite: a NaN or an infinity here is a bug upstream, so ``check_finite`` raises ``SolverError``
naming the entry instead of writing a report that lies.
"""

import json
import math

import numpy as np

from . import metrics
from .cutlist import coarse_grouping
from ..catalog import MODES
from ..errors import SolverError
from ..mesh.operators import edge_lengths

# The paper's admissible tolerance for equal members (Example 1: "about 1 % of the truss length").
LENGTH_TOLERANCE = 0.01


def build_report(*, name, units, V, F, edges, network, mode, target, group_tolerance,
                 steps, seconds, reference=None, warnings=(), extra=None):
    """Assemble the report dict.

    Args:
        name, units: from the spec.
        V: (n, 3) final vertices in the spec's units; F (m, 3) faces; edges (e, 2) members.
        network: the CurveNetwork whose families the redistribution acted on, or None.
        mode: "none" | "uniform" | "length"; target: the prescribed length (mode "length").
        group_tolerance: members closer than this share a length group.
        steps, seconds: solver time steps taken and wall time.
        reference: ReferenceSurface the result should lie on (static, two-phase) or None.
        warnings: strings from the solver; missed targets are added here.
        extra: dict of further top-level entries (model, method, converged, ...).

    Returns:
        dict with keys mesh, members, families, surface, solver, warnings, units, name, ...

    Raises:
        SolverError: a non-finite number anywhere in the report.
    """
    V = np.asarray(V, dtype=np.float64)
    _check_vertices(V, edges, name)
    warnings = list(warnings)
    families = []
    if network is not None and MODES[mode].curves:
        families = metrics.family_statistics(network, V, mode, target)
        warnings += missed_targets(families, mode)
    report = {
        "name": name,
        "mesh": {"vertices": int(len(V)), "faces": int(len(F)), "edges": int(len(edges))},
        "members": metrics.member_statistics(V, edges, group_tolerance),
        "families": families,
        "surface": metrics.surface_statistics(V, F, reference),
        "solver": {"steps": int(steps), "seconds": float(seconds),
                   "seconds_per_step": float(seconds) / max(int(steps), 1)},
        "warnings": warnings,
        "units": units,
    }
    report["members"]["group_tolerance"] = float(group_tolerance)
    coarse = coarse_grouping(edge_lengths(V, edges), group_tolerance, units=units)
    if coarse:
        warnings.append(coarse)
    report["surface"]["reference"] = "none" if reference is None else "projection"
    if extra:
        report.update(extra)
    check_finite(report)
    return report


def _check_vertices(V, edges, name):
    """A non-finite vertex or a collapsed member is a failed solve, not bad input."""
    if not np.isfinite(V).all():
        row = int(np.flatnonzero(~np.isfinite(V).all(axis=1))[0])
        raise SolverError(f"{name}: vertex {row} is non-finite after the solve (a diverged run); "
                          "lower flow.time_step or redistribution.omega")
    E = np.asarray(edges, dtype=np.int64)
    lengths = edge_lengths(V, E)
    if len(lengths) and not lengths.min() > 0:
        edge = int(np.argmin(lengths))
        raise SolverError(f"{name}: member {edge} (vertices {E[edge].tolist()}) collapsed to zero "
                          "length; the mesh folded: choose a length nearer the natural one")


def missed_targets(families, mode, tolerance=LENGTH_TOLERANCE):
    """Warnings for families whose lengths miss what the mode asks by more than ``tolerance``."""
    messages = []
    for row in families:
        if row["max_rel_dev"] <= tolerance:
            continue
        if row["target"] is not None:
            messages.append(
                f"lengths not reached: family {row['name']!r} members range "
                f"{row['min']:.6g}..{row['max']:.6g} for target {row['target']:.6g} "
                f"(max deviation {100 * row['max_rel_dev']:.2f} % > {100 * tolerance:g} %); "
                "run more steps or choose a target nearer the natural member length")
        elif MODES[mode].curves:
            messages.append(
                f"members not uniform: family {row['name']!r} deviates up to "
                f"{100 * row['max_rel_dev']:.2f} % from its curves' mean "
                f"(> {100 * tolerance:g} %); run more steps or raise omega")
    return messages


def check_finite(value, where="report"):
    """Raise SolverError at the first non-finite number in a nested dict/list."""
    if isinstance(value, dict):
        for key, item in value.items():
            check_finite(item, f"{where}.{key}")
    elif isinstance(value, (list, tuple)):
        for index, item in enumerate(value):
            check_finite(item, f"{where}[{index}]")
    elif isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise SolverError(f"{where} is {value}: the solver produced a non-finite number "
                              "(a bug or a diverged run); report it with the spec")
    elif value is not None and not isinstance(value, (str, int, bool, np.integer)):
        raise SolverError(f"{where}: unexpected {type(value).__name__} in the report")


def to_json_ready(value):
    """numpy scalars -> Python scalars, recursively (json cannot write np.float64 keys)."""
    if isinstance(value, dict):
        return {str(k): to_json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json_ready(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def report_json(report):
    """The report as JSON text (every number checked finite first: ``check_finite``)."""
    check_finite(report)
    return json.dumps(to_json_ready(report), indent=2, allow_nan=False) + "\n"
