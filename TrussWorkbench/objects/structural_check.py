"""StructuralCheck: member forces, utilisation and deflection of a Truss (analysis/check.py).

Fed by a Truss (its surface's nodes, members and triangles, its profile), it solves the 3-D
frame (or the pinned truss, or CalculiX) on every recompute: about 0.1 s for the demo's 438
members.  Its Shape is the members as lines, which the GUI colours by utilisation; per-member
results live in float lists (AxialForces, Utilisations) and in the linked Spreadsheet.
Its load cases and combinations (analysis/combinations.py: CombinationRule load_factor, the
single combination of before, or EN1990) are solved from one factorisation; the results are
the ULS envelope, GoverningCombination names the combination of the largest utilisation and
CombinationResults gives a line per combination.
Units: lengths mm (FreeCAD's), forces kN, stresses MPa.
"""

import numpy as np

from ..analysis.check import INPUTS, AnalysisSettings, settings_problem
from ..core.catalog import QT_TRANSLATE_NOOP
from ..core.errors import TrussError
from ..core.mesh.operators import edge_lengths
from ..core.mesh.surface_mesh import SurfaceMesh
from .base import RESULTS, BaseProxy, Prop, check_type, require_link
from .inputs import props, read_object
from .solving import cancellable, hooks, report_progress, vertices_and_faces
from .truss import TYPE as TRUSS_TYPE
from ..document import geometry
from ..analysis.outputs import ANALYSIS_HEADER, analysis_rows, check_truss
from ..fabrication.schedules import write_cells

TYPE = "TrussStructuralCheck"


