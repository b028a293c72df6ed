"""Per-step cost of the coupled flow against mesh size: Example 2's lattice refined 2, 4, 8,
16 and 32 times (588 to 136k vertices), redistribution in mode length with the paper's omega
and tau (target 0.1 / refine), and the exponent p of a fit time ~ n^p.  The time of each step
is split into the linear algebra (the SPDSolver factorisation and solves) and everything else
(assembly, tangential sub-steps, checks)."""

import cProfile
import pstats
import sys
import time

import numpy as np

import common
from TrussWorkbench.core.errors import SolverError

REFINES = (2, 4, 8, 16, 32)


def measure(refine, steps):
    started = time.perf_counter()
    patch, _, solver = common.example2_solver(refine, steps + 1)
    setup = time.perf_counter() - started
    solve_time = [0.0]
    if solver.solver is not None:
        # the sub-steps factorise once per step (SPDSolver.factorize) and solve several times
        # with the returned function: time both
        inner = solver.solver.factorize

        def timed(function):
            def call(*args, **kwargs):
                t0 = time.perf_counter()
                try:
                    return function(*args, **kwargs)
                finally:
                    solve_time[0] += time.perf_counter() - t0
            return call
        solver.solver.factorize = lambda *args: timed(timed(inner)(*args))
        solver.solver.solve = timed(solver.solver.solve)
    solver.step()                               # first step: caches, symbolic analysis
    solve_time[0] = 0.0
    times, cpu, note = [], [], ""
    for _ in range(steps):
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            solver.step()
        except SolverError as error:
            note = f"stopped: {error}"
            break
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    per_step = float(np.median(times)) if times else float("nan")
    cpu_step = float(np.median(cpu)) if cpu else float("nan")
    solve_share = solve_time[0] / max(sum(times), 1e-300)
    method = solver.solver.method if solver.solver is not None else "none"
    return patch.mesh.vertex_count, setup, per_step, cpu_step, solve_share, method, note


def main(refines=REFINES):
    print(f"# per-step cost, Example 2 lattice, mode length ({common.machine()})")
    rows, sizes, costs, cpu_costs = [], [], [], []
    for refine in refines:
        steps = 10 if refine <= 8 else (4 if refine <= 16 else 3)
        n, setup, per_step, cpu_step, share, method, note = measure(refine, steps)
        sizes.append(n)
        costs.append(per_step)
        cpu_costs.append(cpu_step)
        rows.append([refine, n, f"{setup:.2f}", f"{1e3 * per_step:.1f}",
                     f"{1e3 * cpu_step:.1f}", f"{100 * share:.0f} %", method, note])
    common.table(["refine", "vertices", "setup s", "ms per step (wall)", "ms per step (cpu)",
                  "linear algebra", "solver", "note"], rows)
    for label, values in (("wall", costs), ("cpu", cpu_costs)):
        values = np.array(values)
        ok = np.isfinite(values)
        if ok.sum() < 2:
            continue
        n = np.array(sizes)[ok]
        p = np.polyfit(np.log(n), np.log(values[ok]), 1)[0]
        q = np.log(values[ok][-1] / values[ok][-2]) / np.log(n[-1] / n[-2])
        print(f"fitted exponent p (time ~ n^p, {label} time) over {ok.sum()} sizes: {p:.2f}; "
              f"between the two largest sizes: {q:.2f}")
    return sizes, costs


def profile(refine=32, steps=2, top=14):
    """Where one step's time goes at ``refine`` (TrussWorkbench functions by cumulative time)."""
    patch, _, solver = common.example2_solver(refine, steps + 1)
    solver.step()
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(steps):
        solver.step()
    profiler.disable()
    rows = []
    for (path, line, name), (calls, _, own, cumulative, _) in \
            pstats.Stats(profiler).stats.items():
        if "TrussWorkbench" in path or name in ("splu", "cholesky", "cg"):
            rows.append((cumulative, own, calls,
                         f"{path.split('TrussWorkbench/')[-1]}:{line} {name}"))
    rows.sort(reverse=True)
    print(f"# profile of {steps} steps at {patch.mesh.vertex_count} vertices (cProfile)")
    common.table(["function", "calls", "cumulative ms per step", "own ms per step"],
                 [[name, calls, f"{1e3 * cum / steps:.1f}", f"{1e3 * own / steps:.1f}"]
                  for cum, own, calls, name in rows[:top]])


if __name__ == "__main__":
    arguments = [a for a in sys.argv[1:] if a != "--profile"]
    main(tuple(int(a) for a in arguments) or REFINES)
    if "--profile" in sys.argv:
        profile(max(tuple(int(a) for a in arguments) or REFINES))
