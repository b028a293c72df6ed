"""A smooth closed outline (issue 16): one closed curve used as one loop or cut into sides.

Truths: a flat disk's minimal surface is the plane, so the truss area equals the shoelace area
of its boundary nodes (all on the circle) and approaches pi R^2 as the members shorten (the
inscribed polygon: below pi R^2, by O(h^2)); an ellipse x = 6 cos t, y = 4 sin t cut into 4
arcs of equal length from its start has its corners at the ends of its axes (symmetry), into 6
arcs at (6, 0), (-6, 0) and four points of equal arc between them.
"""

import os

import numpy as np
import pytest

from TrussWorkbench.core.layouts.boundary import formula_side
from TrussWorkbench.core.errors import SpecError
from TrussWorkbench.core.layouts.loop_patch import loop_patch
from TrussWorkbench.core.mesh.loops import split_closed_side
from TrussWorkbench.core.layouts.outline_patch import smallest_angles
from TrussWorkbench.core.pipeline import build_sides, solve_spec
from TrussWorkbench.spec import load_spec, parse_spec

OUTLINES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data",
                        "outlines")
R = 6.0


def face_areas(V, F):
    P = V[F]
    return 0.5 * np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1)


def shoelace(points):
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def circle():
    return formula_side(f"{R}*cos(t)", f"{R}*sin(t)", "0", (0.0, 2 * np.pi), name="circle")


@pytest.fixture(scope="module", params=["circle_loop", "ellipse_4", "ellipse_6"])
def solved(request):
    spec = load_spec(os.path.join(OUTLINES, f"{request.param}.toml"))
    return request.param, spec, solve_spec(spec)


def test_the_prescribed_members_are_exact_and_no_triangle_is_a_sliver(solved):
    name, spec, solution = solved
    rows = {row["name"]: row for row in solution.report["families"]}
    for family in spec.redistribution.families:
        assert rows[family]["members"] > 40, (name, rows[family])
        assert rows[family]["max_rel_dev"] < 1e-9, (name, rows[family])
        assert abs(rows[family]["mean"] - 1.0) < 1e-9
    assert smallest_angles(solution.V, solution.F).min() >= 15.0, name


def test_the_flat_disk_is_its_boundary_polygon(solved):
    name, _, solution = solved
    V = solution.V
    assert np.abs(V[:, 2]).max() < 1e-9, name
    boundary = solution.patch.families["boundary"]
    loop = np.concatenate([curve.vertices[:-1] if not curve.closed else curve.vertices
                           for curve in boundary])
    area = face_areas(V, solution.F).sum()
    assert abs(area / shoelace(V[loop]) - 1.0) < 1e-9, name
    if name == "circle_loop":
        assert len(boundary) == 1 and boundary[0].closed
        # the inscribed polygon of 1 m chords: below pi R^2, measured 0.48 % below
        assert 0.0 < 1.0 - area / (np.pi * R * R) < 0.01
        assert np.allclose(np.linalg.norm(V[loop, :2], axis=1), R, rtol=1e-9)


def test_the_one_loop_area_converges_like_h_squared():
    errors = []
    for spacing in (1.0, 0.5, 0.25):
        patch = loop_patch([circle()], spacing)
        errors.append(1.0 - face_areas(patch.mesh.V, patch.mesh.F).sum() / (np.pi * R * R))
    # measured 4.8e-3, 1.6e-3, 3.6e-4: each halving at least halves the error
    assert all(e > 0 for e in errors)
    assert errors[1] < 0.5 * errors[0] and errors[2] < 0.5 * errors[1], errors


def ellipse():
    return formula_side("6*cos(t)", "4*sin(t)", "0", (0.0, 2 * np.pi), name="ellipse")


def test_an_ellipse_cut_into_four_has_its_corners_at_the_axes():
    sides = split_closed_side(ellipse(), 4)
    step = ellipse().length / 4096            # the sampling of the curve: one table step
    corners = np.array([side.start for side in sides])
    assert np.allclose(corners, [[6, 0, 0], [0, 4, 0], [-6, 0, 0], [0, -4, 0]], atol=step)
    lengths = np.array([side.length for side in sides])
    assert np.allclose(lengths, ellipse().length / 4, atol=2 * step)


