"""One listener interface for the solves of the document objects (objects/solving.py
SolveListener: progress, cancel, results) and the failure kind stored as data (ErrorKind),
which `run` reads instead of parsing the Status text."""

import pytest

import TrussWorkbench as tw
from TrussWorkbench.objects import solving

SQUARE = [(0, 0, 0), (1000, 0, 0), (1000, 1000, 300), (0, 1000, 0)]


def chain(doc, steps=20):
    sides = [[list(a), list(b)] for a, b in zip(SQUARE, SQUARE[1:] + SQUARE[:1])]
    boundary = tw.make_boundary(doc, sides)
    patch = tw.make_patch(boundary, divisions=(4, 4))
    network = tw.make_network(patch)
    surface = tw.make_form_finding(patch, network, mode="uniform", omega=100, steps=steps)
    return boundary, patch, surface, tw.make_truss(surface)


class Recorder(solving.SolveListener):
    def __init__(self, cancel_at=None):
        self.fractions, self.results, self.cancel_at = [], [], cancel_at

    def progress(self, obj, fraction, message):
        self.fractions.append((obj.Name, fraction))

    def cancelled(self):
        return self.cancel_at is not None and len(self.fractions) >= self.cancel_at

    def finished(self, obj, result):
        self.results.append((obj.Name, result.steps))


def test_listener_hears_progress_and_each_result(doc):
    _, _, surface, truss = chain(doc)
    before = solving.set_listener(None)
    with solving.listening(Recorder()) as recorder:
        doc.recompute()
    assert solving.set_listener(before) is not recorder        # restored after the block
    assert surface.isValid() and truss.isValid(), surface.Status
    assert recorder.results == [(surface.Name, surface.StepsTaken)]
    fractions = [f for name, f in recorder.fractions if name == surface.Name]
    assert fractions and fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
    assert surface.ErrorKind == "" and truss.ErrorKind == ""


def test_listener_cancels_and_the_kind_is_data(doc):
    boundary, patch, surface, truss = chain(doc, steps=200)
    with solving.listening(Recorder(cancel_at=3)) as recorder:
        doc.recompute()
    assert surface.Status.startswith("Cancelled") and surface.ErrorKind == "cancelled"
    assert recorder.results == []                       # no result from a cancelled solve
    with solving.listening(Recorder()):
        doc.recompute()
    assert [o.ErrorKind for o in (boundary, patch, surface, truss)] == [""] * 4, truss.Status
    # bad input: a family the grid does not have; what depends on it fails upstream
    network = surface.Network
    network.Families = ["rows", "meridians"]
    doc.recompute()
    assert not network.isValid() and network.ErrorKind == "input", network.Status
    assert surface.ErrorKind == "upstream" and surface.Status.startswith("Failed upstream")
    network.Families = ["rows", "columns", "boundary"]
    doc.recompute()
    assert [o.ErrorKind for o in (boundary, patch, network, surface, truss)] == [""] * 5


def test_an_internal_error_is_kind_internal(doc, monkeypatch):
    from TrussWorkbench.core.solvers import flow
    _, _, surface, _ = chain(doc)

    def broken(self):
        raise ZeroDivisionError("a bug")
    monkeypatch.setattr(flow.FlowSolver, "step", broken)
    doc.recompute()
    assert surface.ErrorKind == "internal"
    assert surface.Status.startswith("Error: ZeroDivisionError")
