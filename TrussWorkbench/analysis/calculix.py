"""The same model as the frame solver, solved by CalculiX (``ccx``, Debian's calculix-ccx).

The deck is written directly (FreeCAD's femtools writes B32 elements, which ccx 2.20 refuses
with PIPE sections, and grows with the square of the model): rigid joints as B32R beams with
PIPE (tube) or CIRC (rod) sections, pinned joints as T3D2 bars; supports as *BOUNDARY, the
nodal loads as *CLOAD.  Units N, mm, MPa.  Results come from the .dat file: *NODE PRINT U and
RF and *EL PRINT S (the .frd SECTION FORCES of assembled beams were found wrong): ccx expands
each beam into solid elements, so a member's axial force is its area times the mean axial
stress d^T S d over its integration points.
"""

import contextlib
import ctypes
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass

import numpy as np

from ..core.errors import SolveCancelled, TrussError
from .frame import member_frames

MISSING = ("solver calculix needs the CalculiX program `ccx`, which is not installed; install "
           "it (Debian: apt-get install calculix-ccx) or use solver = frame")
_HEADER = re.compile(r"^\s*([a-z][a-z .]*?)\s*\(.*\)\s*for set\s+(\S+)", re.IGNORECASE)


def ccx_path():
    """The ccx executable, or None."""
    return shutil.which("ccx")


def _rows(values):
    return "\n".join(", ".join(f"{v:.12g}" for v in row) for row in values)


def write_deck(path, V, E, section, material, fixed, P, joints="rigid", divisions=2,
               buckle=0):
    """Write the .inp deck.  V (n, 3) mm, E (m, 2), fixed (n, 6) bool, P (n, 3) N; ``buckle``
    > 0: a *BUCKLE step for that many modes of the loads instead of the *STATIC one.

    A rigid-jointed member is ``divisions`` B32R elements (quadratic: one element per member
    cannot bend in the cubic of a member with end moments; two put CalculiX within about 1 %
    of the exact beam); element ``k * divisions + j + 1`` is piece j of member k.
    """
    V, E = np.asarray(V, float), np.asarray(E, np.int64)
    n, m = len(V), len(E)
    lines = ["*HEADING", "TrussWorkbench structural check", "*NODE, NSET=NALL"]
    lines.append(_rows(np.column_stack([np.arange(1, n + 1), V])))
    _, R = member_frames(V, E)
    helper_axis = np.argmin(np.abs(R[:, 0]), axis=1)
    if joints == "rigid":
        inner = 2 * divisions - 1             # new nodes along each member
        t = np.arange(1, inner + 1) / (2.0 * divisions)
        points = V[E[:, 0], None] + t[None, :, None] * (V[E[:, 1]] - V[E[:, 0]])[:, None]
        new_ids = n + 1 + np.arange(m * inner).reshape(m, inner)
        lines.append(_rows(np.column_stack([new_ids.ravel(), points.reshape(-1, 3)])))
        chain = np.column_stack([E[:, 0] + 1, new_ids, E[:, 1] + 1])     # (m, 2d + 1)
        pieces = np.stack([chain[:, 2 * j:2 * j + 3] for j in range(divisions)], axis=1)
        connectivity = np.column_stack([np.arange(1, m * divisions + 1),
                                        pieces.reshape(-1, 3)]).reshape(m, divisions, 4)
        element = "B32R"
    else:
        connectivity = np.column_stack([np.arange(1, m + 1), E + 1]).reshape(m, 1, 3)
        element = "T3D2"
    nu = material.E / (2.0 * material.G) - 1.0
    sets = []
    for axis in range(3):
        members = np.flatnonzero(helper_axis == axis) if joints == "rigid" else \
            (np.arange(m) if axis == 0 else np.arange(0))         # bars: one set
        if not members.size:
            continue
        name = f"E{axis}"
        sets.append(name)
        rows = connectivity[members].reshape(-1, connectivity.shape[2])
        lines += [f"*ELEMENT, TYPE={element}, ELSET={name}",
                  "\n".join(", ".join(str(int(v)) for v in row) for row in rows)]
    lines += ["*ELSET, ELSET=EALL", ", ".join(sets), "*MATERIAL, NAME=MAT", "*ELASTIC",
              f"{material.E:.12g}, {nu:.12g}"]
    for name in sets:
        if joints == "rigid":
            kind = "CIRC" if section.solid else "PIPE"
            # CIRC takes the diameters in the 1- and 2-directions (an ellipse; measured: a
            # radius there gives a 16x softer cantilever), PIPE the outer radius and the wall
            radius, diameter = f"{section.outer_radius:.12g}", f"{section.diameter:.12g}"
            dims = f"{diameter}, {diameter}" if section.solid else \
                f"{radius}, {section.wall:.12g}"
            direction = ", ".join("1" if a == int(name[1]) else "0" for a in range(3))
            lines += [f"*BEAM SECTION, ELSET={name}, MATERIAL=MAT, SECTION={kind}", dims,
                      direction]
        else:
            lines += [f"*SOLID SECTION, ELSET={name}, MATERIAL=MAT", f"{section.area:.12g}"]
    fixed = np.asarray(fixed, bool).reshape(n, -1)[:, :6 if joints == "rigid" else 3]
    supported = np.flatnonzero(fixed.any(axis=1))
    lines += ["*NSET, NSET=NSUP", "\n".join(str(i + 1) for i in supported), "*BOUNDARY"]
    lines += [f"{i + 1}, {d + 1}, {d + 1}" for i, d in zip(*np.nonzero(fixed))]
    # *BUCKLE: the modes asked for and the accuracy (the default 0.01 gave a factor 8 % off)
    step = ["*BUCKLE", f"{int(buckle)}, 1e-6"] if buckle else ["*STATIC"]
    lines += ["*STEP"] + step + ["*CLOAD"]
    nodes, dofs = np.nonzero(np.asarray(P)[:, :3])
    lines += [f"{i + 1}, {d + 1}, {P[i, d]:.12g}" for i, d in zip(nodes, dofs)]
    if not buckle:
        lines += ["*NODE PRINT, NSET=NALL", "U", "*NODE PRINT, NSET=NSUP", "RF",
                  "*EL PRINT, ELSET=EALL", "S"]
    lines += ["*END STEP", ""]
    with open(path, "w", encoding="ascii") as stream:
        stream.write("\n".join(lines))
    return path


