"""Inputs that must fail at once with exit 2 and one line (issue 10), beyond the table rows of
docs/troubleshooting.md (tests/core/test_bad_inputs.py runs those): a spec that is a device or
a FIFO (it ate memory or hung), the problem-size limits and the pole check on their own."""

import os

import numpy as np
import pytest

from TrussWorkbench.core.layouts import expressions, limits
from TrussWorkbench.core.errors import ExpressionError, TrussError
from TrussWorkbench.fabrication.members import check_sizes

from test_cli_solve import ROOT, run_cli


@pytest.mark.parametrize("kind", ["device", "fifo", "folder"])
def test_a_spec_that_is_not_a_regular_file_is_refused_at_once(tmp_path, kind):
    if kind == "device":
        path = "/dev/zero"
    elif kind == "fifo":
        path = str(tmp_path / "spec.toml")
        os.mkfifo(path)          # no writer ever comes: opening it for reading would block
    else:
        path = str(tmp_path)
    done = run_cli("solve", path, "--quiet")
    assert done.returncode == 2, done.stderr
    what = "a folder" if kind == "folder" else "not a regular file (a device, FIFO or socket)"
    assert done.stderr.splitlines() == [f"error: {path} is {what}; give a spec file (.toml)"]


def test_problem_size_estimates_by_hand():
    # a 10 x 10 grid has 11 * 11 vertices; the diamond lattice at most twice that
    assert limits.patch_vertices((10, 10), "grid") == 121
    assert limits.patch_vertices((10, 10), "diamond") == 242
    facts = limits.check_problem_size((100, 100), "grid", 800)
    assert facts == {"vertices": 10201, "bytes": 10201 * 4000,
                     "seconds": pytest.approx(10201 * 800 * 4e-6)}
    # 706 x 706 fits (707^2 = 499,849), 707 x 707 does not (708^2 = 501,264)
    limits.check_problem_size((706, 706), "grid", 1, tolerance=1e-6)
    with pytest.raises(TrussError, match="make about 501,264 vertices"):
        limits.check_problem_size((707, 707), "grid", 1)
    # the time limit holds without a tolerance only
    with pytest.raises(TrussError, match="would take at least"):
        limits.check_problem_size((300, 300), "grid", 1_000_000)
    limits.check_problem_size((300, 300), "grid", 1_000_000, tolerance=1e-7)


def test_the_shared_fabrication_check():
    check_sizes("tube", 80.0, 5.0, 200.0)                     # mm
    check_sizes("rod", 0.08, None, 0.2, mm_per_unit=1000.0, units="m")
    with pytest.raises(TrussError, match=r"truss.node_diameter \(80\) must be larger than "
                                         r"truss.diameter \(80\)"):
        check_sizes("tube", 80.0, 5.0, 80.0)
    with pytest.raises(TrussError, match="Diameter = 1e-300 mm is outside 0.001 mm"):
        check_sizes("rod", 1e-300, None, 1.0, keys={"diameter": "Diameter", "wall": "Wall",
                                                    "node_diameter": "NodeDiameter"})
    with pytest.raises(TrussError, match="truss.wall must be less than half of truss.diameter"):
        check_sizes("tube", 10.0, 5.0, 20.0)


def test_a_pole_between_samples_is_found_and_smooth_formulas_pass():
    pole = expressions.compile_expression("0.001/(t - 0.3001)")
    with pytest.raises(ExpressionError, match="a pole between t = 0.300049 and t = 0.300293"):
        expressions.check_no_pole(pole, (0, 1))
    for text in ("t^100", "exp(10*t)", "1e6*(t - 0.5)^3", "sin(40*pi*t)", "0*t", "tan(pi*t/2)"):
        expressions.check_no_pole(expressions.compile_expression(text), (0, 1))
    with pytest.raises(ExpressionError, match="'#' not allowed"):
        expressions.compile_expression("0.1*sin(pi*t) # *0 + 5")
    assert np.isfinite(expressions.compile_expression("t")(np.array([0.5]))).all()


@pytest.mark.parametrize("text, near", [
    ("1/((t-0.3)*(t-0.3))", 0.3),            # even: no sign change between the samples
    ("0.001*t*(1 - t)/((t - 0.3)^2)", 0.3),  # zero at both ends, so the side still closes
    ("1e-9/(t - 0.3001)^2", 0.3001),          # 0.38 at the nearest sample: below any ratio
    ("1 + 1e-9/(t - 0.3001)", 0.3001),        # odd, but no sign change and no large value
    ("1/sqrt(abs(t - 0.7001))", 0.7001),      # order 1/2
    ("log(abs(t - 0.7001))", 0.7001),         # a logarithm grows without bound too
])
def test_a_pole_that_keeps_its_sign_is_found(text, near):
    """The samples step over these (0.3 and 0.3001 are no multiple of 1/4096): the first
    test, a sign change between large values, misses them; they were a side that "crosses
    itself" 3e13 away or, with a small coefficient, a solved truss with a spike (the pole
    sits between two samples whatever the coefficient: it is refused as a pole)."""
    with pytest.raises(ExpressionError, match=rf"a pole near t = {near} \(its values grow "
                                              "without bound between the sample points"):
        expressions.check_no_pole(expressions.compile_expression(text), (0, 1))


