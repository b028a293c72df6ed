"""Member design after EN 1993-1-1 for round tubes (CHS) and solid rods: the section class
(Table 5.2), the cross-section check (6.2.1(7), 6.2.9.1), flexural buckling (6.3.1) and the
N + M interaction of 6.3.3 with the interaction factors of Annex B (method 2, Table B.1 for
members not susceptible to torsional deformation: a CHS, a rod).  Units N, mm, MPa.

    checks = member_checks(axial, moment, length, section, material, manufacture="cold-formed")

Per member (m,), compressed or not:
    N_Rk = A fy, M_Rk = W fy (W = W_pl class 1 and 2, W_el class 3)
    section: class 1/2 tube: M_Ed / (M_pl,Rd (1 - n^1.7)) as the ratio u with
             M_Ed / u = M_pl,Rd (1 - (N_Ed / (u N_pl,Rd))^1.7) (the load factor to the surface)
             class 3 tube, rod: N_Ed / N_Rd + M_Ed / M_Rd (6.2.1(7), linear, conservative)
             N_Rd = N_Rk / gamma_M0, M_Rd = M_Rk / gamma_M0
Compressed members (N_Ed < 0) add 6.61 and 6.62 (chi_LT = 1, M_z = 0, see below):
    N_cr = pi^2 E I / L_cr^2, lambda = sqrt(N_Rk / N_cr)
    chi = 1 / (phi + sqrt(phi^2 - lambda^2)) <= 1, phi = 0.5 (1 + alpha (lambda - 0.2) + lambda^2)
    n = |N_Ed| / (chi N_Rk / gamma_M1)
    class 1/2: k_yy = C_my (1 + (lambda - 0.2) n) <= C_my (1 + 0.8 n), k_zy = 0.6 k_yy
    class 3:   k_yy = C_my (1 + 0.6 lambda n) <= C_my (1 + 0.6 n),     k_zy = 0.8 k_yy
    6.61: n + k_yy M_Ed / (M_Rk / gamma_M1)      6.62: n + k_zy M_Ed / (M_Rk / gamma_M1)
utilisation = the largest of the three; ``governing`` names it ("6.2", "6.61", "6.62").

A round section is point-symmetric: bending about any diameter is the same, so the resultant
moment is M_y and M_z = 0 (exact for a circle; the frame's moments about its two local axes
are combined into the resultant, see ``equivalent_moment_factor`` for C_my).

Buckling curves (Table 6.2): hot-finished hollow sections curve a (a0 for S460 and above),
cold-formed hollow sections curve c, solid sections ("U-, T- and solid sections") curve c.
Aluminium (the "aluminium" preset) follows EN 1999-1-1 for the section class (Table 6.2, tube
beta = 3 sqrt(D/t)) and flexural buckling (6.3.1.2, buckling class A: alpha 0.20, lambda_0
0.10); the interaction stays EN 1993-1-1's, which the check says in a warning.
"""

from dataclasses import dataclass

import numpy as np

from ..core import catalog
from ..core.errors import TrussError

CURVE_A = 0.21
STEEL_CLASS_LIMITS = (50.0, 70.0, 90.0)      # Table 5.2, tubes: d/t <= limit x eps^2
# EN 1999-1-1 Table 6.2, class A alloys without welds: beta <= limit x eps, beta = 3 sqrt(D/t)
ALUMINIUM_CLASS_LIMITS = (11.0, 16.0, 22.0)
ALUMINIUM = "aluminium"
ALUMINIUM_BUCKLING = (0.20, 0.10)            # EN 1999-1-1 6.3.1.2, class A: alpha, lambda_0
GOVERNING = ("6.2", "6.61", "6.62")          # the checks, indices of MemberChecks.governing


def buckling_reduction(slenderness, alpha=CURVE_A, plateau=0.2):
    """chi (m,) of 6.3.1.2 for the non-dimensional slenderness lambda (m,); ``plateau`` is
    EN 1993's 0.2 (EN 1999's lambda_0 0.1 for class A alloys)."""
    lam = np.asarray(slenderness, dtype=np.float64)
    phi = 0.5 * (1.0 + alpha * (lam - plateau) + lam ** 2)
    return np.minimum(1.0, 1.0 / (phi + np.sqrt(phi ** 2 - lam ** 2)))


