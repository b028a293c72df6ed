"""A progress dialog with a Cancel button while a solve runs inside a recompute.

The objects call ``handler(obj, fraction, message)`` about every 1 % of a solve
(``objects.solving.set_progress_handler``).  It runs in the GUI thread inside the recompute, so
the handler processes Qt events itself to repaint and to see the Cancel click; Cancel calls
``objects.solving.request_cancel()``, the solver raises ``SolveCancelled`` at its next step and
the object keeps its previous result.  The dialog closes when the solve reaches 100 %, on
Cancel, or when the document's recompute ends (an error part way through), whichever is first.
"""

import time

import FreeCAD

from ..objects import outcome
from .qt_compat import translate

# A solve shorter than this never shows the dialog (QProgressDialog's minimum duration, ms).
MIN_DURATION_MS = 300
SCALE = 1000            # the dialog's maximum: fractions in 0.1 % steps
# The dialog is redrawn (and Qt's events processed, the Cancel click among them) at most this
# often: done at every step, the 100 steps of benchmarks/bench_gui.py's solve spent about 0.1 s
# in QProgressDialog.setValue and processEvents, more than the solve itself.
UPDATE_INTERVAL_S = 0.05


class SolveProgress:
    """The dialog of the solve in progress; one at a time (a recompute solves serially)."""

    current = None      # the open SolveProgress, if any

    def __init__(self, obj):
        from PySide import QtCore, QtGui
        import FreeCADGui
        self._QtGui = QtGui
        self.label = translate("Solving {}").format(obj.Label)
        self.object_name = obj.Name
        self.was_cancelled = False
        self.updates = 0            # times the dialog was redrawn and events processed
        self.shown_at = 0.0
        self.started = time.monotonic()
        self.last_fraction = 0.0
        self.dialog = QtGui.QProgressDialog(self.label, translate("Cancel"), 0, SCALE,
                                            FreeCADGui.getMainWindow())
        self.dialog.setObjectName("TrussSolveProgress")
        self.dialog.setWindowTitle(translate("Truss solve"))
        self.dialog.setWindowModality(QtCore.Qt.WindowModal)
        self.dialog.setMinimumDuration(MIN_DURATION_MS)
        self.dialog.setAutoClose(False)
        self.dialog.setAutoReset(False)
        self.dialog.canceled.connect(self._on_cancel)
        self.dialog.setValue(0)

    def update(self, fraction, message):
        self.last_fraction = float(fraction)
        now = time.monotonic()
        if now - self.started < MIN_DURATION_MS / 1000.0 and fraction < 1.0:
            # Nothing to show yet.  QProgressDialog would show itself early when its estimate
            # of the total passes MIN_DURATION_MS, a flash and a 3D redraw (~0.05 s under
            # Xvfb) for a 0.1 s solve; from here on, it shows at the first update.
            return
        if self.updates and now - self.shown_at < UPDATE_INTERVAL_S and fraction < 1.0:
            return
        self.updates += 1
        self.shown_at = now
        self.dialog.setLabelText(f"{self.label}\n{message}")
        self.dialog.setValue(int(round(SCALE * min(max(fraction, 0.0), 1.0))))
        # Until the dialog shows there is no Cancel to click: events processed then only
        # redrew the 3D view in the middle of the recompute, 0.02-0.07 s of a 0.05 s solve
        # under Xvfb (benchmarks/bench_gui.py --profile).
        if self.dialog.isVisible():
            self._QtGui.QApplication.processEvents()

    def _on_cancel(self):
        from ..objects import solving
        self.was_cancelled = True
        solving.request_cancel()
        quiet_cancel.begin(self.object_name)

    def close(self):
        if SolveProgress.current is self:
            SolveProgress.current = None
        self.dialog.canceled.disconnect(self._on_cancel)
        self.dialog.reset()
        self.dialog.hide()
        self.dialog.deleteLater()


# The last dialog closed, kept for tests and for the command that started the solve.
last = {"progress": None}


def handle_progress(obj, fraction, message):
    """The objects' progress handler: opens, advances and closes the dialog."""
    progress = SolveProgress.current
    if progress is not None and progress.object_name != obj.Name:
        close_current()
        progress = None
    if progress is None:
        progress = SolveProgress.current = SolveProgress(obj)
    progress.update(fraction, message)
    if progress.was_cancelled or fraction >= 1.0:
        close_current()


