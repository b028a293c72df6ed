"""The whole parametric chain in real FreeCAD documents, checked against hand counts, exact
geometry and the core solver run directly."""

import numpy as np

import TrussWorkbench as tw
from TrussWorkbench.core.layouts.boundary import chain_sides, formula_side
from TrussWorkbench.core.solvers.flow import FlowSettings, FlowSolver
from TrussWorkbench.core.layouts.network import network_from_patch
from TrussWorkbench.core.layouts.patch import diamond_patch
from TrussWorkbench.document.geometry import as_array


def assert_valid(*objects):
    for obj in objects:
        assert obj.isValid(), f"{obj.Label}: {obj.Status}"
        assert obj.Status.startswith("OK"), f"{obj.Label}: {obj.Status}"


def test_chain_from_four_sketches_in_any_order_and_direction(doc, build):
    # A skew quadrilateral of four line sketches, each in its own plane, given out of order
    # and with two of them reversed.
    A, B, C, D = (0, 0, 0), (10, 0, 0), (10, 10, 4), (0, 10, 0)
    sketches = [build.line_sketch(doc, C, B, "S1"), build.line_sketch(doc, D, A, "S2"),
                build.line_sketch(doc, A, B, "S3"), build.line_sketch(doc, C, D, "S4")]
    doc.recompute()
    boundary = tw.make_boundary(doc, sketches)
    patch = tw.make_patch(boundary, divisions=(4, 3), pattern="grid")
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    surface = tw.make_form_finding(patch, network, mode="uniform", omega=20, steps=40)
    truss = tw.make_truss(surface, profile="rod", diameter=0.2, node_diameter=0.6,
                          group_tolerance=0.01)
    doc.recompute()
    assert_valid(boundary, patch, network, surface, truss)
    # side 1 is the first given, C -> B; the loop then runs B -> A -> D -> C
    corners = as_array(boundary.CornerPoints)
    np.testing.assert_allclose(corners, [C, B, A, D], atol=1e-9)
    assert abs(boundary.BoundaryLength.Value - (10 + 10 + 2 * np.hypot(10, 4))) < 1e-9
    # grid 4 x 3 by hand: 5*4 vertices, 4*4 + 3*5 + 4*3 edges, 2*12 faces
    assert (patch.VertexCount, patch.EdgeCount, patch.FaceCount) == (20, 43, 24)
    assert network.CurveCount == 2 + 3 + 4  # inner rows (v levels), inner columns, sides
    assert (truss.MemberCount, truss.NodeCount) == (43, 20)
    assert len(truss.Shape.Solids) == 43 + 20
    assert surface.Runs == 1 and surface.StepsTaken == 40
    # the corner vertices never move
    V = as_array(surface.Vertices)
    for corner in (A, B, C, D):
        assert np.min(np.linalg.norm(V - corner, axis=1)) < 1e-9


def test_tilted_planar_square_flows_into_its_plane(doc, build):
    """Truth: the minimal surface of a planar loop is the flat region inside it.  Starting from
    the paper's S = 0 (interior at the origin, 30 mm off the plane) the flow must bring every
    vertex into the plane and the area to the square's 100 mm^2."""
    sketch = build.polygon_sketch(doc, [(0, 0), (10, 0), (10, 10), (0, 10)], "Square")
    normal = np.array([1.0, 2.0, 2.0]) / 3.0
    import FreeCAD
    sketch.Placement = FreeCAD.Placement(FreeCAD.Vector(5, 10, 20),
                                         FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1),
                                                          FreeCAD.Vector(*normal)))
    doc.recompute()
    boundary = tw.make_boundary(doc, [sketch])
    patch = tw.make_patch(boundary, divisions=(5, 5), pattern="grid", initial="origin")
    surface = tw.make_form_finding(patch, None, mode="none", steps=300, time_step=0.02)
    doc.recompute()
    assert_valid(boundary, patch, surface)
    origin = np.array([5.0, 10.0, 20.0])
    assert abs(np.dot(-origin, normal)) > 20   # the start really is off the plane
    V = as_array(surface.Vertices)
    distance = np.abs((V - origin) @ normal)
    assert distance.max() < 1e-6
    assert abs(surface.Area.Value - 100.0) < 1e-6
    # the four corners of the square were found as the sharpest turns of the one closed sketch
    corners = as_array(boundary.CornerPoints)
    expected = np.array([sketch.Placement.multVec(build.vector(p)) for p in
                         [(0, 0, 0), (10, 0, 0), (10, 10, 0), (0, 10, 0)]])
    for corner in expected:
        assert np.min(np.linalg.norm(corners - corner, axis=1)) < 1e-9


