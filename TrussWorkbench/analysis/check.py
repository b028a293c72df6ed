"""The structural check in one call: supports, loads, the frame (or CalculiX), member checks.

    settings = AnalysisSettings(material="S355", area_load=1.0, load_factor=1.5)
    result = structural_check(V, E, F, section, settings, name="demo")
    result.summary   # max_deflection (mm), max_utilisation, load_total, reaction_total (kN) ...

V (n, 3) in mm, E (m, 2) members, F (f, 3) the triangles that carry the area load.
"""

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..core import catalog
from ..core.catalog import QT_TRANSLATE_NOOP
from ..core.errors import SolveCancelled, TrussError
from ..core.inputs import Input, settings_class
from ..core.mesh.numbering import first_extreme
from . import calculix
from .design import GOVERNING, class_problem, design_members
from .frame import JOINTS, FrameSolver
from .materials import material as make_material
from .materials import MATERIAL_NAMES
from .loads import node_weight, point_loads, total_loads
from .buckling import BucklingModel, buckling_warning
from .combinations import RULES, combination_summary, combinations, evaluate, load_cases, \
    member_envelope, span
from .size import check_size, describe

SUPPORTS, SOLVERS = catalog.SUPPORTS.names, catalog.SOLVERS.names   # declared in the catalog


def _t(text):
    return QT_TRANSLATE_NOOP("App::Property", text)


MATERIAL, LOADS, COMBINATIONS = "Material", "Loads", "Combinations"   # property groups

