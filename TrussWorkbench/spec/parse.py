"""The spec file (TOML) of a headless run, read into frozen dataclasses and validated once.

Every key, type and range is checked here so that a bad spec stops before any work with one line
naming the file, the key and the fix (``SpecError``).  Lengths stay in the spec's ``units``; the
core is scale invariant and the FreeCAD path converts with ``Spec.mm_per_unit``.  Formulas are
only parsed by ``core/layouts/expressions.py`` (an ast whitelist), never evaluated as Python.

Keys (defaults in brackets; examples/*.toml use them all):

    name [file stem], description, units = mm | cm | m [mm]
    [boundary]  topology = disk | annulus [disk], tolerance [core default, 1e-6 x size]
                [[boundary.sides]]: x, y, z (formulas in t), range = [t0, t1]; or
                points = [[x, y, z], ...]; name.  Disk: 3 to 8 sides; annulus: 2 rings;
                split = 1 | 3..8: one closed side used as one loop or cut into N sides
    [surface]   (flow.model = static, instead of [boundary]) bezier = rows of [x, y, z]
                control points, or file = *.obj|off|ply|stl (a mesh, meshing/mesh_files.py) or
                *.step|stp (a face; `run` only: STEP carries its own unit); samples [4]
    [mesh]      divisions = [n, m] or spacing = L (spec/layout.py), pattern [grid] (the
                choices of every key: core/catalog.py, docs/choices.md), initial [coons], lattice
    [flow]      model = mean-curvature | static, method = coupled | two-phase, refine [4]
                (two-phase only), time_step [6.25e-3], steps [800], tolerance [0],
                minimal_surface = newton | flow [newton] (mode none, two-phase's first phase):
                the rows of core/flow_inputs.py (core/inputs.py)
    [redistribution]  mode = none | uniform | length | length-start-mean [none], omega
                (required unless none), length (mode length only; length-start-mean takes the
                network's mean member length on the Coons start): rows of
                core/flow_inputs.py; families [the pattern's non-crossing ones]
    [truss]     profile = tube | rod, diameter [20 mm], wall [2 mm, tube only],
                node_diameter [50 mm, at least diameter], group_tolerance [0.5 mm]: the rows
                of fabrication/spec_table.py (core/inputs.py)
    [analysis]  optional, the structural check: analysis/spec_table.py lists its keys

Limits worth knowing: ``flow.time_step`` is dimensionless (geometry scaled to unit size) and
must be at most 1 (the paper uses 6.25e-3; anything near 1 jumps straight to the limit state and
larger values are an input mistake).  ``mesh.divisions`` are at most 2000 each.  A target
length the mesh cannot take is refused by the pipeline (core/pipeline.check_reachable_length).
"""

import os
import re
import stat
import tomllib
from dataclasses import dataclass

import numpy as np

from ..analysis.spec_table import read_analysis_table
from ..core import catalog
from ..core.catalog import (INITIALS, MM_PER_UNIT, MODES, PATTERNS, TOPOLOGIES, curve_modes,
                           patterns_for)
from ..core.errors import SpecError, TrussError
from ..core.flow_inputs import (INPUTS as FLOW_INPUTS, KEYS as FLOW_INPUT_KEYS,
                                REDISTRIBUTION_INPUTS,
                                REDISTRIBUTION_KEYS as REDISTRIBUTION_INPUT_KEYS, FlowSpec)
from ..core.inputs import read_table
from ..core.layouts import expressions
from ..core.layouts.limits import check_problem_size
from ..economy.spec_table import economy_spec
from ..fabrication.spec_table import KEYS as TRUSS_INPUT_KEYS, TrussSpec, truss_spec
from ..meshing.mesh_files import read_mesh
from ..meshing.text_formats import FORMATS as MESH_FILES
from .layout import boundary_split, check_layout_pattern, check_side_count, layout_keys
from .reader import REQUIRED as _REQUIRED, Reader as _Reader, is_finite as _finite
from .reader import is_point as _point, short_repr as _short

