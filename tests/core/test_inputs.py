"""Inputs declared once (core/inputs.py): every numeric input of [analysis], [economy], [truss],
[flow] and [redistribution] has
a finite range; its extreme values (0, negative, 1e-300, 1e300, inf, NaN) are accepted only
inside it and refused otherwise with one line that names the key; a length's range is in mm
whatever the spec's unit; and the normal pressure's nodal loads against hand computations."""

import math

import numpy as np
import pytest

from TrussWorkbench.analysis.check import INPUTS as ANALYSIS, AnalysisSettings
from TrussWorkbench.analysis.loads import normal_pressure, total_loads
from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.core.inputs import InputError, by_key, check_value, read_table
from TrussWorkbench.economy.spec_table import INPUTS as ECONOMY
from TrussWorkbench.core.flow_inputs import INPUTS as FLOW, REDISTRIBUTION_INPUTS as REDISTRIBUTION
from TrussWorkbench.fabrication.spec_table import INPUTS as TRUSS
from TrussWorkbench.spec import parse_spec

EXTREMES = (0, 0.0, -1.0, 1e-300, -1e-300, 1e300, -1e300, math.inf, -math.inf, math.nan)
NUMERIC = [inp for inp in ANALYSIS + ECONOMY + TRUSS + FLOW + REDISTRIBUTION
           if inp.kind in ("number", "length", "integer", "groups")]


@pytest.mark.parametrize("inp", NUMERIC, ids=lambda inp: inp.key)
def test_every_numeric_input_has_a_finite_range(inp):
    assert inp.low is not None and inp.high is not None
    assert math.isfinite(inp.low) and math.isfinite(inp.high) and inp.low < inp.high


@pytest.mark.parametrize("inp", NUMERIC, ids=lambda inp: inp.key)
@pytest.mark.parametrize("value", EXTREMES, ids=repr)
def test_extreme_values_pass_only_inside_the_range(inp, value):
    name = f"table.{inp.key}"
    inside = (math.isfinite(value)
              and (value > inp.low if inp.open_low else value >= inp.low)
              and value <= inp.high
              and (inp.kind not in ("integer", "groups") or value == int(value)))
    given = inp.unset is not None and value == inp.unset
    if inside or given:
        result = check_value(inp, value, name)
        # a number's "not given" reads as None, an integer's (steps 0: the start) as itself
        assert result == (None if given and inp.kind == "number" else value)
    else:
        with pytest.raises(InputError) as error:
            check_value(inp, value, name)
        message = str(error.value)
        assert message.startswith(f"{name} must be ") and "\n" not in message
        assert message.endswith(f"got {value!r}")


# the values issue 22 found passing `solve` and failing `run` or later, and their ranges
@pytest.mark.parametrize("table, key, value, message", [
    (ANALYSIS, "buckling_factor", 101, "must be from 0.01 to 100, got 101"),
    (ANALYSIS, "gamma_M1", 0.9, "must be from 1 to 2, got 0.9"),
    (ANALYSIS, "manufacture", "welded", "must be one of cold-formed, hot-finished, got 'welded'"),
    (ANALYSIS, "buckling_length", "auto", "must be one of global, member, got 'auto'"),
    (ANALYSIS, "load_factor", 2000, "must be from 0.001 to 1000, got 2000"),
    (ANALYSIS, "area_load", 1e306, "must be from -10000 to 10000 kN/m^2, got 1e+306"),
    (ANALYSIS, "E", 1e-300, "must be 0 (not given) or from 1 to 1e+07 MPa, got 1e-300"),
    (ANALYSIS, "threads", 65, "must be a whole number from 1 to 64, got 65"),
    (ECONOMY, "max_groups", 200000, 'must be "auto" or a whole number from 1 to 100000'),
    (ECONOMY, "max_groups", 2.5, '"auto" or a whole number from 1 to 100000, got 2.5'),
    (ECONOMY, "tolerance", 1e-300, "must be from 0.001 to 100000 mm, got 1e-300"),
    (ECONOMY, "max_shape_change", 1e300, "must be from 0 to 1e+06 mm, got 1e+300"),
    (TRUSS, "diameter", 1e-300, "must be from 0.001 to 1e+06 mm, got 1e-300"),
    (TRUSS, "wall", 0.0, "must be from 0.001 to 1e+06 mm, got 0.0"),
    (TRUSS, "group_tolerance", 0.0, "must be above 0 and at most 1e+306 mm, got 0.0"),
    (FLOW, "steps", -1, "must be a whole number 0 (the start, unsolved) or from 1 to 1e+06, "
                        "got -1"),
    (FLOW, "refine", 17, "must be a whole number from 2 to 16, got 17"),
    (FLOW, "tolerance", 0.6, "must be from 0 to 0.5, got 0.6"),
    (FLOW, "time_step", 1e300, "must be from 1e-09 to 1, got 1e+300"),
    (REDISTRIBUTION, "omega", -1.0, "must be 0 (no redistribution) or above 0 and at most 1e+09, "
                                    "got -1.0"),
    (REDISTRIBUTION, "length", 1e300, "must be 0 (not given) or from 0.001 to 1e+06 mm, "
                                      "got 1e+300"),
])
def test_the_values_found_are_refused(table, key, value, message):
    with pytest.raises(InputError) as error:
        check_value(by_key(table)[key], value, key)
    assert message in str(error.value)


