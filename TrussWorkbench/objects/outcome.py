"""What an object's last recompute came to, as data.

``objects.base.BaseProxy.execute`` writes two properties: ``Status``, the line a person reads
("OK: ...", "Error: Boundary: ...", "Cancelled: ...", "Failed upstream: ..."), and the hidden
``ErrorKind``, one of ``KINDS``.  Code that must know what happened asks ``kind_of`` and
``is_cancelled``; code that tells a person asks ``message_of``.  Nothing reads the kind back
out of the Status text, except ``legacy_kind`` for a document saved before ErrorKind existed.

No FreeCAD import: the objects, the document run and the GUI all read it.
"""

from __future__ import annotations

from typing import Any

NONE, INPUT, UPSTREAM, CANCELLED, INTERNAL = "", "input", "upstream", "cancelled", "internal"
KINDS = (NONE, INPUT, UPSTREAM, CANCELLED, INTERNAL)

# How each kind's Status line starts (the Status is for people; these make it)
ERROR_PREFIX = "Error: "
CANCELLED_PREFIX = "Cancelled: "
UPSTREAM_PREFIX = "Failed upstream: "


def kind_of(obj: Any) -> str:
    """The ErrorKind of ``obj`` (one of ``KINDS``), ``NONE`` for an object without one."""
    kind = getattr(obj, "ErrorKind", NONE) or NONE
    return kind if kind in KINDS else INTERNAL


def is_cancelled(obj: Any) -> bool:
    """The last solve of ``obj`` was cancelled: it keeps the result it had."""
    return kind_of(obj) == CANCELLED


def message_of(obj: Any) -> str:
    """The Status of ``obj`` without the "Error: " that marks it in the tree's tooltip."""
    status = str(getattr(obj, "Status", "") or "")
    return status[len(ERROR_PREFIX):] if status.startswith(ERROR_PREFIX) else status


def reason_of(obj: Any) -> str:
    """Why ``obj`` failed, for a sentence that names it already: ``message_of`` without the
    leading "<Label>: " ("Error: Boundary: the loop is open" -> "the loop is open")."""
    message = message_of(obj)
    label = str(getattr(obj, "Label", "") or "")
    return message[len(label) + 2:] if label and message.startswith(label + ": ") else message


def legacy_kind(status: str) -> str:
    """The ErrorKind of an object restored from a document saved before the property existed,
    read from its Status once (the migration of ``BaseProxy.onDocumentRestored``)."""
    if status.startswith(CANCELLED_PREFIX):
        return CANCELLED
    if status.startswith(UPSTREAM_PREFIX):
        return UPSTREAM
    if status.startswith(ERROR_PREFIX):
        return INPUT
    return NONE
