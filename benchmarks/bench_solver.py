"""Example 2 (paper section 4.3): 800 steps of the coupled flow, the workbench's solver against
the straightforward peer (benchmarks/straightforward.py: splu refactorised every step,
redistribution node by node in Python).  Also checks that both give the same mesh and prints
the 200 inner members against the paper's Table 4."""

import ast
import cProfile
import pstats
import sys
import time

import numpy as np

import common
from straightforward import StraightforwardSolver
from TrussWorkbench.core.results.metrics import family_statistics


def main(steps=common.STEPS, peer_steps=None):
    print(f"# Example 2, {steps} steps, tau {common.TIME_STEP}, omega {common.OMEGA}, "
          f"length {common.TARGET} ({common.machine()})")
    _, network, solver = common.example2_solver(steps=steps)
    cpu = time.process_time()
    result = solver.run()
    cpu = time.process_time() - cpu
    method = solver.solver.method if solver.solver is not None else "none"
    rows = [["TrussWorkbench FlowSolver", f"{method}", f"{result.seconds:.3f}", f"{cpu:.3f}",
             f"{1e3 * result.seconds / result.steps:.2f}"]]

    peer_steps = steps if peer_steps is None else peer_steps
    curves = network.curves
    peer = StraightforwardSolver(common.example2_patch(), curves, common.TIME_STEP,
                                 common.OMEGA, common.TARGET)
    peer_cpu = time.process_time()
    peer_seconds = peer.run(peer_steps)
    peer_cpu = time.process_time() - peer_cpu
    factor = steps / peer_steps
    rows.append(["straightforward numpy (peer)", "splu every step",
                 f"{peer_seconds * factor:.3f}"
                 + ("" if peer_steps == steps else f" (from {peer_steps} steps)"),
                 f"{peer_cpu * factor:.3f}", f"{1e3 * peer_seconds / peer_steps:.2f}"])
    common.table(["implementation", "linear solver", f"seconds for {steps} steps (wall)",
                  "(cpu)", "ms per step (wall)"], rows)
    print(f"speed-up {peer_seconds * steps / peer_steps / result.seconds:.1f}x")
    if peer_steps == steps:
        print(f"max |V_solver - V_peer| = {np.abs(result.V - peer.V).max():.3e} "
              "(the same scheme: should be round-off, ~1e-8 from the arc-length tables)")
    stats = {r["name"]: r for r in family_statistics(network, result.V, "length",
                                                      common.TARGET)}
    inner = [stats["diagonals"], stats["antidiagonals"]]
    values = {k: (min if k == "min" else max)(r[k] for r in inner) for k in ("min", "max")}
    mean = sum(r["mean"] * r["members"] for r in inner) / sum(r["members"] for r in inner)
    print(f"200 inner members: max {values['max']:.6f} min {values['min']:.6f} "
          f"mean {mean:.6f} (Table 4, structure 2: max 0.100124 min 0.099969 mean 0.100010)")
    return result.seconds, peer_seconds * steps / peer_steps


def dotted_name(path, line, name):
    """``core.solvers.flow.FlowSolver.step`` for the function defined at ``path``:``line``, the
    way docs/benchmarks.md cites code (by name: line numbers go stale)."""
    module = path.split("TrussWorkbench/")[-1].removesuffix(".py").replace("/", ".")
    module = module.removesuffix(".__init__")

    def walk(body, prefix):
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                here = prefix + [node.name]
                starts = [node.lineno] + [d.lineno for d in node.decorator_list]
                if node.name == name and line in starts:
                    return here
                found = walk(node.body, here)
                if found:
                    return found
        return None

    with open(path, encoding="utf-8") as handle:
        parts = walk(ast.parse(handle.read()).body, [])
    return ".".join([module] + (parts or [name]))


def profile(steps=200, top=14):
    """Where the solver's time goes on Example 2: the TrussWorkbench functions by own time."""
    _, _, solver = common.example2_solver(steps=steps)
    profiler = cProfile.Profile()
    profiler.enable()
    solver.run()
    profiler.disable()
    stats = pstats.Stats(profiler)
    total = sum(v[2] for v in stats.stats.values())
    rows = []
    for (path, line, name), (calls, _, own, cumulative, _) in stats.stats.items():
        if "TrussWorkbench" in path:
            rows.append((cumulative, own, calls, f"`{dotted_name(path, line, name)}`"))
    rows.sort(reverse=True)
    print(f"# profile of {steps} Example 2 steps (cProfile, total own time {total:.2f} s)")
    common.table(["function", "calls", "cumulative s", "own s", "cumulative per step ms"],
                 [[name, calls, f"{cum:.3f}", f"{own:.3f}", f"{1e3 * cum / steps:.2f}"]
                  for cum, own, calls, name in rows[:top]])


if __name__ == "__main__":
    arguments = [a for a in sys.argv[1:] if a != "--profile"]
    main(*(int(a) for a in arguments))
    if "--profile" in sys.argv:
        profile()