def read_dat(path):
    """{(block name, set): (rows, columns) array} of the .dat file's tables."""
    blocks, current = {}, None
    with open(path, encoding="ascii", errors="replace") as stream:
        for line in stream:
            header = _HEADER.match(line)
            if header:
                current = (header.group(1).strip().lower(), header.group(2).upper())
                blocks.setdefault(current, [])
                continue
            parts = line.split()
            if current and parts:
                try:
                    blocks[current].append([float(p) for p in parts])
                except ValueError:
                    current = None
    return {key: np.array(rows) for key, rows in blocks.items() if rows}


@dataclass
class CalculixResult:
    displacement: np.ndarray   # (n, 3) mm
    reaction: np.ndarray       # (n, 3) N
    axial: np.ndarray          # (m,) N, tension positive
    seconds: float
    folder: str


def buckling_factors(path):
    """The buckling factors of a *BUCKLE step's .dat file, mode by mode."""
    factors, reading = [], False
    with open(path, encoding="ascii", errors="replace") as stream:
        for line in stream:
            if "B U C K L I N G" in line:
                reading = True
                continue
            parts = line.split()
            if reading and len(parts) == 2 and parts[0].isdigit():
                factors.append(float(parts[1]))
    return factors


def run_ccx(V, E, section, material, fixed, P, joints="rigid", threads=1, cancel=None,
            keep=None, divisions=2, progress=None, buckle=0):
    """Write the deck, run ccx on it and read the results.

    ccx runs in its own session and process group (``start_child``), and however this call
    ends (done, cancel, SIGINT or SIGTERM raising in it, any exception) that group is ended
    (``stop_group``) before the temporary deck folder is removed; on Linux ccx also gets
    SIGKILL if this process dies without cleaning up (SIGKILL, a crash).

    Args:
        threads: OMP_NUM_THREADS for ccx.  cancel: callable -> True to stop (polled).
        keep: a folder to keep the deck and results in (default: a temporary one, removed).
        divisions: B32R elements per member (rigid joints).
        progress: callable(seconds) called about every 0.25 s while ccx runs.
        buckle: > 0: the linear buckling factors of that many modes of ``P`` (*BUCKLE), a
            list, instead of the static results.

    Raises:
        TrussError: ccx missing or failed (its first *ERROR line).  SolveCancelled.
    """
    executable = ccx_path()
    if executable is None:
        raise TrussError(MISSING)
    V, E = np.asarray(V, float), np.asarray(E, np.int64)
    with contextlib.ExitStack() as cleanup:    # last in, first out: ccx ends, then the folder
        with held_signals():                    # the folder and its removal at once
            folder = keep or tempfile.mkdtemp(prefix="truss-ccx-")
            if keep is None:
                cleanup.callback(_held, shutil.rmtree, folder, ignore_errors=True)
        write_deck(os.path.join(folder, "truss.inp"), V, E, section, material, fixed, P, joints,
                   divisions, buckle)
        env = dict(os.environ, OMP_NUM_THREADS=str(int(threads)),
                   CCX_NPROC_EQUATION_SOLVER=str(int(threads)))
        started = time.perf_counter()
        log = cleanup.enter_context(open(os.path.join(folder, "ccx.log"), "w"))
        with held_signals():                    # ccx and its stop at once
            process = start_child([executable, "-i", "truss"], cwd=folder, env=env,
                                  stdout=log, stderr=subprocess.STDOUT)
            cleanup.callback(_held, stop_group, process)
        reported = started
        while process.poll() is None:
            if cancel is not None and cancel():
                raise SolveCancelled("CalculiX stopped")       # cleanup stops ccx
            time.sleep(0.02)
            if progress is not None and time.perf_counter() - reported > 0.25:
                reported = time.perf_counter()
                progress(reported - started)
        log.close()
        seconds = time.perf_counter() - started
        dat = os.path.join(folder, "truss.dat")
        if buckle:
            factors = buckling_factors(dat) if os.path.isfile(dat) else []
            if process.returncode != 0 or not factors:
                raise TrussError(f"CalculiX failed (exit {process.returncode}): "
                                 f"{_first_error(os.path.join(folder, 'ccx.log'))}")
            return factors
        blocks = read_dat(dat) if os.path.isfile(dat) else {}
        if process.returncode != 0 or ("displacements", "NALL") not in blocks:
            raise TrussError(f"CalculiX failed (exit {process.returncode}): "
                             f"{_first_error(os.path.join(folder, 'ccx.log'))}")
        return _results(blocks, V, E, section, P, fixed, seconds, folder,
                        divisions if joints == "rigid" else 1)


