"""The workbench installed by FreeCAD's own Addon Manager installer, offline, as a user who adds
this repository as a custom repository (a ``file://`` address) gets it: into a fresh user
folder, with the Addon Manager's dependency check, and then ``TestTrussApp`` run from the
installed copy without openmesh (which the Addon Manager does not install: it is not on its
allow-list of Python packages).

FreeCAD 0.20's Addon Manager has no installer API (``addonmanager_installer`` came with 0.21):
there the test skips, saying so; it runs on the 1.0 and 1.1 lanes."""

import json
import os
import shutil
import subprocess

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ADDON_MANAGER = os.path.join(FreeCAD.getResourceDir(), "Mod", "AddonManager")
NO_OPENMESH = os.path.join(ROOT, "tests", "no_openmesh")

INSTALL = r'''
import json, os, sys
result = {}
try:
    from Addon import Addon, MissingDependencies
    import addonmanager_installer as installer_module
    AddonInstaller = installer_module.AddonInstaller
    addon = Addon("TrussWorkbench", URL, Addon.Status.NOT_INSTALLED, "main")
    # what the Addon Manager does with a custom repository: read its package.xml
    addon.load_metadata_file(os.path.join(SERVED, "package.xml"))
    result["url"], result["branch"] = addon.url, addon.branch
    if hasattr(MissingDependencies, "import_from_addon"):      # 1.1
        missing = MissingDependencies()
        missing.import_from_addon(addon, [addon])
    else:                                                     # 1.0
        missing = MissingDependencies(addon, [addon])
    result["python_requires"] = list(missing.python_requires)
    result["python_optional"] = list(missing.python_optional)
    # the shipped allow-list, not the remote one (offline)
    AddonInstaller._load_local_allowed_packages_list()
    allowed = sorted(AddonInstaller.allowed_packages)
    result["optional_kept"] = [name for name in missing.python_optional if name in allowed]
    if METHOD == "GIT":
        # FreeCAD 1.1 uses git only for the addons this user parameter lists (it defaults to
        # "parts_library"); without it a GIT install does nothing and says nothing
        import FreeCAD
        FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Addons").SetString(
            "force_git_in_repos", "TrussWorkbench")
    installer = AddonInstaller(addon, allow_list=allowed)
    result["installed"] = bool(installer.run(installer_module.InstallationMethod[METHOD]))
    result["mod_dir"] = installer.installation_path
    result["url_after_install"] = addon.url
except Exception as error:
    import traceback
    result["error"] = traceback.format_exc()
with open(RESULT, "w") as handle:
    json.dump(result, handle)
sys.stdout.flush()
os._exit(0)
'''

WHERE = r'''
import os, sys
import TrussWorkbench
print("TRUSS_FROM", os.path.dirname(os.path.abspath(TrussWorkbench.__file__)))
try:
    import openmesh
    print("OPENMESH yes")
except ImportError:
    print("OPENMESH no")
sys.stdout.flush()
os._exit(0)
'''


def _freecadcmd():
    command = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    assert command, "freecadcmd is not installed (make setup)"
    return command


def _served_repository(tmp_path):
    """The checkout's tracked files as they are now, committed on main in a repository of their
    own: what the user's custom repository address points at."""
    served = tmp_path / "served"
    listed = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], capture_output=True,
                            check=True).stdout.decode().split("\0")
    for name in filter(None, listed):
        source = os.path.join(ROOT, name)
        if os.path.isfile(source):
            os.makedirs(served / os.path.dirname(name), exist_ok=True)
            shutil.copy2(source, served / name)
    git = ["git", "-C", str(served), "-c", "user.name=test", "-c", "user.email=test@example.org"]
    subprocess.run(["git", "init", "-q", "-b", "main", str(served)], check=True)
    subprocess.run(git + ["add", "-A"], check=True)
    subprocess.run(git + ["commit", "-q", "-m", "served"], check=True)
    return served


