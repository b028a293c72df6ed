"""Each [analysis], [economy], [truss], [flow] and [redistribution] input declared once (issue
21 item 1; issue 22 items 5 and 7): `solve` and `run` refuse the same values with the same line
naming the spec key; the objects refuse an extreme property with its name in Status; the
pressure load gives the same numbers through both commands and survives a saved and reopened
document; an Economy whose bad input is set back says OK again."""

import json
import math

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench import cli  # noqa: E402
from TrussWorkbench.document import run as run_document  # noqa: E402
from TrussWorkbench.core.errors import TrussError  # noqa: E402
from TrussWorkbench.spec import load_spec  # noqa: E402

# A 4 m x 4 m vault rising 1 m, 6 x 6, mode none, both tables.
SPEC = """name = "vault"
units = "m"
[boundary]
[[boundary.sides]]
points = [[0, 0, 0], [4, 0, 0]]
[[boundary.sides]]
points = [[4, 0, 0], [4, 2, 1], [4, 4, 0]]
[[boundary.sides]]
points = [[4, 4, 0], [0, 4, 0]]
[[boundary.sides]]
points = [[0, 4, 0], [0, 2, 1], [0, 0, 0]]
[mesh]
divisions = [6, 6]
[flow]
steps = {steps}
[redistribution]
{redistribution}
[truss]
diameter = {diameter}
wall = 0.004
node_diameter = 0.12
group_tolerance = 0.005
[analysis]
area_load = 0.5
pressure = {pressure}
load_factor = {load_factor}
buckling_factor = {buckling_factor}
[economy]
max_groups = {max_groups}
tolerance = {tolerance}
max_shape_change = {max_shape_change}
"""
GOOD = {"redistribution": 'mode = "none"', "steps": "40", "diameter": "0.05", "pressure": "-0.7",
        "load_factor": "1.5",
        "buckling_factor": "1.0",
        "max_groups": '"auto"', "tolerance": "0.0025", "max_shape_change": "0.005"}


def spec_file(folder, **changes):
    path = folder / "vault.toml"
    path.write_text(SPEC.format(**dict(GOOD, **changes)))
    return path


@pytest.mark.parametrize("key, value, message", [
    ("buckling_factor", "101", "analysis.buckling_factor must be from 0.01 to 100, got 101"),
    ("load_factor", "2000", "analysis.load_factor must be from 0.001 to 1000, got 2000"),
    ("pressure", "1e306", "analysis.pressure must be from -10000 to 10000 kN/m^2, got 1e+306"),
    ("pressure", "nan", "analysis.pressure must be a finite number from -10000 to 10000 "
                        "kN/m^2, got nan"),
    ("max_groups", "200000", 'economy.max_groups must be "auto" or a whole number from 1 to '
                             "100000, got 200000"),
    ("tolerance", "1e-300", "economy.tolerance must be from 1e-06 to 100 m, got 1e-300"),
    ("max_shape_change", "1e300", "economy.max_shape_change must be from 0 to 1000 m, got "
                                  "1e+300"),
    ("max_shape_change", "-inf", "economy.max_shape_change must be a finite number from 0 to "
                                 "1000 m, got -inf"),
    ("diameter", "1e300", "truss.diameter must be from 1e-06 to 1000 m, got 1e+300"),
    ("steps", "-1", "flow.steps must be a whole number from 1 to 1e+06, got -1"),
    ("steps", "nan", "flow.steps must be a whole number from 1 to 1e+06, got nan"),
    ("redistribution", 'mode = "uniform"\nomega = inf', "redistribution.omega must be a finite "
                                                     "number above 0 and at most 1e+09, got inf"),
    ("redistribution", 'mode = "length"\nomega = 800\nlength = 2000',
     "redistribution.length must be from 1e-06 to 1000 m, got 2000"),
])
def test_solve_and_run_refuse_alike(tmp_path, capsys, key, value, message):
    path = spec_file(tmp_path, **{key: value})
    lines = {}
    for command in ("solve", "run"):
        out = tmp_path / command
        assert cli.main([command, str(path), "--out", str(out), "--quiet"]) == 2, command
        lines[command] = capsys.readouterr().err.strip().splitlines()
        assert not out.exists() or not any(out.iterdir()), command     # nothing written
    assert lines["solve"] == lines["run"] == [f"error: vault.toml: {message}"]


