"""Closest points on a triangle mesh (core/mesh/projection.py, the static remeshing's projection):
queries near and off a Bezier roof triangulated at 8k to 131k faces, against a brute force
over all triangles (same exact kernel, no k-d tree) on the smallest size; and the cost of a
static remeshing step (paper section 5, 5 sub-steps each with a projection)."""


import numpy as np

import common
from TrussWorkbench.core.layouts.bezier import BezierSurface, bezier_patch
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.mesh.projection import ReferenceSurface, closest_points_on_triangles


def roof():
    i = np.arange(9)[:, None] / 8.0
    j = np.arange(5)[None, :] / 4.0
    z = 0.35 * np.sin(np.pi * i) + 0.12 * np.cos(2 * np.pi * j) * np.cos(2 * np.pi * i)
    return BezierSurface(np.stack([2.0 * i + 0 * j, j + 0.05 * np.sin(np.pi * i), z + 0.05 * j],
                                  axis=-1))


def brute_force(surface, P, chunk=64):
    best = np.empty(len(P))
    for start in range(0, len(P), chunk):
        p = P[start:start + chunk, None, :]
        q, _ = closest_points_on_triangles(p, surface.A[None], surface.B[None], surface.C[None])
        best[start:start + chunk] = np.linalg.norm(q - p, axis=2).min(axis=1)
    return best


def main(resolutions=((64, 64), (256, 256)), queries=10000):
    print(f"# projection onto a triangulated Bezier roof ({common.machine()})")
    surface = roof()
    rng = np.random.default_rng(0)
    rows = []
    for a, b in resolutions:
        V, F, _ = surface.triangulate((a, b))
        build_wall, _, reference = common.timed(ReferenceSurface, V, F)
        uv = rng.uniform(size=(queries, 2))
        for offset in (1e-3, 1e-2):      # off the surface: near (remeshing) and far
            P = surface.evaluate_uv(uv) + rng.normal(scale=offset, size=(queries, 3))
            wall, cpu, (Q, faces, d) = common.timed(reference.project, P, repeat=3)
            note = ""
            if len(F) <= 10000:
                sample = P[:500]
                bwall, _, exact = common.timed(brute_force, reference, sample)
                note = (f"brute force {1e3 * bwall * queries / len(sample):.0f} ms (est.), "
                        f"max difference {np.abs(exact - d[:500]).max():.1e}")
            rows.append([len(F), f"{1e3 * build_wall:.0f}", f"{offset:g}", queries,
                         f"{1e3 * wall:.1f}", f"{1e3 * cpu:.1f}", f"{1e6 * cpu / queries:.1f}",
                         note])
    common.table(["faces", "build ms", "offset", "queries", "project ms (wall)", "(cpu)",
                  "cpu us per query", "check"], rows)

    print("\n# static remeshing step (Bezier roof, 16 x 8 grid, rows + columns + boundary)")
    patch, (V_ref, F_ref) = bezier_patch(surface, (16, 8), "grid", refine=8)
    reference = ReferenceSurface(V_ref, F_ref)
    network = network_from_patch(patch, ["rows", "columns", "boundary"])
    settings = FlowSettings(model="static", time_step=3.125e-3, steps=150, mode="length",
                            omega=1500.0, length=0.13)
    solver = FlowSolver(patch, network, settings, reference=reference)
    wall, cpu, result = common.timed(solver.run)
    print(f"{result.steps} steps on {patch.mesh.vertex_count} vertices, reference "
          f"{len(F_ref)} faces: {wall:.2f} s wall, {cpu:.2f} s cpu, "
          f"{1e3 * wall / result.steps:.1f} ms per step; final length error "
          f"{result.history['length_error'][-1]:.1e}")


if __name__ == "__main__":
    main()