def plastic_modulus(section):
    """W_pl = (D^3 - d^3) / 6 of a tube, D^3 / 6 of a rod (mm^3)."""
    return (section.diameter ** 3 - (2.0 * section.inner_radius) ** 3) / 6.0


def is_aluminium(material):
    return material.name == ALUMINIUM


def section_class(section, material):
    """(class 1 to 4, the slenderness measure, its three limits) of the section in
    compression or bending: steel d/t against 50, 70, 90 eps^2 (Table 5.2, eps^2 = 235 / fy);
    the aluminium preset beta = 3 sqrt(d/t) against 11, 16, 22 eps (EN 1999-1-1 Table 6.2,
    eps = sqrt(250 / f_o)).  A rod is class 1 (no local buckling of a solid section)."""
    if section.solid:
        return 1, 0.0, (np.inf, np.inf, np.inf)
    ratio = section.diameter / section.wall
    if is_aluminium(material):
        eps = np.sqrt(250.0 / material.fy)
        measure, limits = 3.0 * np.sqrt(ratio), tuple(k * eps for k in ALUMINIUM_CLASS_LIMITS)
    else:
        eps2 = 235.0 / material.fy
        measure, limits = ratio, tuple(k * eps2 for k in STEEL_CLASS_LIMITS)
    return 1 + sum(measure > limit for limit in limits), float(measure), limits


def class_problem(section, material, names=("diameter", "wall")):
    """One line refusing a class 4 tube (its local buckling needs an effective section, which
    the check does not have), naming the ``names`` of diameter and wall and the limit; "" for
    class 1 to 3."""
    cls, measure, limits = section_class(section, material)
    if cls < 4:
        return ""
    d, t = section.diameter, section.wall
    if is_aluminium(material):
        # beta = 3 sqrt(d/t) <= limit: d/t <= (limit / 3)^2
        most = (limits[2] / 3.0) ** 2
        rule = (f"EN 1999-1-1 Table 6.2: beta = 3 sqrt(d/t) = {measure:.3g} > "
                f"{ALUMINIUM_CLASS_LIMITS[2]:g} eps = {limits[2]:.3g}")
    else:
        most = limits[2]
        rule = (f"EN 1993-1-1 Table 5.2: d/t = {measure:.3g} > 90 eps^2 = {limits[2]:.3g} for "
                f"fy {material.fy:g} MPa")
    return (f"{names[0]} {d:g} mm and {names[1]} {t:g} mm make a class 4 tube ({rule}); the "
            f"check has no effective section for its local buckling: give a {names[1]} of at "
            f"least {d / most:.3g} mm or a smaller {names[0]}")


def imperfection(section, material, manufacture):
    """(curve name, alpha, plateau lambda_0) of flexural buckling: EN 1993-1-1 Table 6.2 by
    the catalog's ``manufacture`` row (hot-finished a, a0 from fy 460 MPa; cold-formed c), a
    rod curve c ("solid sections"); the aluminium preset EN 1999-1-1 class A."""
    if is_aluminium(material):
        return "EN 1999 class A", ALUMINIUM_BUCKLING[0], ALUMINIUM_BUCKLING[1]
    if section.solid:
        curve = "c"
    else:
        row = catalog.MANUFACTURES.get(manufacture, "analysis.manufacture")
        curve = row.high_strength_curve if material.fy >= 460.0 else row.curve
    return curve, catalog.BUCKLING_CURVES[curve], 0.2


def end_moments(end_forces):
    """(m, 2, 2) the bending moment about the local y and z axes (last index) at end a and
    end b (middle index) of the frame's end forces (m, 12), with one sign convention along the
    member (the moment at a is minus the force on a; see frame.local_frame_stiffness); zeros
    for a pinned truss's (m, 6)."""
    end_forces = np.asarray(end_forces, dtype=np.float64)
    moments = np.zeros((len(end_forces), 2, 2))
    if end_forces.shape[1] == 12:
        moments[:, 0] = -end_forces[:, 4:6]
        moments[:, 1] = end_forces[:, 10:12]
    return moments


