"""Triangle mesh files in numpy: OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary)
read in time linear in the file and in memory a few times the arrays, checked, and written.
Works without openmesh; where openmesh is installed, ``read_mesh`` also has OpenMesh build the
half-edge mesh as a second opinion (meshing/openmesh_adapter.py).

Shapes: V (n, 3) float64, F (m, 3) int64 (polygons split into fans).  Every problem is a
MeshError naming the file; a declared size is compared with the file's size before anything
is allocated (a PLY header declaring 1e9 vertices in a small file is refused at once).
"""

import os
import re
import warnings

import numpy as np

from ..core.errors import MeshError
from ..core.mesh.surface_mesh import SurfaceMesh
from .half_edges import check_half_edges
from .text_formats import mesh_format, parse_text, write_text

PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
             "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
             "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
             "float64": "f8"}
_BLANK = np.zeros(256, dtype=bool)          # what bytes.split() splits on
_BLANK[[9, 10, 11, 12, 13, 32]] = True
STL_RECORD = np.dtype([("normal", "<f4", 3), ("points", "<f4", (3, 3)), ("attribute", "<u2")])


def read_mesh(path, name=None, second_opinion=True):
    """Read a triangle mesh file into a checked SurfaceMesh.

    Text is parsed in double precision, binary PLY with its declared types, STL in single
    precision with equal points merged into shared vertices.  Then: finite vertices, faces
    (core.mesh.surface_mesh.validate_faces), half-edge checks (half_edges.check_half_edges:
    what OpenMesh
    would drop), vertices used by no face dropped.  With openmesh installed and
    ``second_opinion``, OpenMesh must keep every face too.

    Raises:
        MeshError: a missing, empty or non-regular file, an unknown format, a line or header
            that does not parse, a size the file does not hold, no faces, a NaN vertex, a bad
            face, an inconsistent orientation or a non-manifold vertex.
    """
    path = os.fspath(path)
    name = name or os.path.basename(path)
    extension = mesh_format(path, name)
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise MeshError(f"{name}: no such mesh file (or it is empty): {path}")
    with open(path, "rb") as handle:
        data = handle.read()
    V, F = parse_mesh_bytes(data, extension, name, path)
    if len(F) == 0:
        raise MeshError(f"{name}: no triangles in {path}; check the file")
    mesh = SurfaceMesh(V, F, name)                # NaN vertices, bad faces: named errors
    check_half_edges(mesh.F, mesh.vertex_count, name)
    used = np.zeros(mesh.vertex_count, dtype=bool)
    used[mesh.F.ravel()] = True
    if not used.all():
        remap = np.cumsum(used) - 1
        mesh = SurfaceMesh(mesh.V[used], remap[mesh.F], name, validate=False)
    if second_opinion:
        from . import openmesh_adapter  # optional: imports openmesh when installed
        openmesh_adapter.second_opinion(mesh)
    return mesh


def parse_mesh_bytes(data, extension, name, path="the file"):
    """(V, F) of a mesh file's bytes; the fast parsers first, the line-by-line one
    (text_formats.parse_text) for the message of a text file that does not parse."""
    if extension == ".stl":
        return _stl(data, name, path)
    if extension == ".ply":
        header, body_start = _ply_header(data, name, path)
        if header["format"] != "ascii":
            return _ply_binary(data, header, body_start, name, path)
    try:
        if extension == ".obj":
            return _obj(data)
        if extension == ".off":
            return _off(data)
        return _ply_ascii(data, header, body_start)
    except (ValueError, IndexError, KeyError, OverflowError):
        pass
    try:
        parsed = parse_text(path, extension, name, data=data)
    except MeshError:
        raise
    except (ValueError, IndexError, KeyError, StopIteration, OverflowError):
        parsed = None
    if parsed is None:
        raise MeshError(f"{name}: {path} does not parse as {extension[1:]}; check the file")
    return parsed


