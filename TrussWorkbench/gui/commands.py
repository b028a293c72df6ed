"""The Truss_* commands, declared in one table (the freecad.gears pattern).

Every command that changes the document runs its ``make_*`` call through
``FreeCADGui.doCommand`` so that the Python console and a recording macro show exactly the
scripting API call (``tw.make_patch(...)``), inside an undo transaction, followed by a
recompute.  A command is active only when its input is selected.
"""

import FreeCAD
import FreeCADGui
from FreeCAD import Qt

QT_TRANSLATE_NOOP = Qt.QT_TRANSLATE_NOOP

from ..core.catalog import PATTERNS
from . import reporting
from .qt_compat import translate
from .resources import icon_path
from .selection import (boundary_inputs, form_finding_inputs, kind, ref, remesh_source,
                        selected, single_of_kind, surface_of)


class TrussCommand:
    """One Truss_* command: resources, IsActive from the selection, Activated as a macro."""

    def __init__(self, name, menu, tooltip, inputs, macro, icon=None, accel=None,
                 transaction=True, needs_valid_inputs=True):
        self.name = name
        self.menu = menu
        self.tooltip = tooltip
        self.inputs = inputs      # selection -> inputs (anything truthy) or None when inactive
        self.macro = macro        # inputs -> list of Python lines for doCommand
        self.icon = icon or name
        self.accel = accel
        self.transaction = transaction    # False: the command does not change the document
        # False: the command is how a failed input is fixed (Edit parameters)
        self.needs_valid_inputs = needs_valid_inputs

    def GetResources(self):
        # FreeCAD translates MenuText and ToolTip in the command's context (its name); the
        # table's strings are marked for lupdate with QT_TRANSLATE_NOOP below.
        # (no "WhatsThis": FreeCAD 0.20 prints it in the tool tip as the command's name;
        # install_whats_this gives the actions their What's This text instead)
        resources = {"Pixmap": icon_path(self.icon),
                     "MenuText": QT_TRANSLATE_NOOP(self.name, self.menu),
                     "ToolTip": QT_TRANSLATE_NOOP(self.name, self.tooltip)}
        if self.accel:
            resources["Accel"] = self.accel
        return resources

    def IsActive(self):
        if FreeCAD.ActiveDocument is None:
            return False
        try:
            inputs = self.inputs(selected())
            failed = failed_inputs(inputs) if inputs and self.needs_valid_inputs else []
            explain_inactive(self, failed)    # also gives the tool tip back once deselected
            return bool(inputs) and not failed
        except Exception:  # IsActive runs on every GUI refresh: never let it raise
            return False

    def Activated(self):
        run_command(self, self.inputs(selected()))


def failed_inputs(inputs):
    """The document objects among a command's ``inputs`` (an object, a pair, a list of
    (object, subelements)) whose last recompute failed: a command on them would only make
    another failing object, with its own error dialog (issue 24, point 8)."""
    failed, pending = [], [inputs]
    while pending:
        item = pending.pop()
        if isinstance(item, (list, tuple)):
            pending.extend(item)
        elif hasattr(item, "isValid") and not item.isValid():
            failed.append(item)
    return failed


# the tool tip FreeCAD gave each command action, given back once the input is fixed; and the
# actions of each command (IsActive runs on every GUI refresh: the window is searched once)
_own_tooltips = {}
_actions = {}


def explain_inactive(command, failed):
    """Say in the command's tool tip why it is greyed out (its failed input and the reason),
    or give the tool tip back once the input is fixed.  Checked on every call: FreeCAD 1.1
    sets an action's tool tip again by itself."""
    reason = "; ".join(f"{obj.Label}: {reporting.status_message(obj)}" for obj in failed)
    own = translate(command.tooltip, command.name)
    why = translate("{}\n\nUnavailable until the input is fixed and recomputed: "
                    "{}").format(own, reason) if reason else ""
    for action in command_actions(command.name):
        key = (command.name, id(action))
        if why and action.toolTip() != why:
            _own_tooltips.setdefault(key, action.toolTip())
            action.setToolTip(why)
            action.setStatusTip(why)
        elif not why and key in _own_tooltips:
            action.setToolTip(_own_tooltips.pop(key))
            action.setStatusTip(own)


