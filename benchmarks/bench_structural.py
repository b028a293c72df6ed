"""Structural check speed: the built-in frame solver beside CalculiX on the same model.

    /usr/bin/python3 benchmarks/bench_structural.py [--refine 1 4 9] [--ccx-refine 1 4]
                                                    [--threads 1]

The model: Example 2's diamond lattice at 10 m span (refine 1: the demo's 163 nodes and 438
members; 4: 6501 members; 9: 32446), on its Coons surface, D60x4 S355 tubes, fixed boundary
nodes, 1 kN/m^2 plus self weight.  Per size: the frame's assembly + factorisation + solve and
the member checks (best of 3), the whole structural_check, and ccx (deck written directly,
B32R x 2 per member, OMP_NUM_THREADS=threads) with its agreement to the frame.
Goal: 6501 members in under 2 s.  Prints numbers, asserts nothing about time.
``--sizes 30 60 100 140 [--joints pinned]``: the check's size estimate (analysis/size.py) beside
the peak memory and time measured in a fresh process per grid.
"""

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

from TrussWorkbench.analysis import calculix  # noqa: E402
from TrussWorkbench.analysis.check import AnalysisSettings, structural_check, support_mask  # noqa: E402,E501
from TrussWorkbench.analysis.design import member_checks  # noqa: E402
from TrussWorkbench.analysis.frame import FrameSolver  # noqa: E402
from TrussWorkbench.analysis.loads import total_loads  # noqa: E402
from TrussWorkbench.analysis.sections import Section  # noqa: E402

TUBE = Section(60.0, 4.0)
SETTINGS = AnalysisSettings(material="S355", area_load=1.0)


def model(refine):
    """(V mm, E, F) of Example 2's lattice refined ``refine`` times, 10 m span."""
    patch = common.example2_patch(refine)
    return np.asarray(patch.mesh.V) * 10000.0, patch.mesh.edges, patch.mesh.F


def best_of(function, repeat=3):
    best, result = float("inf"), None
    for _ in range(repeat):
        started = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - started)
    return best, result


def main(refines=(1, 4, 9), ccx_refines=(1, 4), threads=1):
    material = SETTINGS.material_object()
    print(f"{'members':>8} {'nodes':>6} {'frame s':>8} {'check s':>8} {'ccx s':>8} "
          f"{'axial max diff':>14} {'median':>8} {'defl frame':>10} {'defl ccx':>9}")
    for refine in refines:
        V, E, F = model(refine)
        fixed = support_mask(len(V), F, SETTINGS, "bench")
        P, _ = total_loads(V, E, F, TUBE, material, True, 1.0, (), 1.0)

        def frame_solve():
            solver = FrameSolver(V, E, TUBE, material, fixed)
            result = solver.solve(P)
            member_checks(result.axial, result.moment, solver.length, TUBE, material)
            return result
        frame_seconds, frame = best_of(frame_solve)
        check_seconds, _ = best_of(lambda: structural_check(V, E, F, TUBE, SETTINGS))
        line = (f"{len(E):>8} {len(V):>6} {frame_seconds:>8.3f} {check_seconds:>8.3f}")
        if refine in ccx_refines and calculix.ccx_path():
            ccx = calculix.run_ccx(V, E, TUBE, material, fixed, P, threads=threads)
            agreement = calculix.agreement(frame.axial, ccx.axial, frame.deflection.max(),
                                           np.linalg.norm(ccx.displacement, axis=1).max())
            line += (f" {ccx.seconds:>8.2f} {100 * agreement['axial_max_difference']:>13.2f}%"
                     f" {100 * agreement['axial_median_difference']:>7.2f}%"
                     f" {agreement['max_deflection_frame']:>9.3f}mm"
                     f" {agreement['max_deflection_calculix']:>7.3f}mm")
        else:
            line += f" {'-':>8}"
        print(line, flush=True)
    print(f"(ccx {'not installed' if not calculix.ccx_path() else calculix.ccx_path()}, "
          f"{threads} thread(s); axial differences relative to the largest axial force)")


ONE_SIZE = """
import resource, sys, time
import numpy as np
sys.path.insert(0, {root!r})
from TrussWorkbench.analysis.check import AnalysisSettings, structural_check
from TrussWorkbench.analysis.sections import Section
n, joints = {n}, {joints!r}
x, y = np.meshgrid(np.linspace(0, 30000, n + 1), np.linspace(0, 30000, n + 1))
z = 3000 * np.sin(np.pi * x / 30000) * np.sin(np.pi * y / 30000)
V = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
i = np.arange(n); a = (i[:, None] * (n + 1) + i[None, :]).ravel()
F = np.vstack([np.column_stack([a, a + 1, a + n + 2]), np.column_stack([a, a + n + 2, a + n + 1])])
E = np.unique(np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
started = time.perf_counter()
structural_check(V, E, F, Section(60.0, 4.0), AnalysisSettings(area_load=1.0, joints=joints))
print(time.perf_counter() - started, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def sizes(grids=(30, 60, 100, 140), joints="rigid"):
    """The check's estimate (analysis/size.py) beside its measured peak memory and time, each
    size in a fresh process (n x n grids over a 30 m vault, 1 kN/m^2)."""
    import subprocess
    from TrussWorkbench.analysis import size
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print(f"{'grid':>5} {'nodes':>7} {'est GB':>7} {'peak GB':>8} {'est s':>7} {'s':>7}")
    for n in grids:
        done = subprocess.run([sys.executable, "-c", ONE_SIZE.format(root=root, n=n,
                                                                      joints=joints)],
                              capture_output=True, text=True, check=True)
        seconds, peak = (float(v) for v in done.stdout.split())
        memory, estimate = size.estimate((n + 1) ** 2, joints)
        print(f"{n:>5} {(n + 1) ** 2:>7} {memory / 1e9:>7.3f} {peak / 1e9:>8.3f} "
              f"{estimate:>7.1f} {seconds:>7.1f}", flush=True)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--refine", type=int, nargs="+", default=[1, 4, 9])
    parser.add_argument("--ccx-refine", type=int, nargs="*", default=[1, 4])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--sizes", type=int, nargs="*", default=None,
                        help="grids n (n x n) for the size estimate beside the measurement")
    parser.add_argument("--joints", default="rigid")
    arguments = parser.parse_args()
    if arguments.sizes is not None:
        sizes(arguments.sizes or (30, 60, 100, 140), arguments.joints)
    else:
        main(arguments.refine, arguments.ccx_refine, arguments.threads)
