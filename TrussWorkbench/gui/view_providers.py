"""View providers of the Truss objects: tree icons, colours, double-click editing.

``attach(obj)`` is the hook the App-only factories call when FreeCAD.GuiUp (docs/contracts.md,
FreeCAD objects).  The classes' module path is saved in .FCStd files: never rename one
without an alias.  Proxies are stateless (dumps returns None).

Colours: the curve network is drawn thick in orange over the grey-blue surfaces; the truss's
members take their cut-list group's colour from ``fabrication.picture.group_colours``, the
palette of the fabrication PNG, and the node spheres are dark grey.
"""

import FreeCAD
import FreeCADGui

from ..objects.base import Stateless
from .appearance import NODE_COLOUR, set_face_colours
from .resources import icon_path
from .selection import kind

SURFACE_COLOUR = (0.62, 0.74, 0.86)
EVOLVED_COLOUR = (0.45, 0.62, 0.80)
BOUNDARY_COLOUR = (0.13, 0.29, 0.53)
NETWORK_COLOUR = (0.96, 0.47, 0.0)
NETWORK_LINE_WIDTH = 4.0
BOUNDARY_LINE_WIDTH = 3.0
# a result whose recompute failed: its last Shape in a light grey, no group or band colours
# that would claim it is current (issue 24, point 8)
STALE_COLOUR = (0.78, 0.78, 0.78)


class ViewProviderTruss(Stateless):
    """Shared behaviour: icon, double-click opens the parameter panel, inputs as children."""

    icon = "TrussWorkbench"
    children = ()          # link properties whose targets the tree shows under this object

    def __init__(self, vobj):
        vobj.Proxy = self
        self.style(vobj)

    def attach(self, vobj):
        # Runs for new objects and for restored documents: the solve progress dialog is
        # wanted whichever workbench is active.
        self.Object = vobj.Object
        from . import progress
        progress.install()

    def style(self, vobj):
        """Colours and line widths of a new object (saved with the document afterwards)."""

    def getIcon(self):
        return icon_path(self.icon)

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        if obj is None:
            return []
        targets = []
        for name in self.children:
            target = getattr(obj, name, None) if name in obj.PropertiesList else None
            if isinstance(target, tuple):       # a PropertyLinkSub: (object, subelements)
                target = target[0] if target else None
            if target is not None:
                targets.append(target)
        return targets

    def doubleClicked(self, vobj):
        from .task_panels import EDITABLE_KINDS, closing, edit_when_closed, refuse_second_edit
        if kind(vobj.Object) not in EDITABLE_KINDS:
            return False
        # Checked here, before FreeCAD's setEdit closes the open panel (and with it the undo
        # transaction that its Cancel needs).
        if closing():
            edit_when_closed(vobj.Object)
        elif not refuse_second_edit(vobj.Object):
            FreeCADGui.ActiveDocument.setEdit(vobj.Object, 0)
        return True

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return None     # other modes (Transform, ...): FreeCAD's default handling
        from .task_panels import (EDITABLE_KINDS, closing, edit_when_closed, panel_for,
                                  refuse_second_edit)
        if kind(vobj.Object) not in EDITABLE_KINDS:
            return False
        if closing():                  # the last panel is not gone yet: start a moment later
            edit_when_closed(vobj.Object)
            return False
        if refuse_second_edit(vobj.Object):
            return False
        FreeCADGui.Control.showDialog(panel_for(vobj.Object))
        return True

    def unsetEdit(self, vobj, mode=0):
        if mode != 0:
            return None
        from .task_panels import cancel_open_panel
        # FreeCAD closed the edit without OK or Cancel (another edit, the document closing):
        # what the panel applied is undone, as its Cancel would.
        cancel_open_panel(vobj.Object)
        FreeCADGui.Control.closeDialog()
        return True

    def updateData(self, obj, prop):
        pass

    def onChanged(self, vobj, prop):
        pass


class ViewProviderBoundary(ViewProviderTruss):
    """The loop, and its side numbers in the 3D view (gui/side_labels.py)."""

    icon = "Truss_Boundary"

    def attach(self, vobj):
        super().attach(vobj)
        from .side_labels import update_side_labels
        _later(lambda: update_side_labels(vobj.Object))     # a restored document

    def style(self, vobj):
        _set(vobj, "LineColor", BOUNDARY_COLOUR)
        _set(vobj, "LineWidth", BOUNDARY_LINE_WIDTH)
        _set(vobj, "PointColor", NETWORK_COLOUR)

    def updateData(self, obj, prop):
        # Boundary.compute sets Shape last; an undo restores these in any order
        if prop in ("Shape", "SidePoints", "SideIndex", "SideNames"):
            from .side_labels import update_side_labels
            update_side_labels(obj)

    def onChanged(self, vobj, prop):
        if prop == "Visibility":
            from .side_labels import follow_visibility
            follow_visibility(vobj)