# The choices (names, defaults, families per pattern) are core/catalog.py's.
STEP_FILES = (".step", ".stp")
MAX_DIVISIONS = 2000
MAX_SPEC_BYTES = 10_000_000       # a spec is text; meshes are read from surface.file

TOP_KEYS = ("name", "description", "units", "boundary", "mesh", "surface", "flow",
            "redistribution", "truss", "analysis", "economy")
BOUNDARY_KEYS = ("topology", "sides", "tolerance", "split")
FORMULA_KEYS = ("x", "y", "z", "range", "name")
POLYLINE_KEYS = ("points", "name")
MESH_KEYS = ("divisions", "pattern", "initial", "spacing", "lattice")
SURFACE_KEYS = ("bezier", "file", "samples")
FLOW_KEYS = FLOW_INPUT_KEYS           # the rows of core/flow_inputs.py
REDISTRIBUTION_KEYS = REDISTRIBUTION_INPUT_KEYS + ("families",)   # rows + the families
TRUSS_KEYS = TRUSS_INPUT_KEYS         # the rows of fabrication/spec_table.py


@dataclass(frozen=True)
class SideSpec:
    """One boundary side: a formula in t over ``range`` or a polyline through ``points``."""
    index: int                     # 1-based, as given in the file
    name: str
    x: str = None
    y: str = None
    z: str = None
    range: tuple = None            # (t0, t1)
    points: tuple = None           # ((x, y, z), ...)

    @property
    def kind(self):
        return "polyline" if self.points is not None else "formula"


@dataclass(frozen=True)
class BoundarySpec:
    topology: str
    sides: tuple                   # tuple[SideSpec]
    tolerance: float = None        # chaining gap tolerance in units; None: the core's default
    split: int = None              # one closed side: 1 (one loop) or the sides to cut it into

    @property
    def side_count(self):
        """Sides for the [mesh] checks: a closed curve whole (split = 1) or cut into other
        than four sides takes the clipped lattice (by spacing); cut into four it may
        also take divisions (the structured patch)."""
        if self.split:
            return 4 if self.split == 4 else 1
        return len(self.sides)


@dataclass(frozen=True)
class MeshSpec:
    divisions: tuple               # (n, m); None when spacing sets them (core/layouts/layout.py)
    pattern: str
    initial: str
    spacing: float = None          # member length in units, instead of divisions
    lattice: str = None            # "clipped": a four-sided disk laid out like any outline


@dataclass(frozen=True)
class SurfaceSpec:
    """The surface to remesh (model = static): a Bezier control net or a file."""
    bezier: tuple = None           # rows of (x, y, z) control points
    file: str = None               # absolute path
    samples: int = 4               # reference triangulation: samples x the mesh divisions

    @property
    def kind(self):
        if self.bezier is not None:
            return "bezier"
        return "step" if self.file.lower().endswith(STEP_FILES) else "mesh"

    def read_mesh(self):
        """(V (n, 3) in the spec's units, F (m, 3)) of a mesh file, read by the numpy readers
        (meshing/mesh_files.py; OpenMesh checks it too where it is installed)."""
        mesh = read_mesh(self.file, name=f"surface.file {os.path.basename(self.file)!r}")
        return mesh.V, mesh.F


@dataclass(frozen=True)
class RedistributionSpec:
    mode: str
    omega: float
    length: float                  # None unless mode = length
    families: tuple


@dataclass(frozen=True)
class Spec:
    name: str
    units: str
    mesh: MeshSpec
    flow: FlowSpec
    redistribution: RedistributionSpec
    truss: TrussSpec
    boundary: BoundarySpec = None  # model = mean-curvature
    surface: SurfaceSpec = None    # model = static
    analysis: object = None        # analysis.check.AnalysisSettings of [analysis], or None
    path: str = ""
    description: str = ""
    economy: object = None         # economy.spec_table.EconomySpec; None: no economy step

    @property
    def mm_per_unit(self):
        return MM_PER_UNIT[self.units]


