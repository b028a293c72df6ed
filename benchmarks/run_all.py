"""All benchmarks in one go (about 10 minutes on 2 cores): Example 2's 800 steps against the
straightforward peer with a profile, the per-step scaling to 136k vertices, the linear
solvers, the cotangent assembly against libigl, the projection of static remeshing, minimal
surfaces against Surface Evolver, mesh file reading beside OpenMesh, the structural check beside
CalculiX and the fabrication benchmark.  Prints Markdown tables; asserts nothing
about time.  Usage: /usr/bin/python3 benchmarks/run_all.py [--quick]"""

import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bench_cotangent  # noqa: E402
import bench_linear_solvers  # noqa: E402
import bench_minimal  # noqa: E402
import bench_mesh_reading  # noqa: E402
import bench_outline  # noqa: E402
import bench_projection  # noqa: E402
import bench_scaling  # noqa: E402
import bench_solver  # noqa: E402
import bench_structural  # noqa: E402
import bench_two_phase  # noqa: E402
import common  # noqa: E402


def main(quick=False):
    started = time.perf_counter()
    print(f"# TrussWorkbench benchmarks ({common.machine()})\n")
    # the peer takes ~50 ms per step of cpu: 100 of its steps give its rate
    bench_solver.main(steps=common.STEPS, peer_steps=20 if quick else 100)
    print()
    bench_solver.profile(steps=100 if quick else 200)
    print()
    bench_scaling.main((2, 4, 8) if quick else bench_scaling.REFINES)
    print()
    bench_linear_solvers.main((8,) if quick else (8, 32))
    print()
    bench_cotangent.main((8,) if quick else (8, 32))
    print()
    bench_projection.main(((64, 64),) if quick else ((64, 64), (256, 256)))
    print()
    bench_minimal.main(bench_minimal.CELLS[:2] if quick else bench_minimal.CELLS)
    print()
    bench_two_phase.main()
    print()
    print("# structural check: frame beside CalculiX (benchmarks/bench_structural.py)")
    bench_structural.main((1, 4) if quick else (1, 4, 9), (1,) if quick else (1, 4))
    bench_mesh_reading.main(100_000 if quick else 1_000_000)
    bench_outline.main((1.0, 0.5) if quick else (1.0, 0.5, 0.25, 0.125))
    print()
    # fabrication (FreeCAD solids and STEP): its own script, run as it is run alone
    here = os.path.dirname(os.path.abspath(__file__))
    sizes = ["1000"] if quick else ["1000", "2000"]
    print("# fabrication (benchmarks/bench_fabrication.py)")
    sys.stdout.flush()
    subprocess.run([sys.executable, os.path.join(here, "bench_fabrication.py"), "--members",
                    *sizes], check=False)
    print(f"\nall benchmarks: {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
