"""Shared set-up of the benchmarks: the paper's Example 2 at any refinement, timing, printing.

Every script prints numbers and asserts nothing about time.  Run each alone with
``/usr/bin/python3 benchmarks/<script>.py`` or all of them with ``benchmarks/run_all.py``.
"""

import os
import platform
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402

from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side  # noqa: E402
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver  # noqa: E402
from TrussWorkbench.core.layouts.network import network_from_patch  # noqa: E402
from TrussWorkbench.core.layouts.patch import diamond_patch  # noqa: E402

EXAMPLE2_FAMILIES = ["diagonals", "antidiagonals", "boundary"]
# The paper's Example 2 settings (section 4.3).
TIME_STEP, OMEGA, STEPS, TARGET = 6.25e-3, 800.0, 800, 0.1


def example2_sides():
    """gamma_2 first, as examples/example2.toml: the lattice's extra nodes on the straight
    sides (the reading of the paper that reproduces Table 4)."""
    return chain_sides([
        formula_side("t", "0", "0", name="gamma_2"),
        formula_side("1 - 0.05*(2*t-1)^2 + 0.05", "t", "0.25*sin(pi*t)", name="gamma_3"),
        formula_side("t", "1", "0", name="gamma_4"),
        formula_side("0.05*(2*t-1)^2 - 0.05", "t", "0.25*sin(pi*t)", name="gamma_1")])


def example2_patch(refine=1, sides=None):
    """The 11 x 6 diamond lattice refined ``refine`` times (163, 588, 2230, 8682, 34k, 136k
    vertices for refine 1, 2, 4, 8, 16, 32)."""
    return diamond_patch(sides or example2_sides(), (11 * refine, 6 * refine))


def example2_solver(refine=1, steps=STEPS):
    """(patch, network, FlowSolver) of Example 2 refined ``refine`` times at the paper's
    settings, the target length scaled with the lattice (0.1 / refine)."""
    patch = example2_patch(refine)
    network = network_from_patch(patch, EXAMPLE2_FAMILIES)
    settings = FlowSettings(time_step=TIME_STEP, steps=steps, mode="length", omega=OMEGA,
                            length=TARGET / refine)
    return patch, network, FlowSolver(patch, network, settings)


def timed(function, *args, repeat=1, **kwargs):
    """(best wall seconds, best cpu seconds of this process, last result) over ``repeat``
    calls.  On a shared machine the cpu time is the steadier number for one thread."""
    best, best_cpu, result = float("inf"), float("inf"), None
    for _ in range(repeat):
        started, cpu = time.perf_counter(), time.process_time()
        result = function(*args, **kwargs)
        best = min(best, time.perf_counter() - started)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    return best, best_cpu, result


def machine():
    """One line about where the numbers come from."""
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    return (f"{platform.python_implementation()} {platform.python_version()}, numpy "
            f"{np.__version__}, {os.cpu_count()} cores, load average {load:.1f}")


def table(header, rows):
    """Print a Markdown table (rows of already formatted strings)."""
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---:" for _ in header) + "|")
    for row in rows:
        print("| " + " | ".join(str(cell) for cell in row) + " |")
    sys.stdout.flush()


def have(module):
    try:
        __import__(module)
        return True
    except Exception:
        return False
