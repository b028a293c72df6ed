"""The GUI beside headless: the same recompute of a 12 x 8 diamond truss chain in the real
FreeCAD GUI under Xvfb and in a plain headless FreeCAD, the truss display, and panel Cancel.

    /usr/bin/python3 benchmarks/bench_gui.py

Prints seconds (best of seven for the recompute).  Issue 12's goal: the GUI recompute within
2x headless, Cancel without solving again.  Asserts nothing about time.
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests", "gui"))

# Seven rounds (solves of 100..106 steps): on the shared 2-core machine the best of three
# varied by 2x between runs.
ROUNDS = "range(100, 107)"

HEADLESS = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1]); sys.path.insert(0, sys.argv[2])
from TrussWorkbench.document.freecad_path import ensure_freecad
FreeCAD = ensure_freecad()
from gui_chain import build
doc = FreeCAD.newDocument("Bench")
objects = build(doc)
form, truss = objects["form"], objects["truss"]
rounds = []
for steps in ROUNDS_:
    form.Steps = steps
    start = time.perf_counter(); doc.recompute()
    rounds.append(time.perf_counter() - start)
truss.Diameter = 10.0
start = time.perf_counter(); doc.recompute(); truss_seconds = time.perf_counter() - start
assert truss.isValid(), truss.Status
print(json.dumps({"rounds": rounds, "truss": truss_seconds, "members": truss.MemberCount}))
"""


def headless():
    script = HEADLESS.replace("ROUNDS_", ROUNDS)
    run = subprocess.run([sys.executable, "-c", script, ROOT, HERE], capture_output=True,
                         text=True, timeout=600)
    if run.returncode:
        raise SystemExit(run.stderr[-2000:])
    return json.loads(run.stdout.strip().splitlines()[-1])


def gui(script="gui_session.py"):
    from gui_harness import run_gui
    scripts = os.path.join(HERE, "gui_scripts")
    tmp = Path(tempfile.mkdtemp(prefix="bench_gui"))
    import gui_harness
    saved = gui_harness.SCRIPTS
    gui_harness.SCRIPTS = scripts
    try:
        rc, result, log = run_gui(script, tmp, timeout=900)
    finally:
        gui_harness.SCRIPTS = saved
    if rc:
        raise SystemExit(result.get("error", log[-2000:]))
    return result


def main():
    if "--profile" in sys.argv:     # where the GUI time goes (cProfile inside the GUI)
        inside = gui("gui_profile.py")
        print("recompute, settle (s):", inside["rounds"])
        print(inside["profile"])
        return
    started = time.perf_counter()
    peer = headless()
    inside = gui()
    head = min(peer["rounds"])
    in_gui = min(r["recompute"] + r["display"] for r in inside["rounds"])
    print(f"members: {inside['members']} (headless {peer['members']})")
    print(f"chain recompute (solve 100 steps + truss), best of 7: headless {head:.3f} s, "
          f"GUI {in_gui:.3f} s (recompute {min(r['recompute'] for r in inside['rounds']):.3f} "
          f"+ display), ratio {in_gui / head:.2f}")
    print(f"truss alone (new diameter): headless {peer['truss']:.3f} s, GUI "
          f"{inside['truss_recompute']:.3f} s + display {inside['truss_display']:.3f} s")
    for cancel in inside["cancel"]:
        print(f"panel Cancel after Apply: {cancel['seconds']:.3f} s, solver runs "
              f"{cancel['solver_runs']} (-1: the Apply's run undone), "
              f"restored {cancel['restored']}, "
              f"left touched {cancel['touched']}, redo list {cancel['redo']}")
    print(f"peer, Cancel as before (undo + recompute): {inside['cancel_with_recompute']:.3f} s")
    print(f"(benchmark {time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