def _fans(ids, sizes, name="mesh"):
    """(m, 3) triangles of polygons given as flat ids and per-polygon sizes (fans)."""
    sizes = np.asarray(sizes, dtype=np.int64)
    if sizes.size and sizes.min() < 3:
        short = int(np.argmax(sizes < 3))
        raise MeshError(f"{name}: face {short} has fewer than three vertices; remove it")
    if sizes.size and (sizes == 3).all():
        return ids.reshape(-1, 3)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    per_face = sizes - 2
    face = np.repeat(np.arange(len(sizes)), per_face)
    j = np.arange(len(face)) - np.repeat(np.cumsum(per_face) - per_face, per_face) + 1
    first = starts[face]
    return np.column_stack([ids[first], ids[first + j], ids[first + j + 1]])


class _Lines:
    """The lines of a text file as byte ranges (no Python object per line): starts (k,),
    ends (k,) exclusive of the newline, over raw (bytes as uint8)."""

    def __init__(self, data):
        self.raw = np.frombuffer(data, dtype=np.uint8)
        newlines = np.flatnonzero(self.raw == 10)
        self.starts = np.concatenate([[0], newlines + 1])
        self.ends = np.concatenate([newlines, [len(self.raw)]])

    def first_bytes(self, count=2):
        """(k, count) uint8: the first bytes of every line (0 past its end)."""
        head = np.zeros((len(self.starts), count), dtype=np.uint8)
        for k in range(count):
            inside = self.starts + k < self.ends
            head[inside, k] = self.raw[self.starts[inside] + k]
        return head

    def numbers(self, keep, dtype, skip=0):
        """(values, counts): the numbers on the kept lines (a bool mask or an index range)
        after their first ``skip`` bytes, parsed in C, and how many each line holds.

        Raises:
            ValueError: a word that is not a number (the caller falls back to the
                line-by-line parser for the message)."""
        kept = np.zeros(len(self.starts), dtype=bool)
        kept[keep] = True
        lines = np.flatnonzero(kept)
        if not len(lines):
            return np.zeros(0, dtype=dtype), np.zeros(0, dtype=np.int64)
        first, last = lines[0], lines[-1]               # only the span of the kept lines
        lo, hi = self.starts[first], self.ends[last]
        starts = self.starts[lines] - lo
        ends = self.ends[lines] - lo
        lengths = np.diff(np.append(self.starts[first:last + 1], hi + 1))
        if kept[first:last + 1].all():                 # one block of lines (the usual file)
            block = self.raw[lo:hi].copy()
        else:
            block = np.where(np.repeat(kept[first:last + 1], lengths)[:hi - lo],
                             self.raw[lo:hi], np.uint8(32))
        block[self.ends[first:last] - lo] = 10                     # every newline stays
        for k in range(skip):                                      # the "v " of "v x y z"
            inside = starts + k < ends
            block[starts[inside] + k] = 32
        if "int" in np.dtype(dtype).name and 47 in block:          # "f 1/2/3": drop after '/'
            block = _without_slash_suffixes(block)
        blank = _BLANK[block]
        word_start = np.flatnonzero(~blank & np.concatenate([[True], blank[:-1]]))
        line_of_word = np.searchsorted(starts, word_start, side="right") - 1
        counts = np.bincount(line_of_word, minlength=len(starts))
        with warnings.catch_warnings():
            warnings.simplefilter("error")               # numpy warns on an unparsed word
            try:
                values = np.fromstring(block.tobytes(), dtype=dtype, sep=" ")
            except (DeprecationWarning, ValueError):
                raise ValueError("a word that is not a number") from None
        if values.size != counts.sum():
            raise ValueError("a word that is not a number")
        return values, counts


def _without_slash_suffixes(block):
    """Blank every byte from a '/' to the end of its word ("7/3/2" -> "7    ")."""
    blank = _BLANK[block]
    slashes = np.cumsum(block == 47, dtype=np.int32)
    at_last_blank = np.maximum.accumulate(np.where(blank, slashes, 0))
    block = block.copy()
    block[(slashes - at_last_blank) > 0] = 32
    return block


