"""The FEM hand-off: a StructuralCheck as a FEM Analysis of FreeCAD's own objects (ObjectsFem).

    analysis = tw.make_fem_analysis(check)     # in the check's document
    outcome = fem_handoff.solve(analysis)      # femtools.ccxtools, as the FEM workbench runs it

The model is the check's own (analysis/calculix.py's): every member two quadratic beam
elements (seg3, written by FEM as B32R) with the check's tube or rod section and material,
the supports as a ConstraintFixed (fixed) or a ConstraintDisplacement with the rotations
free (pinned) on the support nodes, and the check's factored loads (self weight, area load,
pressure and point loads times the load factor) as nodal forces: a ConstraintForce spreads
its force equally over its vertices, so the loaded free nodes are grouped by load vector
(each node within LOAD_TOLERANCE of its group's mean).  Loads on supported nodes go straight
into the supports and are left out.  The geometry the constraints reference is a Part
feature of one line per member; the mesh links it as ``Shape`` (ccxtools finds the beams'
directions through it).  Pinned joints are refused: FEM's beams have no end releases.
"""

import os
import sys
import time

import numpy as np

from .freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from ..analysis.sections import section_of_profile  # noqa: E402
from ..core.errors import TrussError  # noqa: E402
from ..objects.structural_check import (TYPE as CHECK_TYPE, check_of, member_lines,  # noqa: E402
                                        settings_of, truss_geometry)

DIVISIONS = 2              # beam elements per member, as analysis/calculix.py's deck
LOAD_TOLERANCE = 0.005     # a node's load within 0.5 % of its ConstraintForce group's mean
CARRYING = 0.1            # agreement: the members carrying 10 % of the largest axial force
LINK = "TrussCheck"        # the Analysis's link to the check it was made from


def fem_modules():
    """(ObjectsFem, Fem).  FreeCADCmd and the GUI have FEM's Python folder on sys.path; a plain
    python3 that imported FreeCAD (the `run` command, the tests) gets it added here."""
    for sub in ("Mod/Fem", "Ext"):       # Ext: FreeCAD's PySide shim, which femtools imports
        for base in (FreeCAD.getResourceDir(), FreeCAD.getHomePath()):
            folder = os.path.join(base, sub)
            if os.path.isdir(folder) and folder not in sys.path:
                sys.path.append(folder)
    try:
        import Fem
        import ObjectsFem
    except ImportError as error:
        raise TrussError(f"the FEM hand-off needs FreeCAD's FEM workbench, which is not "
                         f"importable ({error}); install FreeCAD with FEM") from None
    return ObjectsFem, Fem


def make_fem_analysis(check, name="FemAnalysis"):
    """The FEM Analysis of a StructuralCheck, in its document: calling it again for the same
    check replaces the Analysis made before (and its results) with a fresh one.

    Raises:
        TrussError: not a StructuralCheck, invalid or not computed, pinned joints.
    """
    ObjectsFem, Fem = fem_modules()
    settings, (V, E, F, truss), result = _checked(check)
    section = section_of_profile(truss.Profile, truss.Diameter.Value, truss.Wall.Value)
    material = settings.material_object()
    doc = check.Document
    remove_fem_analysis(check)
    geometry = doc.addObject("Part::Feature", f"{check.Name}FemMembers")
    geometry.Label = f"{check.Label} FEM members"
    geometry.Shape = member_lines(V, E)
    vertex = _vertex_names(geometry.Shape, V)
    analysis = ObjectsFem.makeAnalysis(doc, name)
    analysis.Label = f"{check.Label} FEM"
    analysis.addProperty("App::PropertyLink", LINK, "TrussWorkbench",
                         "The StructuralCheck this Analysis was made from")
    setattr(analysis, LINK, check)
    analysis.addObject(_beam_mesh(doc, Fem, V, E, geometry, f"{analysis.Name}Mesh"))
    analysis.addObject(_section(ObjectsFem, doc, section))
    analysis.addObject(_material(ObjectsFem, doc, material))
    supported = np.flatnonzero(result.supported)
    analysis.addObject(_supports(ObjectsFem, doc, settings.supports, geometry,
                                 [vertex[i] for i in supported]))
    free = np.flatnonzero(~result.supported & np.any(result.loads != 0.0, axis=1))
    groups = load_groups(result.loads, free)
    totals = [result.loads[nodes].sum(axis=0) for nodes in groups]
    directions, edge_of_group = _load_directions(doc, check, V, E, groups, totals)
    for number, nodes in enumerate(groups):
        analysis.addObject(_force(ObjectsFem, doc, geometry, [vertex[i] for i in nodes],
                                  totals[number], number, directions,
                                  edge_of_group[number]))
    analysis.addObject(_solver(ObjectsFem, doc))
    doc.recompute()
    return analysis


