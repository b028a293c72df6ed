"""Ctrl-C on the command line (issue 5, item 4): SIGINT mid-solve stops the run.

``solve`` (and ``run``, the FreeCAD document) get SIGINT once the solver has printed progress;
each must exit 130 with the one line ``error: interrupted ...``, no traceback, and write no
report.  The issue asks for "stops within half a second"; the measured latency (signal to
process exit) is printed; the assertion is a generous 2 s, a check that it stopped at all,
not a speed benchmark.
"""

import os
import signal
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"
EXAMPLE2 = os.path.join(ROOT, "examples", "example2.toml")
STOPPED_WITHIN = 2.0


def long_spec(folder, steps=1500):
    """Example 2 with 1500 steps: the first progress line (10 %) comes after 150 steps,
    and the run is surely still solving when interrupted."""
    with open(EXAMPLE2, encoding="utf-8") as stream:
        text = stream.read().replace("steps = 800", f"steps = {steps}")
    path = os.path.join(folder, "long.toml")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text)
    return path


def interrupt_mid_solve(command, wait_for="flow step", deadline=120.0):
    """Start ``command``, wait for a progress line containing ``wait_for``, send SIGINT.

    Returns:
        (returncode, stderr text, latency in seconds from the signal to the exit).
    """
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, bufsize=1)
    lines, started = [], time.perf_counter()
    try:
        for line in process.stderr:
            lines.append(line)
            if wait_for in line:
                break
            assert time.perf_counter() - started < deadline, "no progress line"
        assert process.poll() is None, "the run ended before it could be interrupted:\n" + \
            "".join(lines)
        sent = time.perf_counter()
        process.send_signal(signal.SIGINT)
        process.wait(timeout=30)
        latency = time.perf_counter() - sent
        rest = process.stderr.read()
        return process.returncode, "".join(lines) + rest, latency
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        process.stdout.close()
        process.stderr.close()


def check_interrupted(code, stderr, latency, label):
    print(f"{label}: Ctrl-C stopped the run {1000 * latency:.0f} ms after the signal "
          "(the issue asks for < 500 ms)")
    assert code == 130, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    errors = [line for line in stderr.splitlines() if line.startswith("error:")]
    assert errors == [stderr.strip().splitlines()[-1]], stderr
    assert "interrupted" in errors[0]
    assert latency < STOPPED_WITHIN, f"{latency:.2f} s"


def test_ctrl_c_stops_solve(tmp_path):
    report = tmp_path / "report.json"
    code, stderr, latency = interrupt_mid_solve(
        [PYTHON, "-m", "TrussWorkbench", "solve", long_spec(str(tmp_path)),
         "--report", str(report)])
    check_interrupted(code, stderr, latency, "solve")
    assert not report.exists() and not (tmp_path / "report.json.part").exists()


def test_ctrl_c_stops_solve_during_heavy_substeps(tmp_path):
    """omega * time_step = 40: every step is 40 explicit sub-steps, the longest stretch of
    Python between two implicit solves."""
    path = long_spec(str(tmp_path))
    with open(path, encoding="utf-8") as stream:
        text = stream.read().replace("time_step = 6.25e-3", "time_step = 0.05")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text)
    code, stderr, latency = interrupt_mid_solve(
        [PYTHON, "-m", "TrussWorkbench", "solve", path, "--report",
         str(tmp_path / "report.json")])
    check_interrupted(code, stderr, latency, "solve, 40 sub-steps per step")


def folder_bytes(folder):
    """{file name: sha256} of a folder's files."""
    import hashlib
    found = {}
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as stream:
            found[name] = hashlib.sha256(stream.read()).hexdigest()
    return found


def test_ctrl_c_during_run_leaves_the_previous_outputs_as_they_were(tmp_path):
    """A finished run's document and exports, then the same spec run again (longer) and
    interrupted: exit 130, and the folder holds exactly the earlier files, byte for byte."""
    out = tmp_path / "out"
    short = long_spec(str(tmp_path), steps=5)
    done = subprocess.run([PYTHON, "-m", "TrussWorkbench", "run", short, "--out", str(out),
                           "--quiet"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    before = folder_bytes(out)
    assert "example2.FCStd" in before and "example2-cutlist.csv" in before
    code, stderr, latency = interrupt_mid_solve(
        [PYTHON, "-m", "TrussWorkbench", "run", long_spec(str(tmp_path)), "--out", str(out)],
        wait_for="step")
    check_interrupted(code, stderr, latency, "run (FreeCAD document)")
    assert folder_bytes(out) == before