def _obj(data):
    lines = _Lines(data)
    head = lines.first_bytes(2)
    if ((head[:, 0] == 32) | (head[:, 0] == 9)).any():
        raise ValueError("indented lines: the line-by-line parser reads them")
    second_blank = (head[:, 1] == 32) | (head[:, 1] == 9)
    is_vertex, is_face = (head[:, 0] == ord("v")) & second_blank, \
        (head[:, 0] == ord("f")) & second_blank
    V, counts = lines.numbers(is_vertex, np.float64, skip=2)
    if (counts != 3).any():
        raise ValueError("a vertex line without exactly x, y and z")
    ids, sizes = lines.numbers(is_face, np.int64, skip=2)
    if ids.size and ids.min() < 1:
        raise ValueError("relative or zero indices: the line-by-line parser resolves them")
    return V.reshape(-1, 3), _fans(ids - 1, sizes)


def _off(data):
    if b"#" in data:
        raise ValueError("comments: the line-by-line parser reads them")
    lines = _Lines(data)
    nonblank = [k for k in range(min(len(lines.starts), 4))
                if data[lines.starts[k]:lines.ends[k]].split()]
    header = data[lines.starts[nonblank[0]]:lines.ends[nonblank[0]]].split()
    counts, first = header[1:], nonblank[0] + 1
    if len(counts) < 2:
        counts, first = data[lines.starts[nonblank[1]]:lines.ends[nonblank[1]]].split(), \
            nonblank[1] + 1
    nv, nf = int(counts[0]), int(counts[1])
    if len(lines.starts) < first + nv + nf:
        raise ValueError("fewer lines than declared")
    V, per_line = lines.numbers(slice(first, first + nv), np.float64)
    if (per_line != 3).any():
        raise ValueError("a vertex line without exactly x, y and z")
    return V.reshape(-1, 3), _counted_faces(lines, slice(first + nv, first + nv + nf))


def _counted_faces(lines, rows):
    """Faces of lines "k i1 ... ik" (OFF, ASCII PLY)."""
    values, per_line = lines.numbers(rows, np.int64)
    first = np.concatenate([[0], np.cumsum(per_line)[:-1]])
    sizes = values[first] if values.size else np.zeros(0, dtype=np.int64)
    if (per_line != sizes + 1).any():
        raise ValueError("a face line whose count does not match its indices")
    keep = np.ones(len(values), dtype=bool)
    keep[first] = False
    return _fans(values[keep], sizes)


def _ply_header(data, name, path):
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise MeshError(f"{name}: {path} is not a PLY file (no 'ply' ... 'end_header' header); "
                        "check the file")
    newline = data.find(b"\n", end)
    body_start = len(data) if newline < 0 else newline + 1
    header = {"format": None, "elements": []}
    try:
        for line in data[:end].decode("ascii", "replace").splitlines():
            words = line.split()
            if words[:1] == ["format"]:
                header["format"] = {"ascii": "ascii", "binary_little_endian": "<",
                                    "binary_big_endian": ">"}[words[1]]
            elif words[:1] == ["element"]:
                count = int(words[2])
                if count < 0:
                    raise ValueError
                header["elements"].append({"name": words[1], "count": count, "properties": []})
            elif words[:1] == ["property"]:
                if words[1] == "list":
                    prop = (words[4], "list", PLY_TYPES[words[2]], PLY_TYPES[words[3]])
                else:
                    prop = (words[2], "scalar", PLY_TYPES[words[1]], None)
                header["elements"][-1]["properties"].append(prop)
    except (IndexError, KeyError, ValueError):
        raise MeshError(f"{name}: the PLY header of {path} does not parse (line {line!r}); "
                        "check the file") from None
    if header["format"] is None:
        raise MeshError(f"{name}: the PLY header of {path} has no format line; check the file")
    return header, body_start


