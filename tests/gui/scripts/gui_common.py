"""Shared by the GUI test scripts: result file, exit code, event pumping, dialog catching."""

import json
import os
import sys
import time
import traceback

REPO = os.environ["TRUSS_REPO"]
OUT = os.environ["TRUSS_GUI_OUT"]


def run(main):
    """Call ``main(result)``; write the JSON result; exit 0 only if main returned normally."""
    result = {}
    rc = 1
    try:
        main(result)
        rc = 0
    except Exception:
        result["error"] = traceback.format_exc()
    finally:
        with open(os.environ["TRUSS_GUI_RESULT"], "w") as stream:
            json.dump(result, stream, indent=1, default=str)
        sys.stdout.flush()
        os._exit(rc)


# The skew quadrilateral the GUI scripts build on (mm): a saddle 1 m across, 0.4 m high.
SKEW_QUAD = [(0, 0, 0), (1000, 0, 400), (1000, 1000, 0), (0, 1000, 400)]


def skew_quad_chain(doc, truss=True):
    """The chain the GUI scripts share, recomputed: a closed polygon "Frame" through SKEW_QUAD,
    its Boundary, a 6 x 6 grid Patch, rows, columns and boundary as the CurveNetwork, a
    FormFinding of 60 steps and (unless ``truss`` is False) a Truss of the default tubes.

    Returns a SimpleNamespace: frame, boundary, patch, network, form, truss (or None)."""
    import types
    import FreeCAD
    import Part
    import TrussWorkbench as tw
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in SKEW_QUAD + SKEW_QUAD[:1]])
    boundary = tw.make_boundary(doc, [frame])
    patch = tw.make_patch(boundary, divisions=(6, 6))
    network = tw.make_network(patch, families=["rows", "columns", "boundary"])
    form = tw.make_form_finding(patch, network, steps=60)
    made_truss = tw.make_truss(form) if truss else None
    doc.recompute()
    return types.SimpleNamespace(frame=frame, boundary=boundary, patch=patch, network=network,
                                 form=form, truss=made_truss)


def checkpoint(result, phase):
    """Record how far the script got (the harness shows it when the script hangs)."""
    result.setdefault("phases", []).append(phase)
    with open(os.environ["TRUSS_GUI_RESULT"] + ".partial", "w") as stream:
        json.dump(result, stream, indent=1, default=str)


def pump(seconds=0.2):
    """Let Qt process events (repaint, timers) for about ``seconds``.  (processEvents() leaves
    deleteLater() requests alone while the script holds the event loop: a closed task dialog
    may linger as FreeCAD's active dialog; the scripts close it as the loop would.)"""
    from PySide import QtGui
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        QtGui.QApplication.processEvents()
        time.sleep(0.01)


def dead_forms():
    """The panel forms Python still holds whose widgets are deleted (each named by its first
    fields), once the deletions pending in the event loop are done.  FreeCAD makes a form's
    wrapper (loadUi) and only marks it dead when the form is deleted: held on, it stays in
    PySide's table of live objects, and a widget created later at its address is handed out
    as that dead wrapper ("Internal C++ object (QWidget) already deleted"), whenever the
    allocator happens to reuse the address.  (Wrappers PySide made itself leave that table
    with their widgets: 600 of them held past deletion, over 143 reused addresses, were never
    handed out again.)"""
    import gc
    import importlib
    from PySide import QtCore, QtGui
    # the shiboken of the PySide FreeCAD runs on (importing the other one crashes FreeCAD)
    pyside = QtCore.QObject.__module__.split(".")[0]
    shiboken = importlib.import_module({"PySide2": "shiboken2"}.get(pyside, "shiboken6"))
    QtCore.QCoreApplication.sendPostedEvents(None, QtCore.QEvent.DeferredDelete)
    gc.collect()
    dead = [o for o in gc.get_objects() if type(o) is QtGui.QWidget and not shiboken.isValid(o)]
    # PySide6 (FreeCAD 1.1) has a form's wrapper hold the wrappers of its plain QWidget
    # children (scroll-area parts), and they die with it: one held form, not 16
    parts = {id(part) for form in dead for part in gc.get_referents(form)}
    return [", ".join(sorted(vars(o))[:3]) or "a form" for o in dead if id(o) not in parts]


