"""Which patch lays out a boundary, and with how many cells: divisions or a member length.

Two layouts share one entry point, :func:`layout_patch`:

- the structured patches of core/layouts/patch.py (a four-sided disk's grid or diamond lattice, an
  annulus), sized by ``divisions = (n, m)`` or by ``spacing = L`` through
  :func:`divisions_for_spacing`;
- the clipped diamond lattice of core/layouts/outline_patch.py for a disk of 3 to 8 sides (or a
  four-sided disk when ``lattice = "clipped"`` is asked), sized by ``spacing`` alone.  Its
  ``divisions`` are ``(k, k)``: the lattice at spacing / k, which is how the two-phase method
  (core/solvers/two_phase.py, it multiplies divisions by ``refine``) gets its finer mesh of the same
  domain.

Lengths are in the sides' units.
"""

import math

import numpy as np

from ..catalog import PATTERNS
from ..errors import MeshError
from . import patch as makers
from .limits import MAX_VERTICES, check_problem_size
from .loop_patch import loop_patch
from .outline_patch import outline_patch

MIN_SIDES, MAX_SIDES = 3, 8
MAX_DIVISIONS = 2000
RING_SAMPLES = 256
MAX_ACROSS = 1e6        # cells of a spacing across an outline: far beyond any size limit


def uses_clipped_lattice(topology, side_count, lattice=None):
    """True when a disk is laid out by the clipped lattice: asked for, or not four sides."""
    if topology != "disk":
        return False
    return lattice == "clipped" or side_count != 4


def is_smooth_loop(topology, sides, spacing=None):
    """True for one closed side, or for sides cut at equal arcs out of one smooth closed curve
    (core/mesh/loops.split_closed_side) when laid out by member length: the clipped lattice in the
    curve's fine polygon (core/layouts/loop_patch.py).  Four such sides with divisions instead
    keep the structured patch."""
    sides = list(sides)
    if topology != "disk":
        return False
    if len(sides) == 1:
        return True
    cut = all(getattr(s, "cut_from_loop", False) for s in sides)
    return cut and (spacing is not None or len(sides) != 4)


def clipped_layout(topology, sides, lattice=None, spacing=None):
    """True when the chained ``sides`` are laid out by a clipped lattice (fine or corner
    polygon), by spacing alone."""
    return is_smooth_loop(topology, sides, spacing) or \
        uses_clipped_lattice(topology, len(sides), lattice)


