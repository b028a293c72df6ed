"""Hypothesis strategies of benchmarks/fuzz.py: formulas (arithmetic, hostile, random text),
spec documents (valid on small meshes, broken, mangled TOML), static remeshing specs with random
OBJ meshes, and the small TOML writer they need (tomllib only reads)."""

import json
import math

import numpy as np
from hypothesis import strategies as st

from TrussWorkbench.core.layouts import expressions

# --------------------------------------------------------------------------- formulas

FUNCTIONS = sorted(expressions.FUNCTIONS)
NUMBERS = st.one_of(st.integers(-1000, 1000).map(str),
                    st.floats(-1e6, 1e6, allow_nan=False).map(lambda x: f"{x:.6g}"),
                    st.sampled_from(["0", "1", "2", "0.5", "1e-300", "1e300", "1e308", "100",
                                     "101", "-100", "1e5", "0.0", "3.0e2"]))
ATOMS = st.one_of(st.just("t"), st.just("pi"), st.just("e"), NUMBERS)


def _combine(children):
    binary = st.tuples(children, st.sampled_from(["+", "-", "*", "/", "^", "**"]),
                       children).map(lambda p: f"({p[0]} {p[1]} {p[2]})")
    unary = st.tuples(st.sampled_from(["-", "+"]), children).map(lambda p: f"{p[0]}{p[1]}")
    call = st.tuples(st.sampled_from(FUNCTIONS), children).map(lambda p: f"{p[0]}({p[1]})")
    return st.one_of(binary, unary, call)


ARITHMETIC = st.recursive(ATOMS, _combine, max_leaves=12)
# Fragments that are not arithmetic in t: names, calls, attributes, literals of other types.
HOSTILE = st.sampled_from([
    "__import__('os').system('true')", "t.real", "t[0]", "(lambda: 1)()", "[t]", "{t: 1}",
    "t if t else 1", "t < 1", "t and 1", "not t", "x", "os", "open('/etc/passwd')",
    "sin(t, t)", "sin()", "sin(t=1)", "sin(*[t])", "f'{t}'", "'text'", "b'x'", "None", "True",
    "1j", "t @ t", "t // 2", "t % 2", "t << 2", "~t", "(t := 1)", "...", "eval('1')",
    "().__class__", "t ^ 1e9", "10**400", "t**-1000", "9" * 400, "(" * 200 + "t" + ")" * 200,
    "sin" + "(sin" * 150 + "(t" + "))" * 75 + ")" * 76, "t;1", "t\n1", "#", "", "   ",
    "1e999", "nan", "inf", "-" * 1000 + "t", "+".join(["t"] * 400), "\x00", "t\u00a0+1",
])
EXPRESSION_TEXT = st.one_of(
    ARITHMETIC,
    st.tuples(ARITHMETIC, st.sampled_from(["+", "*", "-", " ", ""]), HOSTILE).map("".join),
    HOSTILE,
    st.text(alphabet="t0123456789.+-*/^()episncoqrxabl_ ,'[]", max_size=40),
    st.text(max_size=20),
)


# --------------------------------------------------------------------------- spec documents

def _float(low, high):
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


@st.composite
def disk_sides(draw):
    """Four sides of a perturbed quadrilateral, as formulas or polylines, shuffled and
    reversed (chain_sides must sort them out)."""
    scale = draw(st.sampled_from([1e-3, 1.0, 10.0, 1000.0, 1.0, 1e-99, 1e-50, 1e50, 1e99]))
    corners = np.array([[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]], dtype=float)
    corners[:, :2] += np.array(draw(st.lists(_float(-0.2, 0.2), min_size=8, max_size=8))
                               ).reshape(4, 2)
    corners[:, 2] = draw(st.lists(_float(-0.5, 0.5), min_size=4, max_size=4))
    corners *= scale
    sides = []
    for k in range(4):
        a, b = corners[k], corners[(k + 1) % 4]
        if draw(st.booleans()):
            a, b = b, a
        if draw(st.integers(0, 3)) == 0:
            middle = 0.5 * (a + b) + np.array([0, 0, draw(_float(-0.3, 0.3)) * scale])
            sides.append({"points": [a.tolist(), middle.tolist(), b.tolist()]})
            continue
        bump = draw(_float(-0.3, 0.3)) * scale
        side = {axis: f"{a[i]:.9g} + ({b[i] - a[i]:.9g})*t" for i, axis in enumerate("xyz")}
        side["z"] += f" + {bump:.6g}*sin(pi*t)"
        side["range"] = [0, 1]
        sides.append(side)
    rest = sides[1:]
    order = draw(st.permutations(range(3)))
    return scale, [sides[0]] + [rest[i] for i in order]


