"""A progress dialog with a Cancel button while a solve runs in a recompute.

The solver calls ``progress(step, steps, info)`` about every 1 % and polls ``cancel()`` every
step (docs/contracts.md, Solver).  Both run in the GUI thread inside the recompute, so the dialog
processes Qt events itself (throttled, so that polling costs nothing) to repaint and to see the
Cancel click; a cancel makes the solver raise ``SolveCancelled``.
"""

import time

# Seconds between two event-processing passes while the solver polls ``cancel()``.
EVENT_INTERVAL = 0.05
# A solve shorter than this never shows the dialog (QProgressDialog's minimum duration, ms).
MIN_DURATION_MS = 400


class SolveProgress:
    """One solve's dialog: ``progress`` and ``cancel`` are the solver's callbacks.

    Attributes ``last_step``, ``steps`` and ``was_cancelled`` are kept for tests and messages.
    """

    def __init__(self, label, steps=100, parent=None):
        from PySide import QtCore, QtGui
        import FreeCADGui
        self._QtGui = QtGui
        self.steps = max(int(steps), 1)
        self.last_step = 0
        self.was_cancelled = False
        self._last_events = 0.0
        self.dialog = QtGui.QProgressDialog(label, "Cancel", 0, self.steps,
                                            parent or FreeCADGui.getMainWindow())
        self.dialog.setObjectName("TrussSolveProgress")
        self.dialog.setWindowTitle("Truss solve")
        self.dialog.setWindowModality(QtCore.Qt.WindowModal)
        self.dialog.setMinimumDuration(MIN_DURATION_MS)
        self.dialog.setAutoClose(False)
        self.dialog.setAutoReset(False)
        self.dialog.setValue(0)

    def progress(self, step, steps, info=None):
        if steps and int(steps) != self.steps:
            self.steps = max(int(steps), 1)
            self.dialog.setMaximum(self.steps)
        self.last_step = int(step)
        self.dialog.setValue(min(self.last_step, self.steps))
        if info:
            text = ", ".join(f"{key} {value:.3g}" for key, value in info.items()
                             if isinstance(value, (int, float)))
            if text:
                self.dialog.setLabelText(f"{self._label()}\nstep {step}/{steps}: {text}")
        self._process_events(force=True)

    def cancel(self):
        self._process_events()
        if self.dialog.wasCanceled():
            self.was_cancelled = True
        return self.was_cancelled

    def close(self):
        self.dialog.reset()
        self.dialog.hide()
        self.dialog.deleteLater()

    def _label(self):
        return self.dialog.labelText().split("\n")[0]

    def _process_events(self, force=False):
        now = time.monotonic()
        if force or now - self._last_events >= EVENT_INTERVAL:
            self._last_events = now
            self._QtGui.QApplication.processEvents()


def start_solve(label, steps):
    """The factory the objects' progress hook calls when a solve starts in the GUI."""
    return SolveProgress(label, steps)


def install():
    """Register ``start_solve`` with the form-finding objects (idempotent)."""
    try:
        from ..objects import form_finding
    except ImportError:
        return False
    hook = getattr(form_finding, "set_progress_factory", None)
    if hook is None:
        return False
    hook(start_solve)
    return True