@pytest.fixture(scope="module")
def vault(tmp_path_factory):
    """The good spec through `solve --out` and `run`: (run's files, run's report, solve's)."""
    folder = tmp_path_factory.mktemp("inputs")
    path = spec_file(folder)
    assert cli.main(["solve", str(path), "--out", str(folder / "solve"), "--quiet"]) == 0
    files, report = run_document.run_spec(load_spec(str(path)), str(folder / "run"))
    solved = json.loads((folder / "solve" / "vault-report.json").read_text())
    return files, report, solved


def test_the_pressure_is_the_same_through_solve_and_run(vault):
    _, run, solve = vault
    for key in ("load_total", "reaction_total", "max_deflection", "max_utilisation"):
        assert run["analysis"][key] == pytest.approx(solve["analysis"][key], rel=1e-9), key
    loads = run["analysis"]["loads"]
    # a uniform pressure's resultant is p times the outline's vector area, here (0, 0, 16 m^2)
    # (the two tents trace the same triangle in the yz plane in opposite directions): the
    # suction of -0.7 kN/m^2 lifts 11.2 kN whatever the curved surface between
    assert loads["pressure"] == pytest.approx(-0.7 * 16.0, rel=1e-9)
    assert loads["area_load"] == pytest.approx(0.5 * loads["loaded_area"], rel=1e-9)
    # and the 49 solid steel spheres of 120 mm (7850 x 9.81 x pi 0.12^3 / 6 = 69.68 N each)
    assert loads["node_weight"] == pytest.approx(49 * 7850 * 9.81 * math.pi * 0.12 ** 3 / 6e3,
                                                 rel=1e-9)
    factored = 1.5 * (loads["self_weight"] + loads["area_load"] + loads["pressure"]
                      + loads["node_weight"])
    assert run["analysis"]["load_total"] == pytest.approx(factored, rel=1e-9)


@pytest.fixture
def reopened(vault):
    doc = FreeCAD.openDocument(vault[0]["document"])
    yield doc
    FreeCAD.closeDocument(doc.Name)


def test_the_saved_document_keeps_the_pressure(reopened, vault):
    check = reopened.getObject("StructuralCheck")
    assert check.Pressure == -0.7 and check.isValid()
    check.touch()
    reopened.recompute()
    assert check.isValid(), check.Status
    assert check.LoadTotal == pytest.approx(vault[1]["analysis"]["load_total"], rel=1e-9)


@pytest.mark.parametrize("prop, value, message", [
    ("AreaLoad", 1e300, "AreaLoad must be from -10000 to 10000 kN/m^2, got 1e+300"),
    ("Pressure", -math.inf, "Pressure must be a finite number from -10000 to 10000 kN/m^2, "
                            "got -inf"),
    ("YoungsModulus", 1e-300, "YoungsModulus must be 0 (not given) or from 1 to 1e+07 MPa, got "
                              "1e-300"),
    ("Density", -1.0, "Density must be from 0 to 100000 kg/m^3, got -1.0"),
])
def test_an_extreme_property_is_refused_by_name(reopened, prop, value, message):
    check = reopened.getObject("StructuralCheck")
    setattr(check, prop, value)
    reopened.recompute()
    assert not check.isValid()
    assert check.Status == f"Error: {check.Label}: {message}"
    assert math.isfinite(check.MaxDeflection.Value)      # the last good result is kept


@pytest.mark.parametrize("prop, value, message", [
    ("Diameter", 1e300, "Diameter must be from 0.001 to 1e+06 mm, got 1e+300"),
    ("GroupTolerance", 0.0, "GroupTolerance must be above 0 and at most 1e+306 mm, got 0.0"),
])
def test_a_truss_property_is_refused_by_name_as_the_spec_key_is(reopened, prop, value,
                                                               message):
    truss = reopened.getObject("Truss")
    setattr(truss, prop, value)
    reopened.recompute()
    assert not truss.isValid()
    assert truss.Status == f"Error: {truss.Label}: {message}"


