"""Bad input makes the object invalid with a Status that says what is wrong, and never crashes
FreeCAD (the crash-prone cases run in a child process whose exit code is checked)."""

import textwrap

import FreeCAD
import numpy as np

import TrussWorkbench as tw

SQUARE = [(0, 0, 0), (10, 0, 0), (10, 10, 0), (0, 10, 0)]


def assert_invalid(obj, *words):
    assert not obj.isValid(), obj.Status
    assert "Invalid" in obj.State
    assert obj.Status.startswith("Error: "), obj.Status
    for word in words:
        assert word in obj.Status, (word, obj.Status)
    assert "\n" not in obj.Status


def test_open_boundary_names_the_ends_and_the_gap(doc, build):
    three = [build.line_sketch(doc, a, b, f"Side{k}") for k, (a, b) in
             enumerate(zip(SQUARE, SQUARE[1:]))]          # the fourth side is missing
    doc.recompute()
    boundary = tw.make_boundary(doc, three)
    doc.recompute()
    assert_invalid(boundary, "boundary is open", "10 mm apart", "(0, 10, 0)", "(0, 0, 0)",
                   "link the missing side")


def test_sketch_with_a_gap(doc, build):
    sketch = build.polygon_sketch(doc, [p[:2] for p in SQUARE], "Gappy", gap=0.25)
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    doc.recompute()
    assert_invalid(boundary, "open", "0.25 mm apart", "Gappy", "close the gap")


def test_four_sides_with_a_gap_between_two(doc, build):
    corners = SQUARE
    sides = [build.line_sketch(doc, corners[0], corners[1], "A"),
             build.line_sketch(doc, corners[1], corners[2], "B"),
             build.line_sketch(doc, (10, 10, 0.05), corners[3], "C"),  # 0.05 mm above B's end
             build.line_sketch(doc, corners[3], corners[0], "D")]
    doc.recompute()
    boundary = tw.make_boundary(doc, sides)
    patch = tw.make_patch(boundary, divisions=(3, 3))
    doc.recompute()
    assert_invalid(boundary, "apart", "side 2 (B)", "(10, 10, 0)")
    # the patch downstream is not computed from an invalid boundary
    assert not patch.Status.startswith("OK")
    # the fix the message offers: a Tolerance wider than the gap joins the ends at their midpoint
    boundary.Tolerance = 0.06
    doc.recompute()
    assert boundary.isValid() and patch.isValid(), (boundary.Status, patch.Status)
    from TrussWorkbench.objects.boundary import boundary_sides
    loop = boundary_sides(boundary)
    assert np.allclose(loop[1].end, (10, 10, 0.025)) and \
        np.allclose(loop[2].start, (10, 10, 0.025))


def test_missing_links(doc, build):
    empty = tw.make_boundary(doc, [], name="Empty")
    orphan = doc.addObject("Mesh::FeaturePython", "Orphan")
    from TrussWorkbench.objects.patch import Patch
    Patch(orphan)
    doc.recompute()
    assert_invalid(empty, "nothing to build the boundary from", "Links")
    assert_invalid(orphan, "no Boundary linked", "set the Boundary property")


def test_deleting_a_linked_sketch_opens_the_boundary(doc, build):
    sides = [build.line_sketch(doc, a, b, f"L{k}") for k, (a, b) in
             enumerate(zip(SQUARE, SQUARE[1:] + SQUARE[:1]))]
    doc.recompute()
    boundary = tw.make_boundary(doc, sides)
    doc.recompute()
    assert boundary.isValid()
    doc.removeObject(sides[2].Name)
    doc.recompute()
    assert_invalid(boundary, "boundary is open", "10 mm apart")


def test_mode_length_without_a_network_and_a_wrong_link(doc, build):
    sketch = build.polygon_sketch(doc, [p[:2] for p in SQUARE], "Square")
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    patch = tw.make_patch(boundary, divisions=(3, 3))
    solver = tw.make_form_finding(patch, None, mode="length", length=3.0, steps=5)
    wrong = tw.make_form_finding(boundary and patch, None, mode="none", steps=5, name="Wrong")
    doc.recompute()
    assert_invalid(solver, "mode length needs a CurveNetwork", "Network")
    assert wrong.isValid()
    wrong.Patch = boundary
    doc.recompute()
    assert_invalid(wrong, "is not a Patch")