def test_formula_boundary_matches_the_core_solver_bit_for_bit(doc, build):
    boundary = tw.make_boundary(doc, build.EXAMPLE2, formula_scale=1000.0)
    patch = tw.make_patch(boundary, divisions=(5, 3), pattern="diamond")
    network = tw.make_network(patch, families=["diagonals", "antidiagonals", "boundary"])
    surface = tw.make_form_finding(patch, network, mode="uniform", omega=100, steps=30)
    doc.recompute()
    assert_valid(boundary, patch, network, surface)
    sides = chain_sides([formula_side(s["x"], s["y"], s["z"], s["range"], f"formula {k + 1}")
                         .scaled(1000.0) for k, s in enumerate(build.EXAMPLE2)])
    core_patch = diamond_patch(sides, (5, 3), "coons")
    core_network = network_from_patch(core_patch, ["diagonals", "antidiagonals", "boundary"])
    result = FlowSolver(core_patch, core_network,
                        FlowSettings(steps=30, mode="uniform", omega=100.0)).run()
    assert np.array_equal(as_array(surface.Vertices), result.V)
    assert surface.FamilyNames == ["diagonals", "antidiagonals", "boundary"]


def test_chain_from_part_edges_and_sub_edges(doc, build):
    """Example 2's sides as polylines of Part edges (one feature per side, shuffled and
    reversed) and as sub-edges of one compound feature give the same boundary."""
    import Part
    t = np.linspace(0.0, 1.0, 201)
    sides = [np.array([build.example2_point(k, s, 1000.0) for s in t]) for k in range(4)]
    features = [build.edge_feature(doc, sides[0], "G1"),
                build.edge_feature(doc, sides[2][::-1], "G3"),
                build.edge_feature(doc, sides[1][::-1], "G2"),
                build.edge_feature(doc, sides[3], "G4")]
    compound = doc.addObject("Part::Feature", "AllSides")
    compound.Shape = Part.Compound([Part.makePolygon([build.vector(p) for p in s])
                                        for s in sides])
    doc.recompute()
    separate = tw.make_boundary(doc, features)
    edge_names = [f"Edge{k}" for k in range(1, len(compound.Shape.Edges) + 1)]
    subs = tw.make_boundary(doc, [(compound, edge_names)], name="SubEdges")
    doc.recompute()
    assert_valid(separate, subs)
    # independent truth: the boundary length by fine sampling of the formulas
    fine = np.linspace(0.0, 1.0, 20001)
    exact = sum(np.linalg.norm(np.diff(np.array([build.example2_point(k, s, 1000.0)
                                                 for s in fine]), axis=0), axis=1).sum()
                for k in range(4))
    for boundary in (separate, subs):
        assert abs(boundary.BoundaryLength.Value - exact) / exact < 1e-4
        corners = as_array(boundary.CornerPoints)
        for corner in [(0, 0, 0), (1000, 0, 0), (1000, 1000, 0), (0, 1000, 0)]:
            assert np.min(np.linalg.norm(corners - corner, axis=1)) < 1e-9
    patch = tw.make_patch(separate, divisions=(11, 6), pattern="diamond")
    doc.recompute()
    assert_valid(patch)
    assert (patch.VertexCount, patch.EdgeCount, patch.FaceCount) == (163, 438, 276)


def test_user_corners_split_one_loop(doc, build):
    # A rectangle drawn with six edges: two extra vertices in the middle of the long sides.
    corners = [(0, 0), (10, 0), (20, 0), (20, 8), (10, 8), (0, 8)]
    sketch = build.polygon_sketch(doc, corners, "Hexagon")
    doc.recompute()
    automatic = tw.make_boundary(doc, [sketch], name="Automatic")
    chosen = tw.make_boundary(doc, [sketch], corners=[0, 1, 4, 5], name="Chosen")
    doc.recompute()
    assert_valid(automatic, chosen)
    np.testing.assert_allclose(as_array(automatic.CornerPoints),
                               [(0, 0, 0), (20, 0, 0), (20, 8, 0), (0, 8, 0)], atol=1e-12)
    np.testing.assert_allclose(as_array(chosen.CornerPoints),
                               [(0, 0, 0), (10, 0, 0), (10, 8, 0), (0, 8, 0)], atol=1e-12)
    # by hand: 10, then the long way round 10 + 8 + 10, then 10 and 8
    points, offsets = as_array(chosen.SidePoints), list(chosen.SideOffsets)
    lengths = [np.linalg.norm(np.diff(points[a:b], axis=0), axis=1).sum()
               for a, b in zip(offsets, offsets[1:])]
    np.testing.assert_allclose(lengths, [10, 28, 10, 8], atol=1e-12)


