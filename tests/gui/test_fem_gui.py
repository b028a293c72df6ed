"""Send to FEM in the real GUI (scripts/fem.py): on the demo's StructuralCheck it makes the FEM
Analysis of FreeCAD's own objects, FEM's active analysis, and the FEM workbench takes it up."""

import pytest

from gui_harness import run_demo_headless, run_gui


@pytest.fixture(scope="module")
def sent(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fem")
    run_demo_headless(folder)          # examples/demo.toml, [analysis] included
    rc, result, log = run_gui("fem.py", folder, timeout=180,
                              env={"TRUSS_DOCUMENT": str(folder / "run" / "demo.FCStd")})
    assert rc == 0, result.get("error", log[-2000:])
    return result


def test_send_to_fem_makes_the_active_analysis(sent):
    assert sent["active_on_check"] and not sent["active_on_truss"]
    group = sent["group"]
    assert group.count("Fem::FemMeshObject") == 1 and group.count("Fem::ConstraintFixed") == 1
    assert group.count("Fem::ConstraintForce") >= 1
    assert group.count("Fem::FemSolverObjectPython") == 1
    assert sent["invalid"] == []
    assert sent["active_analysis"] == sent["analysis"]
    assert sent["analyses_after_second"] == 1
    assert sent["dialogs"] == []


def test_the_fem_workbench_takes_it_up(sent):
    assert sent["workbench"] == "FemWorkbench"
    assert sent["active_in_fem"] is not None
    assert any(sent["fem_commands_active"].values()), sent["fem_commands_active"]


def test_femtools_solve_it_in_the_gui(sent):
    if "solved" not in sent:
        pytest.skip("CalculiX (ccx) is not installed here (Debian 13 has no calculix-ccx)")
    solved = sent["solved"]
    assert solved["result_type"] == "Fem::FemResultObjectPython"
    assert solved["deflection_ratio"] == pytest.approx(1.0, abs=0.05)
    assert solved["axial_relative_p95"] <= 0.05
