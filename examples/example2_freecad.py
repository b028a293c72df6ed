"""The paper's Example 2 at architectural scale, built from sketches and edges in FreeCADCmd.

    freecadcmd examples/example2_freecad.py

The paper's unit square is scaled by 10 000 mm (a 10 m span).  Its four sides:
    gamma_1(t) = (0.05 (2t-1)^2 - 0.05, t, 0.25 sin(pi t))       x varies with t: not planar
    gamma_2(t) = (t, 0, 0)                                       the line y = 0
    gamma_3(t) = (1 - 0.05 (2t-1)^2 + 0.05, t, 0.25 sin(pi t))   not planar either
    gamma_4(t) = (t, 1, 0)                                       the line y = 1
A sketch is planar, so gamma_2 and gamma_4 are Sketcher lines, each sketch placed in its own
vertical plane (y = 0 and y = 10 000 mm) by its Placement; gamma_1 and gamma_3 leave every plane
(x = 0.05 (2t-1)^2 - 0.05 is not constant) and are Part B-spline edges interpolated through
65 sampled points.  The chain: Boundary -> Patch (diamond 11 x 6, the paper's 163 nodes and 438
members) -> CurveNetwork (diagonals, antidiagonals, boundary) -> FormFinding (length 1000 mm,
omega 800, 800 steps of tau 6.25e-3) -> Truss (tubes) -> STEP and cut list.

Environment (FreeCADCmd passes no arguments to a script):
    TRUSS_OUT    output folder (default: out/example2_freecad in the checkout)
    TRUSS_STEPS  time steps (default 800; the tests use a few)
    TRUSS_METHOD coupled (default, the paper) or two-phase (flow on a 4x refined patch, then
                 the truss remeshed onto it: members equal to round-off, slower)
Exit code: 0 on success, 1 with a one-line reason on failure.  ``freecadcmd script.py`` exits 0
even when the script raises, so the script ends with os._exit.
"""

import math
import os
import sys
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

SPAN = 10000.0     # mm per paper unit
SAMPLES = 65       # interpolation points of the curved sides


def gamma_1(t):
    return (SPAN * (0.05 * (2 * t - 1) ** 2 - 0.05), SPAN * t, SPAN * 0.25 * math.sin(math.pi * t))


def gamma_3(t):
    return (SPAN * (1 - 0.05 * (2 * t - 1) ** 2 + 0.05), SPAN * t,
            SPAN * 0.25 * math.sin(math.pi * t))


def curved_side(doc, name, curve):
    """A Part feature holding a B-spline edge interpolated through sampled points."""
    import FreeCAD
    import Part
    points = [FreeCAD.Vector(*curve(k / (SAMPLES - 1))) for k in range(SAMPLES)]
    spline = Part.BSplineCurve()
    spline.interpolate(points)
    feature = doc.addObject("Part::Feature", name)
    feature.Shape = spline.toShape()
    return feature


def line_sketch(doc, name, y):
    """A sketch in the vertical plane at ``y`` holding the line from x = 0 to x = SPAN."""
    import FreeCAD
    import Part
    sketch = doc.addObject("Sketcher::SketchObject", name)
    # Sketch x -> global x, sketch y -> global z: rotate the XY plane 90 degrees about x.
    sketch.Placement = FreeCAD.Placement(FreeCAD.Vector(0, y, 0),
                                         FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 90))
    sketch.addGeometry(Part.LineSegment(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(SPAN, 0, 0)))
    return sketch


def build(doc, steps, method="coupled"):
    import TrussWorkbench as tw
    # gamma_2 first: the lattice's extra nodes then lie on the straight sides, the reading of
    # the paper that reproduces its Table 4 (examples/example2.toml says more)
    sides = [line_sketch(doc, "Gamma2", 0.0), curved_side(doc, "Gamma3", gamma_3),
             line_sketch(doc, "Gamma4", SPAN), curved_side(doc, "Gamma1", gamma_1)]
    doc.recompute()
    boundary = tw.make_boundary(doc, sides)
    patch = tw.make_patch(boundary, divisions=(11, 6), pattern="diamond", initial="coons")
    network = tw.make_network(patch, families=["diagonals", "antidiagonals", "boundary"])
    surface = tw.make_form_finding(patch, network, mode="length", length=0.1 * SPAN, omega=800,
                                   time_step=6.25e-3, steps=steps, method=method, refine=4)
    truss = tw.make_truss(surface, profile="tube", diameter=80.0, wall=10.0,
                          node_diameter=200.0, group_tolerance=5.0)
    return [boundary, patch, network, surface, truss]


def main():
    from TrussWorkbench.document.freecad_path import ensure_freecad
    FreeCAD = ensure_freecad()
    import TrussWorkbench as tw
    out = os.environ.get("TRUSS_OUT") or os.path.join(ROOT, "out", "example2_freecad")
    steps = int(os.environ.get("TRUSS_STEPS", "800"))
    os.makedirs(out, exist_ok=True)
    doc = FreeCAD.newDocument("example2")
    started = time.perf_counter()
    chain = build(doc, steps, os.environ.get("TRUSS_METHOD", "coupled"))
    doc.recompute()
    for obj in chain:
        if not obj.isValid():
            raise RuntimeError(f"{obj.Label}: {obj.Status}")
        print(f"{obj.Label}: {obj.Status}")
    surface, truss = chain[3], chain[4]
    doc.saveAs(os.path.join(out, "example2.FCStd"))
    step = tw.export_step(truss, os.path.join(out, "example2.step"))
    cutlist = tw.export_cutlist(truss, os.path.join(out, "example2-cutlist.csv"))
    from TrussWorkbench.fabrication.ifc_export import ifcopenshell_or_none
    if ifcopenshell_or_none() is not None:          # optional (make setup installs it)
        ifc = tw.export_ifc(truss, os.path.join(out, "example2.ifc"))
        print(f"wrote {ifc['path']}: {ifc['members']} members, {ifc['types']} member types")
    else:
        print("no IFC: IfcOpenShell is not installed (make setup installs it)")
    families = ", ".join(f"{n} {lo:.1f}..{hi:.1f} mm" for n, lo, hi in
                         zip(surface.FamilyNames, surface.FamilyMin, surface.FamilyMax))
    print(f"members {truss.MemberCount}, groups {truss.GroupCount}; {families}")
    print("paper, Table 4 structure 2 (x 10 000 mm): 999.69..1001.24 mm, mean 1000.10 mm")
    print(f"wrote {out}/example2.FCStd, {step['path']} ({step['bytes']} bytes), {cutlist} "
          f"in {time.perf_counter() - started:.1f} s")
    FreeCAD.closeDocument(doc.Name)


def run():
    try:
        main()
        code = 0
    except Exception as error:  # a one-line reason for the caller, the traceback for us
        traceback.print_exc()
        print(f"example2_freecad: failed: {error}", file=sys.stderr)
        code = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


run()
