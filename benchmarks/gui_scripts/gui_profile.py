"""cProfile of the GUI recompute (run by benchmarks/bench_gui.py --profile under Xvfb): where the
time of one chain recompute goes inside the FreeCAD GUI, and the redraw after it."""
import cProfile
import io
import os
import pstats
import sys
import time

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "benchmarks"))
import gui_common  # noqa: E402
from gui_chain import build  # noqa: E402


def settle():
    """Let the event loop finish what the recompute queued (the redraw)."""
    from PySide import QtGui
    app = QtGui.QApplication.instance()
    for _ in range(50):
        app.processEvents()
        if not app.hasPendingEvents():
            break


def main(result):
    import FreeCAD
    import FreeCADGui
    FreeCADGui.activateWorkbench("TrussWorkbench")
    from TrussWorkbench.gui import reporting
    reporting.SHOW_DIALOGS = False
    doc = FreeCAD.newDocument("Bench")
    objects = build(doc)
    form = objects["form"]
    settle()
    profile = cProfile.Profile()
    rounds = []
    for steps in (100, 101, 102):
        form.Steps = steps
        start = time.perf_counter()
        profile.enable()
        doc.recompute()
        profile.disable()
        middle = time.perf_counter()
        profile.enable()
        settle()
        profile.disable()
        rounds.append([middle - start, time.perf_counter() - middle])
    result["rounds"] = rounds
    stream = io.StringIO()
    stats = pstats.Stats(profile, stream=stream)
    stats.sort_stats("cumulative").print_stats(45)
    stats.sort_stats("tottime").print_stats(30)
    result["profile"] = stream.getvalue()


gui_common.run(main)