def command_actions(name):
    """The QActions (toolbar button, menu entry) of the command ``name``."""
    cached = _actions.get(name)
    if cached:
        try:
            if all(action.objectName() == name for action in cached):
                return cached
        except RuntimeError:             # deleted meanwhile: search again
            pass
    from PySide import QtGui
    actions = []
    for action in FreeCADGui.getMainWindow().findChildren(QtGui.QAction):
        try:
            if action.objectName() == name:
                actions.append(action)
        except RuntimeError:             # deleted meanwhile
            pass
    if actions:
        _actions[name] = actions
    return actions


def run_command(command, inputs):
    """Run ``command``'s macro lines in one undo transaction; report failures.

    Returns the objects the command created (they end up selected).
    """
    from ..core.errors import TrussError
    doc = FreeCAD.ActiveDocument
    if doc is None or not inputs:
        return []
    try:
        lines = command.macro(inputs)
    except TrussError as error:          # refused before anything happened (an export's check)
        reporting.report_exception(command.name, error)
        return []
    if not lines:           # a file dialog cancelled
        return []
    before = {obj.Name for obj in doc.Objects}
    if command.transaction:
        # the Undo menu shows it: in the command's context, as FreeCAD translates its menu
        doc.openTransaction(translate(command.menu, command.name))
    try:
        FreeCADGui.doCommand("import TrussWorkbench as tw")
        for line in lines:
            FreeCADGui.doCommand(line)
    except Exception as error:
        if command.transaction:
            doc.abortTransaction()
        reporting.report_exception(command.name, error)
        return []
    if command.transaction:
        doc.commitTransaction()
    created = [obj for obj in doc.Objects if obj.Name not in before]
    failures = reporting.report_new_objects(created, command.name)
    if not failures:
        hide_inputs(created)
    if created:
        # the Truss, not the cut-list sheet made with it
        ours = [obj for obj in created if kind(obj)] or created
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(ours[-1])
    return created


# A new result covers what it was made from: show the result, hide those inputs.
HIDDEN_INPUTS = {"FormFinding": ("Patch", "Network"), "Remesh": ("Source",),
                 "Truss": ("Surface",), "StructuralCheck": ("Truss",)}


def hide_inputs(created):
    for obj in created:
        for name in HIDDEN_INPUTS.get(kind(obj), ()):
            target = getattr(obj, name, None)
            if isinstance(target, tuple):       # a PropertyLinkSub: (object, subelements)
                target = target[0] if target else None
            if target is not None and getattr(target, "ViewObject", None) is not None:
                target.ViewObject.Visibility = False


# --- macros: each returns the console lines of one command ---------------------------------

RECOMPUTE = "FreeCAD.ActiveDocument.recompute()"


def _boundary_macro(items):
    args = ", ".join(f"({ref(obj)}, {list(subs)!r})" if subs else ref(obj) for obj, subs in items)
    return [f"tw.make_boundary(FreeCAD.ActiveDocument, [{args}])", RECOMPUTE]


def _patch_macro(boundary):
    if getattr(boundary, "Topology", "disk") == "disk" and getattr(boundary, "SideCount", 4) \
            not in (0, 4):
        # a disk of 3 or 5 to 8 sides is laid out by member length: about 40 along the loop
        spacing = float(f"{boundary.BoundaryLength.Value / 40.0:.2g}")
        return [f"tw.make_patch({ref(boundary)}, pattern='diamond', spacing={spacing!r})",
                RECOMPUTE]
    return [f"tw.make_patch({ref(boundary)})", RECOMPUTE]


def _network_macro(patch):
    families = list(PATTERNS[patch.Pattern].default_families)
    return [f"tw.make_network({ref(patch)}, families={families!r})", RECOMPUTE]


