"""Panel Cancel without redrawing the truss from an unshared copy (FreeCAD 0.20).

A Truss Shape's members share their group prototype's topology, so OCC meshes one tube per
group (fabrication/solids.py).  FreeCAD 0.20's undo keeps a deep copy of a changed Shape that
shares nothing: aborting a panel's transaction made the Part view mesh all 629 members of
benchmarks/bench_gui.py's truss one by one, 1.5-2.7 s of the Cancel.  So a visible Truss is
hidden while the undo restores it (a hidden Part view defers its drawing), its shared shape is
rebuilt from the restored inputs (the same tables, so the same geometry), and it is shown again.

Hiding is a view property change, which the transaction would record and undo first: the
transaction is committed, then undone with the truss hidden; the Redo entry this leaves is
dropped the way a new edit drops it (a tiny edit in a transaction that is aborted), so the
undo and redo lists end as an abort leaves them.
"""

from .selection import kind


def abort_keeping_shared_shapes(doc, undo_names_before):
    """``doc.abortTransaction()``, with every visible Truss restored as a shared shape.
    ``undo_names_before``: ``doc.UndoNames`` before the transaction was opened."""
    trusses = [obj for obj in doc.Objects if kind(obj) == "Truss" and
               getattr(obj, "ViewObject", None) is not None and obj.ViewObject.Visibility]
    # Only a transaction that recorded something is committed and undone: FreeCAD lists a
    # transaction in UndoNames from its first change on (0.20 has no hasPendingTransaction);
    # one that recorded nothing has no entry, and undo() would undo the user's last edit.
    if not trusses or list(doc.UndoNames) == list(undo_names_before):
        doc.abortTransaction()
        return
    # With the undo list full, the commit below would push its oldest entry off: abort plainly
    # (the truss is then drawn from the unshared copy, slower, but none of the user's undo
    # steps is lost).
    if len(undo_names_before) >= undo_limit():
        doc.abortTransaction()
        return
    doc.commitTransaction()
    for obj in trusses:
        obj.ViewObject.Visibility = False
    try:
        doc.undo()
        for obj in trusses:
            if not shares_prototypes(obj):
                _rebuild(obj)
    finally:
        for obj in trusses:
            obj.ViewObject.Visibility = True
        _drop_redo(doc, trusses[0])


def undo_limit():
    """How many undo steps a document keeps: FreeCAD's GUI sets each document's limit from
    this preference (Preferences > General > Document, "Maximum Undo/Redo steps")."""
    import FreeCAD
    return FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Document").GetInt("MaxUndoSize",
                                                                                 20)


def shares_prototypes(obj):
    """True when the Truss Shape's members (or nodes) share a prototype's topology."""
    solids = obj.Shape.Solids
    members = int(getattr(obj, "MemberCount", 0))
    if len(solids) < 2:
        return True
    first_node = members if members < len(solids) else None
    if any(solid.isPartner(solids[0]) for solid in solids[1:members]):
        return True
    return first_node is not None and any(solid.isPartner(solids[first_node])
                                          for solid in solids[first_node + 1:])


def _rebuild(obj):
    from ..core.errors import TrussError
    from ..objects.truss import build_truss_shape, fabrication_of
    try:
        shape = build_truss_shape(fabrication_of(obj), nodes=bool(obj.Nodes))
    except (TrussError, ValueError):        # inputs not computed: keep the restored copy
        return
    obj.Shape = shape
    obj.purgeTouched()


def _drop_redo(doc, obj):
    """A new transaction's first change empties the Redo list; aborting it undoes the change.
    The change is to Status (a result: it neither touches the object nor relabels
    expressions, as a Label would)."""
    status = obj.Status
    doc.openTransaction("Truss: drop redo")
    obj.Status = status + " "
    obj.Status = status
    doc.abortTransaction()
