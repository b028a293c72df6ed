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
# linear buckling's time over its model's static time (eigsh: some 20 to 50 solves with the
# factors; measured 0.58 at 10,201 nodes and 30,200 members, 0.68 at 3,721 and 10,920)
BUCKLING_TIME = 0.7
BASE_BYTES = 50e6        # numpy, scipy and the workbench before the check
# joints -> (nodes measured, bytes there, memory exponent, seconds there, time exponent)
MODEL = {"rigid": (40401, 1.53e9, 1.10, 23.5, 1.30),
         "pinned": (19881, 0.38e9, 1.19, 209.0, 2.34)}


def estimate(nodes, joints="rigid", members=0, buckling=False):
    """(bytes, seconds) the frame check of ``nodes`` nodes is expected to take; with the
    linear buckling of ``members`` members its model (every rigid-jointed member cut in two:
    nodes + members nodes) and BUCKLING_TIME of that model's static time on top."""
    memory, seconds = _static(nodes, joints)
    if buckling:
        model = nodes + members if joints == "rigid" else nodes
        model_memory, model_seconds = _static(model, joints)
        memory, seconds = max(memory, model_memory), seconds + BUCKLING_TIME * model_seconds
    return memory, seconds


def _static(nodes, joints):
    measured, at_bytes, memory_power, at_seconds, time_power = MODEL[joints]
    ratio = max(int(nodes), 1) / measured
    return BASE_BYTES + at_bytes * ratio ** memory_power, at_seconds * ratio ** time_power


def describe(nodes, joints="rigid", members=0, buckling=False):
    """'90,601 nodes, 543,606 unknowns, about 3.7 GB and 1.1 min' for progress and messages."""
    memory, seconds = estimate(nodes, joints, members, buckling)
    unknowns = nodes * (6 if joints == "rigid" else 3)
    return (f"{nodes:,} nodes, {unknowns:,} unknowns, about {memory / 1e9:.2g} GB and "
            f"{_duration(seconds)}")


def fits(nodes, joints="rigid", members=0, buckling=False):
    memory, seconds = estimate(nodes, joints, members, buckling)
    return memory <= MAX_BYTES and seconds <= MAX_HOURS * 3600


def check_size(nodes, joints="rigid", name="structure", members=0, buckling=False):
    """Refuse a check whose static part is beyond MAX_BYTES or MAX_HOURS, before any work.

    Returns:
        whether the linear buckling asked for fits too (when it does not, the check runs
        without it and says so).

    Raises:
        TrussError: one line with the sizes, the estimate, the limit and the fix.
    """
    if fits(nodes, joints):
        return bool(buckling) and fits(nodes, joints, members, True)
    buckling = False                  # the static check alone does not fit: that is refused
    memory, seconds = estimate(nodes, joints)
    limit = (f"more than the limit of {MAX_BYTES / 1e9:g} GB" if memory > MAX_BYTES else
             f"longer than the limit of {MAX_HOURS:g} hours")
    fix = "use joints = rigid (no eigenvalue check) or " if joints == "pinned" and \
        memory <= MAX_BYTES else ""
    largest = largest_nodes(joints, buckling)
    raise TrussError(f"{name}: the structural check of "
                     f"{describe(nodes, joints, members, buckling)} is {limit}; "
                     f"{fix}check a truss of at most about {largest:,} nodes (a longer "
                     "spacing or fewer divisions), or a part of it")


def largest_nodes(joints="rigid", buckling=False):
    """The largest node count within both limits, in thousands, for a triangulated surface
    (about 3 members per node)."""
    low, high = 1, 10 ** 8
    while high - low > 1:                        # the estimate grows with the nodes
        middle = (low + high) // 2
        low, high = (middle, high) if fits(middle, joints, 3 * middle, buckling) else \
            (low, middle)
    return low // 1000 * 1000


def _duration(seconds):
    if seconds < 1:
        return "under 1 s"
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} hours"
