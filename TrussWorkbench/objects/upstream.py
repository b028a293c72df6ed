"""Results whose input failed are marked, not left looking valid (App only: no GUI).

FreeCAD's recompute leaves out every object that depends on one that failed: a Patch, its
FormFinding and its Truss keep Status "OK" and their old result although their Boundary is
broken.  After each document recompute, ``UpstreamObserver`` recomputes, in dependency order,
each of our objects that is still valid but links an invalid object; ``require_link`` then
raises ``UpstreamFailed``, so the object turns invalid (FreeCAD's error mark in the tree) and
its Status names the input that failed first:
``Failed upstream: Boundary: the loop does not close ...``.  Fixing the input and recomputing
brings the chain back (the solver does not rerun when its inputs are unchanged).
"""

import FreeCAD

from ..core.errors import TrussError
from . import outcome
from .outcome import UPSTREAM_PREFIX


class UpstreamFailed(TrussError):
    """An input of the object is invalid; the message ("Failed upstream: <label>: <reason>")
    names the first failed input.  It is also FreeCAD's status string, the tree's tooltip."""

    def __init__(self, root):
        super().__init__(UPSTREAM_PREFIX + root)


def root_failure(target):
    """"<label>: <reason>" of the input where the failure started, seen from ``target``."""
    if outcome.kind_of(target) == outcome.UPSTREAM:      # its input's failure, named already
        return outcome.message_of(target)[len(UPSTREAM_PREFIX):]
    return f"{target.Label}: {outcome.reason_of(target) or 'recompute failed'}"


def _is_ours(obj):
    # base.BaseProxy sets the marker; checking it keeps this module free of base (which
    # imports this one)
    return getattr(getattr(obj, "Proxy", None), "is_truss_proxy", False) is True


def _has_invalid_input(obj):
    """An input failed.  A cancelled solve does not count: it keeps the result that ``obj``
    was made from."""
    for target in obj.OutList:
        try:
            if not target.isValid() and not outcome.is_cancelled(target):
                return True
        except (ReferenceError, RuntimeError):
            continue
    return False


def mark_stale(doc):
    """Recompute each of our objects that is valid but has an invalid input, pass after pass
    until none is left (each pass marks the next link of the chain).  Returns the names
    marked."""
    marked = []
    for _ in range(len(doc.Objects)):
        found = []
        for obj in doc.Objects:
            try:
                if _is_ours(obj) and obj.isValid() and _has_invalid_input(obj):
                    found.append(obj)
            except (ReferenceError, RuntimeError):
                continue
        if not found:
            break
        saved = _errors_off()
        try:
            for obj in found:
                obj.recompute()
                marked.append(obj.Name)
        finally:
            _errors_back(saved)
    return marked


# FreeCAD prints the traceback of every failed execute; the failed input has printed its error
# once, so the marks (each saying the same in its Status) stay out of the Report view.
CONSOLE_OBSERVERS = ("Console", "ReportOutput")


class ErrorsQuiet:
    """``with ErrorsQuiet():`` keeps errors out of the Report view and the terminal (a task
    panel's recompute, whose errors the panel prints itself, once: FreeCAD 1.0 and 1.1 print
    each failed object's error again while the recompute ends)."""

    def __enter__(self):
        errors_back()       # a pending quiet would have "off" saved as the state to restore
        self.saved = _errors_off()
        return self

    def __exit__(self, *exc_info):
        errors_back()       # an input error's quiet begun inside holds the "off" it found
        _errors_back(self.saved)
        return False


def _errors_off():
    saved = {}
    for name in CONSOLE_OBSERVERS:
        state = FreeCAD.Console.GetStatus(name, "Err")
        if state is not None:
            saved[name] = bool(state)
            FreeCAD.Console.SetStatus(name, "Err", False)
    return saved


def _errors_back(saved):
    for name, state in saved.items():
        FreeCAD.Console.SetStatus(name, "Err", state)


# Bad input is not a bug: base.execute prints its one line, then raises so that FreeCAD marks the
# object invalid, and FreeCAD would print that exception's traceback too.  From the raise until
# the object's recompute ends errors stay out of the Report view and the terminal.  FreeCAD
# signals the end of obj.recompute() with slotRecomputedObject, but of a failed object in a
# document recompute only with slotRecomputedDocument; the next of our objects to execute
# turns errors back on as well, so that its own errors are printed.
_quiet = {"saved": None}


def quiet_until_recomputed():
    if _quiet["saved"] is None:
        _quiet["saved"] = _errors_off()


def errors_back():
    saved, _quiet["saved"] = _quiet["saved"], None
    if saved:
        _errors_back(saved)


class UpstreamObserver:
    """Runs ``mark_stale`` after each document recompute (not re-entrant); ends the quiet of an
    input error (``quiet_until_recomputed``)."""

    def __init__(self):
        self.busy = False

    def slotRecomputedObject(self, obj):
        errors_back()

    def slotRecomputedDocument(self, doc):
        errors_back()
        if self.busy:
            return
        self.busy = True
        try:
            mark_stale(doc)
        finally:
            self.busy = False


_installed = {"observer": None}


def install():
    """Add the observer once per session (new objects and restored documents call this)."""
    if _installed["observer"] is None:
        _installed["observer"] = UpstreamObserver()
        FreeCAD.addDocumentObserver(_installed["observer"])
    return _installed["observer"]