def equivalent_moment_factor(moments):
    """C_my (m,) of Annex B Table B.3 for the linear moment of a member without loads along
    it (the self weight is lumped at the nodes), from its end moments (m, 2, 2).

    The larger end moment vector M_1 sets the direction; the smaller's part along it gives
    psi = M_2 . M_1 / |M_1|^2 and C = max(0.4, 0.6 + 0.4 psi); its perpendicular part
    M_perp (from 0 at the larger end) has psi = 0, C = 0.6.  The two planes' equivalent uniform
    moments make one uniform moment on a round section:
        C_my |M_1| = sqrt((C |M_1|)^2 + (0.6 M_perp)^2).
    A member without moment gets 1.0 (it multiplies nothing)."""
    moments = np.asarray(moments, dtype=np.float64)
    size = np.linalg.norm(moments, axis=2)                       # (m, 2)
    first = np.argmax(size, axis=1)
    rows = np.arange(len(moments))
    large, small = moments[rows, first], moments[rows, 1 - first]
    largest = size[rows, first]
    safe = np.where(largest > 0, largest, 1.0)
    along = np.einsum("mi,mi->m", small, large) / safe
    across = np.abs(small[:, 0] * large[:, 1] - small[:, 1] * large[:, 0]) / safe
    psi = np.clip(along / safe, -1.0, 1.0)
    factor = np.maximum(0.4, 0.6 + 0.4 * psi)
    combined = np.sqrt((factor * largest) ** 2 + (0.6 * across) ** 2) / safe
    return np.where(largest > 0, combined, 1.0)


def global_buckling_length(axial, critical_load_factor, section, material):
    """(m,) L_cr = pi sqrt(E I / (alpha_cr |N_Ed|)) of the compressed members: the length
    whose Euler force is the member's force in the global first mode, N_cr = alpha_cr |N_Ed|
    (EN 1993-1-1 5.2.2(8), 6.3.1.2); 0 for members not in compression or without a factor."""
    axial = np.asarray(axial, dtype=np.float64)
    if critical_load_factor is None:
        return np.zeros(len(axial))
    force = critical_load_factor * np.maximum(-axial, 0.0)
    stiffness = material.E * section.second_moment
    with np.errstate(divide="ignore"):
        return np.where(force > 0, np.pi * np.sqrt(stiffness / np.where(force > 0, force, 1.0)),
                        0.0)


@dataclass
class MemberChecks:
    stress: np.ndarray         # (m,) MPa, extreme fibre |N| / A + M / W_el
    slenderness: np.ndarray    # (m,) lambda bar
    chi: np.ndarray            # (m,) buckling reduction
    utilisation: np.ndarray    # (m,) the largest of section, eq_6_61, eq_6_62
    section: np.ndarray = None         # (m,) the cross-section ratio (6.2)
    eq_6_61: np.ndarray = None         # (m,) 0 for members not in compression
    eq_6_62: np.ndarray = None         # (m,)
    moment_factor: np.ndarray = None   # (m,) C_my
    k_yy: np.ndarray = None            # (m,)
    buckling_length: np.ndarray = None     # (m,) mm
    governing: np.ndarray = None       # (m,) int, index into GOVERNING
    section_class: int = 1
    curve: str = "a"


def _plastic_section_ratio(n, m):
    """(m,) the u with m / u = 1 - (n / u)^1.7 (n = N_Ed / N_pl,Rd, m = M_Ed / M_pl,Rd >= 0):
    1 / s for the root s of m s + (n s)^1.7 = 1, increasing in s (bisection to round-off)."""
    low = np.zeros_like(n)
    high = 1.0 / np.maximum(np.maximum(n, m), 1e-300)      # there m s + (n s)^1.7 >= 1
    for _ in range(200):
        middle = 0.5 * (low + high)
        over = m * middle + (n * middle) ** 1.7 >= 1.0
        high, low = np.where(over, middle, high), np.where(over, low, middle)
        if np.all(high - low <= 1e-15 * high):
            break
    return 1.0 / (0.5 * (low + high))