# The [analysis] inputs, each declared once (core/inputs.py): the spec reader, the
# StructuralCheck's properties, make_structural_check's keywords, the panel's ranges and the
# run's mapping are derived from these rows.  The ranges hold every real structure and keep the
# frame's numbers finite (an area load of 1e306 kN/m^2 overflowed the solve).
INPUTS = (
    Input("material", "Material", "choice", "S355",
          _t("A preset (EN 10025 steels, EN AW-6061 T6) or custom"), group=MATERIAL,
          choices=MATERIAL_NAMES),
    Input("E", "YoungsModulus", "number", None, _t("E in MPa (0: the preset's)"),
          group=MATERIAL, low=1.0, high=1e7, unset=0.0, unit="MPa", step=1000.0, decimals=1),
    Input("G", "ShearModulus", "number", None, _t("G in MPa (0: the preset's)"),
          group=MATERIAL, low=1.0, high=1e7, unset=0.0, unit="MPa", step=1000.0, decimals=1),
    Input("density", "Density", "number", None,
          _t("kg/m^3 (0: the preset's; custom: 0 is weightless)"), group=MATERIAL, low=0.0,
          high=1e5, unset=0.0, unit="kg/m^3", step=100.0, decimals=1),
    Input("fy", "YieldStrength", "number", None, _t("fy in MPa (0: the preset's)"),
          group=MATERIAL, low=1.0, high=1e5, unset=0.0, unit="MPa", step=5.0, decimals=1),
    Input("supports", "Supports", "choice", "fixed", catalog.SUPPORTS.tooltip(),
          choices=catalog.SUPPORTS.names),
    Input("support_nodes", "SupportNodes", "nodes", (),
          _t("Supported node numbers (N0000 = 0); empty: every boundary node")),
    Input("joints", "Joints", "choice", "rigid", catalog.JOINTS.tooltip(),
          choices=catalog.JOINTS.names),
    Input("self_weight", "SelfWeight", "flag", True, _t("Add the members' weight"),
          group=LOADS),
    Input("area_load", "AreaLoad", "number", 0.0,
          _t("Vertical load in kN/m^2 on the surface, a third of each triangle per corner"),
          group=LOADS, low=-1e4, high=1e4, unit="kN/m^2", step=0.25),
    Input("pressure", "Pressure", "number", 0.0,
          _t("Pressure normal to the surface in kN/m^2 (wind: q_p x c_pe, EN 1991-1-4): "
             "positive presses on the upper side, negative lifts"), group=LOADS, low=-1e4,
          high=1e4, unit="kN/m^2", step=0.1),
    Input("point_loads", "PointLoadNodes/PointLoadForces", "loads", (),
          _t("Point loads"), group=LOADS, low=-1e6, high=1e6, unit="kN"),
    Input("snow", "Snow", "number", 0.0,
          _t("Snow load s in kN/m^2 on plan (EN 1991-1-3: mu_i C_e C_t s_k), a third of each "
             "triangle's plan area per corner"), group=LOADS, low=0.0, high=1e4,
          unit="kN/m^2", step=0.25),
    Input("temperature", "TemperatureChange", "number", 0.0,
          _t("Uniform temperature change of the members in K (+ warmer, - colder)"),
          group=LOADS, low=-500.0, high=500.0, unit="K", step=5.0),
    Input("thermal_expansion", "ThermalExpansion", "number", None,
          _t("Linear thermal expansion in 1/K (0: the preset's, 12e-6 steel, 23e-6 aluminium; "
             "custom: steel's)"), group=MATERIAL, low=1e-7, high=1e-3, unset=0.0, unit="1/K",
          step=1e-6, decimals=8),
    Input("load_factor", "LoadFactor", "number", 1.0,
          _t("combinations load_factor: every load times this (1.5: EN 1990 variable "
             "actions)"), group=LOADS, low=1e-3, high=1e3, step=0.05),
    Input("combinations", "CombinationRule", "choice", "load_factor",
          _t("load_factor: one combination, every load times LoadFactor; EN1990: 6.10 with "
             "each variable action leading, and the characteristic SLS (6.14b)"),
          group=COMBINATIONS, choices=RULES),
    Input("half_span", "HalfSpan", "flag", True,
          _t("EN1990: the area load and the snow on half the span too (their asymmetric "
             "cases)"), group=COMBINATIONS),
    Input("gamma_G", "GammaG", "number", 1.35, _t("EN1990: partial factor of the permanent "
          "action, unfavourable (Table A1.2(B))"), group=COMBINATIONS, low=0.0, high=10.0,
          step=0.05),
    Input("gamma_G_favourable", "GammaGFavourable", "number", 1.0, _t("EN1990: partial factor "
          "of the permanent action where it is favourable (wind, temperature, uplift)"),
          group=COMBINATIONS, low=0.0, high=10.0, step=0.05),
    Input("gamma_Q", "GammaQ", "number", 1.5, _t("EN1990: partial factor of the variable "
          "actions"), group=COMBINATIONS, low=0.0, high=10.0, step=0.05),
    Input("psi0_imposed", "Psi0Imposed", "number", 0.0, _t("EN1990: psi_0 of the imposed load "
          "(roofs, category H: 0; Table A1.1)"), group=COMBINATIONS, low=0.0, high=1.0,
          step=0.1),
    Input("psi0_snow", "Psi0Snow", "number", 0.5, _t("EN1990: psi_0 of the snow (sites up to "
          "1000 m: 0.5)"), group=COMBINATIONS, low=0.0, high=1.0, step=0.1),
    Input("psi0_wind", "Psi0Wind", "number", 0.6, _t("EN1990: psi_0 of the wind"),
          group=COMBINATIONS, low=0.0, high=1.0, step=0.1),
    Input("psi0_temperature", "Psi0Temperature", "number", 0.6,
          _t("EN1990: psi_0 of the temperature"), group=COMBINATIONS, low=0.0, high=1.0,
          step=0.1),
    Input("deflection_limit", "DeflectionLimit", "number", 250.0,
          _t("Serviceability: the deflection under the characteristic (SLS) combinations is "
             "limited to span / this; span: the supports' larger extent along x or y"),
          group=COMBINATIONS, low=1.0, high=1e5, step=50.0),
    Input("buckling_factor", "BucklingFactor", "number", 1.0,
          _t("Buckling length / member length"), low=0.01, high=100.0, step=0.1),
    Input("buckling_length", "BucklingLength", "choice", "global",
          catalog.BUCKLING_LENGTHS.tooltip(), choices=catalog.BUCKLING_LENGTHS.names),
    Input("manufacture", "Manufacture", "choice", "cold-formed", catalog.MANUFACTURES.tooltip(),
          choices=catalog.MANUFACTURES.names),
    Input("gamma_M0", "GammaM0", "number", 1.0,
          _t("Partial factor of the cross-section resistance (EN 1993-1-1 6.1, recommended 1.0)"),
          low=1.0, high=2.0, step=0.05),
    Input("gamma_M1", "GammaM1", "number", 1.0,
          _t("Partial factor of the member buckling resistance (EN 1993-1-1 6.1, recommended "
             "1.0)"), low=1.0, high=2.0, step=0.05),
    Input("buckling", "Buckling", "flag", True,
          _t("Linear buckling: the critical load factor of the design loads (EN 1993-1-1 "
             "5.2.1); a warning below 10, a louder one below 3")),
    Input("solver", "Solver", "choice", "frame", catalog.SOLVERS.tooltip(),
          choices=catalog.SOLVERS.names),
    Input("threads", "Threads", "integer", 1, _t("OMP_NUM_THREADS of ccx (solver calculix)"),
          low=1, high=64),
    # read by `run` only, which then saves a FEM Analysis of the check in its document
    # (document/fem_handoff.py); the check's numbers do not depend on it, `solve` says so
    Input("fem", "SendToFem", "flag", False,
          _t("run: the saved document also holds a FEM Analysis of this check "
             "(tw.make_fem_analysis, Send to FEM); rigid joints only")),
)