def test_a_length_range_is_in_mm_and_shown_in_the_spec_unit():
    tolerance = by_key(ECONOMY)["tolerance"]
    assert check_value(tolerance, 0.0025, "economy.tolerance", scale=1000.0, unit="m") == 0.0025
    with pytest.raises(InputError, match=r"economy.tolerance must be from 1e-06 to 100 m, got "
                                         r"1e-07"):
        check_value(tolerance, 1e-7, "economy.tolerance", scale=1000.0, unit="m")
    # 5e-7 m is 0.0005 mm: below the micron although the number is above 1e-06 mm's "0.001"
    with pytest.raises(InputError):
        check_value(tolerance, 5e-7, "economy.tolerance", scale=1000.0, unit="m")


def test_the_spec_reader_names_the_file_and_the_key():
    with pytest.raises(SpecError, match=r"^demo.toml: analysis.buckling_factor must be from "
                                        r"0.01 to 100, got 101$"):
        read_table({"buckling_factor": 101}, ANALYSIS, "analysis", "demo.toml")
    with pytest.raises(SpecError, match="unknown key `analysis.wind`; allowed keys in "
                                        r"\[analysis\]: material, E"):
        read_table({"wind": 1.0}, ANALYSIS, "analysis", "demo.toml")
    settings = AnalysisSettings(**read_table({"pressure": -0.5}, ANALYSIS, "analysis", "x"))
    assert settings.pressure == -0.5 and settings.E is None and settings.load_factor == 1.0


BASE = {"units": "m", "mesh": {"divisions": [4, 4]},
        "boundary": {"sides": [{"points": [[0, 0, 0], [1, 0, 0]]},
                               {"points": [[1, 0, 0], [1, 1, 0]]},
                               {"points": [[1, 1, 0], [0, 1, 0]]},
                               {"points": [[0, 1, 0], [0, 0, 0]]}]}}


@pytest.mark.parametrize("table, body, message", [
    ("analysis", {"pressure": math.nan}, "analysis.pressure must be a finite number"),
    ("analysis", {"point_loads": [[3, 0, 0, 1e300]]}, "analysis.point_loads must be rows"),
    ("economy", {"max_shape_change": 1e300}, "economy.max_shape_change must be from 0 to 1000 m, "
                                             "got 1e+300"),
    ("truss", {"diameter": 1e300}, "truss.diameter must be from 1e-06 to 1000 m, got 1e+300"),
    ("flow", {"steps": -1}, "flow.steps must be a whole number from 1 to 1e+06, got -1"),
    ("flow", {"steps": 0}, "flow.steps must be a whole number from 1 to 1e+06, got 0"),
    ("flow", {"tolerance": math.inf}, "flow.tolerance must be a finite number from 0 to 0.5, "
                                      "got inf"),
    ("flow", {"time_step": 1e300}, "flow.time_step 1e+300 is dimensionless"),
    ("redistribution", {"mode": "uniform", "omega": math.inf}, "redistribution.omega must be a "
                       "finite number above 0 and at most 1e+09, got inf"),
    ("redistribution", {"mode": "length", "omega": 800, "length": 1e-300},
     "redistribution.length must be from 1e-06 to 1000 m, got 1e-300"),
    ("truss", {"node_diameter": math.inf}, "truss.node_diameter must be a finite number from "
                                           "1e-06 to 1000 m, got inf"),
    ("truss", {"wall": 1e-300}, "truss.wall must be from 1e-06 to 1000 m, got 1e-300"),
    ("truss", {"diameter": 2e-6}, "truss.wall (its default) must be from 1e-06 to 1000 m, got "
                                  "2e-07; give truss.wall"),
])
def test_a_spec_with_an_extreme_value_is_refused(table, body, message):
    with pytest.raises(SpecError) as error:
        parse_spec(dict(BASE, **{table: body}), where="x.toml")
    assert message in str(error.value)


