"""Mode length-start-mean through `run` (the FreeCAD objects): the FormFinding resolves the
target from its Coons start with the same core call as `solve` (pipeline.prescribed_length),
stores it (TargetLength) and the report gives it: 0.375 m on the 2 m x 1 m rectangle in 4 x 4
cells (20 members of 0.5 m and 20 of 0.25 m on rows, columns and the boundary)."""

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

ensure_freecad()

from TrussWorkbench.core.pipeline import solve_spec  # noqa: E402
from TrussWorkbench.spec import load_spec  # noqa: E402
from spec_runs import run_report  # noqa: E402  (tests/freecad/spec_runs.py)

SIDES = [("0", "t"), ("2*t", "1"), ("2", "1-t"), ("2*(1-t)", "0")]
SPEC = "\n".join(['name = "start-mean"', 'units = "m"'] + [
    f'[[boundary.sides]]\nx = "{x}"\ny = "{y}"\nz = "0"\nrange = [0, 1]' for x, y in SIDES] + [
    "[mesh]", "divisions = [4, 4]", "[flow]", "steps = 200", "[redistribution]",
    'mode = "length-start-mean"', "omega = 800",
    'families = ["rows", "columns", "boundary"]']) + "\n"


def test_run_resolves_the_start_mean_like_solve(tmp_path):
    path = tmp_path / "start-mean.toml"
    path.write_text(SPEC)
    report = run_report(path, tmp_path / "out", "start-mean")
    core = solve_spec(load_spec(str(path))).report
    assert [f["target"] for f in report["families"]] == \
        pytest.approx([0.375, 0.375, None], rel=1e-12)
    for a, b in zip(report["families"], core["families"]):
        assert (a["name"], a["members"], a["target"]) == (b["name"], b["members"], b["target"])
        assert a["mean"] == pytest.approx(b["mean"], rel=1e-9)
        assert a["max_rel_dev"] == pytest.approx(b["max_rel_dev"], abs=1e-9)