def load_spec(path):
    """Read and validate a spec file.

    Args:
        path: a .toml file.

    Returns:
        Spec with lengths in the spec's units and file paths made absolute.

    Raises:
        SpecError: not TOML (with line and column), unknown keys, wrong types or values.
    """
    where = os.path.basename(path)
    try:
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):     # /dev/zero eats memory, a FIFO hangs in open
            kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file (a " \
                "device, FIFO or socket)"
            raise SpecError(f"{path} is {kind}; give a spec file (.toml)")
        if info.st_size > MAX_SPEC_BYTES:
            raise SpecError(f"{path} is {info.st_size:,} bytes, more than a spec's "
                            f"{MAX_SPEC_BYTES:,}; give the spec file (meshes go in surface.file)")
        with open(path, "rb") as stream:
            data = tomllib.loads(stream.read(MAX_SPEC_BYTES + 1).decode("utf-8"))
    except FileNotFoundError:
        raise SpecError(f"{path}: no such spec file") from None
    except OSError as error:
        raise SpecError(f"{path}: cannot read the spec ({error.strerror})") from None
    except tomllib.TOMLDecodeError as error:
        raise SpecError(f"{where}: not valid TOML: {error}") from None
    except UnicodeDecodeError:
        raise SpecError(f"{where}: not valid TOML: the file is not UTF-8 text") from None
    return parse_spec(data, where, os.path.dirname(os.path.abspath(path)),
                      default_name=os.path.splitext(where)[0], path=os.path.abspath(path))


def parse_spec(data, where="spec", folder=".", default_name="truss", path=""):
    """Validate an already parsed TOML dict (see ``load_spec``)."""
    top = _Reader(data, "", where, TOP_KEYS)
    name = top.string("name", default_name)
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,99}", name):
        top.fail(f"name must be letters, digits, '_', '-' or '.' (it names the output files), "
                 f"got {name!r}")
    description = top.string("description", "")
    units = top.choice("units", catalog.UNITS.names, catalog.UNITS.default)
    flow = _flow(top.table_of("flow") or {}, where)
    surface_table, boundary_table = top.table_of("surface"), top.table_of("boundary")
    boundary = surface = None
    if flow.model == "static":
        if surface_table is None:
            top.fail('flow.model = "static" needs a [surface] table (bezier = ... or file = ...)')
        if boundary_table is not None:
            top.fail('[boundary] is not used with flow.model = "static" (the surface\'s edges '
                     'are the boundary); remove it')
        surface = _surface(surface_table, where, folder)
    else:
        if surface_table is not None:
            top.fail('[surface] is only used with flow.model = "static"; remove it or set '
                     'flow.model = "static"')
        boundary = _boundary(top.table_of("boundary", required=True), where)
    topology = boundary.topology if boundary else "disk"
    mesh = _mesh(top.table_of("mesh", required=True), where, topology,
                 boundary.side_count if boundary else 4, surface is not None)
    if surface is not None and surface.kind == "bezier" and mesh.initial == "origin":
        top.fail('mesh.initial = "origin" is for mean-curvature flow; a static surface starts '
                 'on itself: remove mesh.initial')
    redistribution = _redistribution(top.table_of("redistribution") or {}, where, mesh.pattern,
                                     MM_PER_UNIT[units], units)
    mode = MODES[redistribution.mode]
    if not mode.curves and (flow.method == "two-phase" or flow.model == "static"):
        what = 'flow.method = "two-phase"' if flow.method == "two-phase" else \
            'flow.model = "static"'
        top.fail(f'{what} remeshes along curves: set redistribution.mode = {curve_modes()} '
                 f'(mode "{redistribution.mode}" would leave the mesh as it is)')
    if flow.minimal_surface != "newton" and (mode.curves or
                                             flow.model == "static") and \
            flow.method != "two-phase":
        top.fail('flow.minimal_surface chooses how mode "none" and the two-phase method\'s '
                 'first phase find the minimal surface; remove it (the coupled flow is the '
                 'paper\'s)')
    truss = truss_spec(top.table_of("truss"), where, MM_PER_UNIT[units], units)
    try:
        if mesh.divisions is not None:   # a spacing: core/pipeline.py checks once it has sides
            check_problem_size(mesh.divisions, mesh.pattern, flow.steps,
                               refine=flow.refine if flow.method == "two-phase" else None,
                               tolerance=flow.tolerance)
    except TrussError as error:
        top.fail(str(error))
    analysis = read_analysis_table(top.table_of("analysis"), where)
    economy = economy_spec(top.table_of("economy"), where, truss, MM_PER_UNIT[units], units)
    return Spec(name=name, units=units, mesh=mesh, flow=flow, redistribution=redistribution,
                truss=truss, boundary=boundary, surface=surface, analysis=analysis, path=path,
                description=description, economy=economy)