def _preferred(arguments):
    """", name=value, ..." of the preference defaults (gui/preferences.py) for a macro line."""
    return "".join(f", {name}={value!r}" for name, value in arguments.items())


def _form_finding_macro(pair):
    from .preferences import solver_arguments
    patch, network = pair
    extra = _preferred(solver_arguments())
    if network is None:
        return [f"tw.make_form_finding({ref(patch)}{extra})", RECOMPUTE]
    return [f"tw.make_form_finding({ref(patch)}, {ref(network)}{extra})", RECOMPUTE]


def _remesh_macro(source):
    from .preferences import solver_arguments
    return [f"tw.make_remesh({ref(source)}{_preferred(solver_arguments())})", RECOMPUTE]


def _truss_macro(surface):
    from .preferences import truss_arguments
    return [f"tw.make_truss({ref(surface)}{_preferred(truss_arguments())})", RECOMPUTE]


def _economy_macro(surface):
    """The Economy on ``surface``; a Truss already on it may move onto the Economy (asked):
    its cut list then shows the step's groups, in the step's window (tw.follow_economy)."""
    lines = [f"economy = tw.make_economy({ref(surface)})"]
    trusses = [o for o in surface.InList if kind(o) == "Truss" and o.Surface == surface]
    if trusses and ask_move_trusses(trusses, surface):
        lines += [f"tw.follow_economy({ref(truss)}, economy)" for truss in trusses]
    return lines + [RECOMPUTE]


def ask_move_trusses(trusses, surface):
    """True when the user moves ``trusses`` onto the new Economy (tests replace this)."""
    from PySide import QtGui
    names = ", ".join(truss.Label for truss in trusses)
    answer = QtGui.QMessageBox.question(
        FreeCADGui.getMainWindow(), translate("Economy"),
        translate("Move {} from {} onto the Economy? Its cut list then shows the economy's "
                  "groups.").format(names, surface.Label),
        QtGui.QMessageBox.Yes | QtGui.QMessageBox.No, QtGui.QMessageBox.Yes)
    return answer == QtGui.QMessageBox.Yes


def _structural_check_macro(truss):
    return [f"tw.make_structural_check({ref(truss)})", RECOMPUTE]


def _valid_check(selection):
    """The selected StructuralCheck, or with nothing selected the document's only one, when
    it has results (Send to FEM)."""
    check = single_of_kind(selection, "StructuralCheck")
    if check is None and not selection and FreeCAD.ActiveDocument is not None:
        checks = [obj for obj in FreeCAD.ActiveDocument.Objects
                  if kind(obj) == "StructuralCheck"]
        check = checks[0] if len(checks) == 1 else None
    if check is None or not check.isValid() or "Invalid" in check.State \
            or not check.AxialForces:
        return None
    return check


def _send_to_fem_macro(check):
    """The Analysis, made the FEM workbench's active one (its solver dialog then runs it)."""
    return [f"analysis = tw.make_fem_analysis({ref(check)})", "import FemGui",
            "FemGui.setActiveAnalysis(analysis)", RECOMPUTE]


# The export dialogs: (title, default name's ending, file filter); ask_save_path translates the
# title and filter in the "Truss" context.
EXPORT_DIALOGS = {
    "export_step": (QT_TRANSLATE_NOOP("Truss", "Export truss to STEP"), ".step",
                    QT_TRANSLATE_NOOP("Truss", "STEP (*.step *.stp)")),
    "export_ifc": (QT_TRANSLATE_NOOP("Truss", "Export truss to IFC"), ".ifc",
                   QT_TRANSLATE_NOOP("Truss", "IFC (*.ifc)")),
    "export_cutlist": (QT_TRANSLATE_NOOP("Truss", "Export cut list"), "-cutlist.csv",
                       QT_TRANSLATE_NOOP("Truss", "CSV (*.csv)")),
}