def _surface_style(vobj, colour):
    """A triangle mesh shown flat with its edges, lit on both sides (patches, solver results)."""
    set_face_colours(vobj, [colour])
    _set(vobj, "DisplayMode", "Flat Lines")
    _set(vobj, "Lighting", "Two side")


class ViewProviderPatch(ViewProviderTruss):
    icon = "Truss_Patch"
    children = ("Boundary",)

    def style(self, vobj):
        _surface_style(vobj, SURFACE_COLOUR)


class ViewProviderCurveNetwork(ViewProviderTruss):
    icon = "Truss_Network"

    def style(self, vobj):
        _set(vobj, "LineColor", NETWORK_COLOUR)
        _set(vobj, "LineWidth", NETWORK_LINE_WIDTH)
        _set(vobj, "PointColor", NETWORK_COLOUR)
        _set(vobj, "PointSize", NETWORK_LINE_WIDTH + 1.0)


class ViewProviderFormFinding(ViewProviderTruss):
    icon = "Truss_FormFinding"
    children = ("Patch", "Network")

    def style(self, vobj):
        _surface_style(vobj, EVOLVED_COLOUR)


class ViewProviderRemesh(ViewProviderFormFinding):
    icon = "Truss_Remesh"
    children = ("Source", "Network")


class ViewProviderEconomy(ViewProviderFormFinding):
    icon = "Truss_Economy"
    children = ("Surface",)


class ViewProviderTrussStructure(ViewProviderTruss):
    """Members coloured by cut-list group, nodes grey (the Truss Shape: members, then nodes)."""

    icon = "Truss_Truss"
    children = ("Surface",)

    def style(self, vobj):
        _set(vobj, "DisplayMode", "Shaded")

    def updateData(self, obj, prop):
        # Python's updateData runs before the C++ view rebuilds the new Shape, which draws it
        # in one colour: set the colours now (the property) and again once the event loop
        # runs (the drawing).  Undo restores a Shape through here too.
        # ErrorKind: a failed recompute keeps the last Shape, which is then shown grey
        if prop in ("Shape", "ErrorKind"):
            colour_by_group(obj)
            _later(lambda: colour_by_group(obj))


class ViewProviderStructuralCheck(ViewProviderTruss):
    """The members as lines coloured by utilisation band (analysis/outputs.py, the PNG's
    colours); the task panel shows the legend."""

    icon = "Truss_StructuralCheck"
    children = ("Truss", "Table")

    def style(self, vobj):
        _set(vobj, "LineWidth", 4.0)
        _set(vobj, "PointSize", 1.0)

    def updateData(self, obj, prop):
        if prop in ("Shape", "Utilisations", "ErrorKind"):
            colour_by_utilisation(obj)
            _later(lambda: colour_by_utilisation(obj))


def utilisation_colours(utilisations):
    """(r, g, b, 0) per member of the utilisation bands: LineColorArray's 4th component is a
    transparency in 0.20 and 1.0 alike (0 = opaque)."""
    from ..analysis.outputs import BAND_COLOURS, utilisation_band
    return [tuple(BAND_COLOURS[band]) + (0.0,) for band in utilisation_band(utilisations)]


def is_stale(obj):
    """The object's last recompute failed (its own input or one upstream): the Shape shown is
    the one of an earlier recompute, no longer what the inputs say.  A cancelled solve keeps
    its previous result on purpose and is not stale."""
    from ..objects import outcome
    return outcome.kind_of(obj) in (outcome.INPUT, outcome.UPSTREAM, outcome.INTERNAL)


def colour_by_utilisation(obj):
    vobj = getattr(obj, "ViewObject", None)
    utilisations = list(getattr(obj, "Utilisations", []))
    if vobj is None or obj.Shape.isNull() or "LineColorArray" not in vobj.PropertiesList:
        return
    edges = len(obj.Shape.Edges)
    if is_stale(obj):
        vobj.LineColorArray = [STALE_COLOUR + (0.0,)] * max(edges, 1)
    elif edges == len(utilisations):
        vobj.LineColorArray = utilisation_colours(utilisations)


VIEW_PROVIDERS = {
    "Boundary": ViewProviderBoundary,
    "Patch": ViewProviderPatch,
    "CurveNetwork": ViewProviderCurveNetwork,
    "FormFinding": ViewProviderFormFinding,
    "Remesh": ViewProviderRemesh,
    "Economy": ViewProviderEconomy,
    "Truss": ViewProviderTrussStructure,
    "StructuralCheck": ViewProviderStructuralCheck,
}


def attach(obj):
    """Give a new Truss object its view provider (the factories call this when GuiUp)."""
    cls = VIEW_PROVIDERS.get(kind(obj))
    if cls is None or getattr(obj, "ViewObject", None) is None:
        return None
    return cls(obj.ViewObject)