def close_current():
    progress = SolveProgress.current
    if progress is not None:
        last["progress"] = progress
        progress.close()


class QuietCancel:
    """A Cancel the user clicked is news, not an error: one calm line in the Report view.

    The object raises ``SolveCancelled`` from ``execute`` (that is what keeps it invalid, so
    the next recompute solves again), and FreeCAD prints every exception leaving an
    ``execute`` as a red traceback, then "Recompute failed! Please check report view." at the
    end of the recompute.  From the click until the cancelled object's recompute ends, errors
    are kept out of the Report view and the terminal (the Console observers' "Err" switch, as
    objects/upstream.py does for its marks); if the cancel is the only failure of the
    recompute, the closing "Recompute failed!" line is kept out too, until the event loop
    runs again.  Any other object's error is still printed.
    """

    OBSERVERS = ("Console", "ReportOutput")

    def __init__(self):
        self.object_name = None     # the object whose solve was cancelled, until it is done
        self.cancelled = set()      # names cancelled in this recompute
        self.saved = {}             # observer name -> its "Err" switch before

    def begin(self, object_name):
        self.object_name = object_name
        self.cancelled.add(object_name)
        self._errors_off()

    def object_done(self, obj):
        """The cancelled object's recompute ended: say so once, print errors again."""
        if self.object_name is None or getattr(obj, "Name", None) != self.object_name:
            return
        self.object_name = None
        self._errors_back()
        if outcome.is_cancelled(obj):
            FreeCAD.Console.PrintMessage(translate("Cancelled by the user: {} keeps its last "
                                                   "result").format(obj.Label) + "\n")

    def document_done(self, doc):
        """End of the recompute: when only cancelled solves failed, FreeCAD's "Recompute
        failed!" that follows this signal is kept out as well, until the event loop runs."""
        if self.object_name is not None:            # the object's own signal never came
            cancelled = doc.getObject(self.object_name)
            if cancelled is not None:
                self.object_done(cancelled)
            else:
                self.object_name = None
                self._errors_back()
        failed = [o for o in doc.Objects if _is_invalid(o)]
        if self.cancelled & {o.Name for o in failed} and \
                all(outcome.is_cancelled(o) for o in failed):
            from PySide import QtCore
            self._errors_off()
            QtCore.QTimer.singleShot(0, self._errors_back)
        self.cancelled = set()

    def document_starts(self):
        """A new recompute: what the last one kept out (its closing line) is printed again,
        even when no event loop ran in between (a macro recomputing twice)."""
        if self.object_name is None:
            self._errors_back()

    def _errors_off(self):
        for name in self.OBSERVERS:
            state = FreeCAD.Console.GetStatus(name, "Err")
            # already off: whoever turned it off (a task panel's Apply) turns it on again;
            # saving "off" here would keep errors out for good once that is done
            if state and name not in self.saved:
                self.saved[name] = True
                FreeCAD.Console.SetStatus(name, "Err", False)

    def _errors_back(self):
        saved, self.saved = self.saved, {}
        for name, state in saved.items():
            FreeCAD.Console.SetStatus(name, "Err", state)


def _is_invalid(obj):
    try:
        return not obj.isValid()
    except (ReferenceError, RuntimeError):
        return False


quiet_cancel = QuietCancel()


class _RecomputeObserver:
    """Closes a dialog left open by a solve that stopped early (a tolerance reached, an
    error part way through), whether the document or the object alone was recomputed; tells
    ``quiet_cancel`` where the recompute is."""

    def slotRecomputedObject(self, obj):
        progress = SolveProgress.current
        if progress is not None and getattr(obj, "Name", None) == progress.object_name:
            close_current()
        quiet_cancel.object_done(obj)

    def slotRecomputedDocument(self, doc):
        close_current()
        quiet_cancel.document_done(doc)

    def slotBeforeRecomputeDocument(self, doc):
        quiet_cancel.document_starts()


_installed = {"observer": None}


def install():
    """Route the objects' progress to the dialog (idempotent; GUI sessions only)."""
    from ..objects import solving
    solving.set_progress_handler(handle_progress)
    if _installed["observer"] is None:
        _installed["observer"] = _RecomputeObserver()
        FreeCAD.addDocumentObserver(_installed["observer"])
    return True
