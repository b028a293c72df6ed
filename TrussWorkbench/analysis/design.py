"""Member checks after EN 1993-1-1: the extreme fibre stress and flexural buckling (6.3.1).

    stress = |N| / A + M / W
    utilisation = max(stress / fy, |N| / (chi A fy) for compression)       (gamma_M = 1.0)
    chi = 1 / (phi + sqrt(phi^2 - lambda^2)) <= 1, phi = 0.5 (1 + alpha (lambda - 0.2) + lambda^2)
    lambda = sqrt(A fy / N_cr), N_cr = pi^2 E I / (k L)^2

alpha = 0.21: buckling curve a, hot-finished hollow sections (Table 6.2) of S235 to S420.
"""

from dataclasses import dataclass

import numpy as np

CURVE_A = 0.21


def buckling_reduction(slenderness, alpha=CURVE_A):
    """chi (m,) of 6.3.1.2 for the non-dimensional slenderness lambda (m,)."""
    lam = np.asarray(slenderness, dtype=np.float64)
    phi = 0.5 * (1.0 + alpha * (lam - 0.2) + lam ** 2)
    return np.minimum(1.0, 1.0 / (phi + np.sqrt(phi ** 2 - lam ** 2)))


@dataclass
class MemberChecks:
    stress: np.ndarray        # (m,) MPa, extreme fibre
    slenderness: np.ndarray   # (m,) lambda bar
    chi: np.ndarray           # (m,) buckling reduction
    utilisation: np.ndarray   # (m,)


def member_checks(axial, moment, length, section, material, buckling_factor=1.0,
                  alpha=CURVE_A):
    """Stress and utilisation per member.

    Args:
        axial: (m,) N, tension positive.  moment: (m,) Nmm, the larger end moment.
        length: (m,) mm.  buckling_factor: buckling length / member length.
    """
    A, I, W, fy = section.area, section.second_moment, section.elastic_modulus, material.fy
    stress = np.abs(axial) / A + np.asarray(moment) / W
    critical = np.pi ** 2 * material.E * I / (buckling_factor * np.asarray(length)) ** 2
    slenderness = np.sqrt(A * fy / critical)
    chi = buckling_reduction(slenderness, alpha)
    compression = np.where(axial < 0, -axial / (chi * A * fy), 0.0)
    return MemberChecks(stress, slenderness, chi, np.maximum(stress / fy, compression))