class AnalysisSettings(settings_class("AnalysisSettingsFields", INPUTS)):
    """Everything the check takes besides the geometry (the spec's [analysis] table, one field
    per row of INPUTS: E, G, density, fy None for the preset's).

    supports: "fixed" (all six dofs) or "pinned" (translations) at ``support_nodes``, by
    default every boundary node.  point_loads: rows (node, fx, fy, fz) in kN.
    """

    def material_object(self):
        return make_material(self.material, self.E, self.G, self.density, self.fy,
                             self.thermal_expansion)


def _check_finite(name, displacement, axial, third, what_third="moments"):
    """Every result finite before it is used, reported or drawn (the inputs' ranges should see
    to it; a result that is not is refused rather than written as inf)."""
    for what, values in (("deflections", displacement), ("axial forces", axial),
                         (what_third, third)):
        if not np.all(np.isfinite(values)):
            raise TrussError(f"{name}: the check's {what} are not finite; the loads, E or the "
                             "sections are out of any real range")


def _stages(progress, cancel, calculix_after):
    """stage(k, message): the frame's k-th of 5 stages reported (the frame's share of the bar
    is 0.1 with CalculiX after it, which reports its own) and a cancel honoured before it."""
    share = 0.1 if calculix_after else 1.0

    def stage(k, message):
        if cancel is not None and cancel():
            raise SolveCancelled("structural check cancelled")
        if progress is not None:
            progress(share * (0.1 + 0.18 * k), message)
    return stage


def settings_problem(settings: AnalysisSettings, names: dict) -> str:
    """The first problem between keys of ``settings`` as one line naming them (``names``: key
    -> its spec key or property), or "": the same rules for a spec and a document."""
    if settings.material == "custom":
        missing = [key for key in ("E", "G", "density", "fy") if getattr(settings, key) is None]
        if missing:
            return (f'{names["material"]} = "custom" needs {names[missing[0]]} (E, G, fy in '
                    "MPa, density in kg/m^3)")
    if settings.combinations == "EN1990" and settings.load_factor != 1.0:
        return (f'{names["load_factor"]} applies with {names["combinations"]} = "load_factor" '
                f'only ("EN1990" takes gamma_G and gamma_Q); leave it at 1')
    if settings.temperature and settings.solver == "calculix":
        return (f'{names["temperature"]} needs {names["solver"]} = "frame" (CalculiX is '
                "given no thermal load)")
    if settings.solver == "calculix" and calculix.ccx_path() is None:
        # "analysis.solver calculix needs ..." (a spec); "solver calculix needs ..." (a document)
        return names["solver"][:-len("solver")].lower() + calculix.MISSING
    return ""


@dataclass
class CheckResult:
    """Per-member and per-node results (N, mm, MPa) and the report ``summary``."""
    E: np.ndarray
    length: np.ndarray            # (m,) mm
    axial: np.ndarray             # (m,) N
    moment: np.ndarray            # (m,) Nmm
    stress: np.ndarray            # (m,) MPa
    utilisation: np.ndarray       # (m,)
    displacement: np.ndarray      # (n, 3) mm
    reaction: np.ndarray          # (n, 3) N
    loads: np.ndarray             # (n, 3) N, factored
    supported: np.ndarray         # (n,) bool
    summary: dict
    warnings: list = field(default_factory=list)
    reaction_moment: np.ndarray = None   # (n, 3) Nmm, the frame's (zero with pinned joints)
    buckling_mode: np.ndarray = None     # (n, 3) the first buckling mode, largest 1, or None
    governing: np.ndarray = None         # (m,) str, the governing check (design.GOVERNING)
    buckling_length: np.ndarray = None   # (m,) mm, L_cr of the member checks
    combinations: list = field(default_factory=list)   # combinations.CombinationResult each