@pytest.mark.parametrize("prop, value, message", [
    ("Steps", -1, "Steps must be a whole number 0 (the start, unsolved) or from 1 to 1e+06, "
                  "got -1"),
    ("Refine", 1, "Refine must be a whole number from 2 to 16, got 1"),
    ("TimeStep", 50.0, "TimeStep 50 is dimensionless (geometry scaled to unit size) and must be "
                       "at most 1; the paper uses 6.25e-3"),
    ("Omega", 1e300, "Omega must be 0 (no redistribution) or above 0 and at most 1e+09, got "
                     "1e+300"),
    ("Length", 1e300, "Length must be 0 (not given) or from 0.001 to 1e+06 mm, got "
                      "1e+300"),
])
def test_a_flow_property_is_refused_by_name_as_the_spec_key_is(reopened, prop, value, message):
    form = reopened.getObject("FormFinding")
    setattr(form, prop, value)
    reopened.recompute()
    assert not form.isValid()
    assert form.Status == f"Error: {form.Label}: {message}"


def test_an_economy_input_set_back_says_ok_again(reopened):
    economy = reopened.getObject("Economy")
    good = economy.Status
    assert good.startswith("OK: ")
    economy.Tolerance = 0.0
    reopened.recompute()
    assert economy.Status == ("Error: Economy: Tolerance must be from 0.001 to 100000 mm, got "
                              "0.0")
    economy.Tolerance = 2.5
    reopened.recompute()
    assert economy.isValid() and economy.Status == good


def test_make_refuses_what_the_spec_refuses(reopened):
    truss = reopened.getObject("Truss")
    count = len(reopened.Objects)
    with pytest.raises(TrussError, match="make_structural_check: buckling_factor must be from "
                                         "0.01 to 100, got 101"):
        tw.make_structural_check(truss, buckling_factor=101)
    with pytest.raises(TrussError, match="make_structural_check: unknown keyword 'wind'"):
        tw.make_structural_check(truss, wind=1.0)
    with pytest.raises(TrussError, match="make_economy: max_shape_change must be a finite"):
        tw.make_economy(reopened.getObject("FormFinding"), max_shape_change=math.nan)
    with pytest.raises(TrussError, match="make_truss: node_diameter must be from 0.001 to "
                                         r"1e\+06 mm, got 2000000.0"):
        tw.make_truss(reopened.getObject("Economy"), node_diameter=2e6)
    patch = reopened.getObject("Patch")
    with pytest.raises(TrussError, match="make_form_finding: tolerance must be from 0 to 0.5, "
                                         "got 0.6"):
        tw.make_form_finding(patch, tolerance=0.6)
    with pytest.raises(TrussError, match="make_form_finding: unknown keyword 'stepz'"):
        tw.make_form_finding(patch, stepz=10)
    assert len(reopened.Objects) == count


def test_the_en1990_combinations_are_the_same_through_solve_and_run(tmp_path):
    """combinations = "EN1990" with snow and a temperature (issue 23 item 4): `solve --out`
    and `run` list the same combinations with the same numbers; the document keeps the rule
    and refuses a psi_0 above 1 by its property (a constrained one)."""
    path = spec_file(tmp_path, load_factor="1.0")
    path.write_text(path.read_text().replace(
        "[economy]", 'combinations = "EN1990"\nsnow = 0.8\ntemperature = 25\n[economy]'))
    assert cli.main(["solve", str(path), "--out", str(tmp_path / "solve"), "--quiet"]) == 0
    files, run = run_document.run_spec(load_spec(str(path)), str(tmp_path / "run"))
    solve = json.loads((tmp_path / "solve" / "vault-report.json").read_text())
    run, solve = run["analysis"], solve["analysis"]
    assert run["combination_rule"] == "EN1990"
    assert run["governing_combination"] == solve["governing_combination"]
    names = [c["name"] for c in run["combinations"]]
    assert names == [c["name"] for c in solve["combinations"]]
    assert "ULS: 1.35 G + 1.5 S_half_x + 0.9 W + 0.9 T" in names and \
        "SLS: G + S + 0.6 W + 0.6 T" in names
    for mine, theirs in zip(run["combinations"], solve["combinations"]):
        for key in ("max_utilisation", "max_deflection", "critical_load_factor"):
            assert mine[key] == pytest.approx(theirs[key], rel=1e-9), (mine["name"], key)
    doc = FreeCAD.openDocument(files["document"])
    try:
        check = doc.getObject("StructuralCheck")
        assert check.CombinationRule == "EN1990" and check.Snow == 0.8
        assert check.GoverningCombination == run["governing_combination"]
        assert len(check.CombinationResults) == len(names)
        check.Psi0Snow = 2.0
        doc.recompute()
        assert check.Status == f"Error: {check.Label}: Psi0Snow must be from 0 to 1, got 2.0"
    finally:
        FreeCAD.closeDocument(doc.Name)