# --------------------------------------------------------------------------- the child process

GRACE = 2.0           # seconds between SIGTERM and SIGKILL when a ccx run is stopped
_DEFERRED = (signal.SIGINT, signal.SIGTERM)
_PR_SET_PDEATHSIG = 1


def start_child(command, **popen):
    """subprocess.Popen(command) in a session and process group of its own (its group id is
    its pid; Ctrl-C in a terminal reaches this process, which ends the group), stdin from
    /dev/null; on Linux with PR_SET_PDEATHSIG, SIGKILL when this process dies first."""
    if os.name != "posix":
        return subprocess.Popen(command, stdin=subprocess.DEVNULL, **popen)
    return subprocess.Popen(command, stdin=subprocess.DEVNULL, start_new_session=True,
                            preexec_fn=_parent_death_signal(), **popen)


def stop_group(process, grace=GRACE):
    """End ``process`` (a start_child) and its whole process group, unless it has ended:
    SIGTERM (and SIGCONT, which a stopped process needs to act on it), SIGKILL to whatever of
    the group is left when the leader has exited or after ``grace`` seconds, then reap the
    leader.  The group is signalled only while the leader is unreaped, so that its id cannot
    have passed to another process group."""
    if process.poll() is not None:
        return
    if not hasattr(os, "killpg"):             # Windows: no process groups, no signals
        process.terminate()
        try:
            process.wait(grace)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        return
    _signal_group(process.pid, signal.SIGTERM)
    _signal_group(process.pid, signal.SIGCONT)
    deadline = time.monotonic() + grace
    while not _exited(process.pid) and time.monotonic() < deadline:
        time.sleep(0.01)
    _signal_group(process.pid, signal.SIGKILL)
    process.wait()