def describe(analysis):
    """The Analysis's counts for the report: mesh nodes and elements, constraints, loads."""
    mesh = next(obj for obj in analysis.Group if obj.isDerivedFrom("Fem::FemMeshObject"))
    forces = [obj for obj in analysis.Group if obj.TypeId == "Fem::ConstraintForce"]
    supports = [obj for obj in analysis.Group
                if obj.TypeId in ("Fem::ConstraintFixed", "Fem::ConstraintDisplacement")]
    return {"analysis": analysis.Label, "mesh_nodes": mesh.FemMesh.NodeCount,
            "beam_elements": mesh.FemMesh.EdgeCount,
            "support_nodes": sum(len(obj.References[0][1]) for obj in supports),
            "load_groups": len(forces),
            "loaded_nodes": sum(len(obj.References[0][1]) for obj in forces),
            "objects": len(analysis.Group)}


def fem_analysis_of(check):
    """The Analysis make_fem_analysis made for ``check``, or None."""
    for obj in check.Document.Objects:
        if obj.TypeId == "Fem::FemAnalysis" and getattr(obj, LINK, None) == check:
            return obj
    return None


def remove_fem_analysis(check):
    """Remove the Analysis made for ``check``, its members (results too) and its geometry."""
    doc = check.Document
    analysis = fem_analysis_of(check)
    if analysis is not None:
        members = [obj.Name for obj in analysis.Group]
        doc.removeObject(analysis.Name)
        for name in members:
            if doc.getObject(name) is not None:
                doc.removeObject(name)
    for suffix in ("FemMembers", "FemLoadDirections"):
        geometry = doc.getObject(f"{check.Name}{suffix}")
        if geometry is not None:
            doc.removeObject(geometry.Name)


def load_groups(P, nodes, tolerance=LOAD_TOLERANCE):
    """``nodes`` grouped by load vector: each node's P[i] within half ``tolerance`` of its
    group's first, largest load (relative to it), so within ``tolerance`` of the group's mean,
    which a ConstraintForce gives every node of the group.  A list of index arrays, the
    largest loads first."""
    nodes = np.asarray(nodes, dtype=np.int64)
    order = nodes[np.argsort(-np.linalg.norm(P[nodes], axis=1), kind="stable")]
    groups, firsts = [], []
    for i in order:
        for group, first in zip(groups, firsts):
            if np.linalg.norm(P[i] - first) <= 0.5 * tolerance * np.linalg.norm(first):
                group.append(i)
                break
        else:
            groups.append([i])
            firsts.append(P[i])
    return [np.array(group) for group in groups]


