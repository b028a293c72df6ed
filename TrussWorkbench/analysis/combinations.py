"""Load cases and their combinations (EN 1990), solved with one factorised stiffness.

Load cases (characteristic, unfactored):
    G       permanent: the members' and the node spheres' weight (loads.permanent_loads;
            ``self_weight``)
    Q       imposed: ``area_load`` (on the surface area) and the point loads
    Q_half_x, Q_half_y  ``area_load`` on half the span along x, along y
            (loads.half_span_weights), with the point loads
    S       snow: ``snow`` on plan (EN 1991-1-3)
    S_half_x, S_half_y  ``snow`` on half the span along x, along y
    W       wind: ``pressure`` normal to the surface
    T       a uniform temperature change ``temperature`` (K) of every member

Each case is solved once (FrameSolver.solve with the same factors); a combination adds the
cases' displacements, reactions and member end forces times its factors (the frame is linear),
and only then takes the moment resultants and the member checks, which are not linear: each
ULS combination's members are designed (design.design_members) with its own forces, end
moments (C_my) and its own alpha_cr (the global buckling lengths).

Combinations (``combinations``):
    "load_factor"  as before issue 23: one ULS combination, every case present times
                   ``load_factor`` (no half-span case), and one SLS, every case times 1.
    "EN1990"       6.10 for each leading variable action L (Q, Q_half_x, Q_half_y, S,
                   S_half_x, S_half_y, W, T):
                   gamma_G G + gamma_Q L + gamma_Q psi_0,i A_i for the accompanying A_i, plus
                   gamma_G_favourable G where G may be favourable (L is W, T, a half-span
                   case, or L lifts);
                   SLS characteristic (6.14b): G + L + psi_0,i A_i.  Accompanying actions are
                   the uniform variants; the roof's imposed load is not combined with snow or
                   wind (EN 1990 A1.2.1(3)); psi_0 = 0 drops an action.
"""

from dataclasses import dataclass

import numpy as np

from ..core.errors import TrussError
from .design import design_members
from .frame import axial_and_moment
from .loads import area_load, normal_pressure, permanent_loads, point_loads, snow_load, \
    thermal_loads

VARIABLE = ("Q", "Q_half_x", "Q_half_y", "S", "S_half_x", "S_half_y", "W", "T")
ACCOMPANYING = ("Q", "S", "W", "T")        # the uniform variants accompany a leading action
CASE_NAMES = {"G": "permanent (self weight, node spheres)", "Q": "imposed (area_load, point loads)",
              "Q_half_x": "imposed on half the span along x",
              "Q_half_y": "imposed on half the span along y", "S": "snow on plan",
              "S_half_x": "snow on half the span along x",
              "S_half_y": "snow on half the span along y",
              "W": "wind pressure normal to the surface",
              "T": "temperature change"}
RULES = ("load_factor", "EN1990")


@dataclass
class LoadCase:
    """One characteristic load case: nodal loads (n, 3) N; ``restrained`` (m,) N, the axial
    force of the members held against their thermal strain (case T), else None."""
    name: str
    loads: np.ndarray
    restrained: np.ndarray = None

    @property
    def external(self):
        """(n, 3) N the loads that act on the structure (a temperature's are internal)."""
        return np.zeros_like(self.loads) if self.restrained is not None else self.loads


@dataclass(frozen=True)
class Combination:
    name: str
    kind: str                 # "ULS" or "SLS"
    factors: tuple            # ((case, factor), ...), in CASE_NAMES order

    @property
    def factor_dict(self):
        return dict(self.factors)


def load_cases(V, E, F, section, material, settings, node_diameter=0.0):
    """{name: LoadCase} of the cases with a load (module doc), in CASE_NAMES order;
    ``node_diameter`` mm: the solid node spheres whose weight joins G (0: none)."""
    n = len(V)
    points = point_loads(n, list(settings.point_loads))
    candidates = {
        "G": permanent_loads(V, E, section, material, node_diameter) if settings.self_weight
        else None,
        "Q": area_load(V, F, settings.area_load) + points,
        "S": snow_load(V, F, settings.snow),
        "W": normal_pressure(V, F, settings.pressure),
    }
    if settings.half_span and settings.combinations == "EN1990":
        for axis, suffix in ((0, "x"), (1, "y")):
            if settings.area_load:
                candidates[f"Q_half_{suffix}"] = area_load(V, F, settings.area_load,
                                                           axis) + points
            if settings.snow:
                candidates[f"S_half_{suffix}"] = snow_load(V, F, settings.snow, axis)
    order = list(CASE_NAMES)
    candidates = dict(sorted(candidates.items(), key=lambda item: order.index(item[0])))
    cases = {name: LoadCase(name, loads) for name, loads in candidates.items()
             if loads is not None and np.any(loads)}
    if settings.temperature:
        loads, restrained = thermal_loads(V, E, section, material, settings.temperature)
        cases["T"] = LoadCase("T", loads, restrained)
    return cases


