"""The spec loader: every example parses to the paper's values, every bad input is a SpecError
whose one-line message names the key and what is allowed."""

import glob
import math
import os

import pytest

from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.spec import load_spec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "examples")

BASE = """\
name = "small"
units = "m"

[boundary]
topology = "disk"

[[boundary.sides]]
x = "0.05*(2*t-1)^2 - 0.05"
y = "t"
z = "0.25*sin(pi*t)"
range = [0, 1]

[[boundary.sides]]
points = [[0, 0, 0], [1, 0, 0]]

[[boundary.sides]]
x = "1 - 0.05*(2*t-1)^2 + 0.05"
y = "t"
z = "0.25*sin(pi*t)"
range = [0, 1]

[[boundary.sides]]
points = [[0, 1, 0], [1, 1, 0]]

[mesh]
divisions = [11, 6]
pattern = "diamond"

[flow]
time_step = 6.25e-3
steps = 40

[redistribution]
mode = "length"
omega = 800
length = 0.1
families = ["diagonals", "antidiagonals", "boundary"]

[truss]
diameter = 0.008
wall = 0.001
node_diameter = 0.02
group_tolerance = 0.0005
"""


def write(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def load_text(tmp_path, text):
    return load_spec(write(tmp_path, text))


def edited(old, new, text=BASE):
    assert old in text, old
    return text.replace(old, new, 1)


def error_of(tmp_path, text):
    with pytest.raises(SpecError) as info:
        load_text(tmp_path, text)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("spec.toml: ")
    return message


# --------------------------------------------------------------------------- good specs


def test_every_example_parses():
    paths = sorted(glob.glob(os.path.join(EXAMPLES, "*.toml")))
    names = {os.path.basename(p) for p in paths}
    assert {"example1.toml", "example2.toml", "example2-0105.toml", "example2-0088.toml",
            "bezier-remesh.toml", "demo.toml"} <= names
    for path in paths:
        spec = load_spec(path)
        assert spec.name == os.path.splitext(os.path.basename(path))[0]


def test_example2_has_the_papers_settings():
    spec = load_spec(os.path.join(EXAMPLES, "example2.toml"))
    assert spec.units == "m" and spec.mm_per_unit == 1000.0
    assert spec.mesh.divisions == (11, 6) and spec.mesh.pattern == "diamond"
    assert (spec.flow.time_step, spec.flow.steps) == (6.25e-3, 800)
    assert (spec.redistribution.mode, spec.redistribution.omega,
            spec.redistribution.length) == ("length", 800.0, 0.1)
    assert spec.redistribution.families == ("diagonals", "antidiagonals", "boundary")
    sides = spec.boundary.sides
    assert [s.kind for s in sides] == ["formula"] * 4
    # side 1 is gamma_2 (the extra nodes on the straight sides), gamma_1 comes last
    assert (sides[0].x, sides[0].y, sides[0].z) == ("t", "0", "0")
    assert sides[3].z == "0.25*sin(pi*t)" and sides[3].range == (0.0, 1.0)
    lengths = {load_spec(os.path.join(EXAMPLES, f"example2-{tag}.toml")).redistribution.length
               for tag in ("0105", "0088")}
    assert lengths == {0.105, 0.088}


def test_example1_and_bezier_and_demo_settings():
    one = load_spec(os.path.join(EXAMPLES, "example1.toml"))
    assert (one.redistribution.mode, one.redistribution.omega, one.mesh.initial) == \
        ("uniform", 800.0, "origin")
    bezier = load_spec(os.path.join(EXAMPLES, "bezier-remesh.toml"))
    assert bezier.flow.model == "static" and bezier.boundary is None
    net = bezier.surface.bezier
    assert (len(net), len(net[0])) == (9, 5)
    assert (bezier.redistribution.omega, bezier.flow.time_step, bezier.flow.steps) == \
        (1500.0, 3.125e-3, 150)
    demo = load_spec(os.path.join(EXAMPLES, "demo.toml"))
    assert demo.units == "m" and demo.redistribution.length == 1.0
    # Every length of Example 2 scaled by 10: gamma_3 (side 2) of the demo is 10 x gamma_3 of
    # Example 2.
    assert demo.boundary.sides[1].x == "10 - 0.5*(2*t-1)^2 + 0.5"


def test_defaults_and_polyline_sides(tmp_path):
    spec = load_text(tmp_path, BASE.replace('[truss]\ndiameter = 0.008\nwall = 0.001\n'
                                            'node_diameter = 0.02\ngroup_tolerance = 0.0005\n',
                                            ""))
    assert spec.boundary.sides[1].kind == "polyline"
    assert spec.boundary.sides[1].points == ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    assert spec.mesh.initial == "coons" and spec.flow.model == "mean-curvature"
    # Truss defaults are physical (20 mm tube, 2 mm wall, 50 mm node, 0.5 mm groups) in m.
    assert spec.truss.diameter == pytest.approx(0.02)
    assert spec.truss.wall == pytest.approx(0.002)
    assert spec.truss.node_diameter == pytest.approx(0.05)
    assert spec.truss.group_tolerance == pytest.approx(0.0005)
    no_units = load_text(tmp_path, edited('units = "m"\n', ""))
    assert no_units.units == "mm" and no_units.mm_per_unit == 1.0


def test_numbers_as_formulas_are_accepted(tmp_path):
    spec = load_text(tmp_path, edited('x = "0.05*(2*t-1)^2 - 0.05"', "x = 0"))
    assert spec.boundary.sides[0].x == "0.0"


# --------------------------------------------------------------------------- bad specs


def test_not_toml_names_line_and_column(tmp_path):
    message = error_of(tmp_path, edited("[mesh]\n", "[mesh\n"))
    line = BASE.splitlines().index("[mesh]") + 1
    assert "not valid TOML" in message and f"(at line {line}, column 6)" in message


def test_missing_file():
    with pytest.raises(SpecError, match="no such spec file"):
        load_spec("/nonexistent/spec.toml")


@pytest.mark.parametrize("old, new, words", [
    ("divisions = [11, 6]", "divisions = [0, 6]",
     "mesh.divisions must be two positive integers, got [0, 6]"),
    ("divisions = [11, 6]", "divisions = [-3, 6]", "mesh.divisions must be two positive"),
    ("divisions = [11, 6]", "divisions = [11]", "mesh.divisions must be two positive"),
    ("divisions = [11, 6]", "divisions = [11.5, 6]", "mesh.divisions must be two positive"),
    ("divisions = [11, 6]", 'divisions = "11x6"', "mesh.divisions must be two positive"),
    ("divisions = [11, 6]", "divisions = [5000, 6]", "at most 2000"),
    ("omega = 800", "omega = 0", "redistribution.omega must be above 0 and at most 1e+09, got 0"),
    ("omega = 800", "omega = -800", "redistribution.omega must be above 0 and at most 1e+09"),
    ("omega = 800", 'omega = "fast"', "redistribution.omega must be a finite number"),
    ("omega = 800", "omega = nan", "redistribution.omega must be a finite number above 0 and at "
                                   "most 1e+09, got nan"),
    ("omega = 800", "omega = inf", "redistribution.omega must be a finite number above 0 and at "
                                   "most 1e+09, got inf"),
    ("omega = 800", "omega = true", "redistribution.omega must be a finite number above 0 and "
                                    "at most 1e+09, got True"),
    ("length = 0.1", "length = 0", "redistribution.length must be from 1e-06 to 1000 m"),
    ("length = 0.1", "length = -0.1", "redistribution.length must be from 1e-06 to 1000 m"),
    ("length = 0.1", "length = -inf", "redistribution.length must be a finite number"),
    ("diameter = 0.008", "diameter = 0", "truss.diameter must be from 1e-06 to 1000 m, got 0"),
    ("diameter = 0.008", "diameter = -1", "truss.diameter must be from 1e-06 to 1000 m, got -1"),
    ("wall = 0.001", "wall = 0.004", "truss.wall must be less than half of truss.diameter"),
    ("node_diameter = 0.02", "node_diameter = 0.005", "truss.node_diameter"),
    ("group_tolerance = 0.0005", "group_tolerance = 0",
     "truss.group_tolerance must be above 0 and at most 1e+303 m, got 0"),
    ("time_step = 6.25e-3", "time_step = 0", "flow.time_step 0 must be a positive number"),
    ("time_step = 6.25e-3", "time_step = -1e-3", "flow.time_step -0.001 must be a positive number"),
    ("time_step = 6.25e-3", "time_step = 2.5", "flow.time_step 2.5 is dimensionless"),
    ("time_step = 6.25e-3", "time_step = nan", "flow.time_step must be a finite number"),
    ("steps = 40", "steps = 0", "flow.steps must be a whole number from 1 to 1e+06, got 0"),
    ("steps = 40", "steps = -5", "flow.steps must be a whole number from 1 to 1e+06, got -5"),
    ("steps = 40", "steps = 4.5", "flow.steps must be a whole number from 1 to 1e+06, got 4.5"),
    ('units = "m"', 'units = "inch"', "units must be one of mm, cm, m; got 'inch'"),
    ('pattern = "diamond"', 'pattern = "hexagon"',
     "mesh.pattern must be one of grid, diamond, grid-alternating; got 'hexagon'"),
    ('mode = "length"', 'mode = "fast"',
     "redistribution.mode must be one of none, uniform, length, length-start-mean, got "
     "'fast'"),
    ('topology = "disk"', 'topology = "torus"', "boundary.topology must be one of disk, annulus"),
    ('families = ["diagonals", "antidiagonals", "boundary"]', 'families = ["diagonals", "rows"]',
     "unknown family 'rows' for pattern 'diamond'; allowed: diagonals, antidiagonals, boundary"),
    ('families = ["diagonals", "antidiagonals", "boundary"]', 'families = ["diagonals", '
     '"diagonals"]', "lists a family twice"),
    ('families = ["diagonals", "antidiagonals", "boundary"]', "families = []",
     "redistribution.families is empty"),
    ('[truss]\n', '[truss]\nprofile = "I-beam"\n', "truss.profile must be one of tube, rod"),
    ("[flow]\n", '[flow]\nmodel = "gravity"\n', "flow.model must be one of mean-curvature, static"),
    ("[flow]\n", '[flow]\nmethod = "magic"\n', "flow.method must be one of coupled, two-phase"),
    ("[flow]\n", "[flow]\nrefine = 4\n", 'flow.refine is only used with flow.method = "two-phase"'),
    ("[flow]\n", "[flow]\ntolerance = -1\n", "flow.tolerance must be from 0 to 0.5, got -1"),
    ('[mesh]\n', '[mesh]\ninitial = "random"\n', "mesh.initial must be one of coons, origin"),
    ('name = "small"', 'name = "a/b"', "name must be letters, digits"),
    ("range = [0, 1]", "range = [1, 0]", "boundary.sides[1].range must be two finite numbers"),
    ("range = [0, 1]", "range = [0, nan]", "boundary.sides[1].range must be two finite numbers"),
    ("points = [[0, 0, 0], [1, 0, 0]]", "points = [[0, 0, 0]]",
     "boundary.sides[2].points must be at least two [x, y, z] points"),
    ("points = [[0, 0, 0], [1, 0, 0]]", "points = [[0, 0], [1, 0, 0]]",
     "boundary.sides[2].points must be at least two [x, y, z] points"),
    ('z = "0.25*sin(pi*t)"', 'z = "__import__(\'os\').system(\'true\')"', "boundary.sides[1].z"),
    ('z = "0.25*sin(pi*t)"', 'z = "0.25*sin(pi*t"', "boundary.sides[1].z"),
    ('z = "0.25*sin(pi*t)"', 'z = "sqrt(t - 0.5)"', "not finite at t = 0"),
    ('z = "0.25*sin(pi*t)"', 'z = ""', "boundary.sides[1].z must be a formula in t"),
])
def test_bad_values_name_the_key(tmp_path, old, new, words):
    assert words in error_of(tmp_path, edited(old, new))


@pytest.mark.parametrize("old, new, words", [
    ('name = "small"', 'name = "small"\ncolour = "red"',
     "unknown key `colour`; allowed keys in the top level: name, description, units"),
    ("[mesh]\n", "[mesh]\nsize = 3\n",
     "unknown key `mesh.size`; allowed keys in [mesh]: "
     "divisions, pattern, initial, spacing, lattice"),
    ("[flow]\n", "[flow]\ntau = 3\n", "unknown key `flow.tau`; allowed keys in [flow]: model"),
    ("[redistribution]\n", "[redistribution]\nspeed = 3\n",
     "unknown key `redistribution.speed`; allowed keys in [redistribution]: mode, omega"),
    ("[truss]\n", "[truss]\nmaterial = 3\n", "unknown key `truss.material`; allowed keys"),
    ('topology = "disk"', 'topology = "disk"\nsmooth = true', "unknown key `boundary.smooth`"),
    ('x = "0.05*(2*t-1)^2 - 0.05"', 'x = "0.05*(2*t-1)^2 - 0.05"\nw = "t"',
     "unknown key `boundary.sides[1].w`; allowed keys in [boundary.sides[1]]: x, y, z, range"),
    ("points = [[0, 0, 0], [1, 0, 0]]", "points = [[0, 0, 0], [1, 0, 0]]\nrange = [0, 1]",
     "unknown key `boundary.sides[2].range`; allowed keys in [boundary.sides[2]]: points, name"),
])
def test_unknown_keys_list_the_allowed_ones(tmp_path, old, new, words):
    assert words in error_of(tmp_path, edited(old, new))


@pytest.mark.parametrize("old, words", [
    ("divisions = [11, 6]\n", "missing required key `mesh.divisions`"),
    ("omega = 800\n", "missing required key `redistribution.omega`"),
    ("length = 0.1\n", "missing required key `redistribution.length`"),
    ('y = "t"\n', "missing required key `boundary.sides[1].y`"),
    ("range = [0, 1]\n", "missing required key `boundary.sides[1].range`"),
])
def test_missing_required_keys(tmp_path, old, words):
    assert words in error_of(tmp_path, edited(old, ""))


def test_structural_errors(tmp_path):
    no_boundary = BASE[:BASE.index("[boundary]")] + BASE[BASE.index("[mesh]"):]
    assert "missing required key `boundary`" in error_of(tmp_path, no_boundary)
    no_mesh = edited("[mesh]\ndivisions = [11, 6]\npattern = \"diamond\"\n", "")
    assert "missing required key `mesh`" in error_of(tmp_path, no_mesh)
    three_sides = BASE.replace("[[boundary.sides]]\npoints = [[0, 1, 0], [1, 1, 0]]\n\n", "")
    assert "a disk of 3 sides is laid out by member length; give mesh.spacing" in \
        error_of(tmp_path, three_sides)
    two_sides = three_sides.replace("[[boundary.sides]]\npoints = [[0, 0, 0], [1, 0, 0]]\n\n",
                                    "")
    assert "boundary.sides: a disk needs 3 to 8 sides, got 2" in error_of(tmp_path, two_sides)
    top_mesh = "mesh = 3\n" + no_mesh
    assert "`mesh` must be a table" in error_of(tmp_path, top_mesh)
    uniform_with_length = edited('mode = "length"', 'mode = "uniform"')
    assert 'redistribution.length is only used with mode = "length"' in \
        error_of(tmp_path, uniform_with_length)
    none_with_omega = edited('mode = "length"', 'mode = "none"')
    assert 'redistribution.omega is not used with mode = "none"' in \
        error_of(tmp_path, none_with_omega)
    rod_with_wall = edited("[truss]\n", '[truss]\nprofile = "rod"\n')
    assert 'truss.wall is only used with profile = "tube"' in error_of(tmp_path, rod_with_wall)
    two_phase_without_mode = BASE.replace('mode = "length"\nomega = 800\nlength = 0.1\n', "") \
        .replace("[flow]\n", '[flow]\nmethod = "two-phase"\n')
    assert 'flow.method = "two-phase" remeshes along curves' in \
        error_of(tmp_path, two_phase_without_mode)
    static_without_surface = edited("[flow]\n", '[flow]\nmodel = "static"\n')
    assert "needs a [surface] table" in error_of(tmp_path, static_without_surface)
    surface_with_flow = BASE + '[surface]\nbezier = [[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]]\n'
    assert '[surface] is only used with flow.model = "static"' in \
        error_of(tmp_path, surface_with_flow)


STATIC = """\
name = "static"
[surface]
{surface}
[mesh]
divisions = [8, 4]
[flow]
model = "static"
time_step = 3.125e-3
steps = 10
[redistribution]
mode = "uniform"
omega = 1500
"""


def test_static_surface_checks(tmp_path):
    good = load_text(tmp_path, STATIC.format(
        surface="bezier = [[[0,0,0],[1,0,0.2]],[[0,1,0],[1,1,0.1]]]"))
    assert good.surface.kind == "bezier" and good.mesh.pattern == "grid"
    ragged = STATIC.format(surface="bezier = [[[0,0,0],[1,0,0]],[[0,1,0]]]")
    assert "at least 2 rows of at least 2" in error_of(tmp_path, ragged)
    uneven = STATIC.format(surface="bezier = [[[0,0,0],[1,0,0],[2,0,0]],[[0,1,0],[1,1,0]]]")
    assert "rows must have the same number of points, got [3, 2]" in error_of(tmp_path, uneven)
    both = STATIC.format(surface='bezier = [[[0,0,0],[1,0,0]],[[0,1,0],[1,1,0]]]\nfile = "a.obj"')
    assert "exactly one of" in error_of(tmp_path, both)
    missing = STATIC.format(surface='file = "nothere.obj"')
    assert "surface.file 'nothere.obj': no such file" in error_of(tmp_path, missing)
    wrong_kind = STATIC.format(surface='file = "shell.dwg"')
    assert "surface.file must end in one of .obj, .off, .ply, .stl, .step, .stp" in \
        error_of(tmp_path, wrong_kind)
    (tmp_path / "shell.obj").write_text("v 0 0 0\n")
    relative = load_text(tmp_path, STATIC.format(surface='file = "shell.obj"'))
    assert relative.surface.file == str(tmp_path / "shell.obj") and relative.surface.kind == "mesh"
    static_with_boundary = STATIC.format(surface='file = "shell.obj"') + \
        BASE[BASE.index("[boundary]"):BASE.index("[mesh]")]
    assert "[boundary] is not used with flow.model" in error_of(tmp_path, static_with_boundary)
    two_phase = STATIC.format(surface='file = "shell.obj"').replace(
        'model = "static"', 'model = "static"\nmethod = "two-phase"')
    assert 'flow.method = "two-phase" runs a flow first' in error_of(tmp_path, two_phase)


def test_annulus_needs_two_rings(tmp_path):
    rings = """\
[boundary]
topology = "annulus"
[[boundary.sides]]
x = "cos(t)"
y = "sin(t)"
z = "0"
range = [0, 6.283185307179586]
{second}
[mesh]
divisions = [24, 4]
"""
    second = '[[boundary.sides]]\nx = "2*cos(t)"\ny = "2*sin(t)"\nz = "0.5"\nrange = [0, 7]'
    spec = load_text(tmp_path, rings.format(second=second))
    assert spec.boundary.topology == "annulus" and spec.mesh.pattern == "annulus"
    assert spec.redistribution.mode == "none"
    assert "an annulus needs 2 closed rings, got 1" in error_of(tmp_path,
                                                               rings.format(second=""))
    grid = rings.format(second=second).replace("[mesh]\n", '[mesh]\npattern = "grid"\n')
    assert "mesh.pattern must be one of annulus; got 'grid'" in error_of(tmp_path, grid)


def test_no_value_is_ever_evaluated_as_python(tmp_path):
    marker = tmp_path / "pwned"
    text = edited('z = "0.25*sin(pi*t)"',
                  f'z = "__import__(\'os\').system(\'touch {marker}\')"')
    error_of(tmp_path, text)
    assert not marker.exists()
    assert math.isfinite(load_text(tmp_path, BASE).flow.time_step)
