"""Output files that are atomic and never destructive (what `solve` and `run` write).

Rules (checked before any work, so a long solve never ends in an error about its files):

- a target that exists must be a regular file: a device node, a FIFO, a folder or a symbolic
  link is refused, never replaced or followed (``--report /dev/null`` as root would otherwise
  destroy ``/dev/null``);
- no output may be one of the inputs (the spec, its mesh or STEP file);
- the folder must be writable: it is created, locked and a staging folder made in it at once.

``OutputSet`` writes a whole set (document, STEP, cut list, node schedule, pictures, report)
into a staging folder inside ``--out`` and moves it into place file by file with ``os.replace``
only when every file is complete.  The old report goes first and the new report last, so a run
killed at any moment never leaves a set that looks complete (a report) but mixes two runs.  A
lock file (``.trussworkbench.lock``, holding the owner's pid and command) refuses a second run on
the same ``--out``; the kernel releases it when its process dies, even by kill -9.
"""

import fcntl
import os
import shutil
import stat
import sys
import tempfile
import zipfile
from dataclasses import dataclass

from .core.errors import TrussError, one_line


def spec_inputs(spec):
    """The files a spec reads (never to be overwritten by an output)."""
    return [path for path in (spec.path, spec.surface.file if spec.surface else None) if path]

LOCK_NAME = ".trussworkbench.lock"
STAGING_PREFIX = ".trussworkbench-staging-"


@dataclass(frozen=True)
class Output:
    """One file of a set: ``label`` (what the commands print, the report's ``files`` key), the
    file's name after the set's name (``suffix``), and whether FreeCAD writes it: then only
    `run` does, and `solve --out` leaves the one of an earlier `run` alone."""
    label: str
    suffix: str
    freecad: bool = False


# Every output file, declared once: the writers are handed their paths (OutputSet.paths) and
# commit refuses a staged file that is not here.
OUTPUTS = (
    Output("document", ".FCStd", freecad=True),
    Output("step", ".step", freecad=True),
    Output("cutlist", "-cutlist.csv"),
    Output("nodes", "-nodes.csv"),
    Output("picture", ".png"),
    Output("convergence", "-convergence.png"),
    Output("analysis", "-analysis.csv"),
    Output("analysis_picture", "-analysis.png"),
    Output("report", "-report.json"),
)


def output_labels(freecad=True):
    """The labels of every output, or (``freecad`` False) of those written without FreeCAD."""
    return tuple(output.label for output in OUTPUTS if freecad or not output.freecad)


def set_names(name):
    """The file names of one set of ``name`` (keys: the labels the commands print)."""
    return {output.label: name + output.suffix for output in OUTPUTS}


def _same_file(a, b):
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def check_target(path, what, inputs=()):
    """Refuse an output path that exists and is not a regular file, or is one of ``inputs``.

    Args:
        path: the file to be written.
        what: how the message names it ("--report out/r.json").
        inputs: paths of the input files (spec, mesh) that must never be overwritten.

    Raises:
        TrussError: one line naming the path and the fix.
    """
    try:
        info = os.lstat(path)
    except (FileNotFoundError, NotADirectoryError):     # (a missing folder: made or refused later)
        info = None
    except OSError as error:
        raise TrussError(f"{what}: cannot be checked ({error.strerror}); choose a writable "
                         "path") from None
    if info is not None:
        if stat.S_ISLNK(info.st_mode):
            raise TrussError(f"{what} is a symbolic link; outputs are never written through "
                             "links: remove it or choose another path")
        if stat.S_ISDIR(info.st_mode):
            raise TrussError(f"{what} is a folder; give a file name such as "
                             f"{os.path.join(path, 'report.json')}" if what.startswith("--report")
                             else f"{what} is a folder, not a file; remove or rename it, or "
                             "choose another --out")
        if not stat.S_ISREG(info.st_mode):
            raise TrussError(f"{what} exists and is not a regular file (a device, FIFO or "
                             "socket); choose a file name that is free or a regular file")
    for source in inputs:
        if source and _same_file(path, source):
            raise TrussError(f"{what} is the input file {source}; choose another name so that "
                             "the input is kept")


def check_folder(folder, what="--out"):
    """Refuse ``folder`` if it exists and is not a folder, or if it cannot be created."""
    if os.path.lexists(folder) and not os.path.isdir(folder):
        raise TrussError(f"{what} {folder} is a file, not a folder; give a folder name (it is "
                         "created if missing)")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as error:
        raise TrussError(f"{what} {folder}: cannot create the folder ({error.strerror}); choose "
                         "a writable path") from None


def write_text_atomic(path, text, what=None):
    """Write ``text`` to ``path`` through a fresh temporary file in its folder and os.replace
    (the target checked by check_target first; a crash leaves the old file whole)."""
    what = what or path
    check_target(path, what)
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        handle, temporary = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", dir=folder)
    except OSError as error:
        raise TrussError(f"{what}: cannot write in {folder} ({error.strerror}); choose a "
                         "writable path") from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        with _ignored():
            os.unlink(temporary)
        raise


def probe_writable(path, what):
    """Create and remove a temporary file beside ``path`` (before the solve, not after it)."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        handle, probe = tempfile.mkstemp(prefix=".trussworkbench-probe-", dir=folder)
        os.close(handle)
        os.unlink(probe)
    except OSError as error:
        raise TrussError(f"{what}: cannot write in {folder} ({error.strerror}); choose a "
                         "writable path") from None


class _ignored:
    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        return kind is not None and issubclass(kind, OSError)


def naming_the_file(error, path):
    """``error`` (an OSError of a writer that did not say which file) as one that names
    ``path``; OutputSet turns it into the run's one line."""
    words = one_line(error)
    return OSError(words if os.fspath(path) in words else f"{words.rstrip(': ')}: {path}")