def _flow(table, where):
    raw_step = table.get("time_step")
    if _finite(raw_step):   # its own message first (dimensionless: the paper's value)
        try:
            catalog.check_time_step(raw_step)    # the one limit (run and solve agree)
        except TrussError as error:
            raise SpecError(f"{where}: {error}") from None
    flow = FlowSpec(**read_table(table, FLOW_INPUTS, "flow", where))
    if flow.method == "two-phase" and flow.model == "static":
        raise SpecError(f'{where}: flow.method = "two-phase" runs a flow first; a static model '
                        'has none: use method = "coupled"')
    if "refine" in table and flow.method != "two-phase":
        raise SpecError(f'{where}: flow.refine is only used with flow.method = "two-phase"; '
                        'remove it')
    return flow


def _boundary(table, where):
    r = _Reader(table, "boundary", where, BOUNDARY_KEYS)
    topology = r.choice("topology", TOPOLOGIES.names, TOPOLOGIES.default)
    tolerance = r.number("tolerance", None, positive=True)
    raw = r.raw("sides", _REQUIRED)
    if not isinstance(raw, list) or not all(isinstance(s, dict) for s in raw):
        r.fail("boundary.sides must be an array of tables ([[boundary.sides]])")
    split = boundary_split(r, topology, len(raw))
    if split is None:
        check_side_count(r, topology, len(raw))
    sides = tuple(_side(side, index + 1, where) for index, side in enumerate(raw))
    return BoundarySpec(topology, sides, tolerance, split)


def _side(table, index, where):
    prefix = f"boundary.sides[{index}]"
    is_polyline = "points" in table
    r = _Reader(table, prefix, where, POLYLINE_KEYS if is_polyline else FORMULA_KEYS)
    name = r.string("name", f"side {index}")
    if is_polyline:
        points = table["points"]
        if not isinstance(points, list) or len(points) < 2 or not all(map(_point, points)):
            r.fail(f"{prefix}.points must be at least two [x, y, z] points of finite numbers")
        return SideSpec(index, name, points=tuple(tuple(float(c) for c in p) for p in points))
    formulas = {}
    for axis in "xyz":
        value = r.raw(axis, _REQUIRED)
        if _finite(value):
            value = repr(float(value))
        if not isinstance(value, str) or not value.strip():
            r.fail(f"{prefix}.{axis} must be a formula in t (a string), got {_short(value)}")
        formulas[axis] = value
    t_range = r.raw("range", _REQUIRED)
    if not _point(t_range, 2) or not t_range[0] < t_range[1]:
        r.fail(f"{prefix}.range must be two finite numbers [t0, t1] with t0 < t1, got "
               f"{_short(t_range)}")
    for axis in "xyz":
        _checked_formula(formulas[axis], f"{prefix}.{axis}", where, t_range)
    return SideSpec(index, name, range=(float(t_range[0]), float(t_range[1])), **formulas)


def _checked_formula(text, key, where, t_range=None):
    """Parse (and, given the range, sample) a formula with the safe evaluator, so that a typo or
    a formula undefined on its range stops at load time."""
    try:
        function = expressions.compile_expression(text, name=key)
        if t_range is not None:
            expressions.evaluate_checked(function, np.linspace(t_range[0], t_range[1], 129),
                                         name=key)
            expressions.check_no_pole(function, t_range, name=key)
    except TrussError as error:
        raise SpecError(f"{where}: {error}") from None
    return text