def solve(analysis, working_dir=None):
    """Run the Analysis's CalculiX solver with FEM's own femtools.ccxtools and load its
    results into the Analysis, as the FEM workbench does.

    FreeCAD 0.20 writes the beams as B32, which CalculiX refuses with PIPE sections; its deck
    is given B32R (reduced integration, what FreeCAD 1.0 on writes by its solver's
    BeamReducedIntegration) before ccx runs.

    Returns:
        dict: result (the FEM result object), seconds (writing the deck and ccx), inp (path).
    Raises:
        TrussError: ccx missing or failing.
    """
    fem_modules()
    from femtools import ccxtools         # imports Qt (FreeCAD's PySide): only to solve
    solver = next((obj for obj in analysis.Group if obj.TypeId == "Fem::FemSolverObjectPython"),
                  None)
    if solver is None:
        raise TrussError(f"{analysis.Label} has no solver; make it with make_fem_analysis")
    started = time.perf_counter()
    fea = ccxtools.FemToolsCcx(analysis, solver)
    fea.update_objects()
    fea.setup_working_dir(working_dir, create=True)
    try:
        fea.setup_ccx()
    except Exception as error:     # FEM raises a bare Exception when it finds no ccx
        raise TrussError(f"{analysis.Label}: FEM finds no CalculiX ({error}); install it "
                         "(Debian: apt-get install calculix-ccx) or set its path in FEM's "
                         "preferences") from None
    problem = fea.check_prerequisites()
    if problem:
        raise TrussError(f"{analysis.Label}: {problem.strip()}")
    fea.purge_results()
    fea.write_inp_file()
    if not hasattr(solver, "BeamReducedIntegration"):
        _reduced_integration(fea.inp_file_name)
    fea.ccx_run()
    fea.load_results()
    seconds = time.perf_counter() - started
    results = [obj for obj in analysis.Group if obj.isDerivedFrom("Fem::FemResultObject")]
    if not results:
        raise TrussError(f"{analysis.Label}: CalculiX wrote no results; see "
                         f"{os.path.dirname(fea.inp_file_name)}")
    return {"result": results[-1], "seconds": seconds, "inp": fea.inp_file_name}


def agreement(check, result_object):
    """How the FEM result matches the check: max_deflection of both (mm, over the truss's
    nodes), the ratio of the two, and the members' axial forces N = E A (du . t) / L of the
    FEM's end displacements against the check's: the percentiles 50, 95 and 100 of
    |N_fem - N_check| / |N_check| over the members carrying at least CARRYING of the largest
    (a member carrying next to nothing has a ratio of round-off), and p95 relative to the
    largest force."""
    settings, (V, E, _, truss), result = _checked(check)
    section = section_of_profile(truss.Profile, truss.Diameter.Value, truss.Wall.Value)
    n = len(V)
    numbers = np.asarray(result_object.NodeNumbers, dtype=np.int64)
    vectors = np.array([tuple(v) for v in result_object.DisplacementVectors], dtype=np.float64)
    displacement = np.zeros((n, 3))
    ends = numbers <= n
    displacement[numbers[ends] - 1] = vectors[ends]
    fem_deflection = float(np.linalg.norm(displacement, axis=1).max())
    chord = V[E[:, 1]] - V[E[:, 0]]
    length = np.linalg.norm(chord, axis=1)
    stretch = np.einsum("ij,ij->i", displacement[E[:, 1]] - displacement[E[:, 0]], chord) / length
    fem_axial = settings.material_object().E * section.area * stretch / length
    carrying = np.abs(result.axial) >= CARRYING * np.abs(result.axial).max()
    relative = np.abs(fem_axial - result.axial)[carrying] / np.abs(result.axial)[carrying]
    check_deflection = float(result.summary["max_deflection"])
    return {"max_deflection_check": check_deflection, "max_deflection_fem": fem_deflection,
            "deflection_ratio": fem_deflection / check_deflection,
            "axial_relative_p50": float(np.percentile(relative, 50)),
            "axial_relative_p95": float(np.percentile(relative, 95)),
            "axial_relative_max": float(relative.max()),
            "axial_to_largest_p95": float(np.percentile(
                np.abs(fem_axial - result.axial) / np.abs(result.axial).max(), 95)),
            "members_compared": int(carrying.sum()), "members": len(E),
            "fem_axial": fem_axial}


# --------------------------------------------------------------------------- the pieces


