"""The self-test a user runs in their own FreeCAD (TestTrussApp, registered by Init.py), and the
Addon Manager's metadata (package.xml) against the package."""

import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NS = {"p": "https://wiki.freecad.org/Package_Metadata"}


def user_home(tmp_path):
    """A HOME whose FreeCAD Mod folders (every version's) link to this checkout."""
    home = tmp_path / "home"
    if home.exists():
        return home
    for mod in (".FreeCAD/Mod", ".local/share/FreeCAD/Mod", ".local/share/FreeCAD/v1-1/Mod"):
        (home / mod).mkdir(parents=True)
        (home / mod / "TrussWorkbench").symlink_to(ROOT, target_is_directory=True)
    return home


def freecadcmd(tmp_path, *args):
    env = dict(os.environ, HOME=str(user_home(tmp_path)))
    env.pop("PYTHONPATH", None)           # FreeCAD must find the workbench as a user's would
    return subprocess.run(["freecadcmd", *args], capture_output=True, text=True, timeout=300,
                          env=env, cwd=str(tmp_path))


def test_init_registers_the_self_test_and_it_passes(tmp_path):
    registered = freecadcmd(tmp_path, "-c", "import FreeCAD\n"
                            "print('registered', 'TestTrussApp' in FreeCAD.__unit_test__)")
    assert "registered True" in registered.stdout, registered.stdout + registered.stderr
    run = freecadcmd(tmp_path, "-t", "TestTrussApp")
    log = run.stdout + run.stderr
    assert re.search(r"^Ran 4 tests in ", log, re.M), log[-3000:]
    assert re.search(r"^OK$", log, re.M), log[-3000:]


def test_package_metadata_matches_the_package():
    import TrussWorkbench
    package = ET.parse(os.path.join(ROOT, "package.xml")).getroot()
    assert package.find("p:version", NS).text == TrussWorkbench.__version__
    pythonmin = tuple(int(p) for p in package.find("p:pythonmin", NS).text.split("."))
    assert pythonmin == (3, 11)           # tomllib
    assert sys.version_info[:2] >= pythonmin
    # no repository address until one exists: the Addon Manager would replace the user's own
    # (custom repository) address by it (test_addon_manager)
    assert package.findall("p:url", NS) == []
    depends = {d.text: d.get("optional") == "true" for d in package.findall("p:depend", NS)}
    assert depends == {"numpy": False, "scipy": False, "openmesh": True}
    for icon in package.iter("{%s}icon" % NS["p"]):
        assert os.path.isfile(os.path.join(ROOT, icon.text)), icon.text


@pytest.mark.parametrize("name", ["Init.py", "InitGui.py", "TestTrussApp.py"])
def test_top_level_files_do_not_import_the_gui_where_freecadcmd_runs(name):
    text = open(os.path.join(ROOT, name)).read()
    if name != "InitGui.py":
        assert not re.search(r"^\s*(import|from) (FreeCADGui|PySide)", text, re.M)
