"""Issue 13's two-phase truss of 6501 members: the demo (examples/demo.toml, Example 2 at 10 m)
at 0.25 m members, divisions [44, 24], refine 3, solved by ``solve_spec`` (no structural
check).  Wall and CPU seconds of the whole solve and of each phase, with the first phase by
Newton (the default) and, with ``--flow``, by the paper's flow (``minimal_surface = "flow"``).
Goal (issue 13): under 3 s; 15.4 s before the Newton minimal surface.  Prints a Markdown
table; asserts nothing about time.

Usage: /usr/bin/python3 benchmarks/bench_two_phase.py [--flow]
"""

import dataclasses
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import common  # noqa: E402

from TrussWorkbench.core.pipeline import solve_spec  # noqa: E402
from TrussWorkbench.spec import load_spec  # noqa: E402


def spec_6501(minimal_surface="newton"):
    demo = load_spec(os.path.join(common.ROOT, "examples", "demo.toml"))
    return dataclasses.replace(
        demo, name="demo-6501", analysis=None,
        mesh=dataclasses.replace(demo.mesh, divisions=(44, 24)),
        flow=dataclasses.replace(demo.flow, refine=3, minimal_surface=minimal_surface),
        redistribution=dataclasses.replace(demo.redistribution, length=0.25))


def main(methods=("newton",)):
    print(f"# two-phase truss of 6501 members (issue 13; {common.machine()})\n")
    rows = []
    for method in methods:
        spec = spec_6501(method)
        wall, cpu = time.perf_counter(), time.process_time()
        solution = solve_spec(spec)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        report = solution.report
        fine, remesh = report["phases"]
        rows.append([method, report["members"]["count"], fine["name"], fine["vertices"],
                     fine["steps"], f"{fine['seconds']:.2f}", remesh["steps"],
                     f"{remesh['seconds']:.2f}", f"{wall:.2f}", f"{cpu:.2f}",
                     str(report["converged"]).lower(), len(report["warnings"])])
    common.table(["first phase", "members", "phase name", "fine vertices", "fine steps",
                  "fine s", "remesh steps", "remesh s", "solve s (wall)", "solve s (cpu)",
                  "converged", "warnings"], rows)


if __name__ == "__main__":
    main(("newton", "flow") if "--flow" in sys.argv else ("newton",))
