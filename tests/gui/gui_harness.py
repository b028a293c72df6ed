"""Run a script inside the real FreeCAD GUI under Xvfb and read the JSON it writes.

Each run gets a fresh HOME whose FreeCAD Mod folders link to this checkout exactly as
tools/setup.sh links it, so the test sees this working tree and no user settings.  The script
(tests/gui/scripts/*.py) writes its result to $TRUSS_GUI_RESULT and ends with os._exit(rc);
a script that hangs (a modal dialog nobody closes) is killed by the timeout.
"""

import json
import os
import re
import signal
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPTS = os.path.join(HERE, "scripts")
XVFB = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"]


def make_home(tmp_path):
    home = tmp_path / "home"
    for mod in (home / ".FreeCAD" / "Mod", home / ".local" / "share" / "FreeCAD" / "Mod"):
        mod.mkdir(parents=True, exist_ok=True)
        (mod / "TrussWorkbench").symlink_to(ROOT, target_is_directory=True)
    return home


def run_gui(script, tmp_path, timeout=90, env=None):
    """Run ``scripts/<script>`` in ``freecad`` under Xvfb; return (returncode, result dict, log).

    The result dict is the script's JSON, with ``out_dir`` for files the script wrote.
    """
    out_dir = tmp_path / "out"
    out_dir.mkdir(exist_ok=True)
    result_path = out_dir / "result.json"
    run_env = dict(os.environ)
    run_env.update({
        "HOME": str(make_home(tmp_path)),
        "QTWEBENGINE_DISABLE_SANDBOX": "1",
        "TRUSS_GUI_RESULT": str(result_path),
        "TRUSS_GUI_OUT": str(out_dir),
        "TRUSS_REPO": ROOT,
    })
    run_env.pop("QT_QPA_PLATFORM", None)
    run_env.update(env or {})
    # A session of its own, so that a timeout kills xvfb-run, Xvfb and freecad together.
    process = subprocess.Popen(XVFB + ["freecad", os.path.join(SCRIPTS, script)], env=run_env,
                               cwd=str(out_dir), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, start_new_session=True)
    try:
        output, _ = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        log = output.decode("utf-8", "replace")
        partial = result_path.with_name(result_path.name + ".partial")
        progress = partial.read_text()[-3000:] if partial.exists() else "no checkpoint"
        raise AssertionError(f"{script} did not finish in {timeout} s (a dialog left open?)\n"
                             f"last checkpoint: {progress}\n{log[-2000:]}") from None
    log = output.decode("utf-8", "replace")
    assert result_path.exists(), \
        f"{script} wrote no result (rc {process.returncode})\n{log[-3000:]}"
    result = json.loads(result_path.read_text())
    result["out_dir"] = str(out_dir)
    return process.returncode, result, log


# Qt's own warnings, which FreeCAD forwards to the Report view ("QPainter::begin: Paint device
# returned engine == 0, type: 3" when a widget paints while a dialog closes under load): noise
# of the toolkit, not a line of the workbench's.
QT_WARNING = re.compile(r"^Q[A-Za-z]+::[A-Za-z_]+")


def workbench_lines(report):
    """The Report view's lines without Qt's own warnings (QT_WARNING)."""
    return [line for line in report.strip().splitlines() if not QT_WARNING.match(line.strip())]


def run_demo_headless(folder):
    """`run` of a copy of examples/demo.toml (it has [analysis]) into folder/run, as a user's
    headless run: the folder with demo.FCStd and the other outputs."""
    spec = os.path.join(str(folder), "demo.toml")
    with open(os.path.join(ROOT, "examples", "demo.toml")) as source, \
            open(spec, "w") as copy:
        copy.write(source.read())
    out = os.path.join(str(folder), "run")
    done = subprocess.run(["/usr/bin/python3", "-m", "TrussWorkbench", "run", spec, "--out", out,
                           "--quiet"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return folder / "run"

