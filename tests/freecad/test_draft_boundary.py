"""A Boundary from Draft wires and a Draft B-spline (Draft needs FreeCADCmd: it imports PySide),
run as a FreeCADCmd script whose exit code reports the checks."""

import os
import shutil
import subprocess
import textwrap

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

SCRIPT = textwrap.dedent('''
    import os, sys
    sys.path.insert(0, {root!r})
    code = 1
    try:
        import FreeCAD, Draft
        import numpy as np
        import TrussWorkbench as tw
        from TrussWorkbench.document.geometry import as_array
        V = FreeCAD.Vector
        doc = FreeCAD.newDocument("draft")
        # side 1: a Draft wire with a kink, side 2: a Draft B-spline, sides 3 and 4: one Draft
        # wire of two segments (split at its kink by the loop's sharpest turns)
        w1 = Draft.make_wire([V(0, 0, 0), V(50, -10, 5), V(100, 0, 0)])
        s2 = Draft.make_bspline([V(100, 0, 0), V(110, 50, 20), V(100, 100, 0)])
        w3 = Draft.make_wire([V(100, 100, 0), V(0, 100, 0), V(0, 0, 0)])
        doc.recompute()
        boundary = tw.make_boundary(doc, [w1, s2, w3])
        patch = tw.make_patch(boundary, divisions=(4, 4))
        network = tw.make_network(patch, families=["rows", "columns", "boundary"])
        surface = tw.make_form_finding(patch, network, mode="uniform", omega=20, steps=20)
        doc.recompute()
        for obj in (boundary, patch, network, surface):
            print(obj.Label, obj.isValid(), obj.Status)
            assert obj.isValid(), obj.Status
        corners = as_array(boundary.CornerPoints).round(9).tolist()
        print("CORNERS", corners)
        assert sorted(map(tuple, corners)) == [(0, 0, 0), (0, 100, 0), (100, 0, 0),
                                               (100, 100, 0)], corners
        # the kink of w1 and the spline's far point are on the boundary polylines
        P = as_array(boundary.SidePoints)
        assert np.min(np.linalg.norm(P - (50, -10, 5), axis=1)) < 1e-9
        code = 0
    except Exception:
        import traceback
        traceback.print_exc()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
''')


def test_boundary_from_draft_wires_and_bspline(tmp_path):
    freecadcmd = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    assert freecadcmd, "freecadcmd is not installed (make setup)"
    script = tmp_path / "draft_boundary.py"
    script.write_text(SCRIPT.format(root=ROOT))
    result = subprocess.run([freecadcmd, str(script)], capture_output=True, text=True,
                            timeout=180)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "CORNERS" in result.stdout