@pytest.mark.parametrize("text", [
    "1/((t - 0.3)^2 + 1e-18)",      # a peak of 1e18, 1e-9 wide: finite, refined to its top
    "1/(abs(t - 0.3) + 1e-3)",      # a kink at the top of a peak of 1000
    "exp(-1e6*(t - 0.3)^2)",        # narrower than ten samples
    "sin(1/(t - 0.3001))",          # wild but bounded
    "sin(3000*t)",                  # 955 peaks, each refined
    "1e6*(t - 0.5)^3", "0.25*sin(pi*t)", "sqrt(t)", "abs(t - 0.5)",
])
def test_bounded_peaks_pass(text):
    expressions.check_no_pole(expressions.compile_expression(text), (0, 1))


def test_a_pole_hit_by_the_refinement_is_named():
    """1/(t - 1/3)^2 on [0, 1]: 1/3 is no sample, the refinement around it comes within
    round-off and meets the infinite value itself or its growth; either way a pole."""
    with pytest.raises(ExpressionError, match=r"pole"):
        expressions.check_no_pole(expressions.compile_expression("1/(t - 1/3)^2"), (0, 1))


def test_a_spacing_far_too_fine_is_refused_before_the_lattice_is_laid(tmp_path):
    """The pentagon's arches span about 13 m: a 0.1 mm spacing would lay about 1.7e10 cells
    (refined 3 times for two-phase), so the advice is the spacing that fits 500,000 vertices,
    given by hand as 0.1 mm x sqrt(vertices / 500,000)."""
    with open(os.path.join(ROOT, "examples", "pentagon.toml")) as stream:
        text = stream.read()
    assert "spacing = 1.0 " in text
    spec = tmp_path / "fine.toml"
    spec.write_text(text.replace("spacing = 1.0 ", "spacing = 0.0001 "))
    done = run_cli("solve", str(spec), "--quiet")
    assert done.returncode == 2, done.stderr
    [line] = done.stderr.splitlines()
    assert line.startswith("error: mesh.spacing 0.0001 (about "), line
    vertices = int(line.split("make about ")[1].split(" vertices")[0].replace(",", ""))
    advised = float(line.split("use mesh.spacing of at least about ")[1].split(" ")[0])
    assert advised == pytest.approx(1e-4 * np.sqrt(vertices / limits.MAX_VERTICES), rel=2e-3)


def _numeric_keys(node, path=()):
    """Paths to every number in a parsed spec (list positions included)."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _numeric_keys(value, path + (key,))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield from _numeric_keys(value, path + (index,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path


def _every_numeric_key_spec():
    import tomllib
    with open(os.path.join(ROOT, "examples", "example2.toml"), "rb") as stream:
        data = tomllib.load(stream)
    data["boundary"]["tolerance"] = 1e-6
    data["analysis"] = {"material": "custom", "E": 210000.0, "G": 81000.0, "density": 7850.0,
                        "fy": 355.0, "support_nodes": [0, 1], "area_load": 1.0,
                        "point_loads": [[40, 0.0, 0.0, -1.0]], "load_factor": 1.5,
                        "buckling_factor": 1.0, "gamma_M0": 1.0, "gamma_M1": 1.1,
                        "threads": 1}
    data["economy"] = {"max_groups": 8, "tolerance": 0.001, "max_shape_change": 0.01}
    return data


SPEC_WITH_EVERY_TABLE = _every_numeric_key_spec()
NUMERIC_KEYS = list(_numeric_keys(SPEC_WITH_EVERY_TABLE))


@pytest.mark.parametrize("sign", [1, -1])
@pytest.mark.parametrize("path", NUMERIC_KEYS, ids=[".".join(map(str, p)) for p in NUMERIC_KEYS])
def test_an_integer_beyond_the_float_range_in_any_numeric_key(path, sign):
    """1 and 400 zeros, written as digits, in each number of a spec with every table (38):
    refused before the solve with one readable line.  analysis.support_nodes raised
    OverflowError (exit 1), economy.max_groups was taken (exit 0), and mesh.divisions,
    ranges and point loads repeated all 401 digits in the message."""
    import copy
    from TrussWorkbench.analysis.spec_table import check_before_solve
    from TrussWorkbench.spec import parse_spec
    data = copy.deepcopy(SPEC_WITH_EVERY_TABLE)
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = sign * 10 ** 400
    with pytest.raises(TrussError) as refused:
        check_before_solve(parse_spec(data, where="big.toml"))
    message = str(refused.value)
    assert message.startswith("big.toml: ") and "\n" not in message
    assert "0" * 25 not in message, message