def _name(kind, factors):
    terms = [case if factor == 1 else f"{factor:g} {case}" for case, factor in factors]
    return f"{kind}: " + " + ".join(terms)


def _combination(kind, factors):
    order = list(CASE_NAMES)
    factors = tuple(sorted(((c, float(f)) for c, f in factors.items() if f), key=lambda cf:
                           order.index(cf[0])))
    return Combination(_name(kind, factors), kind, factors)


def combinations(cases, settings):
    """[Combination] of the ULS then the SLS combinations of ``cases`` ({name: LoadCase})."""
    present = list(cases)
    if settings.combinations == "load_factor":     # load_factor > 0: never empty
        return [_combination("ULS", {c: settings.load_factor for c in present
                                     if "_half" not in c}),
                _combination("SLS", {c: 1.0 for c in present if "_half" not in c})]
    psi = {"Q": settings.psi0_imposed, "S": settings.psi0_snow, "W": settings.psi0_wind,
           "T": settings.psi0_temperature}
    permanent = "G" in cases
    leads = [c for c in VARIABLE if c in cases]
    uls, sls = [], []
    if not leads:
        uls.append(_combination("ULS", {"G": settings.gamma_G}))
        sls.append(_combination("SLS", {"G": 1.0}))
    for lead in leads:
        family = lead.split("_")[0]
        others = [c for c in ACCOMPANYING if c in cases and c != family and psi[c] > 0
                  and not ({family, c} & {"Q"} and {family, c} & {"S", "W"})]
        lifts = cases[lead].loads[:, 2].sum() > 0
        gammas = [settings.gamma_G]
        # G may be favourable against wind, temperature, a half-span load (which turns some
        # members' forces against G's) or a load that lifts; against a uniform downward load
        # its effects add to the load's
        if family in ("W", "T") or "_half" in lead or lifts:
            gammas.append(settings.gamma_G_favourable)
        for gamma in dict.fromkeys(gammas) if permanent else [0.0]:
            factors = {"G": gamma, lead: settings.gamma_Q}
            factors.update({c: settings.gamma_Q * psi[c] for c in others})
            uls.append(_combination("ULS", factors))
        factors = {"G": 1.0 if permanent else 0.0, lead: 1.0}
        factors.update({c: psi[c] for c in others})
        sls.append(_combination("SLS", factors))
    unique = {c.name: c for c in uls + sls if c.factors}   # a factor 0 can make two alike
    return list(unique.values())


@dataclass
class CaseResponse:
    """One case's linear response: displacement (n, dof), reaction (n, dof), member end
    forces (m, 2 dof) in local axes, the restrained thermal force included."""
    displacement: np.ndarray
    reaction: np.ndarray
    end_forces: np.ndarray


def respond(solver, case):
    """The CaseResponse of ``case`` on the factorised ``solver`` (frame.FrameSolver)."""
    frame = solver.solve(case.loads)
    end_forces = frame.end_forces.copy()
    if case.restrained is not None:        # end b's axial force is N, end a's -N
        half = end_forces.shape[1] // 2
        end_forces[:, half] += case.restrained
        end_forces[:, 0] -= case.restrained
    return CaseResponse(frame.displacement, frame.reaction, end_forces)


@dataclass
class CombinationResult:
    """A combination's results: displacement (n, 3) mm, reaction (n, dof) N (Nmm), axial
    (m,) N, moment (m,) Nmm, loads (n, 3) N the factored external loads; for a ULS the
    member checks (design.MemberChecks), alpha_cr (None: not analysed or nothing compressed)
    and its mode (n, 3); end_forces (m, 2 dof) the members' end forces in local axes."""
    combination: Combination
    displacement: np.ndarray
    reaction: np.ndarray
    axial: np.ndarray
    moment: np.ndarray
    loads: np.ndarray
    end_forces: np.ndarray = None
    checks: object = None
    critical_load_factor: float = None
    mode: np.ndarray = None

    @property
    def max_deflection(self):
        return float(np.linalg.norm(self.displacement, axis=1).max())

    @property
    def max_utilisation(self):
        return None if self.checks is None else float(self.checks.utilisation.max())


