"""Text mesh formats in numpy: OBJ, OFF and ASCII PLY read and written in double precision,
and the face/vertex counts a file declares (to catch what OpenMesh drops).  No openmesh here.

``FORMATS`` is the one list of the mesh files read and written (the numpy readers of
mesh_files.py, the OpenMesh ones of openmesh_adapter.py, ``surface.file`` in spec/parse.py); it is
here, in the module both readers import (openmesh_adapter.py cannot import mesh_files.py,
which imports it for the second opinion).

Shapes: V (n, 3) float64, F (m, 3) int64 (polygons split into fans).
"""

import os

import numpy as np

from ..core.errors import MeshError

FORMATS = (".obj", ".off", ".ply", ".stl")


def mesh_format(path, name):
    """The extension of ``path`` (lower case) when it is one of FORMATS, else a MeshError
    naming ``name`` and the formats."""
    extension = os.path.splitext(str(path))[1].lower()
    if extension not in FORMATS:
        raise MeshError(f"{name}: unknown mesh format {extension or '(none)'!r}; use one of "
                        f"{', '.join(FORMATS)}")
    return extension


def declared_counts(path):
    """(vertices, polygons, triangles) a mesh file declares; any may be None where unknown.

    triangles counts a k-gon as k - 2 (what triangulation makes); binary PLY gives no polygon
    sizes; STL declares no shared vertices.
    """
    extension = os.path.splitext(path)[1].lower()
    with open(path, "rb") as handle:
        data = handle.read()
    if extension == ".stl":
        if len(data) >= 84:
            count = int(np.frombuffer(data[80:84], dtype="<u4")[0])
            if len(data) == 84 + 50 * count:
                return None, count, count
        count = data.lower().count(b"endfacet")
        return None, count, count
    text = data.decode("latin-1")
    if extension == ".obj":
        lines = text.splitlines()
        sizes = [len(line.split()) - 1 for line in lines if line.startswith(("f ", "f\t"))]
        vertices = sum(1 for line in lines if line.startswith(("v ", "v\t")))
        return vertices, len(sizes), sum(max(k - 2, 0) for k in sizes)
    if extension == ".off":
        lines = [t for t in (line.split("#")[0].split() for line in text.splitlines()) if t]
        header = lines[0]
        counts, body = header[1:], 1
        if len(counts) < 2:
            counts, body = lines[1], 2
        nv, nf = int(counts[0]), int(counts[1])
        sizes = [int(t[0]) for t in lines[body + nv:body + nv + nf]]
        return nv, nf, sum(max(k - 2, 0) for k in sizes)
    end = text.find("end_header")
    faces = vertices = None
    for line in text[:end].splitlines():
        words = line.split()
        if words[:2] == ["element", "face"]:
            faces = int(words[2])
        if words[:2] == ["element", "vertex"]:
            vertices = int(words[2])
    if "format ascii" in text[:end] and faces is not None and vertices is not None:
        body = [line.split() for line in text[end:].splitlines()[1:] if line.strip()]
        sizes = [int(t[0]) for t in body[vertices:vertices + faces]]
        return vertices, faces, sum(max(k - 2, 0) for k in sizes)
    return vertices, faces, None


def parse_text(path, extension, name, data=None):
    """(V (n, 3), F (m, 3)) of an OBJ, OFF or ASCII PLY file (line by line: the reference
    parser, and the one that names the line that does not parse); None for binary formats."""
    if extension == ".stl":
        return None
    if data is None:
        with open(path, "rb") as handle:
            data = handle.read()
    if extension == ".ply" and b"format ascii" not in data[:data.find(b"end_header")]:
        return None
    lines = data.decode("latin-1").splitlines()
    number = 0
    try:
        if extension == ".obj":
            vertices, faces = [], []
            for number, line in enumerate(lines, 1):
                words = line.split()
                if not words:
                    continue
                if words[0] == "v":
                    vertices.append(_xyz(words[1:]))
                elif words[0] == "f":
                    ids = [int(w.split("/")[0]) for w in words[1:]]
                    faces.append([i - 1 if i > 0 else len(vertices) + i for i in ids])
        elif extension == ".off":
            body = [(n, l.split("#")[0].split()) for n, l in enumerate(lines, 1)]
            body = [(n, w) for n, w in body if w]
            number, header = body[0]
            counts, first = header[1:], 1
            if len(counts) < 2:
                (number, counts), first = body[1], 2
            nv, nf = int(counts[0]), int(counts[1])
            vertices = [_xyz(w) for number, w in body[first:first + nv]]
            faces = [[int(x) for x in w[1:1 + int(w[0])]]
                     for number, w in body[first + nv:first + nv + nf]]
        else:
            vertices, faces = _parse_ply(lines)
    except (ValueError, IndexError) as error:
        where = f"line {number} of {path}" if number else f"{path} ({error})"
        raise MeshError(f"{name}: {where} does not parse as {extension[1:]}; "
                        "check the file") from None
    V = np.array(vertices, dtype=np.float64).reshape(-1, 3) if vertices else np.zeros((0, 3))
    short = [k for k, face in enumerate(faces) if len(face) < 3]
    if short:
        raise MeshError(f"{name}: face {short[0]} has fewer than three vertices; remove it")
    fans = [[face[0], face[k], face[k + 1]] for face in faces for k in range(1, len(face) - 1)]
    return V, np.array(fans, dtype=np.int64).reshape(-1, 3)


def _xyz(words):
    """x, y, z of a vertex line; ValueError (reported with the line) when fewer are given."""
    if len(words) < 3:
        raise ValueError("a vertex needs x, y and z")
    return [float(w) for w in words[:3]]


def _parse_ply(lines):
    end = next(k for k, line in enumerate(lines) if line.strip() == "end_header")
    elements, properties = [], {}
    for line in lines[:end]:
        words = line.split()
        if words[:1] == ["element"]:
            elements.append((words[1], int(words[2])))
            properties[words[1]] = []
        elif words[:1] == ["property"] and elements:
            properties[elements[-1][0]].append(words[-1])
    rows = [line.split() for line in lines[end + 1:] if line.strip()]
    vertices, faces, at = [], [], 0
    for element, count in elements:
        block, at = rows[at:at + count], at + count
        if len(block) < count:
            raise ValueError(f"{count} {element} lines declared, {len(block)} given")
        if element == "vertex":
            axes = [properties["vertex"].index(axis) for axis in "xyz"]
            vertices = [[float(row[a]) for a in axes] for row in block]
        elif element == "face":
            faces = [[int(x) for x in row[1:1 + int(row[0])]] for row in block]
    return vertices, faces


def write_text(V, F, path, extension):
    vertex_lines = "\n".join(" ".join(f"{c:.17g}" for c in p) for p in V.tolist())
    if extension == ".obj":
        faces = "\n".join(f"f {a} {b} {c}" for a, b, c in (F + 1).tolist())
        text = (f"# {len(V)} vertices, {len(F)} faces\n"
                + "\n".join("v " + line for line in vertex_lines.splitlines()) + "\n"
                + faces + "\n")
    else:
        faces = "\n".join(f"3 {a} {b} {c}" for a, b, c in F.tolist())
        if extension == ".off":
            header = f"OFF\n{len(V)} {len(F)} 0\n"
        else:
            header = ("ply\nformat ascii 1.0\n"
                      f"element vertex {len(V)}\nproperty double x\nproperty double y\n"
                      f"property double z\nelement face {len(F)}\n"
                      "property list uchar int vertex_indices\nend_header\n")
        text = header + vertex_lines + "\n" + faces + "\n"
    with open(path, "w", encoding="ascii") as handle:
        handle.write(text)
