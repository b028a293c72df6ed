"""The commit's journal and the folder's lock of an output set (output_set.OutputSet).

A commit writes its steps (remove the old report, remove the set's stale files, move each new
file, the report last) as JOURNAL_NAME in the staging folder, put in place by one os.replace:
the commit point.  ``roll_forward`` replays them (each step can run twice); ``recover`` finishes
a killed run's commit under the folder's lock, which ``acquire_lock`` takes (an flock the kernel
releases when its process dies).
"""

import contextlib
import fcntl
import json
import os
import shutil
import signal
import sys

from ..core.errors import TrussError, one_line
from .files import check_target, ignored

LOCK_NAME = ".trussworkbench.lock"
STAGING_PREFIX = ".trussworkbench-staging-"
JOURNAL_NAME = ".commit.json"            # in a staging folder: its commit's steps, once decided
JOURNAL_TEMPORARY = ".commit.json.partial"
# the commit's recovery tests: the process kills itself (SIGKILL) after this many steps
KILL_IN_COMMIT = "TRUSS_TEST_KILL_IN_COMMIT"


def kill_point(done):
    """The recovery tests' hook: with TRUSS_TEST_KILL_IN_COMMIT=K the process kills itself
    (SIGKILL, nothing runs after it) once ``done`` == K steps of a commit are done: 0 before
    the journal is in place, 1 with the journal, 1 + n after n of its steps."""
    if os.environ.get(KILL_IN_COMMIT) == str(done):
        os.kill(os.getpid(), signal.SIGKILL)


def write_journal(staging, name, steps):
    """The commit point: the steps written to a temporary file, flushed to disk, and put in
    place as JOURNAL_NAME by one os.replace."""
    temporary = os.path.join(staging, JOURNAL_TEMPORARY)
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump({"set": name, "steps": [list(step) for step in steps]}, stream)
        stream.flush()
        os.fsync(stream.fileno())
    kill_point(0)
    os.replace(temporary, os.path.join(staging, JOURNAL_NAME))
    folder = os.open(staging, os.O_RDONLY)
    try:
        os.fsync(folder)
    finally:
        os.close(folder)
    kill_point(1)


def read_journal(staging):
    """The steps of a staging folder's journal; None if it has none (the commit point was not
    reached: the folder is discarded).  A journal that does not read is refused, naming it."""
    path = os.path.join(staging, JOURNAL_NAME)
    try:
        with open(path, encoding="utf-8") as stream:
            steps = json.load(stream)["steps"]
        steps = [(action, filename) for action, filename in steps]
    except FileNotFoundError:
        return None
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise TrussError(f"{path}: the journal of an interrupted commit does not read "
                         f"({one_line(error)}); remove that folder and rerun") from None
    for action, filename in steps:     # plain names of files in out, never a path
        if action not in ("remove", "move") or not isinstance(filename, str) or \
                not filename or filename.startswith(".") or os.sep in filename:
            raise TrussError(f"{path}: the journal of an interrupted commit names "
                             f"{filename!r}; remove that folder and rerun")
    return steps


def roll_forward(out, staging, steps, after=None):
    """Do (or finish) the steps of a commit; every step can be replayed, so a run killed at
    any point is finished by doing them all again: a file already moved is skipped, and the
    old report is removed only while the new one is still staged (never the new one)."""
    moved = {filename for action, filename in steps if action == "move"}
    for done, (action, filename) in enumerate(steps, start=2):
        source, target = os.path.join(staging, filename), os.path.join(out, filename)
        if action == "move":
            if os.path.lexists(source):
                os.replace(source, target)
        elif filename not in moved or os.path.lexists(source):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(target)
        if after is not None:
            after(done)


def staging_folders(out):
    try:
        entries = os.listdir(out)
    except OSError:
        return []
    return [os.path.join(out, entry) for entry in sorted(entries)
            if entry.startswith(STAGING_PREFIX) and not os.path.islink(os.path.join(out, entry))
            and os.path.isdir(os.path.join(out, entry))]


def recover_in(out):
    """Under the lock: finish the commit of each staging folder that has a journal, discard
    the others (a run killed before its commit point); returns how many there were."""
    folders = staging_folders(out)
    for staging in folders:
        steps = read_journal(staging)
        if steps is not None:
            try:
                roll_forward(out, staging, steps)
            except OSError as error:
                raise TrussError(f"--out {out}: an interrupted commit cannot be finished "
                                 f"({one_line(error)}); free some disk space, or remove "
                                 f"{staging} to keep the folder as it is") from None
        shutil.rmtree(staging, ignore_errors=True)
    return len(folders)


def recover(out):
    """Make ``out`` hold whole sets only: a commit a killed run left half done is finished
    (after its journal was written) or discarded (before), as the next run on ``out`` does.
    Readers of an output folder call this first.  Returns the number of staging folders found
    (0: nothing to do, and the folder is not touched).

    Raises:
        TrussError: a run works on ``out`` now (it finishes its own commit), or a commit that
            cannot be finished.
    """
    out = os.fspath(out)
    if not staging_folders(out):
        return 0
    handle = acquire_lock(out)
    try:
        return recover_in(out)
    finally:
        release_lock(out, handle)


def release_lock(out, handle):
    with ignored():
        os.unlink(os.path.join(out, LOCK_NAME))
    os.close(handle)


def acquire_lock(out):
    """An exclusive flock on out/.trussworkbench.lock holding our pid and command; one line
    naming the other process if it is taken."""
    path = os.path.join(out, LOCK_NAME)
    check_target(path, f"--out {out}: {LOCK_NAME}")
    for _ in range(10):
        try:
            handle = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        except OSError as error:
            raise TrussError(f"--out {out}: cannot write there ({error.strerror}); choose a "
                             "writable folder") from None
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.read(handle, 400).decode("utf-8", "replace").strip() or "unknown"
            os.close(handle)
            raise TrussError(f"--out {out} is in use by another run ({owner}); wait for it to "
                             "finish or choose another --out") from None
        try:                             # the file we locked must still be the one at path
            same = os.fstat(handle).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if same:
            command = " ".join(os.path.basename(a) if k == 0 else a
                               for k, a in enumerate(sys.argv))[:300]
            os.ftruncate(handle, 0)
            os.write(handle, f"pid {os.getpid()}: {command}\n".encode("utf-8", "replace"))
            return handle
        os.close(handle)
    raise TrussError(f"--out {out}: could not take its lock file; retry")