def _new_user(home):
    """The environment of a new user (an empty HOME, no PYTHONPATH of the test run) whose
    FreeCAD has no openmesh, and that user's Mod folder.  FreeCAD's embedded Python reads
    Debian's sitecustomize, not the one of tests/no_openmesh, so the same blocker is a module
    of that user's FreeCAD instead: each Mod folder's Init.py runs at start-up."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "XDG_DATA_HOME",
                                                             "XDG_CONFIG_HOME")}
    env.update(HOME=str(home), TRUSS_BLOCK_OPENMESH="1")
    probe = home / "user_dir.py"
    probe.write_text("import os, sys, FreeCAD\nprint('USER_DIR', FreeCAD.getUserAppDataDir())\n"
                     "sys.stdout.flush()\nos._exit(0)\n")
    done = subprocess.run([_freecadcmd(), str(probe)], capture_output=True, text=True,
                          timeout=120, env=env, cwd=home)
    (user_dir,) = [line.split(" ", 1)[1] for line in done.stdout.splitlines()
                   if line.startswith("USER_DIR ")]
    mod_dir = os.path.join(user_dir, "Mod")
    os.makedirs(os.path.join(mod_dir, "BlockOpenMesh"))
    shutil.copy(os.path.join(NO_OPENMESH, "sitecustomize.py"),
                os.path.join(mod_dir, "BlockOpenMesh", "Init.py"))
    return env, mod_dir


@pytest.mark.skipif(not os.path.isfile(os.path.join(ADDON_MANAGER, "addonmanager_installer.py")),
                    reason="this FreeCAD's Addon Manager has no installer API (addonmanager_"
                           "installer came with 0.21); tested on the 1.0 and 1.1 lanes")
@pytest.mark.parametrize("method", ["ANY", "GIT"])
def test_the_addon_manager_installs_a_working_workbench(tmp_path, method):
    """ANY: a local address is copied (what the Addon Manager picks for file://); GIT: cloned."""
    served = _served_repository(tmp_path)
    home = tmp_path / "home"
    home.mkdir()
    url = f"file://{served}"
    script = tmp_path / "install.py"
    result_path = tmp_path / "install.json"
    script.write_text(f"URL = {url!r}\nSERVED = {str(served)!r}\nMETHOD = {method!r}\n"
                      f"RESULT = {str(result_path)!r}\n" + INSTALL)
    env, mod_dir = _new_user(home)
    done = subprocess.run([_freecadcmd(), str(script)], capture_output=True, text=True,
                          timeout=300, env=env, cwd=tmp_path)
    assert result_path.exists(), done.stdout[-2000:] + done.stderr[-2000:]
    result = json.loads(result_path.read_text())
    assert "error" not in result, result["error"]
    # package.xml names no repository address of its own: the user's address stays
    assert result["url"] == result["url_after_install"] == url
    assert result["branch"] == "main"
    # numpy and scipy are there (Debian's); openmesh is optional and not on the allow-list
    assert result["python_requires"] == []
    assert result["python_optional"] == ["openmesh"]
    assert result["optional_kept"] == []
    assert result["installed"] is True
    assert os.path.realpath(result["mod_dir"]) == os.path.realpath(mod_dir)
    installed = os.path.join(mod_dir, "TrussWorkbench")
    assert os.path.isfile(os.path.join(installed, "InitGui.py"))
    assert os.path.isfile(os.path.join(installed, "package.xml"))

    where = tmp_path / "where.py"
    where.write_text(WHERE)
    done = subprocess.run([_freecadcmd(), str(where)], capture_output=True, text=True,
                          timeout=120, env=env, cwd=tmp_path)
    lines = dict(line.split(" ", 1) for line in done.stdout.splitlines()
                 if line.startswith(("TRUSS_FROM ", "OPENMESH ")))
    assert os.path.realpath(lines.get("TRUSS_FROM", "")) == \
        os.path.realpath(os.path.join(installed, "TrussWorkbench")), done.stdout[-2000:]
    assert lines["OPENMESH"] == "no"

    done = subprocess.run([_freecadcmd(), "-t", "TestTrussApp"], capture_output=True,
                          text=True, timeout=600, env=env, cwd=tmp_path)
    output = done.stdout + done.stderr
    assert done.returncode == 0, output[-3000:]
    ran = [line for line in output.splitlines() if line.startswith("Ran ")]
    cases = open(os.path.join(ROOT, "TestTrussApp.py")).read().count("\n    def test_")
    assert ran and int(ran[-1].split()[1]) == cases, output[-3000:]
    assert "\nOK" in output, output[-3000:]
