"""Linear buckling (issue 23 item 1): the critical load factor against Euler's columns by
hand, its linear scaling with E, the warnings of EN 1993-1-1 5.2.1, and CalculiX's *BUCKLE on
the demo, the pentagon and the ring (within 5 %; measured 0.5, 0.9 and 0.8 %)."""

import dataclasses
import math

import numpy as np
import pytest

from TrussWorkbench.analysis import calculix
from TrussWorkbench.analysis.buckling import critical_load_factor
from TrussWorkbench.analysis.check import AnalysisSettings, structural_check, support_mask
from TrussWorkbench.analysis.frame import FrameSolver
from TrussWorkbench.analysis.materials import material
from TrussWorkbench.analysis.outputs import check_spec_truss
from TrussWorkbench.analysis.sections import Section, section_of_profile
from TrussWorkbench.headless.run import form_finding
from TrussWorkbench.spec import load_spec

from test_check_size import vault

TUBE = Section(60.0, 4.0)
S355 = material("S355")
ROOT = __file__.rsplit("/tests/", 1)[0]


def column(members, length=4000.0):
    """A vertical strut of ``members`` members along z: V, E."""
    V = np.column_stack([np.zeros(members + 1), np.zeros(members + 1),
                         np.linspace(0.0, length, members + 1)])
    return V, np.column_stack([np.arange(members), np.arange(1, members + 1)])


@pytest.mark.parametrize("members, ends, effective, tolerance", [
    (4, "pinned", 1.0, 1e-4),       # pi^2 EI / L^2
    (4, "cantilever", 2.0, 1e-4),   # pi^2 EI / (2 L)^2
    (1, "pinned", 1.0, 1e-2),       # one member: its own buckling, cut in two (9.944 / 9.870)
])
def test_euler_columns(members, ends, effective, tolerance):
    V, E = column(members)
    fixed = np.zeros((members + 1, 6), dtype=bool)
    if ends == "pinned":
        fixed[0, [0, 1, 2, 5]] = True          # translations and the twist at the foot
        fixed[members, [0, 1]] = True          # the head held sideways
    else:
        fixed[0, :] = True
    P = np.zeros((members + 1, 3))
    P[members, 2] = -1000.0                    # 1 kN down on the head
    axial = FrameSolver(V, E, TUBE, S355, fixed).solve(P).axial
    factor, mode = critical_load_factor(V, E, TUBE, S355, fixed, axial)
    euler = math.pi ** 2 * S355.E * TUBE.second_moment / (effective * 4000.0) ** 2
    assert factor * 1000.0 == pytest.approx(euler, rel=tolerance)
    if members > 1:                # the largest sideways motion is at a node: 1, none along z
        assert np.abs(mode).max() == pytest.approx(1.0) and np.abs(mode[:, 2]).max() < 1e-6


def test_nothing_in_compression_cannot_buckle():
    V, E = column(3)
    fixed = np.zeros((4, 6), dtype=bool)
    fixed[0, :] = True
    P = np.zeros((4, 3))
    P[3, 2] = +1000.0                          # pulled: every member in tension
    axial = FrameSolver(V, E, TUBE, S355, fixed).solve(P).axial
    assert critical_load_factor(V, E, TUBE, S355, fixed, axial)[0] is None


def custom(E, **changes):
    return AnalysisSettings(material="custom", E=E, G=E / 2.6, density=7850.0, fy=355.0,
                            area_load=1.0, load_factor=1.5, **changes)


def test_the_factor_scales_with_e_and_the_warnings_follow_it():
    """A 30 m vault of 1 m CHS 60 x 4 members under 1.5 x (self weight + 1 kN/m^2): alpha_cr
    1.1 with steel's E (below 3: the loud warning), four times that with 4 E (the loads do not
    depend on E; below 10: the EN 5.2.1 warning), none at 16 E (above 10)."""
    V, E, F = vault(30)
    results = {k: structural_check(V, E, F, TUBE, custom(k * 210000.0), name="vault")
               for k in (1, 4, 16)}
    factor = {k: r.summary["critical_load_factor"] for k, r in results.items()}
    assert factor[4] == pytest.approx(4 * factor[1], rel=1e-6)
    assert factor[16] == pytest.approx(16 * factor[1], rel=1e-6)
    assert 1.0 < factor[1] < 3.0 < factor[4] < 10.0 < factor[16]
    loud = [w for w in results[1].warnings if "critical load factor" in w]
    assert loud == [f"vault: critical load factor {factor[1]:.3g} < 3: the structure is close "
                    "to buckling under the design load and this first-order check is not "
                    "valid; stiffen it (more rise, larger tubes, more supports) before any "
                    "sign-off"]
    assert any(f"critical load factor {factor[4]:.3g} < 10 (EN 1993-1-1 5.2.1)" in w
               for w in results[4].warnings)
    assert not any("critical load factor" in w for w in results[16].warnings)
    off = structural_check(V, E, F, TUBE, custom(210000.0, buckling=False), name="vault")
    assert off.summary["critical_load_factor"] is None and off.buckling_mode is None


@pytest.mark.skipif(calculix.ccx_path() is None, reason="CalculiX (ccx) is not installed")
@pytest.mark.parametrize("example", ["demo", "pentagon", "ring"])
def test_the_factor_agrees_with_calculix_buckle(example):
    """*BUCKLE on the same model, four B32R per member, four modes at accuracy 1e-6: within
    5 % (measured with the node spheres' weight: demo 31.54 / 31.67, pentagon 11.70 / 11.80,
    ring 20.51 / 20.34; without it 37.42 / 37.59, 13.35 / 13.47, 23.29 / 23.10)."""
    spec = load_spec(f"{ROOT}/examples/{example}.toml")
    if spec.analysis is None:
        spec = dataclasses.replace(spec, analysis=AnalysisSettings(area_load=1.0,
                                                                   load_factor=1.5))
    solution = form_finding(spec)
    result = check_spec_truss(spec, solution.V, solution.edges, solution.F)
    k = spec.mm_per_unit
    section = section_of_profile(spec.truss.profile, spec.truss.diameter * k,
                                 (spec.truss.wall or 0.0) * k)
    fixed = support_mask(len(solution.V), solution.F, spec.analysis, example)
    factors = calculix.run_ccx(solution.V * k, solution.edges, section,
                               spec.analysis.material_object(), fixed, result.loads,
                               divisions=4, buckle=4)
    assert result.summary["critical_load_factor"] == pytest.approx(min(factors), rel=0.05)