class OutputSet:
    """One run's files, staged in ``out`` and moved into place together.

    Usage::

        with OutputSet(out, name, inputs=[spec.path]) as outputs:   # checks, locks, stages
            write(outputs.path("cutlist"))                          # into the staging folder
            ...
            files = outputs.commit()                                # label -> final path

    Leaving the block without commit (an error, Ctrl-C) removes the staging folder and leaves
    ``out`` as it was.
    """

    def __init__(self, out, name, inputs=(), labels=None):
        """``labels``: the files this command writes (all OUTPUTS by default; `solve` writes
        ``output_labels(freecad=False)`` and leaves the others of an earlier `run` alone)."""
        self.out, self.name = os.fspath(out), name
        self.names = {label: filename for label, filename in set_names(name).items()
                      if labels is None or label in labels}
        self.inputs = [p for p in inputs if p]
        self.staging = None
        self._lock = None
        self._moving = False         # commit has started to replace files in out

    # -- checks and lock
    def check(self):
        """Every target of the set: a regular file or free, and not an input (no side effect
        but creating ``out``)."""
        check_folder(self.out)
        for label, filename in self.names.items():
            target = os.path.join(self.out, filename)
            check_target(target, f"--out {self.out}: {filename}", self.inputs)

    def __enter__(self):
        self.check()
        self._lock = _acquire_lock(self.out)
        try:
            for leftover in os.listdir(self.out):     # a killed run's staging: ours under the lock
                if leftover.startswith(STAGING_PREFIX):
                    shutil.rmtree(os.path.join(self.out, leftover), ignore_errors=True)
            self.staging = tempfile.mkdtemp(prefix=STAGING_PREFIX, dir=self.out)
        except OSError as error:
            self._release()
            raise TrussError(f"--out {self.out}: cannot write there ({error.strerror}); choose "
                             "a writable folder") from None
        return self

    def __exit__(self, kind, value, traceback):
        if self.staging is not None:
            shutil.rmtree(self.staging, ignore_errors=True)
        self._release()
        # a full disk, a lost folder; not a closed stdout or stderr (no file is a pipe here)
        if kind is not None and issubclass(kind, OSError) and \
                not issubclass(kind, BrokenPipeError):
            text = getattr(value, "strerror", None) or one_line(value)
            filename = getattr(value, "filename", None)
            if filename and os.fspath(filename) not in text:     # the file, on every version
                text = f"{text}: {os.fspath(filename)}"
            text = text.replace(self.staging or "\0", self.out).replace("'", "")
            state = ("the folder holds part of the new files and no report: rerun"
                     if self._moving else "nothing was changed in the folder")
            raise TrussError(f"--out {self.out}: writing the outputs failed ({text}); {state}; "
                             "free some disk space or choose another --out") from None
        return False

    def _release(self):
        if self._lock is not None:
            with _ignored():
                os.unlink(os.path.join(self.out, LOCK_NAME))
            os.close(self._lock)
            self._lock = None

    def path(self, label):
        """Where to write ``label`` now (inside the staging folder)."""
        return os.path.join(self.staging, self.names[label])

    def paths(self):
        """{label: where to write it now} of every file of this set, for the writers."""
        return {label: self.path(label) for label in self.names}

    def final(self, label):
        """Where ``label`` will be after commit (absolute)."""
        return os.path.abspath(os.path.join(self.out, self.names[label]))

    def staged(self):
        """{label: final absolute path} of the files written into the staging folder so far,
        in OUTPUTS order: what a report lists under ``files`` before the commit."""
        return {label: self.final(label) for label in self.names
                if os.path.isfile(self.path(label))}

    def commit(self):
        """Move every staged file into ``out``; returns {label: final absolute path}.

        Order: the old report is removed first, stale files of an earlier set that this one
        does not have next, the new files, the new report last."""
        self.check()                     # nothing replaced a target by a link meanwhile
        unknown = sorted(set(os.listdir(self.staging)) - set(self.names.values()))
        if unknown:   # a writer's file that no OUTPUTS row names: our bug (exit 1), not the input
            raise RuntimeError(f"--out {self.out}: {', '.join(unknown)} was written but is no "
                             "file of this set (output_set.OUTPUTS); nothing was changed in "
                             "the folder")
        staged = {label: self.path(label) for label in self.names
                  if os.path.isfile(self.path(label))}
        report = os.path.join(self.out, set_names(self.name)["report"])   # marks a set whole
        self._moving = True
        with _ignored():
            os.unlink(report)
        for label, filename in self.names.items():
            if label not in staged:
                with _ignored():
                    os.unlink(os.path.join(self.out, filename))
        for label, source in staged.items():
            if label != "report":
                os.replace(source, os.path.join(self.out, self.names[label]))
        if "report" in staged:
            os.replace(staged["report"], report)
        return {label: self.final(label) for label in self.names if label in staged}


def _acquire_lock(out):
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


def verify_fcstd(path):
    """A saved FreeCAD document must be a complete zip holding Document.xml (FreeCAD's saveAs
    leaves a truncated file on a full disk without raising).

    Raises:
        TrussError: naming the file and the likely cause.
    """
    problem = None
    try:
        with zipfile.ZipFile(path) as archive:
            if "Document.xml" not in archive.namelist():
                problem = "it holds no Document.xml"
            elif archive.testzip() is not None:
                problem = "a member is corrupt"
    except FileNotFoundError:
        problem = "no file was written"
    except (zipfile.BadZipFile, OSError, EOFError) as error:
        problem = f"not a complete zip file ({error})"
    if problem:
        raise TrussError(f"the saved document {os.path.basename(path)} is damaged: {problem}; "
                         "is the disk full? free some space and rerun")