def _checked(check):
    """(settings, truss_geometry, CheckResult) of a valid, computed StructuralCheck."""
    what = "make_fem_analysis"
    if getattr(getattr(check, "Proxy", None), "Type", None) != CHECK_TYPE:
        raise TrussError(f"{what}: {getattr(check, 'Label', check)!r} is not a StructuralCheck; "
                         "give the check (tw.make_structural_check)")
    if not check.isValid() or "Invalid" in check.State or not check.AxialForces:
        raise TrussError(f"{what}: {check.Label} has no valid results ({check.Status}); fix "
                         "its inputs and recompute it first")
    settings = settings_of(check)
    if settings.joints != "rigid":
        raise TrussError(f"{what}: {check.Label} has pinned joints, which FEM's beams cannot "
                         "release; set Joints to rigid for the hand-off")
    geometry = truss_geometry(check)
    return settings, geometry, check_of(check, geometry_of_truss=geometry)


def _vertex_names(shape, V):
    """"VertexK" of each node: the first of the shape's vertices at it."""
    scale = max(float(np.abs(V).max()), 1.0) * 1e-9
    first = {}
    for k, point in enumerate(shape.Vertexes):
        first.setdefault(tuple(np.round(np.array(point.Point) / scale).astype(np.int64)), k + 1)
    keys = np.round(V / scale).astype(np.int64)
    return [f"Vertex{first[tuple(key)]}" for key in keys]


def _beam_mesh(doc, Fem, V, E, geometry, name):
    """Nodes 1..n the truss's, then 2 * DIVISIONS - 1 inner nodes per member; element
    DIVISIONS * k + j + 1 is piece j of member k (seg3: its ends, then its middle)."""
    mesh = Fem.FemMesh()
    for i, point in enumerate(V):
        mesh.addNode(*map(float, point), i + 1)
    inner = 2 * DIVISIONS - 1
    t = np.arange(1, inner + 1) / (2.0 * DIVISIONS)
    next_id = len(V) + 1
    for k, (a, b) in enumerate(E):
        chain = [a + 1]
        for fraction in t:
            mesh.addNode(*map(float, V[a] + fraction * (V[b] - V[a])), next_id)
            chain.append(next_id)
            next_id += 1
        chain.append(b + 1)
        for j in range(DIVISIONS):
            first, middle, last = chain[2 * j:2 * j + 3]
            mesh.addEdge([int(first), int(last), int(middle)], DIVISIONS * k + j + 1)
    obj = doc.addObject("Fem::FemMeshObject", name)
    obj.FemMesh = mesh
    # ccxtools finds a mesh's geometry (for the beams' directions) by a link named Shape (1.x;
    # 0.20 also Part), as FEM's Gmsh and Netgen meshes have it; a plain FemMeshObject has none
    obj.addProperty("App::PropertyLink", "Shape", "FEM Mesh", "The geometry of the mesh")
    obj.Shape = geometry
    return obj


def _section(ObjectsFem, doc, section):
    obj = ObjectsFem.makeElementGeometry1D(doc)
    if section.solid:
        obj.SectionType, obj.CircDiameter = "Circular", section.diameter
    else:
        obj.SectionType = "Pipe"
        obj.PipeDiameter, obj.PipeThickness = section.diameter, section.wall
    obj.Label = f"{'Rod' if section.solid else 'Tube'} {section.diameter:g} x {section.wall:g}"
    return obj


def _material(ObjectsFem, doc, material):
    obj = ObjectsFem.makeMaterialSolid(doc)
    values = dict(obj.Material)
    values.update({"Name": str(material.name), "YoungsModulus": f"{material.E:.12g} MPa",
                   "PoissonRatio": f"{material.E / (2.0 * material.G) - 1.0:.12g}",
                   "Density": f"{material.density:.12g} kg/m^3"})
    obj.Material = values
    obj.Label = f"Material {material.name}"
    return obj


