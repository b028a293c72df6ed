"""The check's results as the report section, CSV rows and the deformed-shape picture.

CSV ``<name>-analysis.csv``: ``member,node_a,node_b,length,axial_force,moment,stress,
CSV ``<name>-analysis.csv``: ``member,node_a,node_b,length,axial_force,moment,stress,
utilisation,check,buckling_length`` with lengths in the spec's units, force kN (tension
positive), moment kNm, stress MPa, the governing EN 1993-1-1 check ("6.2" the cross-section,
"6.61", "6.62" the interaction of a compressed member) and its buckling length L_cr, names as
in the cut list and node schedule (M0000, N0000): each member's values in the ULS combination
where its utilisation is largest (the envelope).  CSV
``<name>-reactions.csv``: ``node,x,y,z,combination,fx,fy,fz,mx,my,mz``, one row per supported
node and combination (the ULS ones, then the SLS ones, each with its name), its position in
the spec's units, the reaction's force in kN and moment in kNm.
"""

import os

import numpy as np

from ..fabrication.schedules import write_csv
from .check import structural_check
from .sections import section_of_profile

ANALYSIS_HEADER = ["member", "node_a", "node_b", "length", "axial_force", "moment", "stress",
                   "utilisation"]          # the StructuralCheck's sheet; the CSV adds two
CSV_HEADER = ANALYSIS_HEADER + ["check", "buckling_length"]
REACTIONS_HEADER = ["node", "x", "y", "z", "combination", "fx", "fy", "fz", "mx", "my",
                    "mz"]
# where the utilisation colours change (the picture and the GUI's colouring share them)
UTILISATION_BANDS = (0.1, 0.25, 0.5, 0.8, 1.0)
BAND_COLOURS = ((0.55, 0.70, 0.90), (0.16, 0.44, 0.80), (0.20, 0.66, 0.33), (0.93, 0.80, 0.10),
                (0.96, 0.50, 0.10), (0.85, 0.12, 0.12))
BAND_NAMES = ("utilisation < 0.1", "0.1 - 0.25", "0.25 - 0.5", "0.5 - 0.8", "0.8 - 1.0",
              "over 1.0")


def check_truss(V, E, F, profile, diameter, wall, settings, name, cancel=None, progress=None,
                node_diameter=0.0):
    """The structural check of a truss given as its inputs (lengths in mm: V (n, 3), the
    profile's diameter and wall, the node spheres' diameter), the one both paths run:
    ``check_spec_truss`` for `solve`, the StructuralCheck object for `run` and the GUI."""
    section = section_of_profile(profile, float(diameter), float(wall or 0.0))
    return structural_check(np.asarray(V, dtype=np.float64), E, F, section, settings,
                            name=name, cancel=cancel, progress=progress,
                            node_diameter=float(node_diameter))


def check_spec_truss(spec, V, E, F, cancel=None, progress=None):
    """The structural check of a spec's truss: V (n, 3) in the spec's units, E, F."""
    k = spec.mm_per_unit
    truss = spec.truss
    return check_truss(np.asarray(V, dtype=np.float64) * k, E, F, truss.profile,
                       truss.diameter * k, (truss.wall or 0.0) * k, spec.analysis, spec.name,
                       cancel=cancel, progress=progress, node_diameter=truss.node_diameter * k)


def add_analysis(report, result, mm_per_unit=1.0):
    """The report with the check's ``analysis`` section and warnings (both paths).  Changes
    ``report`` in place."""
    report["analysis"] = report_section(result, mm_per_unit)
    report["warnings"] += result.warnings
    return report


def write_analysis_files(result, V, paths, name, mm_per_unit=1.0):
    """The check's member table, its supports' reactions and its picture at
    ``paths["analysis"]``, ``paths["reactions"]`` and ``paths["analysis_picture"]`` (an output
    set's paths); V in the spec's units, ``name`` the picture's title."""
    csv_path = write_analysis_csv(result, paths["analysis"], mm_per_unit)
    reactions = write_csv(paths["reactions"], REACTIONS_HEADER, reaction_rows(result, V))
    png = deformed_png(V, result, paths["analysis_picture"], f"{name}: structural check",
                       mm_per_unit)
    return {"analysis": os.path.abspath(csv_path), "reactions": os.path.abspath(reactions),
            "analysis_picture": os.path.abspath(png)}


def summary_line(section, units):
    """One line of the run summary (EN 1990: the combinations' count and the governing one)."""
    return (f"  analysis ({section['solver']}, {section['joints']} joints): max deflection "
            f"{section['max_deflection']:.4g} {units}, max utilisation "
            f"{section['max_utilisation']:.3g}, members over 1: {section['members_over_1']}, "
            f"load {section['load_total']:.5g} kN, reactions {section['reaction_total']:.5g} kN"
            + (f"; {len(section['combinations'])} combinations, governing "
               f"{section['governing_combination']}"
               if section.get("combination_rule") == "EN1990" else ""))


def utilisation_band(utilisation):
    """(m,) index into BAND_COLOURS."""
    return np.searchsorted(np.asarray(UTILISATION_BANDS), np.asarray(utilisation), side="left")