def _ply_ascii(data, header, body_start):
    lines = _Lines(data)
    at = int(np.searchsorted(lines.starts, body_start))
    V, F = np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    for element in header["elements"]:
        rows, at = slice(at, at + element["count"]), at + element["count"]
        if at > len(lines.starts):
            raise ValueError("fewer lines than declared")
        names = [p[0] for p in element["properties"]]
        if element["name"] == "vertex":
            values, per_line = lines.numbers(rows, np.float64)
            if (per_line != len(names)).any():
                raise ValueError("a vertex line without one number per property")
            table = values.reshape(-1, len(names))
            V = table[:, [names.index(axis) for axis in "xyz"]]
        elif element["name"] == "face":
            if len(names) != 1:
                raise ValueError("face properties besides the list: line by line")
            F = _counted_faces(lines, rows)
    return V, F


def _ply_binary(data, header, at, name, path):
    """Binary PLY: every element of scalars read as one structured array; a face element's
    list of indices read as one array when every face is a triangle, face by face otherwise."""
    order = header["format"]
    V, F = np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    for element in header["elements"]:
        count, props = element["count"], element["properties"]
        if all(kind == "scalar" for _, kind, _, _ in props):
            dtype = np.dtype([(p, order + t) for p, _, t, _ in props])
            _require_bytes(data, at, count * dtype.itemsize, element, name, path)
            block = np.frombuffer(data, dtype=dtype, count=count, offset=at)
            at += count * dtype.itemsize
            if element["name"] == "vertex":
                missing = [axis for axis in "xyz" if axis not in dtype.names]
                if missing:
                    raise MeshError(f"{name}: the PLY vertices of {path} have no {missing[0]}; "
                                    "check the file")
                V = np.column_stack([block[axis].astype(np.float64) for axis in "xyz"])
            continue
        if len(props) != 1 or element["name"] != "face":
            raise MeshError(f"{name}: {path}: PLY element {element['name']!r} mixes lists and "
                            "scalars; save the mesh as ASCII PLY, OBJ or OFF")
        _, _, count_type, index_type = props[0]
        triangle = np.dtype([("k", order + count_type), ("ids", order + index_type, 3)])
        if count == 0:
            continue
        _require_bytes(data, at, count * np.dtype(count_type).itemsize, element, name, path)
        if at + count * triangle.itemsize <= len(data):
            block = np.frombuffer(data, dtype=triangle, count=count, offset=at)
            if (block["k"] == 3).all():
                F = block["ids"].astype(np.int64)
                at += count * triangle.itemsize
                continue
        F, at = _ply_binary_polygons(data, at, count, order + count_type, order + index_type,
                                     element, name, path)
    return V, F


def _ply_binary_polygons(data, at, count, count_type, index_type, element, name, path):
    count_size, index_size = np.dtype(count_type).itemsize, np.dtype(index_type).itemsize
    ids, sizes = [], []
    for _ in range(count):
        _require_bytes(data, at, count_size, element, name, path)
        k = int(np.frombuffer(data, dtype=count_type, count=1, offset=at)[0])
        at += count_size
        _require_bytes(data, at, k * index_size, element, name, path)
        ids.append(np.frombuffer(data, dtype=index_type, count=k, offset=at))
        sizes.append(k)
        at += k * index_size
    flat = np.concatenate(ids).astype(np.int64) if ids else np.zeros(0, dtype=np.int64)
    return _fans(flat, sizes, name), at


def _require_bytes(data, at, needed, element, name, path):
    if at + needed > len(data):
        raise MeshError(f"{name}: {path} declares {element['count']:,} {element['name']} "
                        f"elements but holds only {max(len(data) - at, 0):,} of the {needed:,} "
                        "bytes they need (a truncated or damaged file); check the file")


