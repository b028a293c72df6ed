"""All fabrication files of a truss in one call (what `run SPEC --out DIR` writes).

    <name>-cutlist.csv, <name>-nodes.csv, <name>.png, <name>-convergence.png (with a history),
    <name>.step (with step=True; imports FreeCAD only then)
"""

import os

from ..core.errors import TrussError
from .picture import convergence_png, structure_png
from .schedules import write_cutlist_csv, write_node_csv


def output_paths(folder, name):
    """The file names used for ``name`` in ``folder``."""
    base = os.path.join(os.fspath(folder), name)
    return {"cutlist": f"{base}-cutlist.csv", "nodes": f"{base}-nodes.csv", "png": f"{base}.png",
            "convergence": f"{base}-convergence.png", "step": f"{base}.step"}


def write_outputs(fab, folder, name, history=None, step=True, scale=1.0, title=""):
    """Write the cut list, node schedule, picture(s) and STEP of ``fab`` into ``folder``.

    Args:
        fab: members.Fabrication, in the spec's units (CSV and picture use them).
        folder: existing output folder.
        name: the base file name (the spec's name).
        history: FlowResult.history (dict of per-step arrays) for the convergence plot, or None.
        step: write the STEP file (needs FreeCAD).
        scale: mm per unit of ``fab`` for the STEP file (1000 for m).
        title: the picture's title (default: name and counts).

    Returns:
        dict: cutlist, nodes, png, convergence (None without history), step (the
        export_step dict, or None).
    """
    if not os.path.isdir(folder):
        raise TrussError(f"output folder {folder} does not exist; create it first")
    paths = output_paths(folder, name)
    write_cutlist_csv(fab, paths["cutlist"])
    write_node_csv(fab, paths["nodes"])
    structure_png(fab.nodes.V, fab.members.E, fab.group_of_member, fab.groups, paths["png"],
                  title or f"{name}: {len(fab.members.ids)} members, {len(fab.groups)} groups")
    written = {"cutlist": paths["cutlist"], "nodes": paths["nodes"], "png": paths["png"],
               "convergence": None, "step": None}
    if history is not None:
        written["convergence"] = convergence_png(history, paths["convergence"], f"{name}: convergence")
    if step:
        from .step_export import export_step    # Part, Import: heavy, only with STEP
        written["step"] = export_step(fab, paths["step"], name=name, scale=scale)
    return written


# The output set's label (output_set.set_names) of each file write_outputs writes.
SET_LABELS = {"cutlist": "cutlist", "nodes": "nodes", "png": "picture",
              "convergence": "convergence", "step": "step"}


def files_written(written):
    """{output-set label: path} of the files ``write_outputs`` wrote (its dict): the one
    mapping of `solve --out` and `run`."""
    return {SET_LABELS[key]: value["path"] if isinstance(value, dict) else value
            for key, value in written.items() if key in SET_LABELS and value}