def boundary_nodes(n, F):
    """(b,) the nodes on boundary edges (edges of one triangle only)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    count = sp.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n)).tocsr()
    count.sum_duplicates()
    rows, cols = count.nonzero()
    once = np.asarray(count[rows, cols]).ravel() == 1
    return np.unique(np.concatenate([rows[once], cols[once]]))


def support_mask(n, F, settings, name):
    """(n, 6) bool, the supported dofs."""
    if settings.supports not in SUPPORTS:
        raise TrussError(f"{name}: supports {settings.supports!r} must be one of "
                         f"{', '.join(SUPPORTS)}")
    nodes = np.asarray(settings.support_nodes, dtype=np.float64).ravel()
    if nodes.size:
        bad = (nodes != np.round(nodes)) | (nodes < 0) | (nodes >= n)
        if bad.any():
            raise TrussError(f"{name}: support node {nodes[bad][0]:g} does not exist; nodes are "
                             f"0 to {n - 1}")
        nodes = nodes.astype(np.int64)
    else:
        nodes = boundary_nodes(n, F)
    fixed = np.zeros((n, 6), dtype=bool)
    fixed[nodes, :6 if settings.supports == "fixed" else 3] = True
    return fixed


def _no_load(name):
    return TrussError(f"{name}: no load; set self_weight, an area_load, snow, pressure, "
                      "temperature or point loads")


def _support_only(name):
    return TrussError(f"{name}: every load acts on a supported node, so the members carry "
                      "nothing; load free nodes (an area load, self weight or a point load on a "
                      "node that is not a support)")


def edge_count(F):
    """The members of triangles F (f, 3): their distinct edges, each pair (a < b) counted as
    one integer a (max + 1) + b (np.unique of the (3f, 2) rows with axis=0 took 5 to 10 s at
    1.5 million edges, so the huge check's refusal came after it; this takes under a second)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    pairs = np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    if not len(pairs):
        return 0
    return len(np.unique(pairs[:, 0] * (int(pairs[:, 1].max()) + 1) + pairs[:, 1]))


def check_topology(n, F, settings, name="structure"):
    """The checks that need only the node count and the triangles (before any form finding):
    support and point-load node numbers, no supports, no load, every load on a support, and
    the check's size (analysis.size.check_size)."""
    check_size(n, settings.joints, name, edge_count(F), settings.buckling)
    supported = support_mask(n, F, settings, name).any(axis=1)
    if not supported.any():
        raise TrussError(f"{name}: no supports; fix some nodes (supports on the boundary nodes "
                         "or a node selection)")
    point_loads(n, list(settings.point_loads))
    if not (settings.self_weight or settings.area_load or settings.pressure or settings.snow
            or settings.temperature):
        loaded = [int(row[0]) for row in settings.point_loads if any(row[1:])]
        if not loaded:
            raise _no_load(name)
        if supported[loaded].all():
            raise _support_only(name)


def structural_check(V, E, F, section, settings, name="structure", cancel=None,
                     progress=None, node_diameter=0.0):
    """Solve the truss under its loads and check every member.

    node_diameter: mm, the solid node spheres' diameter (fabrication/solids.py) whose weight
    joins the self weight; 0: no spheres.

    cancel: callable -> True stops the check between its stages and a CalculiX run
    (SolveCancelled).  progress: callable (fraction, message), called at each stage of the
    frame (the first with its size and estimate, analysis/size.py) and while CalculiX runs.

    Raises:
        TrussError: bad settings, no supports, no load on the structure (all on supports), a
        mechanism, ccx missing or failing.
    """
    V = np.asarray(V, dtype=np.float64)
    E = np.asarray(E, dtype=np.int64).reshape(-1, 2)
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    for key, allowed in (("joints", JOINTS), ("solver", SOLVERS)):
        if getattr(settings, key) not in allowed:
            raise TrussError(f"{name}: {key} {getattr(settings, key)!r} must be one of "
                             f"{', '.join(allowed)}")
    if section.area <= 0:
        raise TrussError(f"{name}: the member section has zero area; give the members a "
                         "diameter (and a tube a wall)")
    material = settings.material_object()
    problem = class_problem(section, material, ("truss diameter", "wall"))
    if problem:
        raise TrussError(f"{name}: {problem}")
    if settings.solver == "calculix" and calculix.ccx_path() is None:
        raise TrussError(f"{name}: {calculix.MISSING}")
    buckling = check_size(len(V), settings.joints, name, len(E), settings.buckling)
    stage = _stages(progress, cancel, settings.solver == "calculix")
    stage(0, f"frame: {describe(len(V), settings.joints, len(E), buckling)}: loads and "
             "supports")
    fixed = support_mask(len(V), F, settings, name)
    supported = fixed.any(axis=1)
    _, parts = total_loads(V, E, F, section, material, settings.self_weight, settings.area_load,
                           settings.point_loads, settings.load_factor, settings.pressure)
    spheres = node_weight(len(V), node_diameter if settings.self_weight else 0.0, material)
    parts["node_weight"] = 0.0 - spheres[:, 2].sum() / 1e3
    cases = load_cases(V, E, F, section, material, settings,
                       node_diameter if settings.self_weight else 0.0)
    if not cases:
        raise _no_load(name)
    if not any(np.any(case.loads[~supported]) or case.restrained is not None
               for case in cases.values()):
        raise _support_only(name)
    stage(1, "frame: assembling and factorising the stiffness")
    solver = FrameSolver(V, E, section, material, fixed, settings.joints, name=name)
    stage(2, "frame: solving the load cases")
    combos = combinations(cases, settings)
    if not any(c.kind == "ULS" for c in combos):
        raise TrussError(f"{name}: every ULS combination is empty (gamma_G and gamma_Q are 0 "
                         "or the loads they factor absent); give gamma_Q a factor")
    model = BucklingModel(V, E, section, material, fixed, settings.joints, name, solver) \
        if buckling else None

    def before_buckling(k, count):       # a cancel is honoured between the eigen-solves
        stage(3, "frame: linear buckling" + (f", combination {k + 1} of {count}"
                                              if count > 1 else ""))
    results, design_warnings = evaluate(solver, cases, combos, section, material, settings,
                                        model, name, before_buckling)
    stage(4, "frame: member checks" if settings.solver == "frame" else "frame: done")
    ultimate = [r for r in results if r.combination.kind == "ULS"]
    serviceability = [r for r in results if r.combination.kind == "SLS"]
    governing = ultimate[int(np.argmax([r.max_utilisation for r in ultimate]))]
    deflected = ultimate[int(np.argmax([r.max_deflection for r in ultimate]))]
    analysed = [r for r in ultimate if r.critical_load_factor is not None]
    buckled = min(analysed, key=lambda r: r.critical_load_factor) if analysed else None
    factor = buckled.critical_load_factor if buckled else None
    mode = buckled.mode if buckled else None
    utilisation, axial, moment, stress, check_index, critical_length = \
        member_envelope(ultimate)
    P, displacement = governing.loads, deflected.displacement
    reaction = governing.reaction[:, :3]
    reaction_moment = governing.reaction[:, 3:6] if governing.reaction.shape[1] == 6 else \
        np.zeros((len(V), 3))
    warnings = list(solver.warnings) + [w for w in [buckling_warning(factor, name)] if w]
    if settings.buckling and not buckling:
        warnings.append(f"{name}: linear buckling not analysed: its model "
                        f"({describe(len(V) + len(E), settings.joints)}) is beyond the limit; "
                        "the critical load factor is unknown")
    ccx_summary = None
    if settings.solver == "calculix":
        def waited(seconds):           # ccx says nothing on its way: a bar that slows down
            if progress is not None:
                progress(0.1 + 0.85 * seconds / (seconds + 20.0),
                         f"CalculiX running, {seconds:.0f} s")
        waited(0.0)
        ccx = calculix.run_ccx(V, E, section, material, fixed, P, settings.joints,
                               threads=settings.threads, cancel=cancel, progress=waited)
        if progress is not None:
            progress(1.0, f"CalculiX done in {ccx.seconds:.1f} s")
        ccx_summary = calculix.agreement(governing.axial, ccx.axial, governing.max_deflection,
                                         np.linalg.norm(ccx.displacement, axis=1).max())
        ccx_summary["seconds"] = ccx.seconds
        # CalculiX checks the governing combination: its forces replace the envelope's, the
        # member design with the frame's end forces (C_my, moments) and alpha_cr of it
        axial, displacement, reaction, moment = ccx.axial, ccx.displacement, ccx.reaction, \
            governing.moment
        checks, found = design_members(axial, governing.end_forces, solver.length, section,
                                       material, settings, governing.critical_load_factor,
                                       buckling, name)
        design_warnings += [w for w in found if w not in design_warnings]
        utilisation, stress = checks.utilisation, checks.stress
        check_index, critical_length = checks.governing, checks.buckling_length
    warnings += design_warnings
    _check_finite(name, displacement, axial, utilisation, "utilisations")
    if progress is not None and settings.solver == "frame":
        progress(1.0, "frame: done")
    deflection = np.linalg.norm(displacement, axis=1)
    over = int(np.count_nonzero(utilisation > 1.0))
    worst = first_extreme(utilisation, largest=True)   # ties: one member in m and mm
    if over:
        warnings.append(f"{name}: {over} members are over-utilised (the largest "
                        f"{utilisation[worst]:.3g}, member M{worst:04d}); use a larger "
                        "section, a stronger material or more supports")
    length_of_span = span(V, supported)
    allowed = length_of_span / settings.deflection_limit
    sls_worst = max(serviceability, key=lambda r: r.max_deflection)
    if allowed > 0 and sls_worst.max_deflection > allowed:
        warnings.append(f"{name}: deflection {sls_worst.max_deflection:.3g} mm under "
                        f"{sls_worst.combination.name} exceeds span / "
                        f"{settings.deflection_limit:g} = {allowed:.3g} mm (span "
                        f"{length_of_span:.5g} mm, EN 1990 A1.4); stiffen the structure "
                        "(more rise, larger tubes, more supports)")
    horizontal = [np.hypot(r.reaction[:, 0], r.reaction[:, 1]) for r in ultimate]
    thrust = int(np.argmax([h.max() for h in horizontal]))
    summary = {
        "solver": settings.solver, "joints": settings.joints, "supports": settings.supports,
        "material": material.name, "fy": material.fy, "load_factor": float(settings.load_factor),
        "support_nodes": int(supported.sum()),
        "max_deflection": float(deflection.max()),
        "max_deflection_node": first_extreme(deflection, largest=True),
        "max_utilisation": float(utilisation[worst]),
        "max_utilisation_member": worst,
        # which check governs the largest utilisation: "6.2" (cross-section), "6.61", "6.62"
        "governing_check": GOVERNING[int(check_index[worst])],
        "section_class": governing.checks.section_class,
        "buckling_curve": governing.checks.curve,
        "buckling_length": settings.buckling_length, "manufacture": settings.manufacture,
        "members_over_1": over,
        "max_axial_force": float(np.abs(axial).max()) / 1e3,
        # the smallest alpha_cr of the ULS combinations; None: not analysed, or no member in
        # compression
        "critical_load_factor": factor,
        "load_total": float(-P[:, 2].sum()) / 1e3,
        "reaction_total": float(reaction[:, 2].sum()) / 1e3,
        # the reactions' sums (kN) and the largest horizontal thrust on one support
        "reaction_sum": [float(v) / 1e3 for v in reaction.sum(axis=0)],
        "max_horizontal_reaction": float(horizontal[thrust].max()) / 1e3,
        "max_horizontal_reaction_node": first_extreme(horizontal[thrust], largest=True),
        "loads": {"self_weight": parts["self_weight"], "area_load": parts["area"],
                  "point_loads": parts["points"], "pressure": parts["pressure"],
                  "node_weight": parts["node_weight"],
                  "loaded_area": parts["area_m2"],
                  "snow": float(-cases["S"].loads[:, 2].sum()) / 1e3 if "S" in cases else 0.0,
                  "temperature": float(settings.temperature)},
        "combination_rule": settings.combinations,
        "governing_combination": governing.combination.name,
        "critical_combination": buckled.combination.name if buckled else None,
        "combinations": [combination_summary(r) for r in results],
        "span": length_of_span,
        "deflection_limit": float(settings.deflection_limit),
        "max_deflection_sls": sls_worst.max_deflection,
        "deflection_allowed": allowed,
    }
    if ccx_summary is not None:
        summary["calculix"] = ccx_summary
    return CheckResult(E=E, length=solver.length, axial=axial, moment=moment, stress=stress,
                       utilisation=utilisation, displacement=displacement, reaction=reaction,
                       loads=P, supported=supported, summary=summary, warnings=warnings,
                       reaction_moment=reaction_moment, buckling_mode=mode,
                       combinations=results,
                       governing=np.array(GOVERNING)[check_index],
                       buckling_length=critical_length)
