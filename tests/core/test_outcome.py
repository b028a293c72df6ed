"""objects.outcome: the kind of an object's last recompute as data, and the Status text a
person reads (no FreeCAD needed: the module imports nothing)."""

from types import SimpleNamespace

import pytest

from TrussWorkbench.objects import outcome


@pytest.mark.parametrize("status, kind", [
    ("OK: 4 sides", outcome.NONE),
    ("Not computed yet: recompute the document", outcome.NONE),
    ("Error: Patch: DivisionsU = 0 must be from 1 to 400", outcome.INPUT),
    ("Cancelled: by the user; the previous result is kept", outcome.CANCELLED),
    ("Failed upstream: Boundary: the loop does not close", outcome.UPSTREAM),
    ("", outcome.NONE),
])
def test_a_saved_status_gives_the_kind_once(status, kind):
    assert outcome.legacy_kind(status) == kind


def test_the_kind_is_read_from_the_property_not_the_text():
    # the text says cancelled, the data says input: the data wins
    obj = SimpleNamespace(Status="Cancelled: x", ErrorKind="input")
    assert outcome.kind_of(obj) == "input" and not outcome.is_cancelled(obj)
    assert outcome.is_cancelled(SimpleNamespace(Status="Error: y", ErrorKind="cancelled"))
    # an object that is not ours has no ErrorKind; an unknown value is an internal error
    assert outcome.kind_of(SimpleNamespace(Status="Cancelled")) == outcome.NONE
    assert outcome.kind_of(SimpleNamespace(ErrorKind="bogus")) == outcome.INTERNAL


def test_the_message_drops_only_the_error_mark():
    assert outcome.message_of(SimpleNamespace(Status="Error: Patch: too fine")) == \
        "Patch: too fine"
    assert outcome.message_of(SimpleNamespace(Status="Failed upstream: B: open")) == \
        "Failed upstream: B: open"
    assert outcome.message_of(SimpleNamespace()) == ""


def test_every_kind_is_distinct_and_the_prefixes_end_in_a_space():
    assert len(set(outcome.KINDS)) == len(outcome.KINDS) == 5
    assert all(p.endswith(": ") for p in (outcome.ERROR_PREFIX, outcome.CANCELLED_PREFIX,
                                          outcome.UPSTREAM_PREFIX))


def test_the_reason_drops_the_error_mark_and_the_objects_own_label():
    failed = SimpleNamespace(Label="Boundary001", Status="Error: Boundary001: the loop is open")
    assert outcome.reason_of(failed) == "the loop is open"
    # another object's label stays: it says where the failure came from
    other = SimpleNamespace(Label="Patch", Status="Error: Boundary: the loop is open")
    assert outcome.reason_of(other) == "Boundary: the loop is open"
