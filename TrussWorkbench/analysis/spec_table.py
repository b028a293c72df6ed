"""The spec's [analysis] table (TrussWorkbench/spec.py reads the rest), read into the
AnalysisSettings of check.py with the spec's one-line errors.

    material = S235 | S275 | S355 | aluminium | custom [S355]; E, G, fy (MPa), density
    (kg/m^3) [the material's]; supports = fixed | pinned [fixed]; support_nodes [the boundary
    nodes]; joints = rigid | pinned [rigid]; self_weight [true]; area_load (kN/m^2) [0];
    point_loads = [[node, fx, fy, fz], ...] (kN) [none]; load_factor [1]; buckling_factor
    (buckling length / member length) [1]; solver = frame | calculix [frame]; threads [1]
"""

from ..spec_reader import Reader, is_point, short_repr
from . import calculix
from .frame import JOINTS
from .materials import MATERIAL_NAMES
from ..core import pipeline
from .check import AnalysisSettings, check_topology, SOLVERS, SUPPORTS

ANALYSIS_KEYS = ("material", "E", "G", "density", "fy", "supports", "support_nodes", "joints",
                 "self_weight", "area_load", "point_loads", "load_factor", "buckling_factor",
                 "solver", "threads")


def _node_number(value):
    """A whole number >= 0 that a float holds exactly (below 2^53): the node checks compare
    it with the truss's nodes in floating point (a 400-digit one raised OverflowError)."""
    return isinstance(value, int) and not isinstance(value, bool) and 0 <= value < 2 ** 53


def read_analysis_table(table, where):
    """AnalysisSettings of the [analysis] table, or None without one."""
    if table is None:
        return None
    r = Reader(table, "analysis", where, ANALYSIS_KEYS)
    material = r.choice("material", MATERIAL_NAMES, "S355")
    values = {key: r.number(key, None, positive=True) for key in ("E", "G", "fy")}
    values["density"] = r.number("density", None, minimum=0.0)
    if material == "custom":
        missing = [key for key in ("E", "G", "density", "fy") if values[key] is None]
        if missing:
            r.fail(f'analysis.material = "custom" needs analysis.{missing[0]} (E, G, fy in MPa, '
                   "density in kg/m^3)")
    nodes = r.raw("support_nodes", [])
    if not isinstance(nodes, list) or not all(_node_number(v) for v in nodes):
        r.fail(f"analysis.support_nodes must be a list of node numbers (0, 1, ... as N0000, "
               f"N0001 in the node schedule), got {short_repr(nodes)}")
    loads = r.raw("point_loads", [])
    if not isinstance(loads, list) or not all(
            is_point(row, 4) and _node_number(row[0]) for row in loads):
        r.fail(f"analysis.point_loads must be rows [node, fx, fy, fz] (forces in kN), got "
               f"{short_repr(loads)}")
    self_weight = r.raw("self_weight", True)
    if not isinstance(self_weight, bool):
        r.fail(f"analysis.self_weight must be true or false, got {short_repr(self_weight)}")
    solver = r.choice("solver", SOLVERS, "frame")
    if solver == "calculix" and calculix.ccx_path() is None:
        r.fail(f"analysis.{calculix.MISSING}")
    return AnalysisSettings(
        material=material, supports=r.choice("supports", SUPPORTS, "fixed"),
        support_nodes=tuple(nodes), joints=r.choice("joints", JOINTS, "rigid"),
        self_weight=self_weight, area_load=r.number("area_load", 0.0),
        point_loads=tuple(tuple(float(v) for v in row) for row in loads),
        load_factor=r.number("load_factor", 1.0, positive=True),
        buckling_factor=r.number("buckling_factor", 1.0, positive=True), solver=solver,
        threads=r.integer("threads", 1, maximum=64), **values)


def check_before_solve(spec):
    """The [analysis] checks that need only the truss patch's topology, run before the form
    finding so that a wrong node number costs no solve (check.check_topology).  A mesh or STEP
    file surface is left to the check after the solve."""
    if spec.analysis is None:
        return
    if pipeline.spec_route(spec) == pipeline.REMESH:
        if spec.surface.kind != "bezier":
            return
        patch = pipeline.static_patch(spec)[0]
    else:
        patch = pipeline.make_patch(pipeline.build_sides(spec.boundary),
                                    spec.boundary.topology, spec.mesh.pattern,
                                    spec.mesh.divisions, spec.mesh.initial)
    check_topology(len(patch.mesh.V), patch.mesh.F, spec.analysis, name=spec.name)
