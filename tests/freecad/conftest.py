"""Fixtures for the FreeCAD document tests: a fresh document, and builders of boundary inputs.

Everything runs headless in /usr/bin/python3 with FreeCAD imported through
TrussWorkbench.freecad_path.ensure_freecad().  doc.recompute() swallows exceptions: tests
assert obj.isValid() and Status.
"""

import itertools
import math
import os
import subprocess
import sys
import types

import numpy as np
import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()
import Part  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_names = itertools.count()


@pytest.fixture
def doc():
    name = f"trusstest{next(_names)}"
    document = FreeCAD.newDocument(name)
    yield document
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def vector(p):
    return FreeCAD.Vector(*(float(c) for c in p))


def polygon_sketch(doc, corners, name="Sketch", gap=0.0):
    """A sketch of line segments joining ``corners`` (2D) in a closed loop; ``gap`` shortens the
    last segment so that the loop stays open by that much."""
    sketch = doc.addObject("Sketcher::SketchObject", name)
    pairs = list(zip(corners, corners[1:] + corners[:1]))
    for k, (a, b) in enumerate(pairs):
        a, b = np.array(a, float), np.array(b, float)
        if k == len(pairs) - 1 and gap:
            b = b - gap * (b - a) / np.linalg.norm(b - a)
        sketch.addGeometry(Part.LineSegment(vector((*a, 0)), vector((*b, 0))))
    return sketch


def line_sketch(doc, start, end, name="Line"):
    """A sketch holding one line from ``start`` to ``end`` (3D points in the sketch's plane),
    placed by its Placement: the sketch's x axis along the line, its y axis vertical-ish."""
    start, end = np.array(start, float), np.array(end, float)
    direction = (end - start) / np.linalg.norm(end - start)
    up = np.array([0.0, 0.0, 1.0]) if abs(direction[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    normal = np.cross(direction, up)
    normal /= np.linalg.norm(normal)
    y_axis = np.cross(normal, direction)
    rotation = FreeCAD.Rotation(vector(direction), vector(y_axis), vector(normal), "ZXY")
    sketch = doc.addObject("Sketcher::SketchObject", name)
    sketch.Placement = FreeCAD.Placement(vector(start), rotation)
    length = float(np.linalg.norm(end - start))
    sketch.addGeometry(Part.LineSegment(vector((0, 0, 0)), vector((length, 0, 0))))
    return sketch


def spline_feature(doc, function, samples=33, name="Curve"):
    """A Part feature with a B-spline edge interpolated through function(t), t in [0, 1]."""
    points = [vector(function(k / (samples - 1))) for k in range(samples)]
    spline = Part.BSplineCurve()
    spline.interpolate(points)
    feature = doc.addObject("Part::Feature", name)
    feature.Shape = spline.toShape()
    return feature


def edge_feature(doc, points, name="Edge"):
    """A Part feature with a polyline wire through 3D points."""
    feature = doc.addObject("Part::Feature", name)
    feature.Shape = Part.makePolygon([vector(p) for p in points])
    return feature


EXAMPLE2 = [  # the paper's Example 2 sides as formula dicts (unit square)
    {"x": "0.05*(2*t-1)^2 - 0.05", "y": "t", "z": "0.25*sin(pi*t)", "range": [0, 1]},
    {"x": "t", "y": "0", "z": "0", "range": [0, 1]},
    {"x": "1 - 0.05*(2*t-1)^2 + 0.05", "y": "t", "z": "0.25*sin(pi*t)", "range": [0, 1]},
    {"x": "t", "y": "1", "z": "0", "range": [0, 1]},
]


def example2_point(side, t, scale=1.0):
    x = [0.05 * (2 * t - 1) ** 2 - 0.05, t, 1 - 0.05 * (2 * t - 1) ** 2 + 0.05, t][side]
    y = [t, 0.0, t, 1.0][side]
    z = [0.25 * math.sin(math.pi * t), 0.0, 0.25 * math.sin(math.pi * t), 0.0][side]
    return (scale * x, scale * y, scale * z)


def run_python(code, timeout=120):
    """Run ``code`` in a fresh /usr/bin/python3 (crash-prone cases) -> CompletedProcess."""
    # ROOT first; a lane's own PYTHONPATH (tests/no_openmesh) stays behind it
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [ROOT] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    return subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                          timeout=timeout, env=env, cwd=ROOT)


@pytest.fixture
def build():
    """The builders above, as one namespace."""
    return types.SimpleNamespace(polygon_sketch=polygon_sketch, line_sketch=line_sketch,
                                 spline_feature=spline_feature, edge_feature=edge_feature,
                                 example2_point=example2_point, EXAMPLE2=EXAMPLE2,
                                 run_python=run_python, vector=vector, root=ROOT,
                                 python=sys.executable)
