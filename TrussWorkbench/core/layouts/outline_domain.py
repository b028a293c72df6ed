"""The parameter domain of an n-sided outline: a plane polygon and a mean-value map onto it.

The outline's corners, projected onto the plane through its centroid normal to its vector area
(Newell's normal), are the corners of a straight-sided polygon; a point at arclength fraction f
of side k corresponds to the point at fraction f of polygon edge k.  Inside, the map to space
is the mean-value interpolation (Floater 2003; Hormann and Floater 2006 for concave polygons)
of densely sampled boundary points: it reproduces the outline on the polygon's edges, is smooth
inside and exact for a plane outline with straight sides.

Shapes: domain points (k, 2), space points (k, 3), corners (N, 2).
"""

import numpy as np

from ..errors import BoundaryError

SAMPLES_PER_SIDE = 64


def outline_frame(sides):
    """(origin (3,), axes (2, 3)): the plane of the outline, axes orthonormal, their cross
    product along the outline's vector area (so the loop runs counter-clockwise in it).

    Raises:
        BoundaryError: an outline that encloses no area seen from any direction.
    """
    points = np.concatenate([side.points_at_fractions(
        np.linspace(0.0, 1.0, SAMPLES_PER_SIDE, endpoint=False))[0] for side in sides])
    origin = points.mean(axis=0)
    relative = points - origin
    area = 0.5 * np.cross(relative, np.roll(relative, -1, axis=0)).sum(axis=0)
    size = float(np.linalg.norm(np.ptp(points, axis=0)))
    norm = float(np.linalg.norm(area))
    if not norm > 1e-9 * size ** 2:
        raise BoundaryError("boundary: the outline encloses no area (its vector area is zero); "
                            "give a loop that goes around once")
    normal = area / norm
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
    first = np.cross(helper, normal)
    first /= np.linalg.norm(first)
    return origin, np.stack([first, np.cross(normal, first)])


def domain_polygon(sides, frame):
    """(N, 2) corners of the parameter polygon: each side's start projected onto the frame."""
    origin, axes = frame
    corners = np.array([side.start for side in sides])
    return (corners - origin) @ axes.T


def check_simple_polygon(polygon, labels):
    """Refuse a polygon whose edges cross or touch (other than neighbours at their corner) or
    that runs clockwise, naming the sides (labels, one per edge).

    Raises:
        BoundaryError.
    """
    count = len(polygon)
    twice_area = _signed_double_area(polygon)
    scale = float(np.ptp(polygon, axis=0).max())
    for i in range(count):
        for j in range(i + 1, count):
            if j == i + 1 or (i == 0 and j == count - 1):
                continue
            if _segments_meet(polygon[i], polygon[(i + 1) % count], polygon[j],
                              polygon[(j + 1) % count], 1e-9 * scale):
                raise BoundaryError(
                    f"boundary: seen along the outline's mean normal, the chords of "
                    f"{labels[i]} and {labels[j]} cross; the corners must make a simple polygon "
                    "in plan, move the corners apart")
    if not twice_area > 1e-12 * scale ** 2:
        raise BoundaryError("boundary: the outline's corners enclose no area in plan; move them "
                            "apart")


def polygon_perimeter(polygon):
    return float(np.linalg.norm(np.roll(polygon, -1, axis=0) - polygon, axis=1).sum())


def points_in_polygon(points, polygon):
    """(k,) bool: inside the polygon (N, 2) by the crossing rule (points on an edge: either)."""
    x, y = points[:, 0:1], points[:, 1:2]
    a, b = polygon[None, :, :], np.roll(polygon, -1, axis=0)[None, :, :]
    straddle = (a[..., 1] > y) != (b[..., 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        cross_x = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    return (straddle & (x < cross_x)).sum(axis=1) % 2 == 1


def nearest_on_polygon(points, polygon):
    """For points (k, 2): (distance (k,), edge (k,), fraction (k,) along that edge)."""
    a = polygon[None, :, :]
    d = (np.roll(polygon, -1, axis=0) - polygon)[None, :, :]
    rel = points[:, None, :] - a
    t = np.clip((rel * d).sum(axis=2) / (d * d).sum(axis=2), 0.0, 1.0)
    gap = np.linalg.norm(rel - t[..., None] * d, axis=2)
    edge = np.argmin(gap, axis=1)
    rows = np.arange(len(points))
    return gap[rows, edge], edge, t[rows, edge]


class MeanValueMap:
    """Mean-value interpolation of the outline over the parameter polygon.

    Args:
        sides: the chained sides (N).
        polygon: (N, 2) the domain corners.
        samples: boundary samples per side.

    Call with domain points (k, 2) strictly inside -> (k, 3) points in space.
    """

    def __init__(self, sides, polygon, samples=SAMPLES_PER_SIDE):
        fractions = np.linspace(0.0, 1.0, samples, endpoint=False)
        nxt = np.roll(polygon, -1, axis=0)
        self.domain = np.concatenate([polygon[k] + fractions[:, None] * (nxt[k] - polygon[k])
                                      for k in range(len(sides))])
        self.values = np.concatenate([side.points_at_fractions(fractions)[0] for side in sides])

    @classmethod
    def from_samples(cls, domain, values):
        """The map of boundary samples given directly: domain points (M, 2) of a fine polygon
        (its vertices) and their points in space (M, 3) (core/layouts/loop_patch.py)."""
        mapping = cls.__new__(cls)
        mapping.domain = np.asarray(domain, dtype=np.float64)
        mapping.values = np.asarray(values, dtype=np.float64)
        return mapping

    def __call__(self, points, chunk=2048):
        out = np.empty((len(points), 3))
        for start in range(0, len(points), chunk):
            block = points[start:start + chunk]
            weights = mean_value_weights(block, self.domain)
            out[start:start + chunk] = weights @ self.values
        return out


def mean_value_weights(points, polygon):
    """(k, M) mean-value coordinates of points (k, 2) strictly inside a polygon (M, 2): rows
    sum to 1 and reproduce linear functions; signed angles make them valid for concave
    polygons."""
    s = polygon[None, :, :] - points[:, None, :]
    s_next = np.roll(s, -1, axis=1)
    r = np.linalg.norm(s, axis=2)
    r_next = np.roll(r, -1, axis=1)
    twice_area = s[..., 0] * s_next[..., 1] - s[..., 1] * s_next[..., 0]
    dot = (s * s_next).sum(axis=2)
    # tan(alpha / 2) = 2A / (r r' + D): stable unless the point lies on an edge
    half_tan = twice_area / (r * r_next + dot)
    weights = (np.roll(half_tan, 1, axis=1) + half_tan) / r
    return weights / weights.sum(axis=1, keepdims=True)


def _signed_double_area(polygon):
    x, y = polygon[:, 0], polygon[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _segments_meet(p0, p1, q0, q1, tolerance):
    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    d1, d2 = orient(q0, q1, p0), orient(q0, q1, p1)
    d3, d4 = orient(p0, p1, q0), orient(p0, p1, q1)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True
    points = np.array([p0, p1, q0, q1])
    closest = min(_point_segment(points[0], q0, q1), _point_segment(points[1], q0, q1),
                  _point_segment(points[2], p0, p1), _point_segment(points[3], p0, p1))
    return closest <= tolerance


def _point_segment(p, a, b):
    d = b - a
    t = np.clip(np.dot(p - a, d) / np.dot(d, d), 0.0, 1.0)
    return float(np.linalg.norm(p - a - t * d))