@st.composite
def annulus_sides(draw):
    r1 = draw(_float(0.2, 1.0))
    r2 = r1 + draw(_float(0.2, 1.0))
    height = draw(_float(-1.0, 1.0))
    rings = [{"x": f"{r1:.6g}*cos(2*pi*t)", "y": f"{r1:.6g}*sin(2*pi*t)", "z": "0",
              "range": [0, 1]},
             {"x": f"{r2:.6g}*cos(2*pi*t)", "y": f"{r2:.6g}*sin(2*pi*t)", "z": f"{height:.6g}",
              "range": [0, 1]}]
    return r2, rings


FAMILIES = {"grid": ["rows", "columns", "diagonals", "boundary"],
            "diamond": ["diagonals", "antidiagonals", "boundary"],
            "annulus": ["rings", "meridians", "boundary"]}


@st.composite
def valid_specs(draw):
    """A spec that should solve in well under a second: a small mesh, a few steps."""
    static = draw(st.integers(0, 5)) == 0
    spec = {"name": draw(st.sampled_from(["fuzz", "a-b_c.1", "X"])),
            "units": draw(st.sampled_from(["mm", "cm", "m"]))}
    if static:
        rows = draw(st.integers(2, 4))
        cols = draw(st.integers(2, 4))
        heights = draw(st.lists(_float(-0.4, 0.4), min_size=rows * cols,
                                max_size=rows * cols))
        spec["surface"] = {"bezier": [[[i / (rows - 1), j / (cols - 1), heights[i * cols + j]]
                                       for j in range(cols)] for i in range(rows)],
                           "samples": draw(st.integers(1, 4))}
        topology, scale = "disk", 1.0
    else:
        topology = draw(st.sampled_from(["disk", "disk", "disk", "annulus"]))
        scale, sides = draw(disk_sides() if topology == "disk" else annulus_sides())
        spec["boundary"] = {"topology": topology, "sides": sides}
    pattern = "annulus" if topology == "annulus" else draw(st.sampled_from(["grid", "diamond"]))
    low = 3 if topology == "annulus" else 1
    spec["mesh"] = {"divisions": [draw(st.integers(low, 8)), draw(st.integers(1, 6))],
                    "pattern": pattern}
    if not static:
        spec["mesh"]["initial"] = draw(st.sampled_from(["coons", "coons", "origin"]))
    flow = {"model": "static" if static else "mean-curvature",
            "time_step": draw(st.sampled_from([1e-4, 1e-3, 6.25e-3, 0.02, 0.1])),
            "steps": draw(st.integers(1, 12)),
            "tolerance": draw(st.sampled_from([0.0, 0.0, 1e-3, 0.1]))}
    if not static and topology == "disk" and draw(st.integers(0, 5)) == 0:
        flow.update(method="two-phase", refine=2)
    spec["flow"] = flow
    modes = ["uniform", "length"] if static else ["none", "uniform", "length"]
    mode = draw(st.sampled_from(modes))
    redistribution = {"mode": mode}
    if mode != "none":
        redistribution["omega"] = draw(st.sampled_from([1.0, 50.0, 100.0, 800.0, 1500.0]))
        allowed = FAMILIES[pattern]
        chosen = draw(st.lists(st.sampled_from(allowed), min_size=1, max_size=len(allowed),
                               unique=True))
        redistribution["families"] = chosen
        if mode == "length":
            spacing = scale / max(spec["mesh"]["divisions"])
            redistribution["length"] = float(f"{spacing * draw(_float(0.3, 3.0)):.6g}")
    spec["redistribution"] = redistribution
    return spec


JUNK = st.one_of(
    st.sampled_from([0, -1, 1, 2, 3, 2.5, -0.0, 1e308, -1e308, 10 ** 7, 2 ** 63 - 1,
                     float("nan"), float("inf"), float("-inf"), True, False, "", "text",
                     "1e9", [], [1], [0, 0], [[0, 0, 0]], {}, {"a": 1}, 1e-300, 5e-324]),
    st.integers(), st.floats(), st.text(max_size=12),
    st.lists(st.integers(-3, 3), max_size=4), EXPRESSION_TEXT)


