"""All fabrication files of a truss in one call (what `run SPEC --out DIR` writes): the cut
list, the node schedule, the picture, the convergence plot (with a history) and the STEP file
(with step=True; imports FreeCAD only then), each where the caller's paths say (their names:
output.OUTPUTS).
"""

import os

from ..core.errors import TrussError
from .picture import convergence_png, structure_png
from .schedules import write_cutlist_csv, write_node_csv


def write_outputs(fab, paths, name, history=None, step=True, scale=1.0, title=""):
    """Write the cut list, node schedule, picture(s) and STEP of ``fab`` where ``paths`` says.

    Args:
        fab: members.Fabrication, in the spec's units (CSV and picture use them).
        paths: {label: file path} with cutlist, nodes, picture, convergence and step (an
            output set's, output.OutputSet.paths); their folder must exist.
        name: the set's name (the picture's title and the STEP file's product).
        history: FlowResult.history (dict of per-step arrays) for the convergence plot, or None.
        step: write the STEP file (needs FreeCAD).
        scale: mm per unit of ``fab`` for the STEP file (1000 for m).
        title: the picture's title (default: name and counts).

    Returns:
        dict: cutlist, nodes, picture, convergence (None without history), step (the
        export_step dict, or None).
    """
    folder = os.path.dirname(os.path.abspath(paths["cutlist"]))
    if not os.path.isdir(folder):
        raise TrussError(f"output folder {folder} does not exist; create it first")
    write_cutlist_csv(fab, paths["cutlist"])
    write_node_csv(fab, paths["nodes"])
    structure_png(fab.nodes.V, fab.members.E, fab.group_of_member, fab.groups, paths["picture"],
                  title or f"{name}: {len(fab.members.ids)} members, {len(fab.groups)} groups")
    written = {"cutlist": paths["cutlist"], "nodes": paths["nodes"],
               "picture": paths["picture"], "convergence": None, "step": None}
    if history is not None:
        written["convergence"] = convergence_png(history, paths["convergence"],
                                                 f"{name}: convergence")
    if step:
        from .step_export import export_step    # Part, Import: heavy, only with STEP
        written["step"] = export_step(fab, paths["step"], name=name, scale=scale)
    return written