def divisions_for_spacing(sides, topology, pattern, spacing):
    """(n, m) cells of a structured patch whose members are about ``spacing`` long.

    Args:
        sides: the chained sides (a disk's four in loop order, or an annulus's two rings).
        topology: "disk" | "annulus".
        pattern: "grid" | "diamond" | "annulus".
        spacing: the member length wanted (> 0).

    A grid's rows and columns are members: n = round(W / L), m = round(H / L) with W the mean
    length of sides 2 and 4 and H that of sides 1 and 3.  A diamond's members are the diagonals
    of its half cells; square diamonds of diagonal L are W / 2n = L / sqrt(2) wide, so
    n = round(W / (sqrt(2) L)).  An annulus has round(ring length / L) vertices around and
    round(mean gap between the rings / L) cells across.

    Raises:
        MeshError: a spacing that is not a positive number, or one that needs more than
            MAX_DIVISIONS cells.
    """
    spacing = _positive_spacing(spacing)
    lengths = np.array([side.length for side in sides])
    if topology == "annulus":
        fractions = np.linspace(0.0, 1.0, RING_SAMPLES, endpoint=False)
        gaps = np.linalg.norm(sides[0].points_at_fractions(fractions)[0]
                              - sides[1].points_at_fractions(fractions)[0], axis=1)
        if round(gaps.mean() / spacing) < 2:     # no ring between: boundary members only
            raise MeshError(f"mesh.spacing = {spacing:g} is too long for the annulus (its "
                            f"rings are about {gaps.mean():.3g} apart): no node would lie "
                            f"between them; choose a spacing below {gaps.mean() / 1.5:.3g}")
        cells = (max(3, round(lengths.mean() / spacing)), max(1, round(gaps.mean() / spacing)))
    else:
        width, height = 0.5 * (lengths[1] + lengths[3]), 0.5 * (lengths[0] + lengths[2])
        row = PATTERNS.get(pattern, "mesh.pattern", MeshError)
        member = spacing * row.cell_per_member
        cells = (max(1, round(width / member)), max(1, round(height / member)))
        # an inner node needs 2 lattice steps across (a grid's 2 cells, a diamond's 1)
        fewest = -(-2 // row.steps_per_division)
        if min(cells) < fewest:
            across = min(width, height)
            raise MeshError(f"mesh.spacing = {spacing:g} is too long for the outline (its "
                            f"sides are about {across:.3g} apart): no node would lie inside "
                            "it; choose a spacing below "
                            f"{across / (fewest * row.cell_per_member):.3g}")
    if max(cells) > MAX_DIVISIONS:
        raise MeshError(f"mesh.spacing = {spacing:g} needs {cells[0]} x {cells[1]} cells (at "
                        f"most {MAX_DIVISIONS} each); choose a longer spacing")
    return tuple(int(c) for c in cells)


def resolve_divisions(sides, topology, pattern, divisions=None, spacing=None, lattice=None):
    """The divisions to hand to :func:`layout_patch`: the given ones, those of a spacing on a
    structured patch, or (1, 1) for the clipped lattice (which needs the spacing)."""
    if clipped_layout(topology, sides, lattice, spacing):
        if spacing is None:
            raise MeshError(f"mesh.divisions: a disk of {len(sides)} sides is laid out by member "
                            "length; give mesh.spacing = L (the member length) instead")
        _positive_spacing(spacing)
        return (1, 1)
    if spacing is not None:
        return divisions_for_spacing(sides, topology, pattern, spacing)
    if divisions is None:
        raise MeshError("mesh: give mesh.divisions = [n, m] or mesh.spacing = L")
    return tuple(divisions)


def size_divisions(sides, topology, pattern, divisions, spacing=None, lattice=None):
    """(n, m) cells for the size check (core/layouts/limits.py) of a layout: the structured patch's
    own, or for the clipped lattice the cells of ``spacing`` over the outline's two largest
    extents (an upper bound: the lattice fills only the outline)."""
    if not clipped_layout(topology, sides, lattice, spacing):
        return tuple(int(d) for d in divisions)
    points = np.concatenate([side.points_at_fractions(np.linspace(0.0, 1.0, 33))[0]
                             for side in sides])
    extents = np.sort(np.ptp(points, axis=0))[::-1][:2]
    spacing = _positive_spacing(spacing)
    if extents[1] / spacing > MAX_ACROSS:
        # a billion cells across would overflow the estimate's advice: the shortest spacing
        # the vertex limit allows comes from the outline's extents instead
        shortest = math.sqrt(extents[0] * extents[1] / MAX_VERTICES)
        raise MeshError(f"mesh.spacing = {spacing:g} is far too short for the outline (about "
                        f"{extents[0]:.3g} x {extents[1]:.3g}): use mesh.spacing of at least "
                        f"about {shortest:.3g}")
    return tuple(int(np.ceil(e / spacing)) for e in extents)


def check_layout_size(sides, topology, pattern, divisions, spacing=None, lattice=None, steps=0,
                      refine=None, tolerance=0.0, keys=None):
    """The size limits (core/layouts/limits.py) of a layout before it is built: the cells
    ``size_divisions`` gives (a clipped lattice's upper bound), refined ``refine`` times for a
    two-phase flow.  The one size check of a boundary's patch for both paths (the pipeline with
    the spec's keys, the Patch and FormFinding objects with their property names)."""
    cells = size_divisions(sides, topology, pattern, divisions, spacing, lattice)
    return check_problem_size(cells, pattern, steps, refine=refine, tolerance=tolerance,
                              keys=keys, spacing=spacing)


def layout_patch(sides, topology, pattern, divisions, initial, spacing=None, lattice=None):
    """The Patch of a boundary: structured at ``divisions``, or the clipped lattice at
    ``spacing / divisions[0]`` (see the module docstring)."""
    if is_smooth_loop(topology, sides, spacing):         # one smooth closed curve, whole or cut
        if spacing is None:
            raise MeshError("mesh: a smooth closed outline needs mesh.spacing = L")
        refine = int(divisions[0]) if divisions is not None else 1
        return loop_patch(sides, _positive_spacing(spacing) / refine, initial=initial,
                          pattern=pattern)
    if clipped_layout(topology, sides, lattice, spacing):
        if spacing is None:
            raise MeshError(f"mesh: a disk of {len(sides)} sides needs mesh.spacing = L")
        refine = int(divisions[0]) if divisions is not None else 1
        return outline_patch(sides, _positive_spacing(spacing) / refine, initial=initial,
                             pattern=pattern)
    if topology == "annulus":
        return makers.annulus_patch(sides, divisions=tuple(divisions), initial=initial)
    return makers.pattern_patch(pattern, sides, divisions=tuple(divisions), initial=initial)


def _positive_spacing(spacing):
    try:
        value = float(spacing)
    except (TypeError, ValueError):
        value = float("nan")
    if isinstance(spacing, bool) or not (np.isfinite(value) and value > 0):
        raise MeshError(f"mesh.spacing must be a positive length, got {spacing!r}")
    return value
