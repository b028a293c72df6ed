"""How big a problem may be: vertices, memory and time estimated before anything is allocated.

The limits (README "Troubleshooting", docs/troubleshooting.md):

- at most ``MAX_VERTICES`` (500 000) vertices in any mesh the solver builds: the truss patch,
  and with ``method = "two-phase"`` the flow's patch refined ``refine`` times;
- without a stopping tolerance, at most ``MAX_HOURS`` (24) hours of solver time estimated at
  ``SECONDS_PER_VERTEX_STEP`` per vertex and step (measured: 0.54 s per step at 136k vertices,
  docs/benchmarks.md; larger meshes are slower still, so the estimate is a lower bound).

The memory estimate, ``BYTES_PER_VERTEX`` (about 4 KB: a 300 x 300 grid, 90k vertices, peaks at
415 MB with 60 MB of interpreter), is given in the message.  A problem beyond a limit is refused
with one line naming the keys and the largest divisions that fit.
"""

import math

from ..catalog import PATTERNS
from ..errors import TrussError

MAX_VERTICES = 500_000
MAX_HOURS = 24.0
SECONDS_PER_VERTEX_STEP = 4e-6
BYTES_PER_VERTEX = 4000


def patch_vertices(divisions, pattern):
    """Vertices of a patch of ``divisions`` (n, m) cells, as the pattern's row of the catalog
    counts them (core/catalog.py ``Pattern.vertices``; by default (n + 1)(m + 1))."""
    n, m = (int(d) for d in divisions)
    count = PATTERNS.get(pattern, "mesh.pattern").vertices
    return count(n, m) if count is not None else (n + 1) * (m + 1)


def check_problem_size(divisions, pattern, steps, refine=None, tolerance=0.0, keys=None,
                       spacing=None):
    """Refuse a problem beyond MAX_VERTICES or MAX_HOURS before it is built.

    Args:
        divisions: (n, m) cells of the truss patch.
        pattern: "grid", "diamond" or "annulus".
        steps: time steps at most.
        refine: the two-phase refinement of the flow's patch, or None.
        tolerance: the stopping tolerance; with one (> 0) the time is not limited (the run
            may stop long before ``steps``; it shows progress and can be cancelled).
        keys: how to name the settings: dict with "divisions", "refine", "steps", "spacing"
            (spec keys by default; the FreeCAD objects give their property names).
        spacing: the member length the divisions come from (mesh.spacing), or None: the
            advice is then a larger spacing, not fewer divisions.

    Returns:
        dict: vertices (of the largest mesh), bytes, seconds (estimated).

    Raises:
        TrussError: one line with the estimate, the limit and the fix.
    """
    keys = {"divisions": "mesh.divisions", "refine": "flow.refine", "steps": "flow.steps",
            "tolerance": "flow.tolerance", "spacing": "mesh.spacing",
            **(keys or {})}
    n, m = (int(d) for d in divisions)
    factor = int(refine) if refine else 1
    vertices = patch_vertices((n * factor, m * factor), pattern)
    bytes_needed = vertices * BYTES_PER_VERTEX
    seconds = vertices * int(steps) * SECONDS_PER_VERTEX_STEP
    what = f"{keys['divisions']} [{n}, {m}]" if spacing is None else \
        f"{keys['spacing']} {spacing:g} (about {n} x {m} cells)"
    if factor > 1:
        what += f" refined {factor} times ({keys['refine']})"
    if vertices > MAX_VERTICES:
        scale = math.sqrt(MAX_VERTICES / vertices)
        fit = [max(1, int(d * scale)) for d in (n, m)]
        fix = f"use at most about {fit[0]} x {fit[1]} divisions" if spacing is None else \
            f"use {keys['spacing']} of at least about {spacing / scale:.3g}"
        if factor > 1:
            fix += f" or a smaller {keys['refine']}"
        raise TrussError(f"{what} make about {vertices:,} vertices (about "
                         f"{bytes_needed / 1e9:,.1f} GB of memory), more than the limit of "
                         f"{MAX_VERTICES:,}; {fix}")
    if not tolerance and seconds > MAX_HOURS * 3600:
        raise TrussError(f"{what} with {keys['steps']} = {int(steps):,} would take at least "
                         f"{seconds / 3600:,.0f} hours (limit {MAX_HOURS:g}); use fewer steps or "
                         f"divisions, or set {keys['tolerance']} to stop early")
    return {"vertices": vertices, "bytes": bytes_needed, "seconds": seconds}
