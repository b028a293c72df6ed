"""The App-only scripting API: make_* factories for the parametric chain, and the exports.

    import TrussWorkbench as tw
    boundary = tw.make_boundary(doc, [sketch1, sketch2, wire3, (part, "Edge4")])
    patch = tw.make_patch(boundary, divisions=(11, 6), pattern="diamond")
    network = tw.make_network(patch, families=["diagonals", "antidiagonals", "boundary"])
    surface = tw.make_form_finding(patch, network, mode="length", length=1000.0, omega=800,
                                   time_step=6.25e-3, steps=800)
    truss = tw.make_truss(surface, profile="tube", diameter=60, wall=4, node_diameter=150)
    doc.recompute()          # the factories never recompute: solving may take a while
    tw.export_step(truss, "truss.step"); tw.export_cutlist(truss, "cutlist.csv")

Keywords follow the spec keys (docs/spec.md); lengths are in mm.  A view provider is
attached only when the GUI is up (TrussWorkbench.gui.view_providers.attach).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from ..core import catalog  # noqa: E402
from ..core.catalog import PATTERNS, TRUSS_DEFAULTS  # noqa: E402
from ..core.errors import TrussError  # noqa: E402
from ..objects.base import set_inputs  # noqa: E402
from ..objects.inputs import write_object  # noqa: E402
from ..analysis.check import INPUTS as ANALYSIS_INPUTS  # noqa: E402
from ..economy.spec_table import INPUTS as ECONOMY_INPUTS  # noqa: E402
from . import geometry
from ..core.layouts.boundary import polyline_side
from ..fabrication.schedules import write_cutlist_csv
from ..objects.boundary import Boundary
from ..objects.cutlist_sheet import add_cutlist_sheet
from ..objects.economy import TYPE as ECONOMY_TYPE, Economy
from ..objects.form_finding import FormFinding
from ..objects.network import CurveNetwork
from ..objects.patch import Patch
from ..objects.remesh import Remesh
from ..objects.structural_check import StructuralCheck
from ..objects.truss import fabrication_of, Truss

if TYPE_CHECKING:        # names for the annotations only
    from collections.abc import Iterable, Sequence
    from typing import Any

    import FreeCAD as App

    # a length in mm, or a FreeCAD Quantity ("20 mm"): set_inputs takes it by its value in mm
    Length = float | App.Units.Quantity


def make_boundary(doc: App.Document, objects: Iterable[Any] = (),
                  formulas: Iterable[dict[str, Any]] = (), topology: str = "disk",
                  corners: Iterable[int] = (), tolerance: Length = 0.0, deflection: Length = 0.0,
                  first_side: int = 0, formula_scale: float = 1.0, name: str = "Boundary",
                  sides: int = 0, reverse: bool = False) -> App.DocumentObject:
    """A Boundary from linked edges and formula sides.

    Args:
        doc: the document.
        objects: items in any order and direction, each a document object (all its edges), a
            pair (object, "Edge2") or (object, ["Edge1", "Edge3"]), a list of points [[x, y, z],
            ...] (a polyline side, added to the document as a Part feature) or a formula dict
            {"x": "...", "y": "...", "z": "...", "range": [t0, t1]}.
        formulas: more formula dicts.
        topology: "disk" (4 sides) or "annulus" (2 rings).
        corners: for one closed loop, the 4 vertex indices to split it at (default: sharpest).
        tolerance: largest gap between joined ends in mm (0: automatic).
        deflection: sampling deflection of curved edges in mm (0: automatic).
        first_side: which side is side 1 (default: the first item given).
        reverse: run the loop the other way (side 1 reversed, the side before it is side 2).
        formula_scale: mm per formula unit.
        sides: for one closed loop (or one closed formula), the sides to cut it into (3 to 8,
            core/loops.loop_corners), 1: one loop with no corners, 0: automatic.
    """
    if not isinstance(reverse, (bool, np.bool_)):     # "no" or 1 would silently reverse
        raise TrussError(f"make_boundary: reverse = {reverse!r} must be True or False")
    links, formula_list, first_formula, made = [], [], None, []

    def discard():            # the polyline sides made below, when the boundary is refused
        for feature in made:
            doc.removeObject(feature.Name)
    for position, item in enumerate(list(objects)):
        if isinstance(item, dict):
            if position == 0:
                first_formula = len(formula_list)
            formula_list.append(item)
        elif _is_points(item):
            made.append(_polyline_feature(doc, item, f"{name}Side", f"side {position + 1}"))
            links.append((made[-1], []))
        elif isinstance(item, (tuple, list)) and len(item) == 2:
            target, subs = item
            links.append((target, [subs] if isinstance(subs, str) else list(subs)))
        elif hasattr(item, "Shape"):
            links.append((item, []))
        else:
            discard()
            raise TrussError(f"make_boundary: item {position + 1} ({item!r}) is not an object "
                             "with edges, an (object, 'EdgeN') pair, a point list or a formula")
    formula_list += list(formulas)
    obj = doc.addObject("Part::FeaturePython", name)
    Boundary(obj)
    obj.Links = [(target, tuple(subs)) if subs else (target, "") for target, subs in links]
    obj.FormulaX = [str(f["x"]) for f in formula_list]
    obj.FormulaY = [str(f["y"]) for f in formula_list]
    obj.FormulaZ = [str(f["z"]) for f in formula_list]
    obj.FormulaRange = [float(v) for f in formula_list for v in f.get("range", (0.0, 1.0))]
    if first_formula is not None and not first_side:
        first_side = len(links) + first_formula   # each link one piece when formulas are mixed in
    try:
        set_inputs(obj, "make_boundary", [
            ("FormulaScale", "formula_scale", formula_scale), ("Topology", "topology", topology),
            ("Tolerance", "tolerance", tolerance), ("Deflection", "deflection", deflection),
            ("FirstSide", "first_side", first_side), ("Sides", "sides", sides)])
    except TrussError:
        discard()
        raise
    obj.Corners = [int(c) for c in corners]
    obj.Reversed = bool(reverse)
    _attach(obj, "boundary")
    return obj


def make_patch(boundary: App.DocumentObject, divisions: Sequence[int] = (10, 10),
               pattern: str = "grid", initial: str = "coons", name: str = "Patch",
               spacing: Length | None = None, lattice: str = "structured") -> App.DocumentObject:
    """The structured patch of a Boundary: pattern grid | diamond | annulus, initial coons |
    origin; divisions (n, m): n cells across (annulus: around), m along sides 1/3; or spacing
    (mm), the member length that sets the cells instead (a disk of 3 or 5 to 8 sides needs it:
    its clipped diamond lattice has members of that length); lattice "clipped" lays a
    four-sided disk out the same way."""
    divisions = _pair(divisions, "make_patch")
    obj = boundary.Document.addObject("Mesh::FeaturePython", name)
    Patch(obj)
    obj.Boundary = boundary
    rows = [("Pattern", "pattern", pattern), ("DivisionsU", "divisions[0]", divisions[0]),
            ("DivisionsV", "divisions[1]", divisions[1]), ("Initial", "initial", initial),
            ("Lattice", "lattice", lattice)]
    if spacing is not None:
        value = getattr(spacing, "Value", spacing)
        if isinstance(value, (int, float)) and not value > 0:
            boundary.Document.removeObject(obj.Name)
            raise TrussError(f"make_patch: spacing must be a positive length in mm, got "
                             f"{spacing!r}")
        rows.append(("Spacing", "spacing", spacing))
    set_inputs(obj, "make_patch", rows)
    _attach(obj, "patch")
    return obj


def make_network(patch: App.DocumentObject, families: str | Iterable[str] | None = None,
                 name: str = "CurveNetwork") -> App.DocumentObject:
    """The CurveNetwork of the named curve families of a Patch; by default the families the
    spec uses for the patch's pattern (grid: rows, columns, boundary; diamond: diagonals,
    antidiagonals, boundary; annulus: rings, meridians)."""
    if families is None:
        families = PATTERNS.get(patch.Pattern, f"make_network: {patch.Label}.Pattern"
                                ).default_families
    if isinstance(families, str):       # one family, as the core takes it (not its letters)
        families = [families]
    obj = patch.Document.addObject("Part::FeaturePython", name)
    CurveNetwork(obj)
    obj.Patch = patch
    obj.Families = [str(f) for f in families]
    _attach(obj, "network")
    return obj


def make_form_finding(patch: App.DocumentObject, network: App.DocumentObject | None = None,
                      mode: str | None = None, length: Length | None = None, omega: float = 800.0,
                      time_step: float = catalog.TIME_STEP, steps: int = catalog.STEPS,
                      tolerance: float = 0.0, method: str = catalog.METHODS.default,
                      model: str = catalog.MODELS.default, refine: int = 4,
                      name: str = "FormFinding",
                      minimal_surface: str = catalog.MINIMAL_SURFACES.default
                      ) -> App.DocumentObject:
    """The solver on a Patch (and CurveNetwork): mode none | uniform | length (length in mm) |
    length-start-mean, model mean-curvature | static, method coupled | two-phase.  The default
    mode is length when a length is given, uniform with a network, none without.
    minimal_surface newton | flow: how mode none and the two-phase method's first phase find
    the minimal surface (Newton on the area, stopping by itself, or the paper's flow in
    time)."""
    if mode is None:
        mode = "length" if length else ("uniform" if network is not None else "none")
    _check_length("make_form_finding", mode, length)
    obj = patch.Document.addObject("Mesh::FeaturePython", name)
    FormFinding(obj)
    obj.Patch, obj.Network = patch, network
    set_inputs(obj, "make_form_finding", [
        ("Model", "model", model), ("Method", "method", method), ("Refine", "refine", refine),
        ("MinimalSurface", "minimal_surface", minimal_surface)]
        + _solver_inputs(mode, length, omega, time_step, steps, tolerance))
    _attach(obj, "form_finding")
    return obj


def make_remesh(source: App.DocumentObject | tuple[App.DocumentObject, str | Sequence[str]],
                divisions: Sequence[int] = (10, 10), pattern: str = "grid",
                families: Iterable[str] | None = None, mode: str = "uniform",
                length: Length | None = None, omega: float = 100.0,
                time_step: float = catalog.TIME_STEP, steps: int = catalog.STEPS,
                tolerance: float = 0.0, reference_divisions: int = 64,
                name: str = "Remesh") -> App.DocumentObject:
    """Static remeshing of an existing surface: ``source`` a Part object with one face, a pair
    (object, "FaceN"), or a Mesh object."""
    target, subs = (source if isinstance(source, (tuple, list)) else (source, None))
    divisions = _pair(divisions, "make_remesh")
    _check_length("make_remesh", mode, length)
    PATTERNS.check(pattern, "make_remesh: pattern", allowed=PATTERNS.where(static=True))
    obj = target.Document.addObject("Mesh::FeaturePython", name)
    Remesh(obj)
    obj.Source = (target, [subs] if isinstance(subs, str) else list(subs)) if subs else target
    if families is None:
        families = PATTERNS[pattern].default_families
    obj.Families = [str(f) for f in families]
    set_inputs(obj, "make_remesh", [
        ("Pattern", "pattern", pattern), ("DivisionsU", "divisions[0]", divisions[0]),
        ("DivisionsV", "divisions[1]", divisions[1]),
        ("ReferenceDivisions", "reference_divisions", reference_divisions)]
        + _solver_inputs(mode, length, omega, time_step, steps, tolerance))
    _attach(obj, "remesh")
    return obj


def make_truss(surface: App.DocumentObject, profile: str = catalog.PROFILES.default,
               diameter: Length = TRUSS_DEFAULTS.diameter, wall: Length = TRUSS_DEFAULTS.wall,
               node_diameter: Length = TRUSS_DEFAULTS.node_diameter,
               group_tolerance: Length | None = None, nodes: bool = True,
               name: str = "Truss") -> App.DocumentObject:
    """Member and node solids on the edges and vertices of a FormFinding/Remesh/Economy/Mesh
    object.  ``group_tolerance``: the cut list's window; None: 0.5 mm, or on an Economy twice
    its Tolerance, kept by an expression (follow_economy), so that the cut list groups the
    members as the economy step did."""
    obj = surface.Document.addObject("Part::FeaturePython", name)
    Truss(obj)
    obj.Surface = surface
    on_economy = group_tolerance is None and _is_economy(surface)
    if group_tolerance is None:
        group_tolerance = TRUSS_DEFAULTS.group_tolerance
    set_inputs(obj, "make_truss", [
        ("Profile", "profile", profile), ("Diameter", "diameter", diameter),
        ("Wall", "wall", wall), ("NodeDiameter", "node_diameter", node_diameter),
        ("GroupTolerance", "group_tolerance", group_tolerance)])
    obj.Nodes = bool(nodes)
    if on_economy:
        follow_economy(obj, surface)
    _attach(obj, "truss")
    add_cutlist_sheet(obj)          # filled at the truss's recompute
    return obj


def _is_economy(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == ECONOMY_TYPE


def follow_economy(truss: App.DocumentObject, economy: App.DocumentObject) -> None:
    """Put ``truss`` on ``economy`` (its Surface) with its GroupTolerance bound to twice the
    Economy's Tolerance by an expression: the window the step grouped the members in, also
    after the Tolerance changes (clear the expression to set a window of one's own)."""
    if not _is_economy(economy):
        raise TrussError(f"follow_economy: {economy.Label} is not an Economy")
    truss.Surface = economy
    truss.setExpression("GroupTolerance", f"{economy.Name}.Tolerance * 2")


def make_structural_check(truss: App.DocumentObject, table: bool = True,
                          name: str = "StructuralCheck", **inputs: object
                          ) -> App.DocumentObject:
    """The structural check of a Truss; ``inputs`` are the spec's [analysis] keys, checked as
    the spec checks them (their defaults, units and ranges: analysis.check.INPUTS), e.g.
    ``make_structural_check(truss, area_load=1.0, load_factor=1.5)``: supports fixed | pinned
    on ``support_nodes`` (default: the boundary nodes), joints rigid | pinned, area_load in
    kN/m^2, point_loads rows (node, fx, fy, fz) in kN, solver frame | calculix; E, G, fy in
    MPa and density in kg/m^3 override the material preset when given.  ``table``: a
    Spreadsheet of the members, linked as ``Table``."""
    doc = truss.Document
    obj = doc.addObject("Part::FeaturePython", name)
    StructuralCheck(obj)
    obj.Truss = truss
    write_object(obj, ANALYSIS_INPUTS, inputs, "make_structural_check")
    if table:
        sheet = doc.addObject("Spreadsheet::Sheet", f"{obj.Name}Members")
        sheet.Label = f"{obj.Label} members"
        obj.Table = sheet
    _attach(obj, "structural_check")
    return obj


def make_economy(surface: App.DocumentObject, name: str = "Economy", **inputs: object
                 ) -> App.DocumentObject:
    """The economy step on a FormFinding/Remesh result: its nodes moved so that the members
    fall into the fewest cut-list groups (max_groups "auto") or into max_groups groups, every
    member within +-tolerance (mm) of its group's cut length and every inner node within
    max_shape_change (mm) of the surface; ``inputs`` are the spec's [economy] keys, checked as
    the spec checks them (economy.spec_table.INPUTS).  Link a Truss to it
    (make_truss(economy, ...))."""
    obj = surface.Document.addObject("Mesh::FeaturePython", name)
    Economy(obj)
    obj.Surface = surface
    write_object(obj, ECONOMY_INPUTS, inputs, "make_economy")
    _attach(obj, "economy")
    return obj


def export_step(truss, path, nodes=True):
    """STEP of a Truss: one part per cut-list group and a named instance per member and node.

    Returns:
        dict {"path", "bytes", "seconds", "parts", "instances"}.
    """
    from ..fabrication.step_export import export_step as write_step    # Part, Import: heavy
    _check_valid(truss, "export_step")
    return write_step(fabrication_of(truss), str(path), name=truss.Label, nodes=nodes)


def export_cutlist(truss, path, decimals=6):
    """The cut list of a Truss as CSV (columns group, length, count, min, max, total, members).

    Returns:
        the path written.
    """
    _check_valid(truss, "export_cutlist")
    write_cutlist_csv(fabrication_of(truss), str(path), decimals=decimals)
    return str(path)


# --------------------------------------------------------------------------- helpers


def _check_length(caller, mode, length):
    """A mode that prescribes the member length needs one (an unknown mode is left to
    set_inputs, which names the modes)."""
    if mode in catalog.MODES and catalog.MODES[mode].takes_length and not length:
        raise TrussError(f"{caller}: mode {mode} needs length= (the target member length "
                         "in mm)")


def _solver_inputs(mode, length, omega, time_step, steps, tolerance):
    """The solver's rows for ``set_inputs`` (FormFinding and Remesh share them)."""
    return [("Mode", "mode", mode), ("Length", "length", length or 0.0), ("Omega", "omega", omega),
            ("TimeStep", "time_step", time_step), ("Steps", "steps", steps),
            ("Tolerance", "tolerance", tolerance)]


def _pair(divisions, caller):
    try:
        n, m = divisions
    except (TypeError, ValueError):
        raise TrussError(f"{caller}: divisions = {divisions!r} must be two whole numbers "
                         "(n, m)") from None
    return n, m


def _check_valid(obj, what):
    if not obj.isValid() or "Invalid" in obj.State:
        raise TrussError(f"{what}: {obj.Label} is invalid ({getattr(obj, 'Status', '')}); fix "
                         "it and recompute first")


def _is_points(item):
    if not isinstance(item, (list, tuple)) or len(item) < 2:
        return False
    try:
        return all(len(p) == 3 and all(isinstance(float(c), float) for c in p) for p in item)
    except (TypeError, ValueError):
        return False


def _polyline_feature(doc, points, name, label):
    import Part    # OCC: heavy, only for a polyline side
    polyline_side(points, label)   # the core's checks (coincident points, NaN) before OCC's
    feature = doc.addObject("Part::Feature", name)
    feature.Shape = Part.makePolygon(geometry.vectors(points))
    return feature


def _attach(obj, kind):
    """Give the object its view provider in the GUI (never imported without it); the GUI reads
    the kind from the proxy's Type ("Truss" + kind)."""
    if FreeCAD.GuiUp:
        from ..gui import view_providers    # GUI only (FreeCAD.GuiUp)
        view_providers.attach(obj)
