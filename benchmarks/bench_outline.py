"""Laying the clipped diamond lattice of an n-sided outline (issue 16), beside a peer.

    /usr/bin/python3 benchmarks/bench_outline.py [--spacings 1 0.5 0.25 0.125]

A regular pentagon of circumradius 7 at each member spacing: the nodes, the seconds of
``outline_patch`` (lattice, clipping, constrained triangulation, mean-value start), and the
same with the peer way of finding the edges a constraint crosses (every edge tested, numpy)
instead of the walk from the constraint's end (the peer only up to 2000 nodes).  Both give
as many faces; where four points of the strip lie on one circle the two may split them
differently, so the smallest angle of the layout is printed for both.
"""

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from TrussWorkbench.core.mesh import constrained_triangulation as cdt  # noqa: E402
from TrussWorkbench.core.layouts.boundary import polyline_side  # noqa: E402
from TrussWorkbench.core.layouts.outline_patch import outline_patch, smallest_angles  # noqa: E402


def pentagon(radius=7.0):
    angles = np.pi / 2 + 2 * np.pi * np.arange(5) / 5
    corners = np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(5)])
    return [polyline_side([corners[k], corners[(k + 1) % 5]]) for k in range(5)]


def timed(sides, spacing):
    started = time.perf_counter()
    patch = outline_patch(sides, spacing)
    return patch, time.perf_counter() - started


def layout_angle(patch):
    flat = np.column_stack([patch.uv, np.zeros(len(patch.uv))])
    return float(smallest_angles(flat, patch.mesh.F).min())


def main(spacings=(1.0, 0.5, 0.25, 0.125), peer_limit=2000):
    sides = pentagon()
    print("outline lattice (pentagon, circumradius 7): nodes, seconds walking, seconds peer")
    for spacing in spacings:
        patch, seconds = timed(sides, spacing)
        line = f"  spacing {spacing:<6g} {patch.mesh.vertex_count:6d} nodes  {seconds:7.3f} s"
        if patch.mesh.vertex_count <= peer_limit:
            walk = cdt._crossing_edges
            cdt._crossing_edges = cdt._crossing_edges_by_testing_all
            try:
                peer, peer_seconds = timed(sides, spacing)
            finally:
                cdt._crossing_edges = walk
            line += (f"  peer {peer_seconds:7.3f} s  faces {patch.mesh.face_count} / "
                     f"{peer.mesh.face_count}, smallest angle {layout_angle(patch):.1f} / "
                     f"{layout_angle(peer):.1f}")
        print(line)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spacings", type=float, nargs="+", default=[1.0, 0.5, 0.25, 0.125])
    main(tuple(parser.parse_args().spacings))
