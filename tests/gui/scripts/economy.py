"""The Economy object in the real GUI: made by the Truss_Economy command between the FormFinding
and its Truss (which the command offers to move onto it: Yes is clicked), it gets its view
provider, shows its mesh, sits under the Truss in the tree, the Truss groups in its window, and
its Status and results are what the property editor shows."""
import os
import sys

sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common  # noqa: E402


def main(result):
    import FreeCAD
    import FreeCADGui

    FreeCADGui.activateWorkbench("TrussWorkbench")
    from PySide import QtCore, QtGui
    doc = FreeCAD.newDocument("Economy")
    chain = gui_common.skew_quad_chain(doc)
    form, truss = chain.form, chain.truss
    # the Economy as a designer makes it: the form finding selected, the toolbar command; it
    # asks whether the Truss already on the form finding moves onto the Economy: click Yes
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(form)
    gui_common.pump(0.05)
    result["economy_command_active"] = FreeCADGui.isCommandActive("Truss_Economy")
    asked = []

    def click_yes():
        box = QtGui.QApplication.activeModalWidget()
        if isinstance(box, QtGui.QMessageBox):
            asked.append(box.text())
            box.button(QtGui.QMessageBox.Yes).click()
        else:
            QtCore.QTimer.singleShot(50, click_yes)
    QtCore.QTimer.singleShot(50, click_yes)
    FreeCADGui.runCommand("Truss_Economy")
    gui_common.pump(0.2)
    economy = doc.getObject("Economy")
    result["asked"] = asked
    result["economy_made_by_command"] = economy is not None
    result["economy_call_in_console"] = "tw.make_economy(" in gui_common.console_text()
    result["follow_in_console"] = "tw.follow_economy(" in gui_common.console_text()
    result["truss_surface"] = truss.Surface.Name
    result["truss_expression"] = [list(e) for e in truss.ExpressionEngine]
    economy.Tolerance, economy.MaxShapeChange = 0.5, 2.0
    doc.recompute()
    gui_common.pump(0.3)
    gui_common.checkpoint(result, "chain built")
    result["valid"] = {o.Name: o.isValid() for o in doc.Objects}
    result["view_provider"] = type(economy.ViewObject.Proxy).__name__
    result["visible"] = bool(economy.ViewObject.Visibility)
    result["truss_children"] = [o.Name for o in truss.ViewObject.Proxy.claimChildren()]
    result["economy_children"] = [o.Name for o in economy.ViewObject.Proxy.claimChildren()]
    result["status"] = economy.Status
    result["groups"] = {"before": economy.GroupsBefore, "after": economy.GroupsAfter,
                        "truss": truss.GroupCount, "met": economy.Met,
                        "window": truss.GroupTolerance.Value}
    result["facets"] = int(economy.Mesh.CountFacets)
    result["editor_modes"] = {name: economy.getEditorMode(name)
                              for name in ("GroupsAfter", "MaxNodeDistance", "Tolerance")}
    # the Truss command takes a selected Economy as its surface
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(economy)
    gui_common.pump(0.05)
    result["truss_command_active"] = FreeCADGui.isCommandActive("Truss_Truss")


gui_common.run(main)
