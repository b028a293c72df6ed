import os, sys
sys.path.insert(0, os.path.join(os.environ["TRUSS_REPO"], "tests", "gui", "scripts"))
import gui_common
def main(result):
    import FreeCAD, FreeCADGui
    from PySide import QtGui
    ui = os.path.join(gui_common.OUT, "q.ui")
    open(ui, "w").write('''<?xml version="1.0" encoding="UTF-8"?>
<ui version="4.0"><class>W</class><widget class="QWidget" name="W"><layout class="QVBoxLayout" name="l">
<item><widget class="Gui::QuantitySpinBox" name="Diameter"><property name="unit" stdset="0"><string>mm</string></property></widget></item>
</layout></widget><resources/><connections/></ui>''')
    form = FreeCADGui.PySideUic.loadUi(ui)
    w = form.findChild(QtGui.QWidget, "Diameter")
    result["class"] = w.metaObject().className()
    result["py"] = type(w).__name__
    result["isabs"] = isinstance(w, QtGui.QAbstractSpinBox)
    w.setProperty("rawValue", 20.0)
    result["raw"] = w.property("rawValue")
    result["val"] = str(w.property("value"))
    result["text"] = w.text()
    w.setProperty("minimum", 0.001)
    result["min"] = w.property("minimum")
    eb = FreeCADGui.ExpressionBinding(w)
    result["eb"] = [m for m in dir(eb) if not m.startswith("_")]
    result["msh"] = w.minimumSizeHint().width()
    doc = FreeCAD.newDocument("x")
    o = doc.addObject("App::FeaturePython", "o")
    o.addProperty("App::PropertyLength", "L")
    o.L = 20
    eb.bind(o, "L")
    result["bound"] = eb.isBound()
    p = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Units")
    result["schema"] = p.GetInt("UserSchema")
    FreeCAD.Units.setSchema(1)
    w.setProperty("rawValue", 1500.0)
    result["text_m"] = w.text()
    result["version"] = FreeCAD.Version()[:2]
    import inspect
    result["ctrl"] = [m for m in dir(FreeCADGui.Control) if not m.startswith("_")]
gui_common.run(main)
