"""Nodal loads of a truss: self weight, an area load, snow on plan and a normal pressure shared
by the triangles, point loads, and the equivalent nodal loads of a temperature change.

Forces in N on nodes, gravity along -z (FreeCAD's up is +z).  A member's self weight goes half
to each end node; an area load q (kN/m^2) on a triangle of area a goes a/3 to each corner;
snow s (kN/m^2 on plan, EN 1991-1-3) on a triangle of plan area a_xy goes s a_xy / 3.

Half span along x (y): the triangles whose centroid lies on the low side of the vertical plane
x (y) = the middle of the nodes' extent in x (y); a centroid on the plane counts half, so that
a structure symmetric about that plane carries exactly half the uniform load.
"""

import numpy as np

from ..core.errors import TrussError
from ..core.mesh.operators import edge_lengths

GRAVITY = 9.81                  # m/s^2
KN_PER_M2 = 1e-3                # kN/m^2 in N/mm^2
KG_PER_M3 = 1e-9                # kg/m^3 in kg/mm^3


def self_weight(V, E, section, material):
    """(n, 3) the members' weight, density * g * A * L, half to each end (N)."""
    length = edge_lengths(V, E)
    weight = material.density * KG_PER_M3 * GRAVITY * section.area * length
    P = np.zeros((len(V), 3))
    np.add.at(P[:, 2], E.ravel(), -0.5 * np.repeat(weight, 2))
    return P


def node_weight(n, node_diameter, material):
    """(n, 3) the weight of a solid node sphere of ``node_diameter`` mm on each of n nodes,
    density * g * pi D^3 / 6 (N); fabrication/solids.py makes the spheres solid."""
    P = np.zeros((n, 3))
    P[:, 2] = -material.density * KG_PER_M3 * GRAVITY * np.pi * float(node_diameter) ** 3 / 6.0
    return P


def permanent_loads(V, E, section, material, node_diameter=0.0):
    """(n, 3) the permanent action G's nodal loads (N): the members' weight and the solid node
    spheres' of ``node_diameter`` mm (node_weight; 0: no spheres).  The one place where
    further permanent loads (cladding) join the load case G."""
    P = self_weight(V, E, section, material)
    if node_diameter:
        P = P + node_weight(len(V), node_diameter, material)
    return P


def half_span_weights(V, F, axis):
    """(f,) 1 for a triangle on the loaded half along ``axis`` (0: x, 1: y; module doc), 0.5
    on the plane, 0 beyond."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    extent = float(np.ptp(V[:, axis]))
    middle = 0.5 * (V[:, axis].min() + V[:, axis].max())
    offset = V[F, axis].mean(axis=1) - middle
    on_plane = np.abs(offset) <= 1e-9 * max(extent, 1e-300)
    return np.where(on_plane, 0.5, (offset < 0).astype(np.float64))


def _corner_shares(V, F, share):
    """(n, 3) a vertical force ``share`` (f,) N on each corner of each triangle, downwards."""
    P = np.zeros((len(V), 3))
    np.add.at(P[:, 2], F.ravel(), -np.repeat(share, 3))
    return P


def snow_load(V, F, s, half_span=None):
    """(n, 3) a vertical load of s kN/m^2 on the plan projection of the surface (EN 1991-1-3:
    the snow load is on plan), a third of each triangle's to each corner (N); ``half_span``
    0 or 1: on the low half along x or y only (module doc)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    if not s or not len(F):
        return np.zeros((len(V), 3))
    plan = np.abs(0.5 * np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])[:, 2])
    weight = 1.0 if half_span is None else half_span_weights(V, F, half_span)
    return _corner_shares(V, F, plan * weight * (float(s) * KN_PER_M2 / 3.0))


def thermal_loads(V, E, section, material, change):
    """A uniform temperature change of ``change`` K in every member: its restrained axial
    force N_T = -E A alpha dT (m,) N (compression when heated) and the equivalent nodal loads
    (n, 3) N, -N_T along each member's axis pushing its ends apart; a member's force is then
    the frame's under those loads plus N_T (a bar fixed at both ends: exactly N_T)."""
    E = np.asarray(E, dtype=np.int64).reshape(-1, 2)
    axis = V[E[:, 1]] - V[E[:, 0]]
    unit = axis / np.linalg.norm(axis, axis=1)[:, None]
    restrained = np.full(len(E), -material.E * section.area * material.thermal_expansion
                         * float(change))
    P = np.zeros((len(V), 3))
    np.add.at(P, E[:, 0], restrained[:, None] * unit)
    np.add.at(P, E[:, 1], -restrained[:, None] * unit)
    return P, restrained