def _paths(document, prefix=()):
    """Every (path, value) in a nested dict/list document."""
    found = []
    if isinstance(document, dict):
        items = document.items()
    elif isinstance(document, list):
        items = enumerate(document)
    else:
        return found
    for key, value in items:
        found.append((prefix + (key,), value))
        found.extend(_paths(value, prefix + (key,)))
    return found


def _set(document, path, value):
    target = document
    for key in path[:-1]:
        target = target[key]
    if value is _DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value


_DELETE = object()


@st.composite
def broken_specs(draw):
    """A valid spec with one to three things broken: a value replaced by junk, a key deleted or
    misspelt, an unknown key added."""
    spec = draw(valid_specs())
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(spec)
        if not paths:
            break
        path, _ = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["junk", "junk", "junk", "delete", "rename", "add"]))
        try:
            if action == "junk":
                _set(spec, path, draw(JUNK))
            elif action == "delete":
                _set(spec, path, _DELETE)
            elif action == "rename" and isinstance(path[-1], str):
                value = _get(spec, path)
                _set(spec, path, _DELETE)
                _set(spec, path[:-1] + (path[-1][:-1] or "k",), value)
            elif action == "add":
                container = _get(spec, path[:-1]) if len(path) > 1 else spec
                if isinstance(container, dict):
                    container[draw(st.sampled_from(["extra", "omega", "Mesh", "steps",
                                                    "divisions", "side"]))] = draw(JUNK)
        except (KeyError, IndexError, TypeError):
            pass
    return spec


EXTREMES = [5e-324, 1e-300, 1e-150, 1e-99, 1e-12, 1e12, 1e99, 1e150, 1e300, 1.7e308]


@st.composite
def extreme_specs(draw):
    """A valid spec with one number pushed to an extreme of double precision (same sign)."""
    spec = draw(valid_specs())
    numbers = [(path, value) for path, value in _paths(spec)
               if isinstance(value, float) or (isinstance(value, int)
                                               and not isinstance(value, bool))]
    if numbers:
        path, value = draw(st.sampled_from(numbers))
        extreme = draw(st.sampled_from(EXTREMES))
        _set(spec, path, -extreme if value < 0 else extreme)
    return spec


def _get(document, path):
    for key in path:
        document = document[key]
    return document


# ------------------------------------------------------------------ a small TOML writer

def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {toml_value(v)}"
                               for k, v in value.items()) + "}"
    raise TypeError(type(value))


def _is_table_array(value):
    return isinstance(value, list) and value and all(isinstance(v, dict) for v in value)


def to_toml(document, prefix=""):
    """TOML text of a nested dict (tables, arrays of tables, inline values)."""
    lines, tables = [], []
    for key, value in document.items():
        name = json.dumps(str(key)) if not str(key).replace("_", "a").replace("-", "a"
                                                                               ).isalnum() \
            else str(key)
        full = f"{prefix}.{name}" if prefix else name
        if isinstance(value, dict) and value:
            tables.append((full, value, False))
        elif _is_table_array(value):
            tables.append((full, value, True))
        else:
            lines.append(f"{name} = {toml_value(value)}")
    text = "\n".join(lines) + ("\n" if lines else "")
    for full, value, is_array in tables:
        if is_array:
            for item in value:
                text += f"\n[[{full}]]\n" + to_toml(item, full)
        else:
            text += f"\n[{full}]\n" + to_toml(value, full)
    return text


@st.composite
def mangled_text(draw):
    """TOML text of a spec with characters deleted, inserted or the file cut short."""
    text = to_toml(draw(valid_specs()))
    for _ in range(draw(st.integers(1, 3))):
        if not text:
            break
        where = draw(st.integers(0, len(text) - 1))
        action = draw(st.sampled_from(["delete", "insert", "cut"]))
        if action == "delete":
            text = text[:where] + text[where + draw(st.integers(1, 8)):]
        elif action == "insert":
            text = text[:where] + draw(st.text(alphabet="[]=\"'{},.#\n 0a-", min_size=1,
                                               max_size=4)) + text[where:]
        else:
            text = text[:where]
    return text


