"""STEP export of a truss as an assembly: one part per cut-list group, a named instance per member.

The file holds one product per length group ("G01", a tube or rod of the group's nominal cut
length along +Z) and one for the node sphere ("NODE"), and one placed, named occurrence of it
per member ("M0000", ...) and per node ("N0000", ...), under a top assembly named after the
truss.  It is written from a temporary document of ``App::Link`` objects with
``Import.export`` (1000 members: 0.74 MB in 0.64 s, measured); nothing is fused.
"""

import itertools
import os
import re
import time

import numpy as np

from ..core.errors import TrussError
from ..output.files import naming_the_file
from .members import member_label, node_label
from .solids import FreeCAD, Part, group_prototypes, member_placement, node_prototype

import Import  # noqa: E402  (after FreeCAD's path is set up by .solids)

NODE_PART = "NODE"
_document_counter = itertools.count()


def _safe_name(name):
    cleaned = re.sub(r"[^A-Za-z0-9_\-]", "_", str(name)) or "truss"
    return cleaned


def build_assembly(doc, fab, name="truss", nodes=True):
    """Add the prototypes and links of ``fab`` to ``doc`` (object names are the STEP names).

    Returns:
        (assembly App::Part, prototypes list, member links list, node links list)
    """
    assembly = doc.addObject("App::Part", "Truss")
    assembly.Label = _safe_name(name)
    prototypes = []
    for group, shape in zip(fab.groups, group_prototypes(fab)):
        feature = doc.addObject("Part::Feature", group.id)
        feature.Shape = shape
        prototypes.append(feature)
    origin, direction = fab.placements()
    member_links = []
    for member, g in enumerate(fab.group_of_member.tolist()):
        link = doc.addObject("App::Link", member_label(member))
        link.LinkedObject = prototypes[g]
        link.Placement = member_placement(origin[member], direction[member])
        member_links.append(link)
    node_links = []
    if nodes:
        sphere = doc.addObject("Part::Feature", NODE_PART)
        sphere.Shape = node_prototype(fab.node_diameter)
        prototypes.append(sphere)
        for node, p in enumerate(np.asarray(fab.nodes.V)):
            link = doc.addObject("App::Link", node_label(node))
            link.LinkedObject = sphere
            link.Placement = FreeCAD.Placement(FreeCAD.Vector(*map(float, p)), FreeCAD.Rotation())
            node_links.append(link)
    assembly.Group = member_links + node_links
    # the prototypes stay outside the assembly: they are exported once, through the links
    return assembly, prototypes, member_links, node_links


def export_step(fab, path, name="truss", nodes=True, scale=1.0):
    """Write ``fab`` to a STEP file at ``path`` (the file's unit is mm, FreeCAD's).

    Args:
        fab: members.Fabrication.
        path: the .step file to write (its folder must exist).
        name: the top assembly's name.
        nodes: also write the node spheres.
        scale: mm per unit of ``fab`` (1000 for a truss in m, 1 for one in mm).

    Returns:
        dict: path, bytes, seconds, parts (group ids and "NODE"), instances (count).

    Raises:
        TrussError: the folder does not exist or nothing was written.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise TrussError(f"STEP export: folder {folder} does not exist; create it first")
    began = time.perf_counter()
    if scale != 1.0:
        fab = fab.scaled(scale)
    previous = FreeCAD.ActiveDocument.Name if FreeCAD.ActiveDocument else None
    doc = _temporary_document()
    try:
        assembly, prototypes, member_links, node_links = build_assembly(doc, fab, name, nodes)
        # no recompute: links need none, the file is the same and 2000 members save 2 s
        if os.path.exists(path):
            os.remove(path)
        try:
            Import.export([assembly], path)
        except OSError as error:
            # FreeCAD 1.1 says only "Cannot open file: " (1.0 "Cannot open file: : PATH")
            raise naming_the_file(error, path) from None
    finally:
        FreeCAD.closeDocument(doc.Name)
        if previous and previous in FreeCAD.listDocuments():
            FreeCAD.setActiveDocument(previous)
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise TrussError(f"STEP export: FreeCAD wrote nothing to {path}; check the path")
    return {"path": path, "bytes": os.path.getsize(path),
            "seconds": time.perf_counter() - began,
            "parts": [g.id for g in fab.groups] + ([NODE_PART] if nodes else []),
            "instances": len(member_links) + len(node_links)}


def _temporary_document():
    name = f"TrussStepExport{next(_document_counter)}"
    try:
        return FreeCAD.newDocument(name, hidden=True, temp=True)
    except TypeError:
        return FreeCAD.newDocument(name)


_PRODUCT = re.compile(r"=\s*PRODUCT\s*\(\s*'((?:[^']|'')*)'")
_OCCURRENCE = re.compile(r"=\s*NEXT_ASSEMBLY_USAGE_OCCURRENCE\s*\(\s*'(?:[^']|'')*'\s*,\s*"
                         r"'((?:[^']|'')*)'")


def read_step_summary(path):
    """Read a STEP file back: its product names, instance names and solids.

    Returns:
        dict: products (list of PRODUCT names), instances (the NEXT_ASSEMBLY_USAGE_OCCURRENCE
        names, in file order), solids (list of Part.Solid, placed, from Part.read).
    """
    with open(path, encoding="latin-1") as handle:
        text = handle.read()
    shape = Part.read(os.fspath(path))
    return {"products": _PRODUCT.findall(text), "instances": _OCCURRENCE.findall(text),
            "solids": list(shape.Solids)}