def _export_macro(function, title, extension, file_filter):
    def macro(truss):
        # refused before the file dialog: a name asked for and then refused is a wasted step
        if not truss.isValid() or "Invalid" in truss.State:
            from ..core.errors import TrussError
            raise TrussError(f"{function}: {truss.Label} is invalid "
                             f"({getattr(truss, 'Status', '')}); fix it and recompute first")
        path = ask_save_path(title, truss.Label + extension, file_filter)
        if not path:
            return []
        return [f"tw.{function}({ref(truss)}, {path!r})"]
    return macro


def _export_ifc_macro(truss):
    """Export IFC: refused (one line in the report view) before the file dialog when
    IfcOpenShell is missing."""
    from ..core.errors import TrussError
    from ..fabrication.ifc_export import require_ifcopenshell
    try:
        require_ifcopenshell("Export IFC")
    except TrussError as error:
        reporting.report_exception("Truss_ExportIfc", error)
        return []
    return _export_macro("export_ifc", *EXPORT_DIALOGS["export_ifc"])(truss)


def ask_save_path(title, default_name, file_filter):
    """The file dialog of the export commands (tests replace this function)."""
    import os
    from PySide import QtGui
    start = os.path.join(os.path.dirname(FreeCAD.ActiveDocument.FileName or "") or os.getcwd(),
                         default_name)
    path, _ = QtGui.QFileDialog.getSaveFileName(FreeCADGui.getMainWindow(), translate(title),
                                                start, translate(file_filter))
    return with_extension(path, os.path.splitext(default_name)[1])


def with_extension(path, extension):
    """``path`` with ``extension`` added when the user typed a name without one ("truss" ->
    "truss.step"; "truss.stp" stays).  An empty path (the dialog cancelled) stays empty."""
    import os
    if path and not os.path.splitext(os.path.basename(path))[1]:
        return path + extension
    return path


def _edit_inputs(selection):
    from .task_panels import EDITABLE_KINDS
    objects = [obj for obj, _ in selection]
    from .task_panels import blocks_edit
    if blocks_edit():                        # a second edit would lose the first's Cancel
        return None
    if len(objects) == 1 and kind(objects[0]) in EDITABLE_KINDS:
        return objects[0]
    return None


def _edit_macro(obj):
    return [f"FreeCADGui.ActiveDocument.setEdit({ref(obj)}, 0)"]


def _truss_of(selection):
    return single_of_kind(selection, "Truss")


COMMANDS = [
    TrussCommand("Truss_Boundary", "Boundary",
                 "Boundary loop from the selected edges, sketches, wires or curves",
                 boundary_inputs, _boundary_macro),
    TrussCommand("Truss_Patch", "Patch",
                 "Structured triangulation spanning the selected boundary (grid or diamond)",
                 lambda s: single_of_kind(s, "Boundary"), _patch_macro),
    TrussCommand("Truss_Network", "Curve network",
                 "Network of mesh curves of the selected patch whose members are redistributed",
                 lambda s: single_of_kind(s, "Patch"), _network_macro),
    TrussCommand("Truss_FormFinding", "Form finding",
                 "Mean curvature flow with length-oriented redistribution on the selected "
                 "curve network (and patch); a patch alone: the flow without redistribution",
                 form_finding_inputs, _form_finding_macro),
    TrussCommand("Truss_Remesh", "Static remeshing",
                 "Length-oriented remeshing of the selected face, mesh or form-finding result, "
                 "projected onto it", remesh_source, _remesh_macro),
    TrussCommand("Truss_Truss", "Truss",
                 "Struts and nodes on the selected form-finding or remeshing result",
                 surface_of, _truss_macro),
    TrussCommand("Truss_Economy", "Economy",
                 "Fewer cut lengths: the selected form-finding or remeshing result's nodes moved "
                 "so that every member is within a shop tolerance of as few lengths as possible",
                 lambda s: single_of_kind(s, "FormFinding", "Remesh"), _economy_macro),
    TrussCommand("Truss_StructuralCheck", "Structural check",
                 "Member forces, utilisation (EN 1993-1-1) and deflection of the selected truss "
                 "under self weight and loads; members coloured by utilisation",
                 _truss_of, _structural_check_macro),
    TrussCommand("Truss_SendToFem", "Send to FEM",
                 "FEM Analysis of the selected structural check in FreeCAD's FEM workbench: "
                 "beam mesh, tube section, material, supports, the check's loads and a "
                 "CalculiX solver (rigid joints)", _valid_check, _send_to_fem_macro),
    TrussCommand("Truss_Edit", "Edit parameters",
                 "Edit the parameters of the selected Truss object in a task panel",
                 _edit_inputs, _edit_macro, transaction=False, needs_valid_inputs=False),
    TrussCommand("Truss_ExportStep", "Export STEP",
                 "STEP file of the selected truss: one part per cut-list group, named instances",
                 _truss_of, _export_macro("export_step", *EXPORT_DIALOGS["export_step"]),
                 transaction=False),
    TrussCommand("Truss_ExportIfc", "Export IFC",
                 "IFC4 file of the selected truss: members typed by cut-list group, nodes, "
                 "properties and forces", _truss_of, _export_ifc_macro, transaction=False),
    TrussCommand("Truss_ExportCutList", "Export cut list",
                 "CSV cut list of the selected truss, members grouped by length",
                 _truss_of, _export_macro("export_cutlist", *EXPORT_DIALOGS["export_cutlist"]),
                 transaction=False),
]