def install_restore_hook():
    """Have every restored Truss object pass through ``restore_when_opened`` (once; InitGui.py
    calls this when the GUI starts, before a document opens)."""
    from ..objects.base import RESTORED_HOOKS
    if restore_when_opened not in RESTORED_HOOKS:
        RESTORED_HOOKS.append(restore_when_opened)


def restore_when_opened(obj):
    """``obj`` was restored; once the document has opened (the event loop runs again: FreeCAD
    1.x restores the view providers' proxies after the App objects' onDocumentRestored, 0.20
    before), an object still without a view provider proxy was saved without the GUI: it gets
    the one a GUI command gives, with its style, its colours, and its inputs hidden as the
    command hides them.  A document saved in the GUI keeps what it saved."""
    _later(lambda: restore_missing(obj))


def restore_missing(obj):
    """Attach the view provider of ``obj`` if it has none (see ``restore_when_opened``)."""
    vobj = getattr(obj, "ViewObject", None)
    # a headless save leaves no proxy (0.20 reads it back as the int 0, 1.x as None)
    if vobj is None or isinstance(getattr(vobj, "Proxy", None), ViewProviderTruss):
        return None
    provider = attach(obj)
    if provider is None:
        return None
    if getattr(provider, "Object", None) is None:
        # FreeCAD attached the view object when it was restored (without a proxy) and does not
        # call attach for a proxy set later: the tree's children and the side labels need it
        provider.attach(vobj)
    from .commands import hide_inputs
    hide_inputs([obj])
    # The tree asks claimChildren again only when the object changes: the description set to
    # itself is such a change, and marks nothing for recompute (the touched state is kept).
    touched = "Touched" in obj.State
    obj.Label2 = obj.Label2
    if not touched:
        obj.purgeTouched()
    # updateData does not run for a Shape that was already there
    if kind(obj) == "Truss":
        colour_by_group(obj)
        _later(lambda: colour_by_group(obj))
    elif kind(obj) == "StructuralCheck":
        colour_by_utilisation(obj)
        _later(lambda: colour_by_utilisation(obj))
    return provider


def _later(function):
    from PySide import QtCore

    def guarded():
        try:
            function()
        except (ReferenceError, RuntimeError):      # the object was deleted meanwhile
            pass
    QtCore.QTimer.singleShot(0, guarded)


def _set(vobj, name, value):
    if name in vobj.PropertiesList:
        setattr(vobj, name, value)


def member_face_colours(shape, group_of_member, colours, node_colour=NODE_COLOUR):
    """Per-face colours of a Truss shape: member solids first (in member order), then nodes.

    Args:
        shape: the Truss Shape (compound of solids).
        group_of_member: (k,) group index of every member.
        colours: (g, 3 or 4) colours of the groups.

    Returns:
        list of (r, g, b) tuples, one per face of ``shape``.
    """
    group_rgb = [tuple(float(c) for c in colour[:3]) for colour in colours]
    node_rgb = tuple(float(c) for c in node_colour[:3])
    members = len(group_of_member)
    # The members of a group are copies of one prototype, the nodes of one sphere: their face
    # counts are counted once (a Face object per face cost 0.1 s for 2746 faces on 1.0).
    faces_of = {}
    colours_of_faces = []
    for index, solid in enumerate(shape.Solids):
        key = int(group_of_member[index]) if index < members else "node"
        if key not in faces_of:
            faces_of[key] = solid.countElement("Face")
        rgb = group_rgb[key] if index < members else node_rgb
        colours_of_faces.extend([rgb] * faces_of[key])
    return colours_of_faces


def colour_by_group(obj):
    """Colour the Truss's members by their cut-list group (the fabrication PNG's palette)."""
    vobj = getattr(obj, "ViewObject", None)
    shape = obj.Shape
    if vobj is None or shape.isNull() or not shape.countElement("Solid"):
        return
    if is_stale(obj):
        set_face_colours(vobj, [STALE_COLOUR])
        return
    from ..core.errors import TrussError
    from ..fabrication.picture import group_colours
    from ..objects.truss import fabrication_of
    try:
        fab = fabrication_of(obj)
    except TrussError:
        # sizes the recompute refuses (an undo restores Shape before Diameter, or a failed
        # Apply): the object's Status says why; the colours follow its next valid Shape
        return
    colours = group_colours(len(fab.groups))
    colours_of_faces = member_face_colours(shape, fab.group_of_member, colours)
    faces = shape.countElement("Face")
    if len(colours_of_faces) == faces:
        set_face_colours(vobj, colours_of_faces)
    else:
        FreeCAD.Console.PrintWarning(f"{obj.Label}: {faces} faces but "
                                     f"{len(colours_of_faces)} colours; members left "
                                     "uncoloured\n")