def _mesh(table, where, topology, side_count=4, static=False):
    r = _Reader(table, "mesh", where, MESH_KEYS)
    divisions, spacing, lattice, clipped = layout_keys(r, topology, side_count, static,
                                                       MAX_DIVISIONS, _REQUIRED)
    patterns = patterns_for(topology)
    pattern = r.choice("pattern", patterns, patterns[0])
    check_layout_pattern(r, clipped, side_count, pattern)
    initial = r.choice("initial", INITIALS.names, INITIALS.default)
    return MeshSpec(divisions, pattern, initial, spacing, lattice)


def _surface(table, where, folder):
    r = _Reader(table, "surface", where, SURFACE_KEYS)
    if r.has("bezier") == r.has("file"):
        r.fail("[surface] needs exactly one of `surface.bezier` (a control net) or "
               "`surface.file` (a mesh or STEP file)")
    samples = r.integer("samples", 4, minimum=1, maximum=32)
    if r.has("bezier"):
        net = table["bezier"]
        if (not isinstance(net, list) or len(net) < 2
                or not all(isinstance(row, list) and len(row) >= 2 and all(map(_point, row))
                           for row in net)):
            r.fail("surface.bezier must be at least 2 rows of at least 2 [x, y, z] points")
        if len({len(row) for row in net}) != 1:
            r.fail(f"surface.bezier rows must have the same number of points, got "
                   f"{[len(row) for row in net]}")
        rows = tuple(tuple(tuple(float(c) for c in p) for p in row) for row in net)
        return SurfaceSpec(bezier=rows, samples=samples)
    file = r.string("file", required=True)
    full = os.path.normpath(os.path.join(folder, os.path.expanduser(file)))
    extension = os.path.splitext(full)[1].lower()
    if extension not in MESH_FILES + STEP_FILES:
        r.fail(f"surface.file must end in one of {', '.join(MESH_FILES + STEP_FILES)}, "
               f"got {file!r}")
    if not os.path.isfile(full):
        r.fail(f"surface.file {file!r}: no such file (looked at {full})")
    return SurfaceSpec(file=full, samples=samples)


def _redistribution(table, where, pattern, mm_per_unit, units):
    """mode, omega and length are rows (core/flow_inputs.py); which of them the mode takes,
    and the families (names of the pattern's), are read here."""
    r = _Reader(table, "redistribution", where, REDISTRIBUTION_KEYS)
    values = read_table(table, REDISTRIBUTION_INPUTS, "redistribution", where, mm_per_unit,
                        units, extra_keys=("families",))
    mode = values["mode"]
    row = MODES[mode]
    if not row.curves:
        for key in ("omega", "length"):
            if r.has(key):
                r.fail(f'redistribution.{key} is not used with mode = "{mode}"; remove it or '
                       f'set mode = {curve_modes()}')
    if row.curves and not r.has("omega"):
        r.fail("missing required key `redistribution.omega`")
    if row.takes_length:
        if not r.has("length"):
            r.fail("missing required key `redistribution.length`")
    elif r.has("length"):
        length_modes = " or ".join(f'"{name}"' for name in MODES.where(takes_length=True))
        r.fail(f'redistribution.length is only used with mode = {length_modes} (mode is '
               f'"{mode}"); remove it')
    omega, length = values["omega"], values["length"]
    allowed = PATTERNS[pattern].families
    families = r.raw("families", list(PATTERNS[pattern].default_families))
    if not isinstance(families, list) or not all(isinstance(f, str) for f in families):
        r.fail(f"redistribution.families must be a list of names, got {_short(families)}")
    for family in families:
        if family not in allowed:
            r.fail(f"redistribution.families: unknown family {family!r} for pattern "
                   f"{pattern!r}; allowed: {', '.join(allowed)}")
    if len(set(families)) != len(families):
        r.fail(f"redistribution.families lists a family twice: {_short(families)}")
    if row.curves and not families:
        r.fail(f'redistribution.families is empty; mode = "{mode}" needs at least one family')
    return RedistributionSpec(mode, omega or 0.0, length, tuple(families))  # mode none: 0
