"""A mode whose target comes from the start geometry: "length-start-mean" prescribes the mean
member length of the curve network on the Coons start (core/catalog.py row, the formula in
core/layouts/network.mean_member_length; core/pipeline.prescribed_length resolves it for both
paths).  Checked by hand on flat rectangles, and against mode "length" given that length."""

import json

import pytest

from TrussWorkbench.cli import main
from TrussWorkbench.core import catalog
from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.core.layouts.boundary import formula_side
from TrussWorkbench.core.layouts.network import mean_member_length, network_from_patch
from TrussWorkbench.core.layouts.patch import grid_patch
from TrussWorkbench.core.pipeline import solve_spec
from TrussWorkbench.spec import parse_spec


def rectangle(a, b):
    corners = [("0", f"{b}*t"), (f"{a}*t", f"{b}"), (f"{a}", f"{b}*(1-t)"), (f"{a}*(1-t)", "0")]
    return [(x, y, "0") for x, y in corners]


def rectangle_patch(a, b, divisions):
    sides = [formula_side(*xyz, (0, 1), f"side {k + 1}") for k, xyz in enumerate(rectangle(a, b))]
    return grid_patch(sides, divisions, "coons")


def test_mean_member_length_by_hand():
    """A 3 x 1 rectangle in 3 x 4 cells (3 across from side 1 at x = 0 to side 3 at x = 3, 4
    along side 1), rows + columns + boundary: its Coons start is the even grid, whose
    axis-parallel edges are the network's members, each counted once although the boundary
    family shares them: 5 x 3 = 15 of length 1 and 4 x 4 = 16 of length 0.25, mean 19/31.
    The perimeter alone: 2 x 3 of length 1 and 2 x 4 of 0.25, mean 8/14."""
    patch = rectangle_patch(3.0, 1.0, (3, 4))
    network = network_from_patch(patch, ["rows", "columns", "boundary"])
    assert mean_member_length(patch.mesh.V, network) == pytest.approx(19 / 31, rel=1e-14)
    boundary = network_from_patch(patch, ["boundary"])
    assert mean_member_length(patch.mesh.V, boundary) == pytest.approx(8 / 14, rel=1e-14)


# the 2 x 1 rectangle of rectangle(2, 1), in 4 x 4 cells; write_spec adds the mode's lines
SPEC = "\n".join(['name = "start-mean"', 'units = "m"'] + [
    f'[[boundary.sides]]\nx = "{x}"\ny = "{y}"\nz = "{z}"\nrange = [0, 1]'
    for x, y, z in rectangle(2, 1)] + [
    "[mesh]", "divisions = [4, 4]", "[flow]", "steps = 200", "[redistribution]", "omega = 800",
    'families = ["rows", "columns", "boundary"]']) + "\n"


def write_spec(tmp_path, name, redistribution):
    path = tmp_path / f"{name}.toml"
    path.write_text(SPEC.replace("[redistribution]", "[redistribution]\n" + redistribution)
                    .replace('name = "start-mean"', f'name = "{name}"'))
    return path


def test_the_start_mean_is_the_length_mode_at_that_length(tmp_path, capsys):
    """2 x 1 in 4 x 4 cells: 20 members of 0.5 and 20 of 0.25 on rows, columns and the
    boundary, so the start's mean is 0.375, exactly.  Through the command line, the report of
    mode length-start-mean is the report of mode length with length = 0.375."""
    reports = {}
    for name, lines in (("mean", 'mode = "length-start-mean"'),
                        ("given", 'mode = "length"\nlength = 0.375')):
        out = tmp_path / f"{name}.json"
        assert main(["solve", str(write_spec(tmp_path, name, lines)), "--report", str(out),
                     "--quiet"]) == 0
        reports[name] = json.loads(out.read_text())
    mean, given = reports["mean"], reports["given"]
    # the side curves are only made uniform (eq. 32): no target on the boundary family
    assert [f["target"] for f in mean["families"]] == [0.375, 0.375, None]
    for key in ("families", "members", "surface"):
        assert mean[key] == given[key]
    assert mean["solver"]["steps"] == given["solver"]["steps"] == 200


def test_the_start_mean_takes_no_length_and_needs_a_network(tmp_path):
    sides = [{"x": x, "y": y, "z": z, "range": [0, 1]} for x, y, z in rectangle(2, 1)]
    data = {"boundary": {"sides": sides}, "mesh": {"divisions": [4, 4]},
            "redistribution": {"mode": "length-start-mean", "omega": 800, "length": 0.3}}
    with pytest.raises(SpecError, match='redistribution.length is only used with mode = '
                                        '"length"'):
        parse_spec(data, "t.toml")
    del data["redistribution"]["length"]
    spec = parse_spec(data, "t.toml")
    assert spec.redistribution.length is None
    solution = solve_spec(spec)
    assert solution.target == 0.375
    assert catalog.MODES["length-start-mean"].curves