def open_documentation(path):
    """Show ``path`` in the desktop's viewer for it (tests replace this)."""
    from PySide import QtCore, QtGui
    QtGui.QDesktopServices.openUrl(QtCore.QUrl.fromLocalFile(path))


def _help_inputs(selection):
    return True           # always available, with or without a document


def _help_macro(_):
    from .resources import documentation_path
    open_documentation(documentation_path())
    return []             # nothing for the console: the document is not changed


class HelpCommand(TrussCommand):
    """Help > TrussWorkbench documentation: active without a document too."""

    def IsActive(self):
        return True

    def Activated(self):
        _help_macro(None)


HELP_COMMAND = HelpCommand(
    "Truss_Help", "TrussWorkbench documentation",
    "The TrussWorkbench user guide: commands, panels, what a designer sees, scripts",
    _help_inputs, _help_macro, icon="TrussWorkbench", transaction=False,
    needs_valid_inputs=False)
COMMANDS.append(HELP_COMMAND)

REGISTRY = {command.name: command for command in COMMANDS}
_registered = False


def register_all():
    """Add every Truss_* command to FreeCADGui (idempotent)."""
    global _registered
    if _registered:
        return
    for command in COMMANDS:
        FreeCADGui.addCommand(command.name, command)
    _registered = True


def install_whats_this():
    """What's This (Help > What's This?, then a click on a button or menu entry) explains
    each command with its tool tip, in the user's language; FreeCAD's own What's This is the
    command's name.  FreeCAD sets it again when the language changes: so do we, after it."""
    for command in COMMANDS:
        text = translate(command.tooltip, command.name)
        for action in command_actions(command.name):
            action.setWhatsThis(text)
    window = FreeCADGui.getMainWindow()
    if _language_watch.get("filter") is None:
        _language_watch["filter"] = _LanguageWatch(window)
        window.installEventFilter(_language_watch["filter"])


_language_watch = {"filter": None}


def _language_watch_class():
    from PySide import QtCore

    class LanguageWatch(QtCore.QObject):
        """Sets the What's This texts again once FreeCAD has retranslated its actions."""

        def eventFilter(self, watched, event):
            if event.type() == QtCore.QEvent.LanguageChange:
                QtCore.QTimer.singleShot(0, install_whats_this)
            return False
    return LanguageWatch


def _LanguageWatch(parent):
    return _language_watch_class()(parent)


def is_active(name):
    return REGISTRY[name].IsActive()