def test_annulus_between_two_circles(doc):
    import Part
    import FreeCAD
    outer = doc.addObject("Part::Feature", "Outer")
    outer.Shape = Part.Wire([Part.makeCircle(100.0)])
    inner = doc.addObject("Part::Feature", "Inner")
    inner.Shape = Part.Wire([Part.makeCircle(40.0, FreeCAD.Vector(0, 0, 30))])
    doc.recompute()
    boundary = tw.make_boundary(doc, [outer, inner], topology="annulus")
    patch = tw.make_patch(boundary, divisions=(16, 3), pattern="annulus")
    network = tw.make_network(patch, families=["rings", "meridians"])
    surface = tw.make_form_finding(patch, network, mode="uniform", omega=20, steps=20)
    doc.recompute()
    assert_valid(boundary, patch, network, surface)
    assert boundary.SideCount == 2
    assert abs(boundary.BoundaryLength.Value - 2 * np.pi * 140.0) < 1e-3 * 2 * np.pi * 140
    assert (patch.VertexCount, patch.FaceCount) == (16 * 4, 2 * 16 * 3)


def test_two_phase_matches_the_core_two_phase_bit_for_bit(doc, build):
    from TrussWorkbench.core.solvers.two_phase import two_phase_form_finding
    boundary = tw.make_boundary(doc, build.EXAMPLE2, formula_scale=1000.0)
    patch = tw.make_patch(boundary, divisions=(3, 2), pattern="diamond")
    families = ["diagonals", "antidiagonals", "boundary"]
    network = tw.make_network(patch, families=families)
    surface = tw.make_form_finding(patch, network, mode="uniform", omega=100, steps=20,
                                   method="two-phase", refine=2)
    doc.recompute()
    assert_valid(boundary, patch, network, surface)
    sides = chain_sides([formula_side(s["x"], s["y"], s["z"], s["range"], f"formula {k + 1}")
                         .scaled(1000.0) for k, s in enumerate(build.EXAMPLE2)])
    result = two_phase_form_finding(lambda cells: diamond_patch(sides, cells, "coons"), (3, 2),
                                    2, families, FlowSettings(steps=20, mode="uniform",
                                                              omega=100.0))
    assert np.array_equal(as_array(surface.Vertices), result.V)
    assert surface.StepsTaken == result.steps and surface.StepsTaken > 20
    # every inner vertex lies on the refined minimal surface it was projected onto
    assert surface.MaxDistance.Value < 1.0


def test_one_smooth_closed_edge_is_cut_into_four_equal_arcs(doc):
    import Part
    circle = doc.addObject("Part::Feature", "Circle")
    circle.Shape = Part.Wire([Part.makeCircle(50.0)])
    doc.recompute()
    boundary = tw.make_boundary(doc, [circle], deflection=0.01)
    patch = tw.make_patch(boundary, divisions=(4, 4))
    doc.recompute()
    assert_valid(boundary, patch)
    points, offsets = as_array(boundary.SidePoints), list(boundary.SideOffsets)
    lengths = [np.linalg.norm(np.diff(points[a:b], axis=0), axis=1).sum()
               for a, b in zip(offsets, offsets[1:])]
    # a quarter of the circle each, to one sampling segment (corners sit on sample points;
    # deflection 0.01 mm on radius 50 mm gives chords of sqrt(8 * 50 * 0.01) = 2 mm)
    chord = np.linalg.norm(np.diff(points, axis=0), axis=1).max()
    assert chord < 2.01
    np.testing.assert_allclose(lengths, 0.5 * np.pi * 50.0, atol=chord)
    np.testing.assert_allclose(np.linalg.norm(as_array(boundary.CornerPoints), axis=1), 50.0,
                               atol=1e-9)


def test_network_defaults_to_the_families_of_the_patch_pattern(doc, build):
    A, B, C, D = (0, 0, 0), (10, 0, 0), (10, 10, 4), (0, 10, 0)
    sketches = [build.line_sketch(doc, P, Q, f"S{k}") for k, (P, Q) in
                enumerate([(A, B), (B, C), (C, D), (D, A)])]
    doc.recompute()
    boundary = tw.make_boundary(doc, sketches)
    grid = tw.make_patch(boundary, divisions=(4, 3), pattern="grid")
    diamond = tw.make_patch(boundary, divisions=(4, 3), pattern="diamond", name="Diamond")
    grid_network, diamond_network = tw.make_network(grid), tw.make_network(diamond)
    doc.recompute()
    assert_valid(grid_network, diamond_network)
    assert list(grid_network.Families) == ["rows", "columns", "boundary"]
    assert list(diamond_network.Families) == ["diagonals", "antidiagonals", "boundary"]