def _signal_group(pgid, signum):
    try:
        os.killpg(pgid, signum)
    except (ProcessLookupError, PermissionError):
        pass


def _exited(pid):
    """The child ``pid`` has exited (it is left unreaped: os.WNOWAIT)."""
    try:
        return os.waitid(os.P_PID, pid, os.WEXITED | os.WNOHANG | os.WNOWAIT) is not None
    except ChildProcessError:                 # reaped already
        return True


def _parent_death_signal():
    """preexec_fn for start_child: prctl(PR_SET_PDEATHSIG, SIGKILL) in the child, so that ccx
    ends with this process (the calling thread) even when no cleanup runs; None where Linux's
    prctl is not to be had (ccx then outlives only a SIGKILL of this process)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    prctl.argtypes = [ctypes.c_int] + [ctypes.c_ulong] * 4
    prctl.restype = ctypes.c_int
    parent = os.getpid()

    def preexec():
        # only the prctl call between fork and exec; a parent gone before it: the same end
        if prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0 \
                and os.getppid() != parent:
            os.kill(os.getpid(), signal.SIGKILL)
    return preexec


@contextlib.contextmanager
def held_signals():
    """SIGINT and SIGTERM held back for the block: their Python handlers (the CLI's, which
    raise) run when it ends, so that starting ccx and registering its stop, or a cleanup, is
    not cut in two.  Only in the main thread, and only where Python handles the signal (not
    inside FreeCAD's GUI, where SIGTERM keeps its default action)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    arrived, previous = [], {}
    for signum in _DEFERRED:
        if callable(signal.getsignal(signum)):
            previous[signum] = signal.signal(signum, lambda s, _frame: arrived.append(s))
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(arrived):       # each signal once, in the order it came
            previous[signum](signum, None)


def _held(function, *args, **kwargs):
    with held_signals():
        return function(*args, **kwargs)


def _first_error(log):
    with open(log, errors="replace") as stream:
        text = stream.read()
    for line in text.splitlines():
        if "ERROR" in line:
            return " ".join(line.split())
    return "no results written; see the ccx output"


def _results(blocks, V, E, section, P, fixed, seconds, folder, divisions):
    n, m = len(V), len(E)
    displacement = np.zeros((n, 3))
    rows = blocks[("displacements", "NALL")]
    ends = rows[:, 0] <= n
    displacement[rows[ends, 0].astype(int) - 1] = rows[ends, 1:4]
    reaction = np.zeros((n, 3))
    forces = blocks.get(("forces", "NSUP"))
    if forces is not None:
        reaction[forces[:, 0].astype(int) - 1] = forces[:, 1:4]
    # RF is the members' force on a support; a load applied on the support goes straight in
    held = np.asarray(fixed, bool).reshape(n, -1)[:, :3]
    reaction -= np.where(held, np.asarray(P)[:, :3], 0.0)
    stress = blocks[("stresses", "EALL")]
    element = (stress[:, 0].astype(int) - 1) // divisions       # the member of each piece
    s = stress[:, 2:8]               # sxx syy szz sxy sxz syz
    _, R = member_frames(V, E)
    d = R[element, 0]
    axial_stress = (s[:, 0] * d[:, 0] ** 2 + s[:, 1] * d[:, 1] ** 2 + s[:, 2] * d[:, 2] ** 2
                    + 2 * (s[:, 3] * d[:, 0] * d[:, 1] + s[:, 4] * d[:, 0] * d[:, 2]
                           + s[:, 5] * d[:, 1] * d[:, 2]))
    total = np.bincount(element, axial_stress, minlength=m)
    count = np.bincount(element, minlength=m)
    axial = section.area * total / np.maximum(count, 1)
    return CalculixResult(displacement, reaction, axial, seconds, folder)


def agreement(frame_axial, ccx_axial, frame_deflection, ccx_deflection):
    """How closely CalculiX matches the frame: axial differences relative to the largest
    axial force (max and median) and both maximum deflections."""
    scale = max(float(np.abs(frame_axial).max()), 1e-300)
    difference = np.abs(np.asarray(ccx_axial) - frame_axial) / scale
    return {"axial_max_difference": float(difference.max()),
            "axial_median_difference": float(np.median(difference)),
            "max_deflection_frame": float(frame_deflection),
            "max_deflection_calculix": float(ccx_deflection)}