def test_unreachable_and_missing_target_lengths_name_the_property(doc, build):
    sketch = build.polygon_sketch(doc, [p[:2] for p in SQUARE], "Square")
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    patch = tw.make_patch(boundary, divisions=(4, 4))
    network = tw.make_network(patch, families=["rows", "columns"])
    far = tw.make_form_finding(patch, network, mode="length", length=50.0, steps=5, name="Far")
    zero = tw.make_form_finding(patch, network, mode="length", length=2.5, steps=5, name="Zero")
    zero.Length = 0.0
    doc.recompute()
    # a row of the 10 mm square has 4 members, 2 of them inner: they cannot be 50 mm each
    assert_invalid(far, "Length = 50 mm cannot be reached", "about 10 mm long",
                   "change DivisionsU/DivisionsV")
    assert "redistribution.length" not in far.Status
    assert_invalid(zero, "mode length needs a positive Length")


CRASH_PRONE = textwrap.dedent('''
    import sys
    from TrussWorkbench.document.freecad_path import ensure_freecad
    FreeCAD = ensure_freecad()
    import Mesh, Part
    import TrussWorkbench as tw

    def show(obj):
        print(obj.Name, obj.isValid(), obj.Status)

    doc = FreeCAD.newDocument("crash")
    # 1. all four corners on one line: the Coons start has zero-area triangles
    line = doc.addObject("Part::Feature", "Collinear")
    pts = [(0, 0, 0), (10, 0, 0), (20, 0, 0), (30, 0, 0)]
    line.Shape = Part.Compound([Part.makePolygon([FreeCAD.Vector(*a), FreeCAD.Vector(*b)])
                                    for a, b in zip(pts, pts[1:] + pts[:1])])
    b1 = tw.make_boundary(doc, [(line, ["Edge1", "Edge2", "Edge3", "Edge4"])], name="Flat")
    p1 = tw.make_patch(b1, divisions=(3, 3), name="FlatPatch")
    f1 = tw.make_form_finding(p1, None, mode="none", steps=5, name="FlatFlow")
    # 2. node spheres thinner than the members
    sq = doc.addObject("Part::Feature", "Square")
    c = [(0, 0, 0), (10, 0, 0), (10, 10, 3), (0, 10, 0)]
    sq.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in c + c[:1]])
    b2 = tw.make_boundary(doc, [sq], name="Square")
    p2 = tw.make_patch(b2, divisions=(3, 3), name="SquarePatch")
    f2 = tw.make_form_finding(p2, None, mode="none", steps=5, name="SquareFlow")
    t2 = tw.make_truss(f2, profile="rod", diameter=2.0, node_diameter=1.0, name="ThinNodes")
    # 3. a Remesh of a mesh with a repeated-vertex face
    bad = doc.addObject("Mesh::Feature", "BadMesh")
    v = [FreeCAD.Vector(*p) for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]]
    bad.Mesh = Mesh.Mesh((v, [(0, 1, 2), (0, 2, 3), (1, 1, 2)]))
    r3 = tw.make_remesh(bad, divisions=(2, 2), steps=3, name="BadRemesh")
    # 4. a divisions count the pattern cannot take, and a recompute after deleting an input
    p4 = tw.make_patch(b2, divisions=(3, 3), pattern="annulus", name="WrongPattern")
    doc.recompute()
    doc.removeObject(p2.Name)
    doc.recompute()
    for obj in (b1, p1, f1, t2, r3, p4, f2):
        show(obj)
    sys.stdout.flush()
''')


