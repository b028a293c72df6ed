"""gui/qt_compat under each Qt binding installed here: PySide2 (FreeCAD 0.20, 1.0) and PySide6
(FreeCAD 1.1, from PyPI).  Each binding runs in its own offscreen process (two Qt libraries in
one process conflict); the module is loaded from its file, without FreeCAD."""

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODULE = os.path.join(ROOT, "TrussWorkbench", "gui", "qt_compat.py")

# Runs in the child: what FreeCAD does with getStandardButtons and clicked, for this binding.
CHILD = r"""
import importlib.util, json, sys
spec = importlib.util.spec_from_file_location("qt_compat", sys.argv[2])
qt_compat = importlib.util.module_from_spec(spec); spec.loader.exec_module(qt_compat)
QtWidgets = __import__(sys.argv[1] + ".QtWidgets", fromlist=["QtWidgets"])
app = QtWidgets.QApplication([])
B = QtWidgets.QDialogButtonBox
try:
    int(B.Ok | B.Cancel); int_works = True
except TypeError:
    int_works = False
buttons = qt_compat.standard_buttons(B, "Ok", "Apply", "Cancel")
box = QtWidgets.QDialogButtonBox(buttons)       # the binding's own flags
shown = sorted(b.text().replace("&", "") for b in box.buttons())
value = qt_compat.enum_value(buttons)
# what the panels hand FreeCAD (an int) names the same buttons when read back as Qt flags
enum = getattr(B, "StandardButton", B)
again = QtWidgets.QDialogButtonBox(enum(value) if hasattr(enum, "__members__") else
                                   B.StandardButtons(value))
shown_again = sorted(b.text().replace("&", "") for b in again.buttons())
apply_member = getattr(B, "StandardButton", B).Apply
print(json.dumps({
    "int_works": int_works, "value": value, "shown": shown, "shown_again": shown_again,
    # FreeCAD 1.1 passes clicked() an enum member, 0.20 and 1.0 an int: both must match
    "apply_enum": qt_compat.is_button(apply_member, B, "Apply"),
    "apply_int": qt_compat.is_button(qt_compat.enum_value(apply_member), B, "Apply"),
    "ok_is_apply": qt_compat.is_button(getattr(B, "StandardButton", B).Ok, B, "Apply"),
    "plain_int": qt_compat.enum_value(7),
}))
"""


def binding_available(name):
    probe = subprocess.run([sys.executable, "-c", f"import {name}.QtWidgets"],
                           capture_output=True)
    return probe.returncode == 0


BINDINGS = [name for name in ("PySide2", "PySide6") if binding_available(name)]


@pytest.mark.parametrize("binding", BINDINGS)
def test_standard_buttons_and_clicked_under_each_binding(binding):
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    run = subprocess.run([sys.executable, "-c", CHILD, binding, MODULE], env=env,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr[-2000:]
    seen = json.loads(run.stdout.strip().splitlines()[-1])
    # Qt's values (qdialogbuttonbox.h): Ok 0x400, Apply 0x2000000, Cancel 0x400000
    assert seen["value"] == 0x400 | 0x2000000 | 0x400000
    assert seen["shown"] == seen["shown_again"] == ["Apply", "Cancel", "OK"]
    assert seen["apply_enum"] and seen["apply_int"] and not seen["ok_is_apply"]
    assert seen["plain_int"] == 7
    # the reason for the module: PySide6's enums refuse int(), PySide2's accept it
    assert seen["int_works"] == (binding == "PySide2")


def freecad_binding():
    """The binding Debian's FreeCAD here uses: PySide6 from 1.1 on (Qt 6), PySide2 before."""
    version = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "freecad-python3"],
                             capture_output=True, text=True).stdout
    major_minor = tuple(int(part) for part in version.split(":")[-1].split(".")[:2]
                        if part.isdigit())
    return "PySide6" if major_minor >= (1, 1) else "PySide2"


def test_the_bindings_that_matter_are_here():
    """The test above must have run under PySide6 (FreeCAD 1.1's; tools/setup.sh installs
    PySide6-Essentials from PyPI where Debian lacks it) and under the lane's own FreeCAD binding,
    or it proves nothing for that lane.  Debian forky has no PySide2 at all."""
    expected = sorted({"PySide6", freecad_binding()}, key=["PySide2", "PySide6"].index)
    assert [b for b in BINDINGS if b in expected] == expected, BINDINGS