class StructuralCheck(BaseProxy):
    Type = TYPE
    INPUTS = INPUTS            # the inputs declared once (the panel reads their ranges)

    def properties(self):
        return super().properties() + [
            Prop("App::PropertyLink", "Truss", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The Truss to check")),
        ] + props(INPUTS) + [
            Prop("App::PropertyLink", "Table", "Inputs",
                 QT_TRANSLATE_NOOP("App::Property", "The Spreadsheet filled with one row per "
                                                    "member")),
            Prop("App::PropertyLength", "MaxDeflection", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Largest node displacement")),
            Prop("App::PropertyFloat", "MaxUtilisation", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Largest member utilisation (EN 1993-1-1 6.2, "
                                                    "6.3.3: 6.61, 6.62)")),
            Prop("App::PropertyInteger", "MembersOver1", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Members with utilisation > 1")),
            Prop("App::PropertyFloat", "LoadTotal", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Total vertical load (kN)")),
            Prop("App::PropertyFloat", "ReactionTotal", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Total vertical reaction (kN)")),
            Prop("App::PropertyFloat", "CriticalLoadFactor", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "alpha_cr of the design loads, linear "
                                                    "buckling (0: not analysed, or nothing in "
                                                    "compression)")),
            Prop("App::PropertyFloat", "MaxAxialForce", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Largest |axial force| (kN)")),
            Prop("App::PropertyFloat", "CalculixDifference", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "solver calculix: largest axial difference to "
                                                    "the frame / largest axial force")),
            Prop("App::PropertyFloatList", "AxialForces", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Per member, tension positive (kN)")),
            Prop("App::PropertyFloatList", "Utilisations", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Per member")),
            Prop("App::PropertyString", "GoverningCombination", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "The ULS combination of the largest "
                                                    "utilisation (the results above are the "
                                                    "envelope of the ULS combinations)")),
            Prop("App::PropertyStringList", "CombinationResults", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "Per load combination: its name, largest "
                                                    "utilisation, deflection (mm) and critical "
                                                    "load factor")),
            Prop("App::PropertyStringList", "Warnings", RESULTS,
                 QT_TRANSLATE_NOOP("App::Property", "What the check warns about")),
        ]

    def compute(self, obj):
        geometry_of_truss = truss_geometry(obj)      # read once: the surface may be large
        result = check_of(obj, geometry_of_truss=geometry_of_truss)
        s = result.summary
        obj.Shape = member_lines(*geometry_of_truss[:2])
        obj.MaxDeflection = s["max_deflection"]
        obj.MaxUtilisation = s["max_utilisation"]
        obj.MembersOver1 = s["members_over_1"]
        obj.LoadTotal, obj.ReactionTotal = s["load_total"], s["reaction_total"]
        obj.MaxAxialForce = s["max_axial_force"]
        obj.CriticalLoadFactor = s["critical_load_factor"] or 0.0
        obj.CalculixDifference = s.get("calculix", {}).get("axial_max_difference", 0.0)
        obj.AxialForces = (result.axial / 1e3).tolist()
        obj.Utilisations = result.utilisation.tolist()
        obj.GoverningCombination = s["governing_combination"]
        obj.CombinationResults = [combination_line(entry) for entry in s["combinations"]]
        obj.Warnings = list(result.warnings)
        if obj.Table is not None:
            fill_table(obj.Table, result)
        status = (f"OK: max utilisation {s['max_utilisation']:.3g} "
                  f"(M{s['max_utilisation_member']:04d}, EN 1993-1-1 {s['governing_check']}), "
                  f"{s['members_over_1']} members over 1, "
                  f"max deflection {s['max_deflection']:.3g} mm"
                  + (f", critical load factor {s['critical_load_factor']:.3g}"
                     if s["critical_load_factor"] else "")
                  + f"; load {s['load_total']:.5g} kN "
                  f"= reactions {s['reaction_total']:.5g} kN ({s['solver']}, {s['joints']} "
                  "joints)")
        return "; warning: ".join([status] + list(result.warnings))


def combination_line(entry):
    """'ULS: 1.35 G + 1.5 S: utilisation 0.433, deflection 5.69 mm, alpha_cr 9.83' of a
    report's combination entry (analysis.combinations.combination_summary, mm)."""
    parts = [] if entry["max_utilisation"] is None else \
        [f"utilisation {entry['max_utilisation']:.3g}"]
    parts.append(f"deflection {entry['max_deflection']:.3g} mm")
    if entry["critical_load_factor"] is not None:
        parts.append(f"alpha_cr {entry['critical_load_factor']:.3g}")
    return f"{entry['name']}: " + ", ".join(parts)


def truss_geometry(obj):
    """(V (n, 3) mm, E (m, 2), F (f, 3), the Truss object) of the linked Truss; its section
    is built where it is used (analysis/outputs.check_truss)."""
    truss = check_type(obj, require_link(obj, "Truss", "Truss"), (TRUSS_TYPE,), "Truss")
    surface = require_link(truss, "Surface", "surface")
    V, F = vertices_and_faces(surface)
    if len(F) == 0:
        raise TrussError(f"{obj.Label}: {surface.Label} has no triangles yet; recompute it")
    mesh = SurfaceMesh(V, F, name=surface.Label)
    return np.asarray(mesh.V), mesh.edges, np.asarray(mesh.F), truss


def settings_of(obj):
    """The AnalysisSettings the object's properties give (analysis.check.INPUTS, checked as
    the spec's keys are; a custom material's Density 0 is weightless)."""
    values = read_object(obj, INPUTS)
    if values["material"] == "custom" and values["density"] is None:
        values["density"] = 0.0
    settings = AnalysisSettings(**values)
    problem = settings_problem(settings, {inp.key: inp.prop for inp in INPUTS})
    if problem:
        raise TrussError(f"{obj.Label}: {problem}")
    return settings


def check_of(obj, cancel=None, geometry_of_truss=None):
    """The CheckResult of the object's inputs (what execute shows; `run` writes its files);
    ``geometry_of_truss`` is truss_geometry(obj) when the caller has read it already."""
    settings = settings_of(obj)        # before the geometry: a bad input costs nothing
    V, E, F, truss = geometry_of_truss or truss_geometry(obj)
    cancel = cancel or hooks(obj, "structural check")[1]    # the GUI's Cancel stops ccx

    def progress(fraction, message):                         # the GUI's progress dialog
        report_progress(obj, fraction, message)
    return cancellable(lambda: check_truss(V, E, F, truss.Profile, truss.Diameter.Value,
                                           truss.Wall.Value, settings, obj.Label,
                                           cancel=cancel, progress=progress,
                                           node_diameter=truss.NodeDiameter.Value))


def nodes_at(obj, points):
    """The node numbers nearest to ``points`` (k, 3) mm, each within a tenth of the shortest
    member (picked vertices of the check's lines or of the Truss); a point off every node
    raises."""
    V, E, _, _ = truss_geometry(obj)
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    tolerance = 0.1 * edge_lengths(V, E).min()
    distance = np.linalg.norm(points[:, None, :] - V[None, :, :], axis=2)
    nearest = distance.argmin(axis=1)
    off = distance[np.arange(len(points)), nearest] > tolerance
    if off.any():
        raise TrussError(f"{obj.Label}: the picked point {points[off][0].round(3).tolist()} is "
                         "not at a node; pick vertices of the members")
    return sorted(set(int(n) for n in nearest))


def member_lines(V, E):
    """Part.Compound of one line edge per member (in member order) of nodes V (n, 3) mm and
    members E (m, 2)."""
    import Part    # OCC: heavy, only for the check's lines
    points = geometry.vectors(V)
    return Part.Compound([Part.LineSegment(points[a], points[b]).toShape() for a, b in E])


def fill_table(sheet, result):
    """One row per member, as <name>-analysis.csv's first eight columns (lengths in mm; its
    check and buckling_length are the CSV's only, the big truss's blocks are of eight).
    Past 16,383 members the rows continue in column blocks to the right, the header over each
    (J:Q from M16383 on); past fabrication.schedules.MAX_SHEET_CELLS cells the sheet shows the
    first members and says so in row 1 after the last block (schedules.write_cells), as a
    warning does."""
    import FreeCAD
    from ..fabrication.schedules import note_text
    where = "The -analysis.csv of `run` ([analysis]) holds every member."
    rows = [row[:len(ANALYSIS_HEADER)] for row in analysis_rows(result)]
    layout = write_cells(sheet, ANALYSIS_HEADER, rows, note=where)
    if layout.truncated:
        FreeCAD.Console.PrintWarning(f"{sheet.Label}: {note_text(layout, where)[1:]}\n")
    sheet.recompute()      # it is an input of the check (a link), recomputed before it: now
    sheet.purgeTouched()


def forces_of_truss(truss):
    """(axial force kN (k,), utilisation (k,)) of ``truss``'s members from a valid, computed
    StructuralCheck linked to it (the first), as the check object shows them; None without
    one (tw.export_ifc then writes no forces)."""
    for obj in truss.InList:
        if getattr(getattr(obj, "Proxy", None), "Type", "") != TYPE or obj.Truss != truss:
            continue
        if not obj.isValid() or "Invalid" in obj.State or "Touched" in obj.State:
            continue
        axial, utilisation = np.asarray(obj.AxialForces), np.asarray(obj.Utilisations)
        if len(axial) and len(axial) == len(utilisation):
            return axial, utilisation
    return None
