"""`solve` with an [analysis] table: the report section and files, and bad input as one line
`error: ...` with exit code 2."""

import json
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"

SPEC = """\
name = "vault"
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
divisions = [4, 4]
pattern = "grid"
[flow]
steps = 20
[truss]
profile = "tube"
diameter = 0.05
wall = 0.004
node_diameter = 0.15
[analysis]
"""


def solve(tmp_path, analysis, out=True):
    spec = tmp_path / "vault.toml"
    spec.write_text(SPEC + analysis)
    command = [PYTHON, "-m", "TrussWorkbench", "solve", str(spec), "--quiet"]
    command += ["--out", str(tmp_path / "out")] if out else ["--report", str(tmp_path / "r.json")]
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=120)


def test_solve_writes_the_analysis_section_and_files(tmp_path):
    done = solve(tmp_path, 'area_load = 1.0\nsupports = "pinned"\n')
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "out" / "vault-report.json").read_text())
    analysis = report["analysis"]
    assert analysis["reaction_total"] == pytest.approx(analysis["load_total"], rel=1e-9)
    # 1 kN/m^2 on the surface area plus the tubes' weight
    assert analysis["loads"]["area_load"] == pytest.approx(report["surface"]["area"], rel=1e-9)
    # no point loads: their total is 0, not the "-0.0" of a negated zero sum
    assert '"point_loads": 0.0' in (tmp_path / "out" / "vault-report.json").read_text()
    assert analysis["supports"] == "pinned" and analysis["max_deflection"] > 0
    assert (tmp_path / "out" / "vault-analysis.csv").exists()
    assert (tmp_path / "out" / "vault-analysis.png").exists()
    assert "analysis (frame, rigid joints): max deflection" in done.stdout


@pytest.mark.parametrize("analysis, message", [
    ('material = "S999"', "analysis.material must be one of S235, S275, S355, aluminium, custom"),
    ('material = "custom"\nE = 200000', 'analysis.material = "custom" needs analysis.G'),
    ('area_load = "1"', "analysis.area_load must be a finite number from -10000 to 10000 kN/m^2, "
                           "got '1'"),
    ("support_nodes = [-1]", "analysis.support_nodes must be a list of node numbers"),
    ("point_loads = [[3, 0, 0]]", "analysis.point_loads must be rows [node, fx, fy, fz]"),
    ("load_factor = 0", "analysis.load_factor must be from 0.001 to 1000, got 0"),
    ('joints = "welded"', "analysis.joints must be one of rigid, pinned"),
    ("loads = 1", "unknown key `analysis.loads`; allowed keys in [analysis]: material"),
    # past the spec check, found against the patch before the form finding
    ("self_weight = false\npoint_loads = [[0, 0, 0, -10]]",
     "vault: every load acts on a supported node, so the members carry nothing"),
    ("self_weight = false", "vault: no load; set self_weight, an area_load, snow, pressure, "
                            "temperature or point loads"),
    ("support_nodes = [999]", "vault: support node 999 does not exist; nodes are 0 to 24"),
    ("point_loads = [[99, 0, 0, -1]]", "node 99 does not exist; nodes are 0 to 24"),
    # found by the structural check after the form finding
    ('joints = "pinned"\nsupport_nodes = [0, 4]',
     "vault is a mechanism with pinned joints: some nodes can move without resistance"),
])
def test_bad_analysis_input_is_one_line_and_exit_2(tmp_path, analysis, message):
    done = solve(tmp_path, analysis + "\n", out=False)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines
    assert not (tmp_path / "r.json").exists()


@pytest.mark.parametrize("analysis", ["support_nodes = [999]",
                                      "self_weight = false\npoint_loads = [[0, 0, 0, -10]]"])
def test_node_and_load_errors_come_before_the_form_finding(tmp_path, analysis):
    """A million flow steps would take minutes: the error comes at once."""
    spec = tmp_path / "vault.toml"
    spec.write_text(SPEC.replace("steps = 20", "steps = 1000000") + analysis + "\n")
    for command in (["solve", str(spec), "--quiet"],
                    ["run", str(spec), "--out", str(tmp_path / "out"), "--quiet"]):
        done = subprocess.run([PYTHON, "-m", "TrussWorkbench", *command], cwd=ROOT,
                              capture_output=True, text=True, timeout=60)
        assert done.returncode == 2 and done.stderr.startswith("error: vault: "), done.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("example, mesh", [
    ("triangle.toml", None), ("pentagon.toml", None), ("ring.toml", None),
    # the vault above, four-sided, laid out by spacing instead of divisions
    (None, 'spacing = 1.0\npattern = "grid"'),
])
def test_an_outline_laid_out_by_spacing_takes_an_analysis(tmp_path, example, mesh):
    """[analysis] beside mesh.spacing (issue 22 item 1): the pre-check used to build the patch
    without the spacing ("a disk of 3 sides needs mesh.spacing = L"; exit 1 on four sides)."""
    if example:
        with open(os.path.join(ROOT, "examples", example)) as stream:
            text = stream.read().replace("steps = 800", "steps = 30")
    else:
        text = SPEC.replace("[analysis]\n", "").replace(
            'divisions = [4, 4]\npattern = "grid"', mesh)
    spec = tmp_path / "outline.toml"
    spec.write_text(text + "\n[analysis]\narea_load = 1.0\nsupport_nodes = [0, 1, 2]\n")
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "solve", str(spec), "--quiet"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    analysis = json.loads(done.stdout)["analysis"]
    assert analysis["support_nodes"] == 3
    assert analysis["reaction_total"] == pytest.approx(analysis["load_total"], rel=1e-6)