def wait_until(condition, seconds=10.0):
    """Pump events until ``condition()`` is true (True) or ``seconds`` pass (False)."""
    end = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > end:
            return False
        pump(0.05)
    return True


def widgets(widget_class, name=None):
    """The application's widgets of ``widget_class`` (named ``name``).  Not the main window's
    findChildren: PySide keeps every wrapper that returns alive as long as the main window's,
    and a closed panel's form, kept past its deletion, is handed out later for a new widget
    at the same address (dead_forms)."""
    from PySide import QtGui
    found = []
    for widget in QtGui.QApplication.allWidgets():
        try:
            if isinstance(widget, widget_class) and (name is None or
                                                     widget.objectName() == name):
                found.append(widget)
        except RuntimeError:     # deleted between the listing and its name (a closing panel's)
            pass
    return found


def showing(candidates):
    """The widgets of ``candidates`` that are alive and visible.  PySide may hand back a wrapper
    whose C++ widget Qt deleted meanwhile (a closing panel's children): it is skipped."""
    alive = []
    for widget in candidates:
        try:
            if widget.isVisible():
                alive.append(widget)
        except RuntimeError:          # "Internal C++ object ... already deleted"
            pass
    return alive


def wait_visible(widget_class, name, seconds=10.0):
    """The visible widget of that class and name once it shows, or None after ``seconds``.

    A closed panel's deleteLater() waits for the event loop, which the script holds: while it
    lingers as FreeCAD's active dialog the edit waits (task_panels.edit_when_closed).  Halfway
    it is closed as the event loop would close it."""
    import FreeCADGui
    from TrussWorkbench.gui import task_panels
    for attempt in range(2):
        end = time.monotonic() + seconds / 2
        while time.monotonic() < end:
            found = showing(widgets(widget_class, name))
            if found:
                return found[0]
            pump(0.05)
        if attempt == 0 and task_panels.closing():
            FreeCADGui.Control.closeDialog()
    return None


def click_task_button(which, seconds=5.0):
    """Click Apply/OK/Cancel of the open task dialog, as a user would.  A closing dialog's
    buttons may be deleted while they are looked at: look again (up to ``seconds``)."""
    from PySide import QtGui
    end = time.monotonic() + seconds
    while True:
        try:
            for box in widgets(QtGui.QDialogButtonBox):
                button = box.button(which)
                if button is not None and button.isVisible():
                    button.click()
                    pump(0.1)
                    return True
        except RuntimeError:          # "Internal C++ object ... already deleted"
            pass
        if time.monotonic() > end:
            return False
        pump(0.05)


def report_text():
    """Everything the Report view shows."""
    import FreeCADGui
    from PySide import QtGui
    view = FreeCADGui.getMainWindow().findChild(QtGui.QTextEdit, "Report view")
    return view.toPlainText() if view is not None else ""


def console_text():
    """Everything the Python console shows (the recorded commands)."""
    import FreeCADGui
    from PySide import QtGui
    console = FreeCADGui.getMainWindow().findChild(QtGui.QPlainTextEdit, "Python console")
    return console.toPlainText() if console is not None else ""


class DialogCatcher:
    """Closes modal dialogs opened while it is armed, recording their titles and texts.

    A QTimer polls for QApplication.activeModalWidget() (a QMessageBox.exec_() blocks the
    script, but timers still fire in its event loop).
    """

    def __init__(self, interval_ms=100):
        from PySide import QtCore
        self.seen = []
        self.timer = QtCore.QTimer()
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self._close_modal)
        self.timer.start()

    def _close_modal(self):
        from PySide import QtGui
        widget = QtGui.QApplication.activeModalWidget()
        if isinstance(widget, QtGui.QMessageBox):
            self.seen.append({"title": widget.windowTitle(), "text": widget.text(),
                              "name": widget.objectName()})
            widget.done(0)

    def stop(self):
        self.timer.stop()