def square_mesh(n, lift):
    """An n x n grid over the square [0, 2000] x [0, 1000] mm, z = lift(x, y), and its
    triangles (each quad split by one diagonal)."""
    x, y = np.meshgrid(np.linspace(0, 2000, n + 1), np.linspace(0, 1000, n + 1))
    V = np.column_stack([x.ravel(), y.ravel(), lift(x, y).ravel()])
    i = np.arange(n)
    a = (i[:, None] * (n + 1) + i[None, :]).ravel()
    F = np.vstack([np.column_stack([a, a + 1, a + n + 2]), np.column_stack([a, a + n + 2,
                                                                            a + n + 1])])
    return V, F


def test_pressure_on_a_tilted_plane_is_normal_to_it():
    """z = x over 2 m x 1 m: area 2 sqrt(2) m^2, upward normal (-1, 0, 1) / sqrt(2); 0.5 kN/m^2
    presses with sqrt(2) kN along -(that normal): (+1000, 0, -1000) N."""
    V, F = square_mesh(3, lambda x, y: x)
    for faces in (F, F[:, ::-1]):                  # either orientation of the triangles
        P = normal_pressure(V, faces, 0.5)
        np.testing.assert_allclose(P.sum(axis=0), [1000.0, 0.0, -1000.0], atol=1e-9)
    np.testing.assert_allclose(normal_pressure(V, F, -0.5).sum(axis=0), [-1000, 0, 1000],
                               atol=1e-9)


def test_pressure_on_a_vault_weighs_its_plan_area():
    """A curved surface over a plane outline: the area vectors sum to the outline's (0, 0,
    2 m^2), so 1 kN/m^2 of pressure is 2 kN down and nothing sideways, while the same area
    load, acting on the larger curved area, is more."""
    V, F = square_mesh(12, lambda x, y: 400 * np.sin(np.pi * x / 2000) * np.sin(np.pi * y / 1000))
    P = normal_pressure(V, F, 1.0)
    np.testing.assert_allclose(P.sum(axis=0), [0.0, 0.0, -2000.0], atol=1e-6)

    class Section:
        area = 100.0
    _, parts = total_loads(V, np.zeros((0, 2), dtype=np.int64), F, Section, None, False, 1.0,
                           (), 1.0, pressure=1.0)
    assert parts["pressure"] == pytest.approx(2.0, abs=1e-9)
    assert parts["area"] == pytest.approx(parts["area_m2"]) and parts["area_m2"] > 2.2


def test_a_spec_gives_no_unset_value_and_a_script_may_pass_numpy():
    """A spec leaves a key out instead (E = 0 is refused, density = 0 is weightless, as before
    the table); a document's or a script's 0 is the preset's; numpy numbers, bools and arrays
    from a script pass as Python's do."""
    table = by_key(ANALYSIS)
    with pytest.raises(InputError, match=r"^analysis.E must be from 1 to 1e\+07 MPa, got 0$"):
        check_value(table["E"], 0, "analysis.E", allow_unset=False)
    assert check_value(table["density"], 0, "analysis.density", allow_unset=False) == 0.0
    assert check_value(table["E"], 0, "YoungsModulus") is None
    assert check_value(table["density"], 0.0, "Density") is None
    assert check_value(table["threads"], np.int64(2), "threads") == 2
    assert check_value(table["self_weight"], np.bool_(False), "self_weight") is False
    assert check_value(table["support_nodes"], np.array([3, 1]), "support_nodes") == (3, 1)
    assert check_value(table["support_nodes"], range(2), "support_nodes") == (0, 1)
    assert check_value(table["point_loads"], np.array([[2, 0.0, 0.0, -5.0]]), "loads") == \
        ((2, 0.0, 0.0, -5.0),)
    with pytest.raises(InputError):
        check_value(table["threads"], np.bool_(True), "threads")
    settings = AnalysisSettings(**read_table({"density": 0.0, "material": "custom",
                                              "E": 70000, "G": 26000, "fy": 200}, ANALYSIS,
                                             "analysis", "x.toml"))
    assert settings.density == 0.0 and settings.material_object().density == 0.0
