"""Memory and size (issue 5, item 6): the peak memory of a 1e5-vertex solve (target < 2 GB) and
the saved size of a FreeCAD document with 1e4 members.

    /usr/bin/python3 benchmarks/bench_memory.py [--vertices 100000] [--steps 3] [--members 10000]

Each measurement runs in its own child process so that its peak resident set size
(``resource.getrusage(RUSAGE_SELF).ru_maxrss`` at its end) is its own; the solve also reports
tracemalloc's peak of Python and numpy allocations.  Prints a Markdown table; asserts nothing.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import textwrap
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PYTHON = "/usr/bin/python3"
LIMIT_BYTES = 2 * 1024 ** 3


def square_spec(divisions, steps, mode="uniform"):
    """A 10 m square with a sine bump on one side, a grid of divisions x divisions cells, rows
    and columns redistributed uniformly (the network a truss uses)."""
    return textwrap.dedent(f"""
        name = "memory"
        units = "m"
        [boundary]
        topology = "disk"
        [[boundary.sides]]
        x = "0"
        y = "10*t"
        z = "2*sin(pi*t)"
        range = [0, 1]
        [[boundary.sides]]
        points = [[0, 10, 0], [10, 10, 0]]
        [[boundary.sides]]
        points = [[10, 10, 0], [10, 0, 0]]
        [[boundary.sides]]
        points = [[10, 0, 0], [0, 0, 0]]
        [mesh]
        divisions = [{divisions}, {divisions}]
        pattern = "grid"
        [flow]
        time_step = 6.25e-3
        steps = {steps}
        [redistribution]
        mode = "{mode}"
        omega = 100
        families = ["rows", "columns", "boundary"]
    """)


SOLVE_CHILD = """
import json, os, resource, sys, time, tracemalloc
sys.path.insert(0, {root!r})
tracemalloc.start()
from TrussWorkbench.spec import load_spec
from TrussWorkbench.core.pipeline import solve_spec
started = time.perf_counter()
solution = solve_spec(load_spec({spec!r}))
seconds = time.perf_counter() - started
current, peak = tracemalloc.get_traced_memory()
print("RESULT " + json.dumps({{
    "vertices": solution.report["mesh"]["vertices"], "edges": solution.report["mesh"]["edges"],
    "steps": solution.report["solver"]["steps"],
    "solver_seconds": solution.report["solver"]["seconds"], "seconds": seconds,
    "tracemalloc_peak": peak,
    "maxrss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}}))
"""


def run_child(code, timeout=3600):
    """Run ``code`` in a fresh interpreter -> the RESULT dict it prints (with its own peak
    RSS, ``maxrss``, from RUSAGE_SELF: RUSAGE_CHILDREN would be the largest child so far)."""
    done = subprocess.run([PYTHON, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout)
    if done.returncode != 0:
        raise SystemExit(f"child failed ({done.returncode}):\n{done.stderr[-3000:]}")
    line = next(l for l in done.stdout.splitlines() if l.startswith("RESULT "))
    return json.loads(line[7:])


def measure_solve(vertices, steps, folder):
    divisions = int(math.ceil(math.sqrt(vertices))) - 1
    spec = os.path.join(folder, f"memory-{divisions}.toml")
    with open(spec, "w", encoding="utf-8") as stream:
        stream.write(square_spec(divisions, steps))
    return run_child(SOLVE_CHILD.format(root=ROOT, spec=spec))


DOCUMENT_CHILD = """
import json, os, resource, sys, time, zipfile
sys.path.insert(0, {root!r})
from TrussWorkbench.document.freecad_path import ensure_freecad
FreeCAD = ensure_freecad()
import TrussWorkbench as tw
doc = FreeCAD.newDocument("members")
n, m = {n}, {m}
sides = [{{"x": "0", "y": "10000*t", "z": "2000*sin(pi*t)", "range": [0, 1]}},
         {{"x": "10000*t", "y": "10000", "z": "0", "range": [0, 1]}},
         {{"x": "10000", "y": "10000 - 10000*t", "z": "0", "range": [0, 1]}},
         {{"x": "10000 - 10000*t", "y": "0", "z": "0", "range": [0, 1]}}]
started = time.perf_counter()
boundary = tw.make_boundary(doc, sides)
patch = tw.make_patch(boundary, divisions=(n, m), pattern="grid")
network = tw.make_network(patch, families=["rows", "columns", "boundary"])
solver = tw.make_form_finding(patch, network, mode="uniform", omega=100, steps=3)
truss = tw.make_truss(solver, diameter=40, wall=3, node_diameter=100)
doc.recompute()
recompute = time.perf_counter() - started
bad = [o.Name + ": " + o.Status for o in doc.Objects if hasattr(o, "Status") and not o.isValid()]
path = {path!r}
started = time.perf_counter()
doc.saveAs(path)
save = time.perf_counter() - started
with zipfile.ZipFile(path) as archive:
    parts = sorted(((i.filename, i.file_size, i.compress_size) for i in archive.infolist()),
                   key=lambda p: -p[2])
started = time.perf_counter()
FreeCAD.closeDocument(doc.Name)
doc = FreeCAD.openDocument(path)
reopen = time.perf_counter() - started
print("RESULT " + json.dumps({{
    "members": doc.getObject("Truss").MemberCount,
    "nodes": doc.getObject("Truss").NodeCount, "groups": doc.getObject("Truss").GroupCount,
    "bytes": os.path.getsize(path), "parts": parts[:6], "invalid": bad,
    "recompute_seconds": recompute, "save_seconds": save, "reopen_seconds": reopen,
    "maxrss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}}))
sys.stdout.flush()
os._exit(0)
"""


def grid_for_members(members):
    """(n, m) of a grid whose edge count 3nm + n + m is nearest ``members`` (n = m or m + 1)."""
    best = None
    for n in range(2, 2000):
        for m in (n - 1, n):
            edges = 3 * n * m + n + m
            if best is None or abs(edges - members) < abs(best[2] - members):
                best = (n, m, edges)
        if 3 * n * (n - 1) > 2 * members:
            break
    return best


def measure_document(members, folder):
    n, m, _ = grid_for_members(members)
    path = os.path.join(folder, f"members-{members}.FCStd")
    result = run_child(DOCUMENT_CHILD.format(root=ROOT, n=n, m=m, path=path))
    result["divisions"] = [n, m]
    return result


def mb(value):
    return f"{value / 1024 ** 2:.1f} MB"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=100000)
    parser.add_argument("--steps", type=int, default=3)
    parser.add_argument("--members", type=int, default=10000)
    args = parser.parse_args(argv)
    import tempfile
    folder = tempfile.mkdtemp(prefix="truss-memory-")
    print("## Memory of a solve (benchmarks/bench_memory.py)\n")
    print("| vertices | edges | steps | peak RSS | tracemalloc peak | s/step | under 2 GB |")
    print("|---:|---:|---:|---:|---:|---:|:---:|")
    solve = measure_solve(args.vertices, args.steps, folder)
    print(f"| {solve['vertices']} | {solve['edges']} | {solve['steps']} | "
          f"{mb(solve['maxrss'])} | {mb(solve['tracemalloc_peak'])} | "
          f"{solve['solver_seconds'] / max(solve['steps'], 1):.2f} | "
          f"{'yes' if solve['maxrss'] < LIMIT_BYTES else 'NO'} |")
    print(f"\n(whole solve with setup: {solve['seconds']:.1f} s)\n")
    print("## Size of a saved document\n")
    started = time.perf_counter()
    doc = measure_document(args.members, folder)
    print("| members | nodes | groups | grid | .FCStd | recompute s | save s | reopen s | "
          "peak RSS |")
    print("|---:|---:|---:|---|---:|---:|---:|---:|---:|")
    print(f"| {doc['members']} | {doc['nodes']} | {doc['groups']} | "
          f"{doc['divisions'][0]} x {doc['divisions'][1]} | {mb(doc['bytes'])} | "
          f"{doc['recompute_seconds']:.1f} | {doc['save_seconds']:.1f} | "
          f"{doc['reopen_seconds']:.1f} | {mb(doc['maxrss'])} |")
    print("\nlargest parts of the .FCStd (name, bytes, compressed):")
    for name, size, compressed in doc["parts"]:
        print(f"  {name:<24} {size:>12,d} {compressed:>12,d}")
    if doc["invalid"]:
        print("invalid objects:", doc["invalid"])
    print(f"\n({time.perf_counter() - started:.1f} s for the document measurement)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
