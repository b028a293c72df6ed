"""Cotangent stiffness and lumped (barycentric) mass: core/mesh/operators.py against libigl's
cotmatrix and massmatrix (PyPI ``libigl``, installed for this benchmark only, never a runtime
dependency) on the same meshes: Example 2's lattice refined 8 and 32 times, flowed a few steps
so that the triangles are not all alike.  igl's cotmatrix is negative semi-definite, ours is
the positive stiffness of eq. 16: the check is ours == -igl to round-off."""

import sys

import numpy as np

import common
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.mesh.operators import barycentric_areas, cotangent_laplacian

try:
    import igl
except Exception:  # libigl is optional: pip install --break-system-packages libigl
    igl = None


def mesh(refine):
    patch = common.example2_patch(refine)
    solver = FlowSolver(patch, None, FlowSettings(time_step=common.TIME_STEP))
    for _ in range(3):
        solver.step()
    return np.ascontiguousarray(solver.V), np.ascontiguousarray(patch.mesh.F)


def main(refines=(8, 32), repeat=5):
    print(f"# cotangent assembly ({common.machine()})")
    if igl is None:
        print("libigl not installed (pip install --break-system-packages libigl): "
              "timing TrussWorkbench alone")
    rows = []
    for refine in refines:
        V, F = mesh(refine)
        wall, cpu, L = common.timed(cotangent_laplacian, V, F, repeat=repeat)
        mwall, mcpu, M = common.timed(barycentric_areas, V, F, repeat=repeat)
        rows.append([refine, len(V), "TrussWorkbench", f"{1e3 * wall:.1f}", f"{1e3 * cpu:.1f}",
                     f"{1e3 * mwall:.1f}", "", ""])
        if igl is not None:
            iwall, icpu, Li = common.timed(igl.cotmatrix, V, F, repeat=repeat)
            imwall, _, Mi = common.timed(igl.massmatrix, V, F, igl.MASSMATRIX_TYPE_BARYCENTRIC,
                                         repeat=repeat)
            scale = abs(L).max()
            l_diff = abs(L + Li).max() / scale
            m_diff = np.abs(M - Mi.diagonal()).max() / M.max()
            pattern = (abs(L) > 0).astype(int) - (abs(Li) > 0).astype(int)
            rows.append([refine, len(V), "libigl", f"{1e3 * iwall:.1f}", f"{1e3 * icpu:.1f}",
                         f"{1e3 * imwall:.1f}", f"{l_diff:.1e}", f"{m_diff:.1e}"])
            if abs(pattern).sum():
                print(f"refine {refine}: the sparsity patterns differ in "
                      f"{int(abs(pattern).sum())} entries")
    common.table(["refine", "vertices", "implementation", "cotmatrix ms (wall)", "(cpu)",
                  "massmatrix ms", "max abs(L + L_igl) / max abs(L)", "max abs(M - M_igl) / max M"],
                 rows)


if __name__ == "__main__":
    main(tuple(int(a) for a in sys.argv[1:]) or (8, 32))