MESH_MARKER = "\n# ---- fuzz.obj ----\n"


@st.composite
def mesh_specs(draw):
    """A static remeshing spec of an OBJ file: a height field grid, sometimes broken (faces
    dropped, duplicated, degenerate, out of range, non-manifold, reversed; NaN coordinates;
    junk lines).  The payload is the spec's TOML, MESH_MARKER and the OBJ text."""
    k = draw(st.integers(2, 8))
    heights = draw(st.lists(_float(-0.3, 0.3), min_size=(k + 1) ** 2, max_size=(k + 1) ** 2))
    vertices = [[i / k, j / k, heights[i * (k + 1) + j]] for i in range(k + 1)
                for j in range(k + 1)]
    faces = []
    for i in range(k):
        for j in range(k):
            a, b = i * (k + 1) + j, (i + 1) * (k + 1) + j
            faces += [[a, b, b + 1], [a, b + 1, a + 1]]
    vertex_lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices]
    face_lines = [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    for _ in range(draw(st.integers(0, 2))):
        action = draw(st.sampled_from(["drop", "duplicate", "repeat", "range", "nonmanifold",
                                       "reverse", "nan", "junk", "quad", "drop vertex"]))
        f = draw(st.integers(0, len(face_lines) - 1)) if face_lines else 0
        if action == "drop" and face_lines:
            del face_lines[f]
        elif action == "duplicate" and face_lines:
            face_lines.append(face_lines[f])
        elif action == "repeat" and face_lines:
            a = face_lines[f].split()[1]
            face_lines.append(f"f {a} {a} {face_lines[f].split()[2]}")
        elif action == "range":
            face_lines.append(f"f 1 2 {len(vertex_lines) + draw(st.integers(1, 5))}")
        elif action == "nonmanifold" and face_lines:
            vertex_lines.append("v 0.5 0.5 1")
            _, a, b, _ = face_lines[f].split()
            face_lines.append(f"f {a} {b} {len(vertex_lines)}")
        elif action == "reverse" and face_lines:
            _, a, b, c = face_lines[f].split()
            face_lines[f] = f"f {a} {c} {b}"
        elif action == "nan":
            v = draw(st.integers(0, len(vertex_lines) - 1))
            vertex_lines[v] = "v " + draw(st.sampled_from(["nan 0 0", "0 inf 0", "1e309 0 0"]))
        elif action == "junk":
            face_lines.insert(f, draw(st.sampled_from(["f", "f 1", "vt 0 0", "x y z", "f a b c",
                                                       "v 1 2", "f 0 1 2", "f -1 -2 -3"])))
        elif action == "quad":
            face_lines.append("f 1 2 3 4")
        elif action == "drop vertex" and vertex_lines:
            del vertex_lines[draw(st.integers(0, len(vertex_lines) - 1))]
    pattern = draw(st.sampled_from(["grid", "diamond"]))
    mode = draw(st.sampled_from(["uniform", "length"]))
    divisions = [draw(st.integers(1, 6)), draw(st.integers(1, 6))]
    spec = {"name": "mesh", "units": "m", "surface": {"file": "fuzz.obj"},
            "mesh": {"divisions": divisions, "pattern": pattern},
            "flow": {"model": "static", "steps": draw(st.integers(1, 10)),
                     "time_step": draw(st.sampled_from([1e-3, 6.25e-3, 0.02]))},
            "redistribution": {"mode": mode, "omega": draw(st.sampled_from([50.0, 100.0, 800.0])),
                               "families": draw(st.lists(st.sampled_from(FAMILIES[pattern]),
                                                         min_size=1, unique=True))}}
    if mode == "length":
        spec["redistribution"]["length"] = float(f"{draw(_float(0.3, 2.0)) / max(divisions):.6g}")
    return to_toml(spec) + MESH_MARKER + "\n".join(vertex_lines + face_lines) + "\n"


SPEC_TEXT = st.one_of(valid_specs().map(to_toml), valid_specs().map(to_toml),
                      broken_specs().map(to_toml), broken_specs().map(to_toml), mangled_text(),
                      extreme_specs().map(to_toml),
                      mesh_specs(), st.binary(max_size=40).map(lambda b: b.decode("latin-1")))
