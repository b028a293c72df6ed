"""The structural check's size: its memory and time estimated from the node count before
anything is assembled, and the limit beyond which it is refused.

The frame's stiffness has 6 unknowns per node (3 with pinned joints) and is factorised by
SuperLU; the fill of a triangulated surface grows a little faster than the node count.  Peak
memory and time, measured on square grids of 961 to 40,401 nodes (benchmarks/bench_structural.py
--sizes prints the estimate beside the measurement):

    rigid:  1.53 GB and 23.5 s at 40,401 nodes, growing as n^1.10 and n^1.30
    pinned: 0.38 GB and 209 s at 19,881 nodes, growing as n^1.19 and n^2.34 (the
            near-mechanism check's smallest eigenvalue, shift-invert Lanczos, dominates)

A 300 x 300 vault (90,601 nodes) is about 3.7 GB and 67 s rigid; the issue measured 3.9 GB and
154 s on a slower machine.  The time depends on the machine and is shown, not enforced beyond
MAX_HOURS; the memory limit is MAX_BYTES whatever the machine has, so that a spec that checks
on one computer checks on another.  CalculiX (solver = "calculix") runs after the frame; its
own memory is not estimated here.
"""

from ..core.errors import TrussError

MAX_BYTES = 8e9          # the frame's peak memory, at most
MAX_HOURS = 2.0          # the estimated time, at most
BASE_BYTES = 50e6        # numpy, scipy and the workbench before the check
# joints -> (nodes measured, bytes there, memory exponent, seconds there, time exponent)
MODEL = {"rigid": (40401, 1.53e9, 1.10, 23.5, 1.30),
         "pinned": (19881, 0.38e9, 1.19, 209.0, 2.34)}


def estimate(nodes, joints="rigid"):
    """(bytes, seconds) the frame check of ``nodes`` nodes is expected to take."""
    measured, at_bytes, memory_power, at_seconds, time_power = MODEL[joints]
    ratio = max(int(nodes), 1) / measured
    return BASE_BYTES + at_bytes * ratio ** memory_power, at_seconds * ratio ** time_power


def describe(nodes, joints="rigid"):
    """'90,601 nodes, 543,606 unknowns, about 3.7 GB and 1.1 min' for progress and messages."""
    memory, seconds = estimate(nodes, joints)
    unknowns = nodes * (6 if joints == "rigid" else 3)
    return (f"{nodes:,} nodes, {unknowns:,} unknowns, about {memory / 1e9:.2g} GB and "
            f"{_duration(seconds)}")


def check_size(nodes, joints="rigid", name="structure"):
    """Refuse a check whose estimate is beyond MAX_BYTES or MAX_HOURS, before any work.

    Raises:
        TrussError: one line with the sizes, the estimate, the limit and the fix.
    """
    memory, seconds = estimate(nodes, joints)
    if memory <= MAX_BYTES and seconds <= MAX_HOURS * 3600:
        return
    limit = (f"more than the limit of {MAX_BYTES / 1e9:g} GB" if memory > MAX_BYTES else
             f"longer than the limit of {MAX_HOURS:g} hours")
    fix = "use joints = rigid (no eigenvalue check) or " if joints == "pinned" and \
        memory <= MAX_BYTES else ""
    largest = largest_nodes(joints)
    raise TrussError(f"{name}: the structural check of {describe(nodes, joints)} is {limit}; "
                     f"{fix}check a truss of at most about {largest:,} nodes (a longer "
                     "spacing or fewer divisions), or a part of it")


def largest_nodes(joints="rigid"):
    """The largest node count within both limits."""
    measured, at_bytes, memory_power, at_seconds, time_power = MODEL[joints]
    by_memory = measured * ((MAX_BYTES - BASE_BYTES) / at_bytes) ** (1 / memory_power)
    by_time = measured * (MAX_HOURS * 3600 / at_seconds) ** (1 / time_power)
    return int(min(by_memory, by_time) // 1000 * 1000)


def _duration(seconds):
    if seconds < 1:
        return "under 1 s"
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} hours"
