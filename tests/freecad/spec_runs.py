"""`python -m TrussWorkbench run SPEC --out FOLDER` from the checkout, as a user runs it, and the
report it writes (tests/freecad/*.py import it as ``from spec_runs import run_report``)."""

import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"


def run_report(spec_path, out, name):
    """The report dict of ``run`` of ``spec_path`` into ``out`` (``<name>-report.json``); the run
    must exit 0 (its stderr's tail is the failure message otherwise)."""
    result = subprocess.run([PYTHON, "-m", "TrussWorkbench", "run", str(spec_path), "--out",
                             str(out)], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    with open(os.path.join(str(out), f"{name}-report.json"), encoding="utf-8") as handle:
        return json.load(handle)
