"""Issue 12, point 7: after reopening Example 2 in the GUI, a recompute does not solve again
(scripts/reopen.py on the document examples/example2_freecad.py saves)."""

import os
import subprocess

from gui_harness import ROOT, run_gui


def test_reopened_example2_recomputes_without_solving_again(tmp_path):
    out = tmp_path / "example2"
    env = dict(os.environ, TRUSS_OUT=str(out), TRUSS_STEPS="20")
    made = subprocess.run(["freecadcmd", os.path.join(ROOT, "examples", "example2_freecad.py")],
                          env=env, capture_output=True, text=True, timeout=300)
    assert made.returncode == 0, made.stdout[-2000:] + made.stderr[-2000:]
    rc, result, log = run_gui("reopen.py", tmp_path, timeout=120,
                              env={"TRUSS_REOPEN": str(out / "example2.FCStd")})
    assert rc == 0, result.get("error", log[-2000:])
    assert result["runs_opened"] == {"FormFinding": 1}
    assert result["runs_after"] == result["runs_opened"]
    assert all(result["valid_after"].values()), result["valid_after"]
