"""Reading a triangle mesh file (meshing/mesh_files.py, numpy) beside OpenMesh's own reader
(``openmesh.read_trimesh``, C++) on the same files in the same run: a bump surface of about one
million triangles written as OBJ, OFF, binary PLY and binary STL.  Each read runs in a fresh
process so that its peak memory (ru_maxrss above the resident size after the imports) is its
own; the seconds are wall time, with the process's CPU time beside them (the machine
may be shared: the load average is printed).
The numpy reader also checks everything (finite vertices, faces, orientation, non-manifold
vertices); OpenMesh's reader checks nothing and reads single precision.

Usage: /usr/bin/python3 benchmarks/bench_mesh_reading.py [--triangles 1000000]"""

import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

import common  # noqa: F401  (puts the repository on sys.path)
from TrussWorkbench.core.mesh.surface_mesh import SurfaceMesh
from TrussWorkbench.meshing import mesh_files
from TrussWorkbench.meshing.text_formats import write_text

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

MEASURE = """
import resource, sys, time
sys.path.insert(0, {root!r})
import numpy as np
from TrussWorkbench.meshing import mesh_files, openmesh_adapter
reader = {reader!r}
if reader == "openmesh":
    import openmesh
with open("/proc/self/statm") as statm:          # resident pages now (not the import peak)
    before = int(statm.read().split()[1]) * resource.getpagesize() / 1024
started, cpu_started = time.perf_counter(), time.process_time()
if reader == "numpy":
    mesh = mesh_files.read_mesh({path!r}, second_opinion=False)
    faces = mesh.face_count
elif reader == "numpy+openmesh check":
    mesh = mesh_files.read_mesh({path!r}, second_opinion=True)
    faces = mesh.face_count
else:
    faces = openmesh.read_trimesh({path!r}).n_faces()
seconds, cpu = time.perf_counter() - started, time.process_time() - cpu_started
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
print(seconds, cpu, peak * 1024, faces)
"""


def bump(triangles):
    """(V, F) of z = 0.2 sin(pi x) sin(pi y) on the unit square, about ``triangles`` faces."""
    k = max(2, int(round(np.sqrt(triangles / 2))))
    u, v = np.meshgrid(np.linspace(0, 1, k + 1), np.linspace(0, 1, k + 1), indexing="ij")
    V = np.column_stack([u.ravel(), v.ravel(), (0.2 * np.sin(np.pi * u) * np.sin(np.pi * v))
                         .ravel()])
    ids = np.arange((k + 1) ** 2).reshape(k + 1, k + 1)
    a, b, c, d = ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), \
        ids[:-1, 1:].ravel()
    return V, np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def write_binary_ply(V, F, path):
    vertices = np.zeros(len(V), dtype=[("x", "<f8"), ("y", "<f8"), ("z", "<f8")])
    vertices["x"], vertices["y"], vertices["z"] = V.T
    faces = np.zeros(len(F), dtype=[("k", "u1"), ("ids", "<i4", 3)])
    faces["k"], faces["ids"] = 3, F
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(V)}\n"
              "property double x\nproperty double y\nproperty double z\n"
              f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    with open(path, "wb") as handle:
        handle.write(header.encode() + vertices.tobytes() + faces.tobytes())


def measure(reader, path):
    code = MEASURE.format(root=ROOT, reader=reader, path=path)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=900)
    if done.returncode != 0:
        return None
    seconds, cpu, peak, faces = done.stdout.split()
    return float(seconds), float(cpu), float(peak), int(faces)


def openmesh_installed():
    done = subprocess.run([sys.executable, "-c", "import openmesh"], capture_output=True)
    return done.returncode == 0


def main(triangles=1_000_000):
    V, F = bump(triangles)
    readers = ["numpy", "numpy+openmesh check", "openmesh"] if openmesh_installed() \
        else ["numpy"]
    print(f"# mesh reading: {len(F):,} triangles, {len(V):,} vertices ({common.machine()})\n")
    print("| file | MB | reader | seconds (CPU) | peak memory MB (x file) | faces |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        files = {}
        for extension in (".obj", ".off"):
            files[extension] = os.path.join(folder, f"bump{extension}")
            write_text(V, F, files[extension], extension)
        files[".ply (binary)"] = os.path.join(folder, "bump.ply")
        write_binary_ply(V, F, files[".ply (binary)"])
        files[".stl (binary)"] = mesh_files.write_mesh(SurfaceMesh(V, F, "bump"),
                                                       os.path.join(folder, "bump.stl"))
        for label, path in files.items():
            size = os.path.getsize(path)
            for reader in readers:
                result = measure(reader, path)
                if result is None:
                    print(f"| {label} | {size / 1e6:.1f} | {reader} | failed | | |")
                    continue
                seconds, cpu, peak, faces = result
                print(f"| {label} | {size / 1e6:.1f} | {reader} | {seconds:.2f} ({cpu:.2f}) | "
                      f"{peak / 1e6:.0f} ({peak / size:.1f}x) | {faces:,} |")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=int, default=1_000_000)
    main(parser.parse_args().triangles)
