"""Every choice of the workbench, declared once: its name, label, tooltip and, for a lattice
pattern, the function that lays it out.

The spec (``spec/parse.py``), the FreeCAD enumeration properties (``objects/``), the ``make_*``
factories, the task panels and ``docs/choices.md`` (``tools/write_choices_doc.py``) read these
tables; nothing else spells the list of names.  An unknown name is refused by
:meth:`Choices.check` with one line naming the key, the value and the names allowed.

The catalog lives in ``core/`` because the core dispatches on the same names (the patch makers,
the size limits, the Bezier lattices) and may import nothing above itself.  It imports only
``core/errors.py``, ``core/layouts/lattices.py`` and ``core/layouts/network.py`` (pure numpy).

Adding a lattice pattern: its index lattice in ``core/layouts/lattices.py`` (``(uv, F,
families)``, see ``grid_lattice``) and one ``Pattern`` row in ``PATTERNS`` below (an outline
is clipped from it when the row names the clipped lattice's lines, ``clipped_lines``).  Adding a
redistribution mode: one ``Mode`` row in ``MODES``; a target from the start geometry is its
``start_target`` function (``core/layouts/network.mean_member_length`` for
"length-start-mean"), a new formula of the sweep is in ``core/solvers/redistribution.py``.
"""

import builtins
import math
from dataclasses import dataclass

from .errors import TrussError
from .layouts.lattices import (annulus_lattice, diamond_lattice, grid_alternating_lattice,
                               grid_lattice)
from .layouts.network import mean_member_length

# Marks a string for Qt's lupdate (context "App::Property"); FreeCAD's GUI defines it as a
# builtin, plain python does not: there it is the identity.
QT_TRANSLATE_NOOP = getattr(builtins, "QT_TRANSLATE_NOOP", lambda context, text: text)


@dataclass(frozen=True)
class Choice:
    """One value of a choice: ``name`` as written in a spec, a property and a make_* keyword."""
    name: str
    label: str
    tooltip: str


@dataclass(frozen=True)
class Pattern(Choice):
    """A lattice pattern of the structured patch.

    ``lattice(n, m) -> (uv, F, families)`` (core/layouts/lattices.py) lays it out;
    ``families`` are those a spec or a CurveNetwork may choose, ``default_families`` the ones
    used when none are given.  ``steps_per_division``: lattice index steps per division (the
    Bezier reference is refined by it); ``vertices(n, m)``: the vertex count of n x m
    divisions, for the size check before anything is built (at least the count; the
    annulus's is (n + 1)(m + 1), n + 1 more than it has); ``cell_per_member``: the cell width
    over the member length a
    spacing sets (a diamond's members are the diagonals of its half cells).  ``static``:
    remeshing a surface takes it.

    ``clipped_lines``: the names of the two line families of the clipped lattice of an
    n-sided outline or a smooth loop (core/layouts/clipped_lattice.py: its lines along e1, then
    along e2), which the pattern is then laid out by (``clipped``); empty: no outline is
    clipped from it.  ``clipped_turned``: the clipped lattice turned by 45 degrees, so that its
    first lines run along side 1 (a grid's rows); else its cells' split does and the lines
    cross side 1 at 45 degrees (the diamond's).  ``clipped_alternating``: the cells' split
    alternates direction cell by cell (by the parity of the lattice indices, from the outline's
    start), like a checkerboard.
    """
    topology: str = "disk"
    lattice: object = None
    families: tuple = ()
    default_families: tuple = ()
    steps_per_division: int = 1
    vertices: object = None            # callable(n, m) -> int; None: (n + 1)(m + 1)
    cell_per_member: float = 1.0
    clipped_lines: tuple = ()
    clipped_turned: bool = False
    clipped_alternating: bool = False
    static: bool = True

    @property
    def clipped(self):
        """The clipped lattice of an outline takes the pattern (it names the lattice's lines)."""
        return bool(self.clipped_lines)