def test_crash_prone_cases_fail_cleanly_in_a_child_process(build):
    result = build.run_python(CRASH_PRONE)
    assert result.returncode == 0, result.stderr[-2000:]
    lines = {line.split()[0]: line for line in result.stdout.splitlines() if line.strip()
             and line.split()[0] in ("Flat", "FlatPatch", "FlatFlow", "ThinNodes", "BadRemesh",
                                     "WrongPattern", "SquareFlow")}
    assert len(lines) == 7, result.stdout
    # the label replaces the core's "boundary:" prefix (no "Flat: boundary: ...")
    assert ": boundary:" not in lines["Flat"], lines["Flat"]
    expected = {"Flat": ["Flat: ", "cross", "simple loop"],
                "ThinNodes": ["ThinNodes: NodeDiameter (1) must be larger than Diameter (2)"],
                "BadRemesh": ["BadRemesh:", "4 sides"],
                "WrongPattern": ["annulus does not fit the disk boundary"],
                "SquareFlow": ["no Patch linked", "set the Patch property"]}
    for name, words in expected.items():
        assert " False Error: " in lines[name], lines[name]
        for word in words:
            assert word in lines[name], lines[name]
    # objects downstream of an invalid one are not computed (FreeCAD skips them)
    for name in ("FlatPatch", "FlatFlow"):
        assert "OK" not in lines[name], lines[name]


def test_make_functions_refuse_values_freecad_would_clamp(doc):
    """Without the check FreeCAD clamps or rounds a constrained property without a word:
    divisions 0 became a 1-cell grid, TimeStep 0 became 1e-9, Steps -5 became 0, Omega -1
    became 0 -- each with Status OK.  Now each is an error naming the argument, and no
    half-made object stays in the document."""
    import pytest
    from TrussWorkbench.core.errors import TrussError
    sides = [[list(a), list(b)] for a, b in zip(SQUARE, SQUARE[1:] + SQUARE[:1])]
    boundary = tw.make_boundary(doc, sides)
    patch = tw.make_patch(boundary, divisions=(4, 4))
    cases = [
        (lambda: tw.make_patch(boundary, divisions=(0, 4)),
         "make_patch: divisions[0] = 0 must be from 1 to 2000"),
        (lambda: tw.make_patch(boundary, divisions=(2.5, 4)),
         "make_patch: divisions[0] = 2.5 must be a whole number"),
        (lambda: tw.make_patch(boundary, divisions=4),
         "make_patch: divisions = 4 must be two whole numbers (n, m)"),
        (lambda: tw.make_patch(boundary, pattern="hexagon"),
         "make_patch: pattern = 'hexagon' must be one of grid, diamond, grid-alternating, "
         "annulus"),
        (lambda: tw.make_form_finding(patch, None, mode="none", steps=-5),
         "make_form_finding: steps must be a whole number 0 (the start, unsolved) or from 1 "
         "to 1e+06, got -5"),
        (lambda: tw.make_form_finding(patch, None, mode="none", time_step=0),
         "make_form_finding: time_step must be from 1e-09 to 1, got 0"),
        (lambda: tw.make_form_finding(patch, None, mode="none", omega=-1),
         "make_form_finding: omega must be 0 (no redistribution) or above 0 and at most 1e+09, "
         "got -1"),
        (lambda: tw.make_form_finding(patch, None, mode="length", length=-100.0),
         "make_form_finding: length must be 0 (not given) or from 0.001 to 1e+06 mm, got "
         "-100.0"),
        (lambda: tw.make_form_finding(patch, None, mode="none", time_step=float("nan")),
         "make_form_finding: time_step must be a finite number from 1e-09 to 1, got nan"),
        (lambda: tw.make_truss(patch, diameter=-20.0),
         "make_truss: diameter must be from 0.001 to 1e+06 mm, got -20.0"),
        (lambda: tw.make_truss(patch, profile="square"),
         "make_truss: profile must be one of tube, rod, got 'square'"),
        (lambda: tw.make_boundary(doc, sides, topology="torus"),
         "make_boundary: topology = 'torus' must be one of disk, annulus"),
        (lambda: tw.make_boundary(doc, sides + [42]),
         "make_boundary: item 5 (42) is not an object with edges, an (object, 'EdgeN') pair, "
         "a point list or a formula"),
    ]
    names = sorted(o.Name for o in doc.Objects)
    for call, message in cases:
        with pytest.raises(TrussError) as raised:
            call()
        assert str(raised.value) == message
        assert sorted(o.Name for o in doc.Objects) == names, message
    doc.recompute()
    assert patch.isValid() and patch.DivisionsU == 4
    # a Quantity is taken by its value in mm, as the property itself would take it
    truss = tw.make_truss(patch, diameter=FreeCAD.Units.Quantity("2 cm"))
    assert truss.Diameter.Value == 20.0