def member_checks(axial, moment, length, section, material, buckling_factor=1.0,
                  manufacture="cold-formed", gamma_M0=1.0, gamma_M1=1.0, moment_factor=None,
                  buckling_length=None):
    """The EN 1993-1-1 checks per member (see the module).

    Args:
        axial: (m,) N, tension positive.  moment: (m,) Nmm, the larger end resultant.
        length: (m,) mm.  buckling_factor: k, L_cr = k L (a number or (m,)).
        moment_factor: (m,) C_my (equivalent_moment_factor); None: 1.0 (uniform moment,
            the conservative value).
        buckling_length: (m,) mm, L_cr given (replaces k L); None: k L.

    Raises:
        TrussError: a class 4 tube (class_problem).
    """
    problem = class_problem(section, material)
    if problem:
        raise TrussError(problem)
    axial = np.asarray(axial, dtype=np.float64)
    moment = np.abs(np.asarray(moment, dtype=np.float64))
    A, I, fy = section.area, section.second_moment, material.fy
    W_el = section.elastic_modulus
    cls = section_class(section, material)[0]
    W = plastic_modulus(section) if cls <= 2 else W_el
    N_Rk, M_Rk = A * fy, W * fy
    stress = np.abs(axial) / A + moment / W_el
    n0, m0 = np.abs(axial) * gamma_M0 / N_Rk, moment * gamma_M0 / M_Rk
    if cls <= 2 and not section.solid:
        section_ratio = _plastic_section_ratio(n0, m0)
    else:
        section_ratio = n0 + m0
    critical_length = (buckling_factor * np.asarray(length, dtype=np.float64)
                       if buckling_length is None else np.asarray(buckling_length, float))
    critical = np.pi ** 2 * material.E * I / critical_length ** 2
    slenderness = np.sqrt(N_Rk / critical)
    curve, alpha, plateau = imperfection(section, material, manufacture)
    chi = buckling_reduction(slenderness, alpha, plateau)
    C = np.ones(len(axial)) if moment_factor is None else np.asarray(moment_factor, float)
    compressed = axial < 0
    n = np.where(compressed, -axial * gamma_M1 / (chi * N_Rk), 0.0)
    if cls <= 2:
        k_yy = C * np.minimum(1.0 + (slenderness - 0.2) * n, 1.0 + 0.8 * n)
        k_zy = 0.6 * k_yy
    else:
        k_yy = C * np.minimum(1.0 + 0.6 * slenderness * n, 1.0 + 0.6 * n)
        k_zy = 0.8 * k_yy
    bending = moment * gamma_M1 / M_Rk
    eq_6_61 = np.where(compressed, n + k_yy * bending, 0.0)
    eq_6_62 = np.where(compressed, n + k_zy * bending, 0.0)
    every = np.stack([section_ratio, eq_6_61, eq_6_62])
    governing = np.argmax(every, axis=0)
    return MemberChecks(stress, slenderness, chi, every.max(axis=0), section_ratio, eq_6_61,
                        eq_6_62, C, k_yy, critical_length, governing, cls, curve)


def design_members(axial, end_forces, length, section, material, settings, factor,
                   buckling_analysed, name="structure"):
    """(MemberChecks, warnings) of the check's members: the buckling length by
    ``settings.buckling_length`` ("global": max(k L, the global mode's L_cr), "member": k L)
    and C_my from the frame's end forces (m, 12 | 6); ``factor`` the critical load factor
    (None: nothing in compression, or not analysed: then ``buckling_analysed`` False)."""
    warnings = []
    k_length = settings.buckling_factor * np.asarray(length, dtype=np.float64)
    critical_length = k_length
    if settings.buckling_length == "global":
        if buckling_analysed:
            critical_length = np.maximum(k_length, global_buckling_length(
                axial, factor, section, material))
        elif np.any(np.asarray(axial) < 0):
            warnings.append(f"{name}: buckling_length global without the buckling analysis: "
                            f"the buckling lengths are buckling_factor {settings.buckling_factor:g}"
                            " x the member lengths, blind to the global modes (unconservative "
                            "on a shallow dome or a sway structure); turn buckling on or set "
                            "buckling_factor from the global mode")
    moments = end_moments(end_forces)
    checks = member_checks(axial, np.linalg.norm(moments, axis=2).max(axis=1), length, section,
                           material, manufacture=settings.manufacture,
                           gamma_M0=settings.gamma_M0, gamma_M1=settings.gamma_M1,
                           moment_factor=equivalent_moment_factor(moments),
                           buckling_length=critical_length)
    if is_aluminium(material):
        warnings.append(f"{name}: aluminium: the section class (EN 1999-1-1 Table 6.2, no "
                        "welds) and flexural buckling (6.3.1, class A) follow EN 1999-1-1, the "
                        "N + M interaction EN 1993-1-1 Annex B, not EN 1999-1-1 6.3.3; the heat "
                        "affected zones of welded ends are not checked")
    return checks, warnings
