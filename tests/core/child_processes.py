"""Processes as /proc shows them, for the signal tests (tests/core/test_signals.py and
tests/freecad/test_signals_run.py, which puts this folder on sys.path to import it).

A command is started in a session of its own (its process group is its pid, apart from the
test's), the test waits until the process it means to interrupt is there (a ``ccx`` child,
or a progress line), signals, and then reads /proc: a process that has exited but is not
reaped (a zombie, as under a PID 1 that reaps nothing) counts as gone.
"""

import os
import signal
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON = "/usr/bin/python3"
DEMO = os.path.join(ROOT, "examples", "demo.toml")
EXAMPLE2 = os.path.join(ROOT, "examples", "example2.toml")


def processes():
    """{pid: (ppid, pgid, state, comm)} of every live process (zombies left out)."""
    found = {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", encoding="ascii", errors="replace") as stream:
                text = stream.read()
        except OSError:               # gone meanwhile
            continue
        comm = text[text.index("(") + 1:text.rindex(")")]
        state, ppid, pgid = text[text.rindex(")") + 2:].split()[:3]
        if state not in "ZX":
            found[int(name)] = (int(ppid), int(pgid), state, comm)
    return found


def group_members(pgid):
    """The live pids of process group ``pgid``."""
    return sorted(pid for pid, (_, group, _, _) in processes().items() if group == pgid)


def ccx_spec(folder, divisions=(22, 12)):
    """The demo with solver = "calculix" on 22 x 12 divisions (members 0.5 m): the core's solve
    takes well under a second, ccx about 7 s on one thread, long enough to be caught running."""
    with open(DEMO, encoding="utf-8") as stream:
        text = stream.read()
    length = 1.0 * 11 / divisions[0]
    for old, new in (('solver = "frame"', 'solver = "calculix"'),
                     ("divisions = [11, 6]", f"divisions = [{divisions[0]}, {divisions[1]}]"),
                     ("\nlength = 1.0\n", f"\nlength = {length!r}\n")):
        assert old in text, old
        text = text.replace(old, new)
    path = os.path.join(folder, "demo-ccx.toml")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text)
    return path


def long_spec(folder, steps=10000, name="long.toml"):
    """Example 2 with 10000 steps: its first progress line (10 %) comes after about a second,
    and the solve has some nine seconds to go when it is signalled."""
    with open(EXAMPLE2, encoding="utf-8") as stream:
        text = stream.read()
    assert "steps = 800" in text
    path = os.path.join(folder, name)
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text.replace("steps = 800", f"steps = {steps}"))
    return path


def start(command, tmpdir):
    """``command`` from the repository root with TMPDIR=tmpdir, in a session of its own."""
    return subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            stdin=subprocess.DEVNULL, text=True, start_new_session=True,
                            env=dict(os.environ, TMPDIR=str(tmpdir)))


def wait_for_child(process, comm="ccx", deadline=120.0):
    """The pid of ``process``'s child named ``comm``, once it runs (polled every 5 ms)."""
    started = time.monotonic()
    while True:
        found = [pid for pid, (ppid, _, _, name) in processes().items()
                 if ppid == process.pid and name == comm]
        if found:
            return found[0]
        assert process.poll() is None, f"the command ended before {comm} ran: " + \
            process.stderr.read()
        assert time.monotonic() - started < deadline, f"no {comm} after {deadline} s"
        time.sleep(0.005)


def wait_for_line(process, text, deadline=120.0):
    """The stderr lines up to the first that contains ``text`` (the process still runs)."""
    lines, started = [], time.monotonic()
    for line in process.stderr:
        lines.append(line)
        if text in line:
            break
        assert time.monotonic() - started < deadline, f"no {text!r} line"
    assert process.poll() is None, "the run ended before it could be signalled:\n" + \
        "".join(lines)
    return lines


def finish(process, timeout=60):
    """(returncode, stdout, stderr) once ``process`` has ended."""
    out, err = process.communicate(timeout=timeout)
    return process.returncode, out, err


def kill_leftovers(process, *pids):
    """End what a failed test left: the command's own group (started by start) and the given
    pids (a ccx of the old code, stopped and orphaned), each by its id."""
    alive = processes()
    for pid in pids:
        if pid in alive and alive[pid][3] == "ccx":      # not a pid reused meanwhile
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGKILL)
    process.communicate()
