"""The economy step (TrussWorkbench/economy) on the demo, Example 1 at 10 m and the demo's
lattice refined to 6501 members, beside a peer: the same descent with the Jacobian by finite
differences over its sparsity pattern (``least_squares(jac="2-point", jac_sparsity=...)``, how
the research prototype ran) instead of the analytic one.  Wall and CPU seconds of the step
alone (the form finding is timed apart).  Prints a Markdown table; asserts nothing about time.

Usage: /usr/bin/python3 benchmarks/bench_economy.py [--no-peer] [--cases=demo,example1,6501]
"""

import dataclasses
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import common  # noqa: E402

from TrussWorkbench.core.pipeline import solve_spec  # noqa: E402
from TrussWorkbench.economy import optimise  # noqa: E402
from TrussWorkbench.economy.least_squares import LSMR_ITERATIONS  # noqa: E402
from TrussWorkbench.economy.step import economise_solution  # noqa: E402
from TrussWorkbench.spec import load_spec  # noqa: E402

EXAMPLES = os.path.join(common.ROOT, "examples")


def cases():
    demo = load_spec(os.path.join(EXAMPLES, "demo-economy.toml"))
    fine = dataclasses.replace(
        demo, name="demo-6501",
        mesh=dataclasses.replace(demo.mesh, divisions=(44, 24)),
        flow=dataclasses.replace(demo.flow, refine=2),
        redistribution=dataclasses.replace(demo.redistribution, length=0.25))
    return {"demo": demo, "example1": load_spec(os.path.join(EXAMPLES,
                                                             "example1-economy.toml")),
            "6501": fine}


def finite_difference_least_squares(evaluate, y, evaluations=30, relative_decrease=1e-8):
    """The peer: the same residuals, the Jacobian by finite differences on its pattern."""
    from scipy.optimize import least_squares
    pattern = evaluate(y, True)[1].copy()
    pattern.data[:] = 1.0
    return least_squares(lambda v: evaluate(v, False)[0], y, jac="2-point",
                         jac_sparsity=pattern, method="trf", tr_solver="lsmr",
                         tr_options={"maxiter": LSMR_ITERATIONS}, max_nfev=evaluations,
                         ftol=relative_decrease).x


def timed_economy(solution):
    wall, cpu = time.perf_counter(), time.process_time()
    _, result = economise_solution(solution)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def main(names=("demo", "example1", "6501"), peer=True):
    print(f"# economy step ({common.machine()})\n")
    rows = []
    specs = cases()
    for name in names:
        spec = specs[name]
        started = time.perf_counter()
        solution = solve_spec(spec)
        form_seconds = time.perf_counter() - started
        result, wall, cpu = timed_economy(solution)
        e = spec.economy
        row = [name, len(solution.edges), f"+-{1000 * e.tolerance:g}",
               f"{1000 * e.max_shape_change:g}", result.groups_before, result.groups_after,
               f"{1000 * result.max_member_deviation:.3f}",
               f"{1000 * result.max_node_distance:.2f}", f"{result.smallest_angle:.1f}",
               result.flipped, result.symmetry_order, f"{form_seconds:.1f}", f"{wall:.1f}",
               f"{cpu:.1f}"]
        if peer:
            ours = optimise.solve_least_squares
            optimise.solve_least_squares = finite_difference_least_squares
            try:
                peer_result, peer_wall, peer_cpu = timed_economy(solution)
            finally:
                optimise.solve_least_squares = ours
            row += [peer_result.groups_after, f"{peer_wall:.1f}", f"{peer_cpu:.1f}"]
        rows.append(row)
        print(f"{name}: done", file=sys.stderr, flush=True)
    header = ["case", "members", "tolerance mm", "shape mm", "groups before", "groups after",
              "max dev mm", "max dist mm", "min angle", "flipped", "symmetry",
              "form finding s", "economy s", "economy cpu s"]
    if peer:
        header += ["peer groups", "peer s", "peer cpu s"]
    common.table(header, rows)


if __name__ == "__main__":
    chosen = ("demo", "example1", "6501")
    for argument in sys.argv[1:]:
        if argument.startswith("--cases"):
            chosen = tuple(argument.split("=", 1)[1].split(","))
    main(chosen, peer="--no-peer" not in sys.argv)