def report_section(result, mm_per_unit=1.0):
    """The report's ``analysis`` dict: max_deflection in the spec's units, forces kN."""
    section = dict(result.summary)
    for key in ("max_deflection", "max_deflection_sls", "span", "deflection_allowed"):
        section[key] = result.summary[key] / mm_per_unit
    section["combinations"] = [dict(entry, max_deflection=entry["max_deflection"] / mm_per_unit)
                               for entry in result.summary["combinations"]]
    if "calculix" in section:
        ccx = dict(section["calculix"])
        for key in ("max_deflection_frame", "max_deflection_calculix"):
            ccx[key] /= mm_per_unit
        section["calculix"] = ccx
    section["units"] = {"max_deflection": "spec units", "span": "spec units",
                        "forces": "kN"}
    section["warnings"] = list(result.warnings)
    return section


def analysis_rows(result, mm_per_unit=1.0, decimals=6):
    """One row per member (see the module doc)."""
    def number(values, scale):
        rounded = np.round(np.asarray(values, dtype=np.float64) * scale, decimals)
        return np.where(rounded == 0, 0.0, rounded).tolist()    # no "-0.0"
    columns = zip(number(result.length, 1.0 / mm_per_unit), number(result.axial, 1e-3),
                  number(result.moment, 1e-6), number(result.stress, 1.0),
                  number(result.utilisation, 1.0), list(result.governing),
                  number(result.buckling_length, 1.0 / mm_per_unit))
    return [[f"M{k:04d}", f"N{a:04d}", f"N{b:04d}", *values]
            for k, ((a, b), values) in enumerate(zip(result.E.tolist(), columns))]


def write_analysis_csv(result, path, mm_per_unit=1.0):
    return write_csv(path, CSV_HEADER, analysis_rows(result, mm_per_unit))


def reaction_rows(result, V, decimals=6):
    """One row per supported node and combination: its number, position (V (n, 3), the spec's
    units), the combination's name, the reaction's force (kN) and moment (kNm; zero with
    pinned joints)."""
    def number(values, scale):
        rounded = np.round(np.asarray(values, dtype=np.float64) * scale, decimals)
        return np.where(rounded == 0, 0.0, rounded).tolist()    # no "-0.0"
    nodes = np.flatnonzero(result.supported)
    position = number(np.asarray(V)[nodes], 1.0)
    rows = []
    for combination in result.combinations:
        reaction = combination.reaction
        moment = reaction[:, 3:6] if reaction.shape[1] == 6 else np.zeros((len(reaction), 3))
        columns = zip(position, number(reaction[nodes, :3], 1e-3), number(moment[nodes], 1e-6))
        rows += [[f"N{k:04d}", *where, combination.combination.name, *force, *moments]
                 for k, (where, force, moments) in zip(nodes.tolist(), columns)]
    return rows


def deformed_png(V, result, path, title="", mm_per_unit=1.0, width=10.0, dpi=120):
    """The undeformed truss in grey and the deformed one coloured by utilisation band, the
    displacements magnified so that the largest is 5 % of the structure's size.

    V: (n, 3) node positions in units of ``mm_per_unit`` mm.
    """
    # matplotlib (and picture.py, which imports it) only when a picture is drawn: heavy
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from ..fabrication.picture import figure_height, save_figure, axonometric
    V = np.asarray(V, dtype=np.float64)
    E = result.E
    displacement = result.displacement
    largest = float(np.linalg.norm(displacement, axis=1).max())
    size = float(np.linalg.norm(np.ptp(V, axis=0)))
    magnify = 0.05 * size / largest if largest > 0 else 0.0
    moved = V + magnify * displacement        # displacement in mm, V in its units

    screen, depth = axonometric(V)
    screen_moved, _ = axonometric(moved)
    order = np.argsort(depth[E].mean(axis=1))
    figure = Figure(figsize=(width, figure_height(screen, width, 9)), dpi=dpi)
    axes = figure.add_axes([0.02, 0.02, 0.72, 0.88])
    axes.add_collection(LineCollection(screen[E[order]], colors="0.8", linewidths=0.8))
    colours = np.array(BAND_COLOURS)[utilisation_band(result.utilisation)]
    axes.add_collection(LineCollection(screen_moved[E[order]], colors=colours[order],
                                       linewidths=2.0 if len(E) < 500 else 1.0))
    supported = result.supported
    axes.scatter(screen[supported, 0], screen[supported, 1], marker="^", s=14, c="k", zorder=3)
    axes.set_aspect("equal")
    axes.autoscale_view()
    axes.margins(0.03)
    axes.set_axis_off()
    s = result.summary
    figure.suptitle(title or "structural check")
    handles = [Line2D([0], [0], color=c, lw=3) for c in BAND_COLOURS]
    handles += [Line2D([0], [0], color="0.8", lw=1),
                Line2D([0], [0], marker="^", color="k", lw=0)]
    names = list(BAND_NAMES) + ["undeformed", "support"]
    figure.legend(handles, names, loc="upper left", bbox_to_anchor=(0.75, 0.90),
                  fontsize="small", frameon=False, title="members")
    figure.text(0.75, 0.25, f"max deflection {s['max_deflection']:.3g} mm\n"
                f"(drawn x {magnify * mm_per_unit:.3g})\n"
                f"max utilisation {s['max_utilisation']:.3g}\n"
                f"members over 1: {s['members_over_1']}\nload {s['load_total']:.4g} kN",
                fontsize="small", va="top")
    return save_figure(figure, path)