def _supports(ObjectsFem, doc, kind, geometry, vertices):
    if kind == "fixed":
        obj = ObjectsFem.makeConstraintFixed(doc)
    else:                  # pinned: translations held, rotations free
        obj = ObjectsFem.makeConstraintDisplacement(doc)
        for axis in "xyz":
            setattr(obj, f"{axis}Free", False)
            setattr(obj, f"{axis}Displacement", 0.0)
            setattr(obj, f"rot{axis}Free", True)
            for held, value in ((f"{axis}Fix", True), (f"rot{axis}Fix", False)):   # 0.20
                if hasattr(obj, held):
                    setattr(obj, held, value)
    obj.References = [(geometry, tuple(vertices))]
    obj.Label = f"Supports {kind} ({len(vertices)} nodes)"
    return obj


def _load_directions(doc, check, V, E, groups, totals):
    """A hidden Part feature of one line per distinct load direction, from the first node
    loaded that way along the load, a member long: a ConstraintForce takes its direction from
    a referenced edge (a DirectionVector set by hand is reset to +z when the document is
    reopened).  -> (the feature, the edge name of each group)."""
    units, starts = [], []
    edge_of_group = []
    for nodes, total in zip(groups, totals):
        unit = total / np.linalg.norm(total)
        match = next((k for k, other in enumerate(units) if np.dot(unit, other) > 1 - 1e-12),
                     None)
        if match is None:
            units.append(unit)
            starts.append(V[nodes[0]])
            match = len(units) - 1
        edge_of_group.append(f"Edge{match + 1}")
    length = float(np.median(np.linalg.norm(V[E[:, 1]] - V[E[:, 0]], axis=1)))
    ends = [start + length * unit for start, unit in zip(starts, units)]
    feature = doc.addObject("Part::Feature", f"{check.Name}FemLoadDirections")
    feature.Label = f"{check.Label} FEM load directions"
    feature.Shape = member_lines(np.array(starts + ends),
                                 np.column_stack([np.arange(len(units)),
                                                  len(units) + np.arange(len(units))]))
    feature.Visibility = False
    return feature, edge_of_group


def _force(ObjectsFem, doc, geometry, vertices, total, number, directions, edge):
    """A ConstraintForce of ``total`` (3,) N spread over ``vertices``, its direction ``edge``
    of ``directions`` (Reversed where FEM reads the edge the other way)."""
    obj = ObjectsFem.makeConstraintForce(doc)
    obj.References = [(geometry, tuple(vertices))]
    magnitude = float(np.linalg.norm(total))
    if obj.getTypeIdOfProperty("Force") == "App::PropertyFloat":      # FreeCAD 0.20: N
        obj.Force = magnitude
    else:                                                              # 1.x: a Quantity
        obj.Force = FreeCAD.Units.Quantity(f"{magnitude!r} N")
    obj.Direction = (directions, [edge])
    if np.dot(np.array(obj.DirectionVector), total) < 0:
        obj.Reversed = True
    obj.Label = f"Load {number + 1} ({len(vertices)} nodes, {magnitude / len(vertices):.4g} N each)"
    return obj


def _solver(ObjectsFem, doc):
    maker = next(getattr(ObjectsFem, name) for name in dir(ObjectsFem)
                 if name.lower() == "makesolvercalculixccxtools")    # Calculix (0.20), CalculiX
    obj = maker(doc)
    obj.AnalysisType = "static"
    if hasattr(obj, "BeamReducedIntegration"):
        obj.BeamReducedIntegration = True
    if hasattr(obj, "BeamShellResultOutput3D"):
        obj.BeamShellResultOutput3D = False      # results at the beam nodes, not expanded
    return obj


def _reduced_integration(inp_path):
    with open(inp_path, encoding="utf-8") as stream:
        text = stream.read()
    with open(inp_path, "w", encoding="utf-8") as stream:
        stream.write(text.replace("TYPE=B32,", "TYPE=B32R,"))