def combine(responses, cases, combination):
    """(displacement (n, dof), reaction (n, dof), end forces (m, 2 dof), external loads
    (n, 3)) of ``combination``: the cases' responses times its factors."""
    displacement = reaction = end_forces = loads = 0.0
    for case, factor in combination.factors:
        response = responses[case]
        displacement = displacement + factor * response.displacement
        reaction = reaction + factor * response.reaction
        end_forces = end_forces + factor * response.end_forces
        loads = loads + factor * cases[case].external
    return displacement, reaction, end_forces, loads


def evaluate(solver, cases, combos, section, material, settings, buckling_model=None,
             name="structure", before_buckling=None):
    """([CombinationResult] of ``combos`` on ``solver``, warnings): every case solved once;
    each ULS gets, with ``buckling_model`` (buckling.BucklingModel), its critical load factor
    (``before_buckling(k, count)`` called before the k-th of its count eigen-solves:
    progress; a cancel raises there), then its member design (design.design_members with
    ``settings``: its own forces, end forces and alpha_cr); warnings: design's, each once."""
    responses = {case: respond(solver, load) for case, load in cases.items()}
    results, warnings = [], []
    count = sum(c.kind == "ULS" for c in combos)
    done = 0
    for combination in combos:
        displacement, reaction, end_forces, loads = combine(responses, cases, combination)
        axial, moment = axial_and_moment(end_forces)
        for values in (displacement, axial, moment):
            if not np.all(np.isfinite(values)):
                raise TrussError(f"{name}: the results of {combination.name} are not finite; "
                                 "the loads, E or the sections are out of any real range")
        result = CombinationResult(combination, displacement[:, :3], reaction, axial, moment,
                                   loads, end_forces)
        if combination.kind == "ULS":
            if buckling_model is not None:
                if before_buckling is not None:
                    before_buckling(done, count)
                result.critical_load_factor, result.mode = buckling_model.factor(axial)
            done += 1
            result.checks, found = design_members(
                axial, end_forces, solver.length, section, material, settings,
                result.critical_load_factor, buckling_model is not None, name)
            warnings += [w for w in found if w not in warnings]
        results.append(result)
    return results, warnings


def member_envelope(ultimate):
    """(utilisation, axial, moment, stress, governing, buckling_length), each (m,), of every
    member in the ULS combination where its utilisation is largest (the first of equal ones):
    governing the index of its check in design.GOVERNING, buckling_length its L_cr (mm)."""
    utilisation = np.array([r.checks.utilisation for r in ultimate])       # (k, m)
    which = np.argmax(utilisation, axis=0)
    members = np.arange(utilisation.shape[1])

    def pick(values):
        return np.array(values)[which, members]
    return (utilisation[which, members], pick([r.axial for r in ultimate]),
            pick([r.moment for r in ultimate]), pick([r.checks.stress for r in ultimate]),
            pick([r.checks.governing for r in ultimate]),
            pick([r.checks.buckling_length for r in ultimate]))


def span(V, supported):
    """The span (mm) of the deflection limit span / deflection_limit: the supported nodes'
    larger horizontal extent along x or y (V (n, 3) mm, supported (n,) bool), the axes of the
    half-span rule too (a square's side, a circle's diameter; a plan turned 45 degrees gives
    its extent along the axes)."""
    plan = V[supported, :2]
    return float(np.ptp(plan, axis=0).max()) if len(plan) else 0.0


def combination_summary(result, mm_per_unit=1.0):
    """The report's entry of one CombinationResult (deflection in the spec's units)."""
    return {"name": result.combination.name, "kind": result.combination.kind,
            "factors": result.combination.factor_dict,
            "max_utilisation": result.max_utilisation,
            "max_deflection": result.max_deflection / mm_per_unit,
            "critical_load_factor": result.critical_load_factor,
            "load_total": float(-result.loads[:, 2].sum()) / 1e3}