@dataclass(frozen=True)
class Mode(Choice):
    """A redistribution mode: what the code branches on is declared here, never its name.

    ``curves``: the mode moves vertices along the curves of a CurveNetwork, so it needs one
    (the chosen families) and a positive ``omega``; static remeshing and the two-phase method
    take only such modes; without it the solver is the plain flow or Newton on the area and the
    report has no family rows.  ``length``: the mode prescribes the member length, so it needs
    a positive ``length``; the sweep relaxes the inner segments of open inner curves towards
    it (eq. 29/31), the start is checked for reaching it, the report's family rows and the
    economy step compare the members with it.  ``goal``: what the solver's warning says was
    missed ("{length}" is replaced by the target).
    """
    curves: bool = True
    length: bool = False
    goal: str = "equal segments on every curve"
    # callable(V (n, 3) of the Coons start, CurveNetwork) -> the prescribed length, for a mode
    # whose target comes from the start geometry (core/pipeline.prescribed_length calls it for
    # both paths); None: the length is given (redistribution.length, a Length property).
    start_target: object = None

    @property
    def takes_length(self):
        """The mode prescribes a length that the user gives (not one the start sets)."""
        return self.length and self.start_target is None

    def target(self, length):
        """The prescribed length when the mode takes one, else None."""
        return length if self.length else None

    def weight(self, omega):
        """omega when the mode redistributes, else 0 (the solver then ignores it)."""
        return omega if self.curves else 0.0


class Choices:
    """An ordered table of ``Choice`` rows for one key (``key`` names it in messages)."""

    def __init__(self, key, rows, default=None):
        self.key = key
        self.rows = {row.name: row for row in rows}
        self.default = default if default is not None else rows[0].name
        assert self.default in self.rows, (key, self.default)

    @property
    def names(self):
        return tuple(self.rows)

    def __iter__(self):
        return iter(self.rows.values())

    def __contains__(self, name):
        return name in self.rows

    def __len__(self):
        return len(self.rows)

    def check(self, value, where=None, error=TrussError, allowed=None):
        """``value`` when it is one of the names (or of ``allowed``, a subset), else ``error``
        with one line: where, the value and the names to use."""
        names = tuple(allowed) if allowed is not None else self.names
        if isinstance(value, str) and value in names:
            return value
        raise error(f"{where or self.key} = {value!r} must be one of {', '.join(names)}")

    def __getitem__(self, name):
        return self.rows[self.check(name)]

    def get(self, name, where=None, error=TrussError):
        """The row of ``name``; an unknown one raises ``error`` (see ``check``)."""
        return self.rows[self.check(name, where, error)]

    def tooltip(self, intro=""):
        """"name: tooltip; ..." for a property's documentation."""
        text = "; ".join(f"{row.name}: {row.tooltip}" for row in self)
        return f"{intro}{text}" if intro else text

    def where(self, **attributes):
        """The names whose rows have all the given attribute values, in order."""
        return tuple(row.name for row in self
                     if all(getattr(row, k) == v for k, v in attributes.items()))


def _t(text):
    return QT_TRANSLATE_NOOP("App::Property", text)


# ------------------------------------------------------------------------------ the layout

TOPOLOGIES = Choices("boundary.topology", [
    Choice("disk", "Disk", _t("one loop of 3 to 8 sides")),
    Choice("annulus", "Annulus", _t("two closed rings")),
])

