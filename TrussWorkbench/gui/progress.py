"""A progress dialog with a Cancel button while a solve runs inside a recompute.

The objects call ``handler(obj, fraction, message)`` about every 1 % of a solve
(``objects.solving.set_progress_handler``).  It runs in the GUI thread inside the recompute, so
the handler processes Qt events itself to repaint and to see the Cancel click; Cancel calls
``objects.solving.request_cancel()``, the solver raises ``SolveCancelled`` at its next step and
the object keeps its previous result.  The dialog closes when the solve reaches 100 %, on
Cancel, or when the document's recompute ends (an error part way through), whichever is first.
"""

import FreeCAD

# A solve shorter than this never shows the dialog (QProgressDialog's minimum duration, ms).
MIN_DURATION_MS = 300
SCALE = 1000            # the dialog's maximum: fractions in 0.1 % steps


class SolveProgress:
    """The dialog of the solve in progress; one at a time (a recompute solves serially)."""

    current = None      # the open SolveProgress, if any

    def __init__(self, obj):
        from PySide import QtCore, QtGui
        import FreeCADGui
        self._QtGui = QtGui
        self.label = f"Solving {obj.Label}"
        self.object_name = obj.Name
        self.was_cancelled = False
        self.updates = 0
        self.last_fraction = 0.0
        self.dialog = QtGui.QProgressDialog(self.label, "Cancel", 0, SCALE,
                                            FreeCADGui.getMainWindow())
        self.dialog.setObjectName("TrussSolveProgress")
        self.dialog.setWindowTitle("Truss solve")
        self.dialog.setWindowModality(QtCore.Qt.WindowModal)
        self.dialog.setMinimumDuration(MIN_DURATION_MS)
        self.dialog.setAutoClose(False)
        self.dialog.setAutoReset(False)
        self.dialog.canceled.connect(self._on_cancel)
        self.dialog.setValue(0)

    def update(self, fraction, message):
        self.updates += 1
        self.last_fraction = float(fraction)
        self.dialog.setLabelText(f"{self.label}\n{message}")
        self.dialog.setValue(int(round(SCALE * min(max(fraction, 0.0), 1.0))))
        self._QtGui.QApplication.processEvents()

    def _on_cancel(self):
        from ..objects import solving
        self.was_cancelled = True
        solving.request_cancel()
        FreeCAD.Console.PrintWarning(f"{self.label}: cancel requested\n")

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


class _RecomputeObserver:
    """Closes a dialog left open by a solve that stopped early (a tolerance reached, an
    error part way through), whether the document or the object alone was recomputed."""

    def slotRecomputedObject(self, obj):
        progress = SolveProgress.current
        if progress is not None and getattr(obj, "Name", None) == progress.object_name:
            close_current()

    def slotRecomputedDocument(self, doc):
        close_current()


_installed = {"observer": None}


def install():
    """Route the objects' progress to the dialog (idempotent; GUI sessions only)."""
    from ..objects import solving
    solving.set_progress_handler(handle_progress)
    if _installed["observer"] is None:
        _installed["observer"] = _RecomputeObserver()
        FreeCAD.addDocumentObserver(_installed["observer"])
    return True
