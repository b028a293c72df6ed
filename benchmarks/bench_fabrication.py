"""Fabrication speed: tables, solids, STEP export and read-back for about 1000 and 2000 members.

    /usr/bin/python3 benchmarks/bench_fabrication.py [--members 1000 2000] [--out DIR]

Prints one line per size: members, groups, seconds for the tables (numpy), the placed solids
(truss_shape), the STEP export, the read-back, the CSV schedules and the picture, and the STEP
size.  Target: solids + STEP for 2000 members under 10 s.
"""

import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from TrussWorkbench.document.freecad_path import ensure_freecad  # noqa: E402

ensure_freecad()

from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh  # noqa: E402
from TrussWorkbench.fabrication import Profile, fabricate  # noqa: E402
from TrussWorkbench.fabrication.picture import structure_png  # noqa: E402
from TrussWorkbench.fabrication.schedules import write_cutlist_csv, write_node_csv  # noqa: E402
from TrussWorkbench.fabrication.solids import truss_shape  # noqa: E402
from TrussWorkbench.fabrication.step_export import export_step, read_step_summary  # noqa: E402


def dome_with_members(target, h=1000.0):
    """A split-quad grid dome with about ``target`` members (3 n m + n + m of them)."""
    n = max(2, int(round(np.sqrt(target / 3.0) * 1.2)))
    m = max(2, int(round((target - n) / (3 * n + 1))))
    i, j = np.meshgrid(np.arange(n + 1), np.arange(m + 1), indexing="xy")
    u, v = i.ravel() / n, j.ravel() / m
    V = np.c_[i.ravel() * h, j.ravel() * h, 0.2 * n * h * np.sin(np.pi * u) * np.sin(np.pi * v)]
    k = lambda a, b: b * (n + 1) + a  # noqa: E731
    F = [f for a in range(n) for b in range(m)
         for f in ([k(a, b), k(a + 1, b), k(a + 1, b + 1)],
                   [k(a, b), k(a + 1, b + 1), k(a, b + 1)])]
    return SurfaceMesh(V, np.array(F))


def run(target, folder):
    mesh = dome_with_members(target)
    times = {}
    began = time.perf_counter()
    fab = fabricate(mesh.V, mesh.edges, Profile("tube", 60.0, 4.0), 150.0, tolerance=5.0)
    times["tables"] = time.perf_counter() - began
    began = time.perf_counter()
    shape = truss_shape(fab)
    times["solids"] = time.perf_counter() - began
    path = os.path.join(folder, f"bench-{target}.step")
    info = export_step(fab, path, name=f"bench{target}")
    times["step"] = info["seconds"]
    began = time.perf_counter()
    summary = read_step_summary(path)
    times["read"] = time.perf_counter() - began
    began = time.perf_counter()
    write_cutlist_csv(fab, os.path.join(folder, f"bench-{target}-cutlist.csv"))
    write_node_csv(fab, os.path.join(folder, f"bench-{target}-nodes.csv"))
    times["csv"] = time.perf_counter() - began
    began = time.perf_counter()
    structure_png(mesh.V, mesh.edges, fab.group_of_member, fab.groups,
                  os.path.join(folder, f"bench-{target}.png"))
    times["png"] = time.perf_counter() - began
    members, nodes = len(fab.members.ids), len(fab.nodes.ids)
    assert len(shape.Solids) == members + nodes == len(summary["solids"])
    print(f"members {members:5d}  nodes {nodes:5d}  groups {len(fab.groups):3d}  "
          + "  ".join(f"{k} {v:6.3f} s" for k, v in times.items())
          + f"  solids+step {times['solids'] + times['step']:6.3f} s"
          + f"  STEP {info['bytes'] / 1e6:.2f} MB", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, nargs="+", default=[1000, 2000])
    parser.add_argument("--out", default=None, help="keep the files here (default: temporary)")
    args = parser.parse_args()
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        for target in args.members:
            run(target, args.out)
    else:
        with tempfile.TemporaryDirectory() as folder:
            for target in args.members:
                run(target, folder)


if __name__ == "__main__":
    main()
