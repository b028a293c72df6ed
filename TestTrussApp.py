"""The workbench's self-test, for a user's own FreeCAD: Tools > Test framework > TestTrussApp, or

    freecadcmd -t TestTrussApp

Init.py registers it in ``FreeCAD.__unit_test__``.  Each case checks a number against a value
worked out by hand, so a broken install (a numpy, scipy or OCC the workbench cannot use) fails
here with the reason, not later in a design.  It takes a few seconds and writes only to a
temporary folder.
"""

import math
import os
import tempfile
import unittest

import numpy as np

import FreeCAD

SIDE = 1000.0  # mm


def square_formulas(height=0.0):
    """The four sides of a SIDE x SIDE square in the plane z = 0, or, with a height, a skew
    quadrilateral whose corners (1, 0) and (0, 1) are lifted by that much (formula units)."""
    h = f"{height}"
    return [{"x": "t", "y": "0", "z": f"{h}*t", "range": [0, 1]},
            {"x": "1", "y": "t", "z": f"{h}*(1-t)", "range": [0, 1]},
            {"x": "1-t", "y": "1", "z": f"{h}*t", "range": [0, 1]},
            {"x": "0", "y": "1-t", "z": f"{h}*(1-t)", "range": [0, 1]}]


class TestTrussCore(unittest.TestCase):
    """The numerical core alone."""

    def test_areas_and_cotangents_of_a_right_triangle(self):
        from TrussWorkbench.core.mesh import operators
        V = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
        F = np.array([[0, 1, 2]])
        self.assertAlmostEqual(operators.total_area(V, F), 2.0, places=12)
        L = operators.cotangent_laplacian(V, F).toarray()
        # cot 90 = 0 on the hypotenuse's opposite corner, cot 45 = 1 at the other two
        weights = sorted(abs(L[i, j]) for i, j in ((0, 1), (0, 2), (1, 2)))
        self.assertAlmostEqual(weights[0], 0.0, places=12)
        self.assertAlmostEqual(weights[1], weights[2], places=12)
        np.testing.assert_allclose(L.sum(axis=1), 0.0, atol=1e-12)


class TestTrussDocument(unittest.TestCase):
    """The document chain, as a script would build it."""

    def setUp(self):
        self.doc = FreeCAD.newDocument("TrussSelfTest")

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def chain(self, height, mode="uniform", steps=40):
        import TrussWorkbench as tw
        boundary = tw.make_boundary(self.doc, formulas=square_formulas(height),
                                    formula_scale=SIDE)
        patch = tw.make_patch(boundary, divisions=(4, 4), pattern="grid")
        network = tw.make_network(patch) if mode != "none" else None
        surface = tw.make_form_finding(patch, network, mode=mode, steps=steps)
        truss = tw.make_truss(surface, diameter=20, wall=2, node_diameter=50)
        self.doc.recompute()
        for obj in (boundary, patch, surface, truss):
            self.assertTrue(obj.isValid(), f"{obj.Label}: {obj.Status}")
        return surface, truss

    def test_a_flat_square_stays_flat_with_its_area(self):
        surface, truss = self.chain(0.0, mode="none", steps=5)
        points = np.array([[p.x, p.y, p.z] for p in surface.Mesh.Points])
        self.assertLess(np.abs(points[:, 2]).max(), 1e-9 * SIDE)
        self.assertAlmostEqual(surface.Mesh.Area / SIDE ** 2, 1.0, places=9)
        # a 4 x 4 grid: 25 nodes, 40 sides of cells and 16 diagonals
        self.assertEqual((truss.NodeCount, truss.MemberCount), (25, 56))

    def test_a_skew_quadrilateral_centres_at_half_its_lift_with_equal_side_members(self):
        surface, truss = self.chain(0.4)
        points = np.array([[p.x, p.y, p.z] for p in surface.Mesh.Points])
        # the skew quadrilateral's centre lies at half the lift, by its point symmetry
        centre = points[np.argmin(np.linalg.norm(points[:, :2] - SIDE / 2, axis=1))]
        self.assertAlmostEqual(centre[2] / SIDE, 0.2, places=3)
        # the side y = 0 runs from (0, 0, 0) to (1, 0, 0.4): four members of a quarter of it
        on_side = points[np.abs(points[:, 1]) < 1e-9 * SIDE]
        on_side = on_side[np.argsort(on_side[:, 0])]
        members = np.linalg.norm(np.diff(on_side, axis=0), axis=1)
        np.testing.assert_allclose(members, SIDE * math.hypot(1.0, 0.4) / 4, rtol=1e-3)

    def test_step_export_reads_back_with_every_solid(self):
        import Part
        import TrussWorkbench as tw
        _, truss = self.chain(0.0, mode="none", steps=2)
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "selftest.step")
            tw.export_step(truss, path)
            shape = Part.read(path)
        self.assertEqual(len(shape.Solids), truss.MemberCount + truss.NodeCount)


if __name__ == "__main__":
    unittest.main()