def test_an_ellipse_cut_into_six_has_equal_arcs_from_its_start():
    sides = split_closed_side(ellipse(), 6)
    step = ellipse().length / 4096
    lengths = np.array([side.length for side in sides])
    assert np.allclose(lengths, ellipse().length / 6, atol=2 * step)
    assert np.allclose(sides[0].start, [6, 0, 0], atol=1e-12)
    assert np.allclose(sides[3].start, [-6, 0, 0], atol=step)
    # mirror symmetry about the x axis: corner 2 mirrors corner 6, corner 3 mirrors corner 5
    assert np.allclose(sides[1].start * [1, -1, 1], sides[5].start, atol=step)
    assert np.allclose(sides[2].start * [1, -1, 1], sides[4].start, atol=step)


def test_the_spec_cuts_the_curve_as_the_core_does():
    spec = load_spec(os.path.join(OUTLINES, "ellipse_6.toml"))
    sides = build_sides(spec.boundary)
    expected = split_closed_side(ellipse(), 6)
    assert len(sides) == 6
    for got, want in zip(sides, expected):
        assert np.array_equal(got.start, want.start)


BASE = {"units": "m", "mesh": {"spacing": 1.0, "pattern": "diamond"},
        "boundary": {"split": 1, "sides": [{"x": "6*cos(t)", "y": "6*sin(t)", "z": "0",
                                            "range": [0, 6.283185307179586]}]}}


def spec_with(boundary=None, mesh=None):
    data = {key: dict(value) for key, value in BASE.items() if isinstance(value, dict)}
    data["units"] = "m"
    data["boundary"].update(boundary or {})
    data["mesh"].update(mesh or {})
    return data


@pytest.mark.parametrize("boundary, mesh, words", [
    ({"split": 2}, None, "boundary.split must be 1"),
    ({"split": True}, None, "boundary.split must be 1"),
    ({"split": 4, "sides": BASE["boundary"]["sides"] * 2}, None, "exactly one"),
    ({"split": None}, None, None),
    (None, {"spacing": None, "divisions": [4, 4]}, "a closed curve is laid out by member"),
])
def test_bad_splits_are_refused_in_one_line(boundary, mesh, words):
    data = spec_with(boundary, mesh)
    for table in (data["boundary"], data["mesh"]):
        for key in [k for k, v in table.items() if v is None]:
            del table[key]
    with pytest.raises(SpecError) as error:
        parse_spec(data, where="t.toml")
    message = str(error.value)
    assert "\n" not in message
    assert (words or "one side must be a closed curve") in message, message


def test_an_open_curve_with_split_is_refused_naming_the_gap():
    data = spec_with({"sides": [{"x": "6*cos(t)", "y": "6*sin(t)", "z": "0",
                                 "range": [0, 3.0]}]})
    spec = parse_spec(data, where="t.toml")
    with pytest.raises(Exception) as error:
        build_sides(spec.boundary)
    assert "is not closed" in str(error.value) and "boundary.split" in str(error.value)


def test_the_grid_on_one_loop_is_exact():
    from dataclasses import replace
    spec = load_spec(os.path.join(OUTLINES, "circle_loop.toml"))
    spec = replace(spec, mesh=replace(spec.mesh, pattern="grid"),
                   redistribution=replace(spec.redistribution, families=("rows", "columns")))
    solution = solve_spec(spec)
    rows = {row["name"]: row for row in solution.report["families"]}
    for family in ("rows", "columns"):
        assert rows[family]["members"] > 40
        assert rows[family]["max_rel_dev"] < 1e-9, rows[family]
    assert smallest_angles(solution.V, solution.F).min() >= 15.0
    area = face_areas(solution.V, solution.F).sum()
    assert 0.0 < 1.0 - area / (np.pi * R * R) < 0.01
