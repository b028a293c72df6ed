"""The FEM hand-off (issue 25): `run` of the demo with [analysis] fem = true saves a FEM Analysis
of FreeCAD's own objects; reopened, FEM's femtools.ccxtools solves it (where CalculiX is
installed) within 5 % of the check's largest deflection and, at the 95th percentile, of its
axial forces; the refusals; `solve` says it builds none."""

import json
import os

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

import TrussWorkbench as tw  # noqa: E402
from TrussWorkbench import cli  # noqa: E402
from TrussWorkbench.analysis import calculix  # noqa: E402
from TrussWorkbench.core.errors import TrussError  # noqa: E402
from TrussWorkbench.document import fem_handoff  # noqa: E402
from TrussWorkbench.document import run as run_document  # noqa: E402
from TrussWorkbench.analysis.check import support_mask  # noqa: E402
from TrussWorkbench.analysis.sections import section_of_profile  # noqa: E402
from TrussWorkbench.objects.structural_check import (  # noqa: E402
    TYPE as CHECK_TYPE, check_of, settings_of, truss_geometry)
from TrussWorkbench.spec import load_spec  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NO_CCX = "CalculiX (ccx) is not installed here (Debian 13 has no calculix-ccx)"


def _fem_cannot_run_ccx():
    """Why FEM's CalculiX tools cannot run here, or "": ccx missing, or (FreeCAD 1.1) VTK's
    Python modules, which its femsolver/calculix/calculixtools.py imports, missing."""
    if calculix.ccx_path() is None:
        return NO_CCX
    fem_handoff.fem_modules()
    try:
        import femsolver.calculix.solver  # noqa: F401  (1.1: imports calculixtools, VTK)
    except ImportError as error:
        return f"FEM's CalculiX solver cannot be imported ({error}; tools/setup.sh installs " \
               "python3-vtk9 for it)"
    return ""


CANNOT_RUN_CCX = _fem_cannot_run_ccx()


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """The demo with fem = true through `run`: its files and report."""
    folder = tmp_path_factory.mktemp("fem")
    with open(os.path.join(ROOT, "examples", "demo.toml")) as stream:
        text = stream.read().replace('solver = "frame"', 'solver = "frame"\nfem = true')
    spec_path = folder / "demo.toml"
    spec_path.write_text(text)
    files, report = run_document.run_spec(load_spec(str(spec_path)), str(folder / "run"))
    return {"folder": folder, "spec": spec_path, "files": files, "report": report}


@pytest.fixture
def reopened(demo):
    fem_handoff.fem_modules()      # FEM's Python objects restore only with FEM importable
    doc = FreeCAD.openDocument(demo["files"]["document"])
    yield doc
    FreeCAD.closeDocument(doc.Name)


def _check(doc):
    return next(obj for obj in doc.Objects
                if getattr(getattr(obj, "Proxy", None), "Type", "") == CHECK_TYPE)


def test_run_reports_the_analysis_it_saved(demo):
    fem = demo["report"]["fem"]
    with open(demo["files"]["nodes"]) as stream:
        nodes = len(stream.read().splitlines()) - 1
    # 163 nodes, 438 members: 163 + 3 x 438 mesh nodes, 2 x 438 seg3 beams (B32R)
    assert nodes == 163 and fem["beam_elements"] == 2 * 438
    assert fem["mesh_nodes"] == nodes + 3 * 438
    assert fem["support_nodes"] == demo["report"]["analysis"]["support_nodes"]
    assert fem["loaded_nodes"] == nodes - fem["support_nodes"]
    assert 1 <= fem["load_groups"] <= fem["loaded_nodes"]
    # mesh, section, material, supports, the load groups, the solver
    assert fem["objects"] == 4 + fem["load_groups"] + 1
    saved = json.loads(open(demo["files"]["report"]).read())
    assert saved["fem"] == fem


