"""Minimal surfaces against Surface Evolver (issue 13), in one run: the paper's Example 2 and the
skew quadrilateral (corners (0,0,0), (1,0,0.4), (1,1,0), (0,1,0.4), straight sides) on grids
of 1089, 4225 and 16641 vertices.  Area error against Evolver's converged areas (quadratic
elements and Richardson extrapolation, 9+ digits: issue 13), wall and cpu seconds, both
programs; with ``--flow`` also the paper's mean curvature flow at 1089 vertices (the issue's
settings: tau 0.01, at most 3000 steps, tolerance 1e-13).

Surface Evolver (Debian ``evolver-nox``, the binary ``evolver``) starts from the square of two
triangles (diagonal from the first corner to the third, like this lattice's) and refines it 5,
6 or 7 times; at every level ``g 5`` and ``hessian_seek``, at the end ``g 5`` and ``hessian``
until the area repeats to 15 digits.  Its boundary vertices of Example 2's curved sides sit at
equal parameter (t = y), this patch's at equal arc length: the lattices are alike, not equal.
Without ``evolver`` on PATH its rows are skipped with a message.

Usage: /usr/bin/python3 benchmarks/bench_minimal.py [--quick] [--flow]
"""

import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

import common
from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side, polyline_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.solvers.minimal_surface import MinimalSurfaceSolver
from TrussWorkbench.core.mesh.operators import total_area
from TrussWorkbench.core.layouts.patch import grid_patch

REFERENCE = {"Example 2": 1.1472259689, "skew quad": 1.0514819764}
CELLS = (32, 64, 128)                  # 1089, 4225, 16641 vertices
SKEW = [(0, 0, 0), (1, 0, 0.4), (1, 1, 0), (0, 1, 0.4)]

EVOLVER_FILES = {
    "Example 2": """\
boundary 1 parameters 1
x1: 0.05*(2*p1-1)^2 - 0.05
x2: p1
x3: 0.25*sin(pi*p1)
boundary 2 parameters 1
x1: 1 - 0.05*(2*p1-1)^2 + 0.05
x2: p1
x3: 0.25*sin(pi*p1)
vertices
1 0 boundary 1 fixed
2 1 boundary 1 fixed
3 0 boundary 2 fixed
4 1 boundary 2 fixed
edges
1 1 3 fixed
2 3 4 boundary 2 fixed
3 4 2 fixed
4 2 1 boundary 1 fixed
5 1 4
faces
1 1 2 -5
2 5 3 4
""",
    "skew quad": """\
vertices
1 0 0 0 fixed
2 1 0 0.4 fixed
3 1 1 0 fixed
4 0 1 0.4 fixed
edges
1 1 2 fixed
2 2 3 fixed
3 3 4 fixed
4 4 1 fixed
5 1 3
faces
1 1 2 -5
2 5 3 4
"""}


def sides(name):
    if name == "Example 2":
        return chain_sides([
            formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", name="gamma_1"),
            formula_side("t", "0", "0", name="gamma_2"),
            formula_side("1 - 0.05*(2*t-1)^2 + 0.05", "t", "0.25*sin(pi*t)", name="gamma_3"),
            formula_side("t", "1", "0", name="gamma_4")])
    corners = np.array(SKEW, dtype=float)
    return chain_sides([polyline_side(np.array([corners[k], corners[(k + 1) % 4]]))
                        for k in range(4)])


def smallest_angle(V, F):
    worst = 180.0
    for k in range(3):
        a, b = V[F[:, (k + 1) % 3]] - V[F[:, k]], V[F[:, (k + 2) % 3]] - V[F[:, k]]
        cosine = np.einsum("ij,ij->i", a, b) / np.linalg.norm(a, axis=1) / \
            np.linalg.norm(b, axis=1)
        worst = min(worst, float(np.degrees(np.arccos(np.clip(cosine, -1, 1))).min()))
    return worst


def ours(name, cells):
    """(vertices, relative area error, wall s, cpu s, iterations, smallest angle)."""
    patch = grid_patch(sides(name), (cells, cells))
    wall, cpu, result = common.timed(lambda: MinimalSurfaceSolver(patch).solve())
    assert result.converged, result.warnings
    area = total_area(result.V, result.F)
    return (len(result.V), area / REFERENCE[name] - 1, wall, cpu, result.steps,
            smallest_angle(result.V, result.F))


def flow(name, cells, steps=3000):
    """The paper's flow (the issue's settings) -> (vertices, error, wall s, steps)."""
    patch = grid_patch(sides(name), (cells, cells))
    settings = FlowSettings(time_step=0.01, steps=steps, tolerance=1e-13)
    started = time.perf_counter()
    result = FlowSolver(patch, None, settings).run()
    return (len(result.V), total_area(result.V, result.F) / REFERENCE[name] - 1,
            time.perf_counter() - started, result.steps)


def evolver_script(levels):
    level = "r\ng 5\nhessian_seek\n"
    return ("g 5\nhessian_seek\n" + level * levels + "g 5\n"
            + "hessian\nprintf \"AREA %.15g\\n\", total_area\n" * 4
            + "printf \"VERTICES %d\\n\", vertex_count\nq\nq\n")


def evolver(name, levels, folder):
    """(vertices, relative area error, wall s, cpu s, area change of the last hessian)."""
    path = os.path.join(folder, f"{name.replace(' ', '_')}.fe")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(EVOLVER_FILES[name])
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run(["evolver", path], input=evolver_script(levels), text=True,
                          capture_output=True, timeout=600)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    areas = [float(a) for a in re.findall(r"AREA ([-0-9.e+]+)", done.stdout)]
    vertices = re.findall(r"VERTICES (\d+)", done.stdout)
    if not areas or not vertices:
        raise RuntimeError(f"evolver gave no area: {done.stdout[-500:]}{done.stderr[-500:]}")
    return (int(vertices[-1]), areas[-1] / REFERENCE[name] - 1, wall, cpu,
            abs(areas[-1] - areas[-2]) / areas[-1])


def main(cells=CELLS, with_flow=False):
    print(f"# Minimal surfaces against Surface Evolver ({common.machine()})")
    have_evolver = shutil.which("evolver") is not None
    if not have_evolver:
        print("evolver is not on PATH (Debian: apt-get install evolver-nox): its rows are "
              "skipped")
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for name in REFERENCE:
            for k in cells:
                n, error, wall, cpu, iterations, angle = ours(name, k)
                rows.append([name, n, "TrussWorkbench Newton", f"{error:+.3e}", f"{wall:.3f}",
                             f"{cpu:.3f}", f"{iterations} iterations, smallest angle "
                             f"{angle:.1f} deg"])
                if have_evolver:
                    levels = int(round(np.log2(k)))
                    n, error, wall, cpu, change = evolver(name, levels, folder)
                    rows.append([name, n, "Surface Evolver", f"{error:+.3e}", f"{wall:.3f}",
                                 f"{cpu:.3f}", f"{levels} refinements, last hessian changed "
                                 f"the area by {change:.1e}"])
            if with_flow:
                n, error, wall, steps = flow(name, cells[0])
                rows.append([name, n, "TrussWorkbench flow (tau 0.01)", f"{error:+.3e}",
                             f"{wall:.3f}", "", f"{steps} steps"])
    common.table(["boundary", "vertices", "program", "area error", "seconds (wall)",
                  "(cpu)", "notes"], rows)


if __name__ == "__main__":
    main(CELLS[:2] if "--quick" in sys.argv else CELLS, with_flow="--flow" in sys.argv)
