"""The [mesh] keys that choose a layout by member length (issue 16), checked for spec/parse.py.

``spacing = L`` replaces ``divisions`` (core/layouts/layout.py turns it into divisions for the
structured patches); a disk that is not four-sided, or ``lattice = "clipped"``, is laid out by
the clipped lattice (diamond, grid or grid-alternating) and needs the spacing.
"""

from ..core.catalog import LATTICES, PATTERNS
from ..core.layouts.boundary import DISK_SIDES
from .reader import short_repr


def layout_keys(reader, topology, side_count, static, max_divisions, required):
    """(divisions or None, spacing or None, lattice or None, clipped) of a [mesh] table;
    ``reader`` is spec/parse.py's _Reader of that table (its ``fail`` raises the SpecError),
    ``required`` its marker of a required key."""
    lattice = reader.choice("lattice", LATTICES.names, None) if reader.has("lattice") else None
    clipped = topology == "disk" and (side_count != 4 or lattice == "clipped")
    if reader.has("spacing") and reader.has("divisions"):
        reader.fail("mesh: give either mesh.divisions = [n, m] or mesh.spacing = L (the member "
                    "length), not both")
    if lattice is not None and topology != "disk":
        reader.fail("mesh.lattice is for a disk; remove it")
    if lattice == "structured" and side_count != 4:     # it would be clipped without a word
        what = "a closed curve" if side_count == 1 else f"a disk of {side_count} sides"
        reader.fail(f'mesh.lattice = "structured" needs a disk of 4 sides; {what} is always '
                    "clipped: remove mesh.lattice")
    if static and reader.has("spacing"):
        reader.fail("mesh.spacing needs a [boundary]; give mesh.divisions = [n, m] for a "
                    "[surface]")
    if reader.has("spacing"):
        return None, reader.number("spacing", positive=True), lattice, clipped
    if clipped:
        what = "a closed curve" if side_count == 1 else f"a disk of {side_count} sides"
        reader.fail(f"mesh.divisions: {what} is laid out by member length; give "
                    "mesh.spacing = L instead")
    divisions = reader.raw("divisions", required)
    if (not isinstance(divisions, list) or len(divisions) != 2
            or not all(isinstance(d, int) and not isinstance(d, bool) and d > 0
                       for d in divisions)):
        reader.fail(f"mesh.divisions must be two positive integers, got {short_repr(divisions)}")
    if max(divisions) > max_divisions:
        reader.fail(f"mesh.divisions must be at most {max_divisions} each, got "
                    f"{short_repr(divisions)}")
    return tuple(divisions), None, lattice, clipped


def boundary_split(reader, topology, count):
    """``boundary.split`` (None when absent): 1 (one loop) or 3 to 8 sides cut out of the one
    closed side given (core/loops.split_closed_side); a closed side needs it."""
    if not reader.has("split"):
        return None
    low, high = DISK_SIDES
    value = reader.raw("split", None)
    if topology != "disk":
        reader.fail("boundary.split is for a disk bounded by one closed curve; remove it")
    if isinstance(value, bool) or not isinstance(value, int) or \
            not (value == 1 or low <= value <= high):
        reader.fail(f"boundary.split must be 1 (one loop, no corners) or {low} to {high} (the "
                    f"sides to cut the closed curve into), got {short_repr(value)}")
    if count != 1:
        reader.fail(f"boundary.split cuts one closed curve into sides; give exactly one "
                    f"[[boundary.sides]] (got {count}) or remove boundary.split")
    return value


def check_side_count(reader, topology, count):
    low, high = DISK_SIDES
    if topology == "disk" and count == 1:
        reader.fail("boundary.sides: one side must be a closed curve cut by boundary.split = N "
                    f"({low} to {high} sides) or used whole with boundary.split = 1")
    if topology == "disk" and not low <= count <= high:
        reader.fail(f"boundary.sides: a disk needs {low} to {high} sides, got {count}")
    if topology == "annulus" and count != 2:
        reader.fail(f"boundary.sides: an annulus needs 2 closed rings, got {count}")


def check_layout_pattern(reader, clipped, side_count, pattern):
    """A clipped lattice takes the patterns the catalog marks clipped (diamond, grid; a clipped
    grid's cell splits lie on no curve: it has no "diagonals" family)."""
    clipped_patterns = PATTERNS.where(clipped=True)
    if clipped and pattern not in clipped_patterns:
        what = "a closed curve" if side_count == 1 else f"a disk of {side_count} sides"
        reader.fail(f'mesh.pattern: {what} (or lattice = "clipped") takes the '
                    f"{' or '.join(clipped_patterns)} lattice; set pattern = "
                    f'"{clipped_patterns[0]}"')