def test_the_reopened_analysis_holds_the_check_model(reopened, demo):
    check = _check(reopened)
    analysis = fem_handoff.fem_analysis_of(check)
    assert analysis is not None and analysis.TypeId == "Fem::FemAnalysis"
    types = [obj.TypeId for obj in analysis.Group]
    assert types.count("Fem::FemMeshObject") == 1 and types.count("Fem::ConstraintFixed") == 1
    section = next(obj for obj in analysis.Group if hasattr(obj, "PipeDiameter"))
    assert section.SectionType == "Pipe" and section.PipeDiameter.Value == pytest.approx(60.0)
    assert section.PipeThickness.Value == pytest.approx(4.0)
    material = next(obj for obj in analysis.Group if hasattr(obj, "Material"))
    assert FreeCAD.Units.Quantity(material.Material["YoungsModulus"]).getValueAs("MPa") \
        == pytest.approx(210000.0)
    # the forces add up to the check's load on the free nodes (the supports' own go straight
    # into them); each group's nodes are within 0.5 % of its mean (load_groups)
    total = np.zeros(3)
    for force in (obj for obj in analysis.Group if obj.TypeId == "Fem::ConstraintForce"):
        value = force.Force if isinstance(force.Force, float) else force.Force.getValueAs("N")
        total += float(value) * np.array(force.DirectionVector)
    result = check_of(check)
    assert total == pytest.approx(result.loads[~result.supported].sum(axis=0), rel=1e-9)
    mesh = next(obj for obj in analysis.Group if obj.TypeId == "Fem::FemMeshObject")
    assert mesh.Shape.Name == f"{check.Name}FemMembers" and len(mesh.Shape.Shape.Edges) == 438


def test_a_second_hand_off_replaces_the_first(reopened):
    check = _check(reopened)
    before = len(reopened.Objects)
    analysis = tw.make_fem_analysis(check)
    assert len([o for o in reopened.Objects if o.TypeId == "Fem::FemAnalysis"]) == 1
    assert len(reopened.Objects) == before and fem_handoff.fem_analysis_of(check) == analysis


@pytest.mark.skipif(bool(CANNOT_RUN_CCX), reason=CANNOT_RUN_CCX)
def test_femtools_solve_it_as_the_check_does(reopened, tmp_path):
    check = _check(reopened)
    analysis = fem_handoff.fem_analysis_of(check)
    outcome = fem_handoff.solve(analysis, str(tmp_path))
    agreement = fem_handoff.agreement(check, outcome["result"])
    print({key: value for key, value in agreement.items() if key != "fem_axial"},
          f"{outcome['seconds']:.1f} s")
    assert agreement["deflection_ratio"] == pytest.approx(1.0, abs=0.05)
    assert agreement["axial_relative_p95"] <= 0.05
    assert agreement["axial_to_largest_p95"] <= 0.05


def test_refusals(doc):
    with pytest.raises(TrussError, match="is not a StructuralCheck"):
        tw.make_fem_analysis(doc.addObject("Part::Feature", "Box"))


def test_an_invalid_check_is_refused(reopened):
    check = _check(reopened)
    check.SupportNodes = [100000]
    reopened.recompute()
    assert not check.isValid()
    with pytest.raises(TrussError, match="has no valid results.*fix its inputs and recompute"):
        tw.make_fem_analysis(check)


def test_pinned_joints_are_refused(reopened):
    check = _check(reopened)
    check.Joints = "pinned"
    reopened.recompute()
    with pytest.raises(TrussError, match="pinned joints.*set Joints to rigid"):
        tw.make_fem_analysis(check)


def test_solve_accepts_the_key_and_says_run_builds_it(demo):
    out = demo["folder"] / "solve"
    assert cli.main(["solve", str(demo["spec"]), "--out", str(out), "--quiet"]) == 0
    report = json.loads((out / "demo-report.json").read_text())
    assert "fem" not in report
    assert any("FEM Analysis is built by `run` only" in w for w in report["warnings"])


FREECADCMD_SCRIPT = '''
import json, sys
sys.path.insert(0, {root!r})
code = 1
try:
    import FreeCAD
    import TrussWorkbench as tw
    from TrussWorkbench.document import fem_handoff
    doc = FreeCAD.openDocument({document!r})
    check = doc.getObject("StructuralCheck")
    analysis = tw.make_fem_analysis(check)        # replaces the one `run` saved
    out = {{"analyses": len([o for o in doc.Objects if o.TypeId == "Fem::FemAnalysis"]),
           "counts": fem_handoff.describe(analysis)}}
    if {solve!r}:
        outcome = fem_handoff.solve(analysis, {folder!r})
        agreement = fem_handoff.agreement(check, outcome["result"])
        out["deflection_ratio"] = agreement["deflection_ratio"]
        out["axial_relative_p95"] = agreement["axial_relative_p95"]
    with open({result!r}, "w") as stream:
        json.dump(out, stream)
    code = 0
except BaseException:
    import traceback
    traceback.print_exc()
finally:
    import os
    os._exit(code)       # freecadcmd exits 0 even when the script raises
'''