def _stl(data, name, path):
    """Triangles of a binary or ASCII STL; equal points merged into one vertex."""
    if len(data) >= 84:
        count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
        if len(data) == 84 + 50 * count:
            points = np.frombuffer(data, dtype=STL_RECORD, count=count, offset=84)["points"]
            return _merged(points.reshape(-1, 3), name)
    if not data.lstrip()[:5].lower() == b"solid":
        raise MeshError(f"{name}: {path} is neither binary STL (84 + 50 bytes per triangle) nor "
                        "ASCII STL ('solid ...'); check the file")
    words = re.findall(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)", data, flags=re.IGNORECASE)
    try:
        points = np.array([w for row in words for w in row], dtype=np.float64).reshape(-1, 3)
    except ValueError:
        raise MeshError(f"{name}: a vertex line of {path} does not parse as numbers; check the "
                        "file") from None
    if len(points) % 3:
        raise MeshError(f"{name}: {path} has {len(points)} vertex lines, not three per facet; "
                        "check the file")
    return _merged(points, name)


def _merged(points, name):
    """(V, F) of a triangle soup (3m, 3): equal points become one vertex (first seen first).

    Points are grouped by their bit patterns (single precision: x and y in one 64-bit key, z in
    a second: two integer sort keys instead of three float ones)."""
    finite = np.isfinite(points).all(axis=1)
    if not finite.all():
        corner = int(np.argmin(finite))
        raise MeshError(f"{name}: triangle {corner // 3} has a NaN or infinite coordinate; fix "
                        "the file")
    points = np.ascontiguousarray(points + points.dtype.type(0))   # -0.0 is 0.0
    if points.dtype == np.float32:
        bits = points.view(np.uint32)
        keys = [bits[:, 2], (bits[:, 0].astype(np.uint64) << np.uint64(32)) | bits[:, 1]]
    else:
        bits = points.view(np.uint64)
        keys = [bits[:, 2], bits[:, 1], bits[:, 0]]
    order = np.lexsort(keys)
    new = np.zeros(len(points), dtype=bool)
    new[:1] = True
    for key in keys:
        ranked = key[order]
        new[1:] |= ranked[1:] != ranked[:-1]
    group = np.cumsum(new) - 1
    count = int(group[-1]) + 1 if len(group) else 0
    first_seen = np.full(count, len(points), dtype=np.int64)
    np.minimum.at(first_seen, group, order)
    rank = np.empty_like(first_seen)
    rank[np.argsort(first_seen, kind="stable")] = np.arange(count)
    index = np.empty(len(points), dtype=np.int64)
    index[order] = rank[group]
    V = np.empty((count, 3))
    V[rank] = points[first_seen]
    return V, index.reshape(-1, 3)


def write_mesh(mesh, path):
    """Write a SurfaceMesh to .obj/.off/.ply (text, 17 significant digits) or .stl (binary,
    single precision by format), after the same checks as read_mesh.

    Raises:
        MeshError: an unknown format, invalid faces, or a file that could not be written.
    """
    path = os.fspath(path)
    name = getattr(mesh, "name", "mesh")
    extension = mesh_format(path, name)
    mesh = SurfaceMesh(mesh.V, mesh.F, name)
    check_half_edges(mesh.F, mesh.vertex_count, name)
    try:
        if extension == ".stl":
            record = np.zeros(len(mesh.F), dtype=STL_RECORD)
            corners = mesh.V[mesh.F]
            normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
            length = np.linalg.norm(normal, axis=1, keepdims=True)
            record["normal"] = np.divide(normal, length, out=np.zeros_like(normal),
                                         where=length > 0)
            record["points"] = corners
            with open(path, "wb") as handle:
                handle.write(b"TrussWorkbench binary STL".ljust(80, b" ")
                             + np.uint32(len(mesh.F)).tobytes() + record.tobytes())
        else:
            write_text(mesh.V, mesh.F, path, extension)
    except OSError as exc:
        raise MeshError(f"{name}: cannot write {path} ({exc.strerror}); check the folder") \
            from None
    return path

