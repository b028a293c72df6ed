"""Errors of Truss objects: always in the Report view, a dialog only right after creation.

The Lattice2 pattern (lattice2Executer): a user who has just clicked a command expects to hear
at once why nothing appeared, so a failed new object gets a message box; later recomputes (a
sketch edited, a property changed) only write to the Report view, where FreeCAD's recompute
already puts the exception of a failed ``execute``.
"""

import FreeCAD

from ..objects import outcome

# Tests and scripted sessions turn the dialog off; the Report view lines are always written.
SHOW_DIALOGS = True


def status_message(obj):
    """The reason an object is invalid: its ``Status`` property or FreeCAD's status string."""
    if _says_something(getattr(obj, "Status", "")):
        return outcome.reason_of(obj)       # "Error: Boundary001: open" -> "open"
    try:
        fc_status = str(obj.getStatusString() or "")
    except AttributeError:
        fc_status = ""
    if _says_something(fc_status):
        label = obj.Label + ": "
        return fc_status[len(label):] if fc_status.startswith(label) else fc_status
    return "recompute failed (see the Report view)"


def _says_something(text):
    return bool(text) and str(text).lower() not in ("valid", "ok", "touched")


def failed_objects(objects):
    """The objects of ``objects`` that are still alive and invalid after a recompute."""
    failed = []
    for obj in objects:
        try:
            if not obj.isValid():
                failed.append(obj)
        except (ReferenceError, RuntimeError):
            continue
    return failed


def report_new_objects(objects, command_name):
    """After a command created ``objects``: Report view line per failure, one dialog for all.

    Returns the list of (object, message) that failed.  A cancelled solve is a warning and
    gets no dialog: the user asked for it.
    """
    failures = [(obj, status_message(obj)) for obj in failed_objects(objects)]
    errors = []
    for obj, message in failures:
        if outcome.is_cancelled(obj):
            FreeCAD.Console.PrintWarning(f"{command_name}: {obj.Label}: {message}\n")
        else:
            FreeCAD.Console.PrintError(f"{command_name}: {obj.Label}: {message}\n")
            errors.append(f"{obj.Label}: {message}")
    if errors:
        show_error_dialog(command_name, "\n".join(errors))
    return failures


def report_exception(command_name, error):
    """A command that raised before producing objects (bad selection, bad input)."""
    message = f"{type(error).__name__}: {error}" if not str(error) else str(error)
    FreeCAD.Console.PrintError(f"{command_name}: {message}\n")
    show_error_dialog(command_name, message)


def show_error_dialog(title, message):
    from .preferences import show_dialogs
    if not SHOW_DIALOGS or not show_dialogs():      # the preference page's check box
        return
    from PySide import QtGui
    import FreeCADGui
    box = QtGui.QMessageBox(QtGui.QMessageBox.Critical, title, message,
                            QtGui.QMessageBox.Ok, FreeCADGui.getMainWindow())
    box.setObjectName("TrussErrorDialog")
    (getattr(box, "exec", None) or box.exec_)()
