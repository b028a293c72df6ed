"""The spec's [analysis] table (TrussWorkbench/spec/parse.py reads the rest), read into the
AnalysisSettings of check.py by the rows of check.INPUTS, with the spec's one-line errors.

    material = S235 | S275 | S355 | aluminium | custom [S355]; E, G, fy (MPa), density
    (kg/m^3) [the material's]; supports = fixed | pinned [fixed]; support_nodes [the boundary
    nodes]; joints = rigid | pinned [rigid]; self_weight [true]; area_load (kN/m^2) [0];
    point_loads = [[node, fx, fy, fz], ...] (kN) [none]; snow (kN/m^2 on plan) [0]; pressure
    (kN/m^2 normal) [0]; temperature (K) [0], thermal_expansion (1/K) [the material's];
    combinations = load_factor | EN1990 [load_factor]; load_factor [1]; gamma_G [1.35],
    gamma_G_favourable [1.0], gamma_Q [1.5], psi0_imposed [0], psi0_snow [0.5], psi0_wind
    [0.6], psi0_temperature [0.6], half_span [true], deflection_limit (span / it) [250];
    buckling_factor (buckling length / member length) [1]; buckling_length = global | member
    [global]; manufacture = cold-formed | hot-finished [cold-formed]; gamma_M0, gamma_M1
    [1.0]; buckling [true]; solver = frame | calculix [frame]; threads [1];
    fem [false] (`run`: a FEM Analysis of the check in the document, document/fem_handoff.py)
"""

from ..core import pipeline
from ..core.errors import SpecError
from ..core.inputs import read_table
from .check import INPUTS, AnalysisSettings, check_topology, settings_problem
from .design import class_problem
from .sections import section_of_profile


def read_analysis_table(table, where):
    """AnalysisSettings of the [analysis] table, or None without one."""
    if table is None:
        return None
    settings = AnalysisSettings(**read_table(table, INPUTS, "analysis", where))
    problem = settings_problem(settings, {inp.key: f"analysis.{inp.key}" for inp in INPUTS})
    if problem:
        raise SpecError(f"{where}: {problem}")
    return settings


def check_before_solve(spec):
    """The [analysis] checks that need only the truss patch's topology, run before the form
    finding so that a wrong node number costs no solve (check.check_topology).  The patch is
    laid out as the solve lays it out (pipeline.laid_out: by mesh.spacing or mesh.divisions);
    a mesh or STEP file surface is left to the check after the solve."""
    if spec.analysis is None:
        return
    k, truss = spec.mm_per_unit, spec.truss
    section = section_of_profile(truss.profile, truss.diameter * k, (truss.wall or 0.0) * k)
    problem = class_problem(section, spec.analysis.material_object(),
                            ("truss.diameter", "truss.wall"))
    if problem:                   # a class 4 tube: refused before the form finding
        raise SpecError(f"{spec.name}: {problem}")
    if pipeline.spec_route(spec) == pipeline.REMESH:
        if spec.surface.kind != "bezier":
            return
        patch = pipeline.static_patch(spec)[0]
    else:
        patch = pipeline.laid_out(spec)[2]
    check_topology(len(patch.mesh.V), patch.mesh.F, spec.analysis, name=spec.name)