def triangle_areas(V, F):
    """(f,) areas of the triangles (mm^2)."""
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                                axis=1)


def area_load(V, F, q, half_span=None):
    """(n, 3) a vertical load of q kN/m^2 on the surface area, a third of each triangle to each
    of its corners (N); ``half_span`` 0 or 1: on the low half along x or y only (module
    doc)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    if not q or not len(F):
        return np.zeros((len(V), 3))
    weight = 1.0 if half_span is None else half_span_weights(V, F, half_span)
    return _corner_shares(V, F, triangle_areas(V, F) * weight * (float(q) * KN_PER_M2 / 3.0))


def upward_normals(V, F):
    """(f, 3) each triangle's normal times its area (mm^2), the whole surface turned so that
    its normals point up (the sum of their z above zero; F's orientation is consistent)."""
    N = 0.5 * np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return -N if N[:, 2].sum() < 0 else N


def normal_pressure(V, F, p):
    """(n, 3) a pressure of p kN/m^2 normal to the surface (wind: q_p * c_pe after EN 1991-1-4),
    positive pressing on the upper side (against the upward normal), negative a suction, a
    third of each triangle's force to each corner (N)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    P = np.zeros((len(V), 3))
    if p and len(F):
        share = upward_normals(V, F) * (-float(p) * KN_PER_M2 / 3.0)
        for corner in range(3):
            np.add.at(P, F[:, corner], share)
    return P


def point_loads(n, loads, name="point_loads"):
    """(n, 3) from ``loads``: rows (node, fx, fy, fz) with forces in kN (N out)."""
    P = np.zeros((n, 3))
    rows = np.asarray(loads, dtype=np.float64).reshape(-1, 4) if len(loads) else np.zeros((0, 4))
    if not np.all(np.isfinite(rows)):
        raise TrussError(f"{name}: every point load must be finite numbers (node, fx, fy, fz)")
    node = rows[:, 0]
    bad = (node != np.round(node)) | (node < 0) | (node >= n)
    if bad.any():
        raise TrussError(f"{name}: node {rows[bad][0, 0]:g} does not exist; nodes are 0 to "
                         f"{n - 1} (N0000 to N{n - 1:04d} in the node schedule)")
    np.add.at(P, node.astype(np.int64), rows[:, 1:] * 1e3)
    return P


def total_loads(V, E, F, section, material, self_weight_on=True, area_q=0.0, points=(),
                factor=1.0, pressure=0.0):
    """The factored nodal loads and their parts.

    Returns:
        P (n, 3) in N; parts: dict self_weight, area, points, pressure -> the unfactored
        vertical total of each in kN (positive downwards) plus "area_m2", the loaded surface
        area in m^2.
    """
    if not (np.isfinite(factor) and factor > 0):
        raise TrussError(f"load_factor {factor!r} must be a positive number")
    if not np.isfinite(area_q):
        raise TrussError(f"area_load {area_q!r} kN/m^2 must be a finite number")
    weight = permanent_loads(V, E, section, material) if self_weight_on else \
        np.zeros((len(V), 3))
    area = area_load(V, F, area_q)
    point = point_loads(len(V), list(points))
    normal = normal_pressure(V, F, pressure)
    # 0.0 - x: a zero total is reported as 0.0, not the -0.0 of a negated zero
    parts = {"self_weight": 0.0 - weight[:, 2].sum() / 1e3, "area": 0.0 - area[:, 2].sum() / 1e3,
             "points": 0.0 - point[:, 2].sum() / 1e3,
             "pressure": 0.0 - normal[:, 2].sum() / 1e3,
             "area_m2": float(triangle_areas(V, np.asarray(F).reshape(-1, 3)).sum()) / 1e6
             if len(F) else 0.0}
    return factor * (weight + area + point + normal), parts