PATTERNS = Choices("mesh.pattern", [
    Pattern("grid", "Grid", _t("quads split by one diagonal"), lattice=grid_lattice,
            families=("rows", "columns", "diagonals", "boundary"),
            default_families=("rows", "columns", "boundary"),
            clipped_lines=("rows", "columns"), clipped_turned=True),
    Pattern("diamond", "Diamond", _t("the paper's checkerboard lattice of diamonds"),
            lattice=diamond_lattice, families=("diagonals", "antidiagonals", "boundary"),
            default_families=("diagonals", "antidiagonals", "boundary"),
            steps_per_division=2, cell_per_member=math.sqrt(2.0),
            clipped_lines=("diagonals", "antidiagonals"),
            vertices=lambda n, m: (2 * n + 1) * (2 * m + 1) // 2 + 2 * (m + 1)),
    Pattern("grid-alternating", "Grid, alternating diagonals",
            _t("quads split by diagonals that alternate direction cell by cell, like a "
               "checkerboard"), lattice=grid_alternating_lattice,
            families=("rows", "columns", "diagonals", "antidiagonals", "boundary"),
            default_families=("rows", "columns", "boundary"),
            clipped_lines=("rows", "columns"), clipped_turned=True, clipped_alternating=True),
    Pattern("annulus", "Annulus", _t("rings and meridians (annulus only)"), topology="annulus",
            lattice=annulus_lattice, families=("rings", "meridians", "boundary"),
            default_families=("rings", "meridians"), static=False),
])

LATTICES = Choices("mesh.lattice", [
    Choice("structured", "Structured", _t("the four-sided patches")),
    Choice("clipped", "Clipped", _t("the grid, diamond or grid-alternating lattice clipped at "
                                    "the outline (always for 3 or 5 to 8 sides; needs a "
                                    "spacing)")),
])

INITIALS = Choices("mesh.initial", [
    Choice("coons", "Coons patch", _t("the Coons patch of the sides")),
    Choice("origin", "Origin", _t("the paper's S = 0: every inner vertex at the origin")),
])


def patterns_for(topology):
    """The pattern names a boundary of ``topology`` takes (its first is the default)."""
    return PATTERNS.where(topology=TOPOLOGIES.check(topology))


# ------------------------------------------------------------------------------ the solver

MODELS = Choices("flow.model", [
    Choice("mean-curvature", "Mean curvature flow",
           _t("the paper's flow towards a minimal surface")),
    Choice("static", "Static remeshing", _t("remesh onto a given surface (paper section 5)")),
])

METHODS = Choices("flow.method", [
    Choice("coupled", "Coupled", _t("flow and redistribution together (the paper)")),
    Choice("two-phase", "Two-phase", _t("the flow on a refined patch, then static remeshing of "
                                       "the truss patch onto it")),
])

MODES = Choices("redistribution.mode", [
    Mode("none", "None", _t("no tangential redistribution"), curves=False, goal=""),
    Mode("uniform", "Uniform", _t("equal lengths along each curve (eq. 6)")),
    Mode("length", "Length", _t("the prescribed member length (eq. 7)"), length=True,
         goal="prescribed length {length:g}"),
    Mode("length-start-mean", "Length, the start's mean",
         _t("the prescribed member length (eq. 7) set to the mean member length of the curve "
            "network on the Coons start"), length=True, start_target=mean_member_length,
         goal="prescribed length {length:g} (the start's mean)"),
])


def curve_modes(quote='"'):
    """'"uniform" or "length"': the modes that redistribute along curves, for messages."""
    return " or ".join(f"{quote}{name}{quote}" for name in MODES.where(curves=True))

MINIMAL_SURFACES = Choices("flow.minimal_surface", [
    Choice("newton", "Newton", _t("Newton on the area, stops by itself")),
    Choice("flow", "Flow", _t("the paper's mean curvature flow in time")),
])

# The solver's defaults where a caller gives none (the spec, make_*, the properties).
TIME_STEP = 6.25e-3          # dimensionless, the paper's tau
STEPS = 800
# The one time-step limit: the spec, the TimeStep property and the solver all call
# check_time_step.  Below MIN_TIME_STEP M / tau overflows in the linear system; above
# MAX_TIME_STEP a step of geometry scaled to unit size is a typo (the paper uses 6.25e-3).
MIN_TIME_STEP, MAX_TIME_STEP = 1e-9, 1.0
# The TimeStep property takes values up to this, beyond MAX_TIME_STEP, so that a typo is
# refused by check_time_step with its message instead of being clamped silently.
TIME_STEP_PROPERTY_MAX = 1e3


def check_time_step(value, key="flow.time_step", error=TrussError):
    """``value`` when it is a time step the solver takes, else ``error`` with one line naming
    ``key`` (the spec's key, or an object's property) and the limit."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise error(f"{key} {value!r} must be a positive number; the paper uses 6.25e-3 (it "
                    "is dimensionless)")
    if value < MIN_TIME_STEP:
        raise error(f"{key} {value!r} must be at least {MIN_TIME_STEP:g}; the paper uses "
                    "6.25e-3 (it is dimensionless)")
    if value > MAX_TIME_STEP:
        raise error(f"{key} {value:g} is dimensionless (geometry scaled to unit size) and must "
                    f"be at most {MAX_TIME_STEP:g}; the paper uses 6.25e-3")
    return value


# ------------------------------------------------------------------------------ the truss

UNITS = Choices("units", [
    Choice("mm", "Millimetre", _t("lengths in mm")),
    Choice("cm", "Centimetre", _t("lengths in cm")),
    Choice("m", "Metre", _t("lengths in m")),
])
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0, "m": 1000.0}

PROFILES = Choices("truss.profile", [
    Choice("tube", "Tube", _t("round hollow section")),
    Choice("rod", "Rod", _t("solid round bar")),
])


@dataclass(frozen=True)
class TrussDefaults:
    """Member and node sizes (mm) when none are given; the spec converts them to its units."""
    diameter: float = 20.0
    wall: float = 2.0
    node_diameter: float = 50.0
    group_tolerance: float = 0.5

    def as_dict(self):
        return {"diameter": self.diameter, "wall": self.wall,
                "node_diameter": self.node_diameter, "group_tolerance": self.group_tolerance}


TRUSS_DEFAULTS = TrussDefaults()


# ------------------------------------------------------------------------------ [analysis]

SUPPORTS = Choices("analysis.supports", [
    Choice("fixed", "Fixed", _t("all six degrees of freedom held")),
    Choice("pinned", "Pinned", _t("translations held")),
])

JOINTS = Choices("analysis.joints", [
    Choice("rigid", "Rigid", _t("a 3-D frame")),
    Choice("pinned", "Pinned", _t("an axial-only truss (warns when nearly a mechanism)")),
])

SOLVERS = Choices("analysis.solver", [
    Choice("frame", "Frame", _t("the built-in solver")),
    Choice("calculix", "CalculiX", _t("ccx (must be installed)")),
])



@dataclass(frozen=True)
class Manufacture(Choice):
    """How a tube is made, which sets its flexural buckling curve (EN 1993-1-1 Table 6.2,
    hollow sections): ``curve`` up to S420, ``high_strength_curve`` from fy 460 MPa."""
    curve: str = "c"
    high_strength_curve: str = "c"


# EN 1993-1-1 Table 6.1: the imperfection factor alpha of each buckling curve
BUCKLING_CURVES = {"a0": 0.13, "a": 0.21, "b": 0.34, "c": 0.49, "d": 0.76}

# cold-formed first, the default: the conservative curve and the usual small tube (EN 10219)
MANUFACTURES = Choices("analysis.manufacture", [
    Manufacture("cold-formed", "Cold-formed", _t("EN 10219 tubes: buckling curve c"), "c", "c"),
    Manufacture("hot-finished", "Hot-finished",
                _t("EN 10210 tubes: buckling curve a (a0 from fy 460 MPa)"), "a", "a0"),
])

BUCKLING_LENGTHS = Choices("analysis.buckling_length", [
    Choice("global", "Global", _t("the larger of buckling_factor x member length and the "
                                  "global buckling mode's length pi sqrt(E I / (alpha_cr |N|)) "
                                  "(EN 1993-1-1 5.2.2(8))")),
    Choice("member", "Member", _t("buckling_factor x member length only")),
])

# The tables a reader or docs/choices.md lists, in order.
ALL = (TOPOLOGIES, PATTERNS, LATTICES, INITIALS, MODELS, METHODS, MODES, MINIMAL_SURFACES,
       UNITS, PROFILES, SUPPORTS, JOINTS, SOLVERS, MANUFACTURES, BUCKLING_LENGTHS)