def test_in_a_freecadcmd_script(demo, tmp_path):
    import shutil
    import subprocess
    command = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    assert command, "freecadcmd is not installed (make setup)"
    result = tmp_path / "result.json"
    script = tmp_path / "fem_script.py"
    script.write_text(FREECADCMD_SCRIPT.format(
        root=ROOT, document=demo["files"]["document"], solve=not CANNOT_RUN_CCX,
        folder=str(tmp_path / "ccx"), result=str(result)))
    done = subprocess.run([command, str(script)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, (done.stdout + done.stderr)[-3000:]
    out = json.loads(result.read_text())
    assert out["analyses"] == 1 and out["counts"] == demo["report"]["fem"]
    if not CANNOT_RUN_CCX:
        assert out["deflection_ratio"] == pytest.approx(1.0, abs=0.05)
        assert out["axial_relative_p95"] <= 0.05


def test_pinned_supports_rods_and_a_pressure_in_many_directions(reopened, tmp_path):
    """Pinned supports (translations held, rotations free), a rod section and the pressure's
    loads along the surface normals (many directions, each an edge of the load directions):
    still the check's numbers."""
    check = _check(reopened)
    check.Supports, check.Pressure, check.AreaLoad = "pinned", 0.5, 0.0
    truss = check.Truss
    truss.Profile, truss.Diameter = "rod", 30.0
    reopened.recompute()
    assert check.isValid(), check.Status
    analysis = tw.make_fem_analysis(check)
    [support] = [o for o in analysis.Group if o.TypeId == "Fem::ConstraintDisplacement"]
    assert not support.xFree and not support.zFree and support.rotxFree and support.rotzFree
    section = next(obj for obj in analysis.Group if hasattr(obj, "CircDiameter"))
    assert section.SectionType == "Circular" and section.CircDiameter.Value == 30.0
    directions = reopened.getObject(f"{check.Name}FemLoadDirections")
    forces = [o for o in analysis.Group if o.TypeId == "Fem::ConstraintForce"]
    assert len(directions.Shape.Edges) > 10 and len(forces) >= len(directions.Shape.Edges)
    # every group along its load, not against it (Reversed where FEM reads the edge the other
    # way): the forces add up to the free nodes' loads
    result = check_of(check)
    total = sum(np.array(f.DirectionVector) * (f.Force if isinstance(f.Force, float)
                                               else f.Force.getValueAs("N").Value)
                for f in forces)
    expected = result.loads[~result.supported].sum(axis=0)
    assert total == pytest.approx(expected, abs=1e-6 * np.linalg.norm(expected))
    assert any(f.Reversed for f in forces) or all(f.DirectionVector.z < 0 for f in forces)
    if CANNOT_RUN_CCX:
        pytest.skip(CANNOT_RUN_CCX)
    # FEM's model is the project's CalculiX deck (solver = "calculix"); here the frame and
    # CalculiX's beams themselves differ by 10 % (30 mm rods), so FEM is held to the deck
    agreement = fem_handoff.agreement(check, fem_handoff.solve(analysis, str(tmp_path))["result"])
    V, E, F, truss = truss_geometry(check)
    settings = settings_of(check)
    deck = calculix.run_ccx(V, E, section_of_profile("rod", 30.0, 0.0),
                            settings.material_object(), support_mask(len(V), F, settings, "x"),
                            result.loads)
    deck_deflection = float(np.linalg.norm(deck.displacement, axis=1).max())
    print({key: value for key, value in agreement.items() if key != "fem_axial"},
          "deck", deck_deflection)
    assert agreement["max_deflection_fem"] == pytest.approx(deck_deflection, rel=0.005)
    # the same model: the same end displacements, so the same E A (du . t) / L, but for the
    # load groups, which move each node's load by up to 0.5 % (measured: 0.47 % of the largest)
    chord = V[E[:, 1]] - V[E[:, 0]]
    du = deck.displacement[E[:, 1]] - deck.displacement[E[:, 0]]
    deck_axial = settings.material_object().E * section_of_profile("rod", 30.0, 0.0).area \
        * np.einsum("ij,ij->i", du, chord) / np.einsum("ij,ij->i", chord, chord)
    difference = np.abs(agreement["fem_axial"] - deck_axial).max() / np.abs(deck_axial).max()
    print("axial difference to the deck", difference)
    assert difference <= 0.01
