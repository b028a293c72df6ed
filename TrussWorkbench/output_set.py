"""Output files that are atomic and never destructive (what `solve` and `run` write).

Rules (checked before any work, so a long solve never ends in an error about its files):

- a target that exists must be a regular file: a device node, a FIFO, a folder or a symbolic
  link is refused, never replaced or followed (``--report /dev/null`` as root would otherwise
  destroy ``/dev/null``);
- no output may be one of the inputs (the spec, its mesh or STEP file);
- no output may be a file of another set in the same folder (set ``x``'s ``x-analysis.png`` is
  set ``x-analysis``'s picture): a set only ever removes or replaces files of its own;
- the folder must be writable, for names as long as every real one: it is created, locked and
  a staging folder made in it at once, and every staged name (and a temporary one as long as
  the document's) is created there once; ``probe_writable`` creates a name as long as the real
  temporary one of ``write_text_atomic``.

``OutputSet`` writes a whole set (document, STEP, cut list, node schedule, pictures, report)
into a staging folder inside ``--out``.  ``commit`` writes the list of its steps (remove the old
report, remove this set's stale files, move each new file, the report last) into the staging
folder as a journal, put in place by one ``os.replace``: that is the commit point.  A run killed
before it left ``out`` untouched (the next run discards the staging folder); one killed after it
left a journal that the next run on the folder, or ``recover``, replays to the end (every step
can be replayed), so the folder always ends with exactly the old set or exactly the new one.
Meanwhile a killed commit never leaves a report over a mix: the old report goes first, the new
one last.  A lock file (``.trussworkbench.lock``, holding the owner's pid and command) refuses a
second run on the same ``--out``; the kernel releases it when its process dies, even by kill -9.
"""

import contextlib
import errno
import fcntl
import json
import os
import secrets
import shutil
import signal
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
JOURNAL_NAME = ".commit.json"            # in a staging folder: its commit's steps, once decided
JOURNAL_TEMPORARY = ".commit.json.partial"
# FreeCAD saves a document as <file>.<uuid> and renames it (App::Document::saveToFile)
FREECAD_TEMPORARY_TAIL = "." + "0" * 36
# the commit's recovery tests: the process kills itself (SIGKILL) after this many steps
KILL_IN_COMMIT = "TRUSS_TEST_KILL_IN_COMMIT"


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
        raise _unwritable(what, "cannot be checked", error) from None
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


def _unwritable(what, doing, error, fix="choose a writable path"):
    """The one line for an OSError at ``what``: a name too long for its file system asks for a
    shorter one (of the option it came from), anything else for a writable path."""
    if error.errno == errno.ENAMETOOLONG:
        fix = ("give --report a shorter file name or folder" if what.startswith("--report")
               else "choose a shorter --out folder or give the spec a shorter name")
        return TrussError(f"{what}: the name is too long for the file system ({error.strerror})"
                          f"; {fix}")
    return TrussError(f"{what}: {doing} ({error.strerror}); {fix}")


def _temporary_name(basename):
    """The temporary name of ``basename`` in write_text_atomic: ``.<name>.<8 random>``, the
    name's head cut so that it is exactly as long as the name itself (at most 10 longer for a
    name under 20 characters): a legal name has a legal temporary name, and a probe of it
    tests the real name's length too."""
    head = basename if len(basename) < 20 else basename[:len(basename) - 10]
    return f".{head}.{secrets.token_hex(4)}"


def _create_temporary(folder, basename):
    """A new empty file named _temporary_name(basename) in ``folder``: (descriptor, path)."""
    for _ in range(100):
        path = os.path.join(folder, _temporary_name(basename))
        try:
            return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW,
                           0o600), path
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", folder)


def write_text_atomic(path, text, what=None):
    """Write ``text`` to ``path`` through a fresh temporary file in its folder and os.replace
    (the target checked by check_target first; a crash leaves the old file whole)."""
    what = what or path
    check_target(path, what)
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        handle, temporary = _create_temporary(folder, os.path.basename(path))
    except OSError as error:
        raise _unwritable(what, f"cannot write in {folder}", error) from None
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
    """Create and remove, beside ``path``, the temporary file write_text_atomic will write
    (before the solve, not after it): same folder, same name length, which is at least the
    length of ``path``'s own name, so an over-long name is refused here."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        handle, probe = _create_temporary(folder, os.path.basename(path))
        os.close(handle)
        os.unlink(probe)
    except OSError as error:
        raise _unwritable(what, f"cannot write in {folder}", error) from None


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
    ``out`` as it was; once commit has written its journal, the set is put in place whole,
    by this run or (killed) by the next one (``recover``).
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
        self._journaled = False      # commit has written its journal: the new set will win

    # -- checks and lock
    def check(self):
        """Every target of the set: a regular file or free, not an input, and no file of
        another set in ``out`` (no side effect but creating ``out``)."""
        check_folder(self.out)
        for label, filename in self.names.items():
            target = os.path.join(self.out, filename)
            check_target(target, f"--out {self.out}: {filename}", self.inputs)
        self._check_other_sets()

    def _check_other_sets(self):
        """Refuse a name of this set that is a file of another set here: set ``x``'s
        ``x-analysis.png`` is set ``x-analysis``'s picture, and replacing or removing it would
        break that set."""
        ours = set(self.names.values())
        for filename in self.names.values():
            for other in _sets_named_by(filename, self.name):
                if filename in _files_of_set(self.out, other, ours):
                    raise TrussError(
                        f"--out {self.out}: set '{self.name}' would write {filename}, a file of "
                        f"set '{other}' there (the two names share a prefix); give one of the "
                        "specs another name, or choose another --out")

    def __enter__(self):
        check_folder(self.out)
        self._lock = _acquire_lock(self.out)
        try:
            _recover_in(self.out)          # a killed run's commit: ours under the lock
            self.check()
            self.staging = tempfile.mkdtemp(prefix=STAGING_PREFIX, dir=self.out)
            self._probe_names()
        except BaseException as error:
            if self.staging is not None:
                shutil.rmtree(self.staging, ignore_errors=True)
                self.staging = None
            self._release()
            if isinstance(error, OSError):
                raise _unwritable(f"--out {self.out}", "cannot write there", error,
                                  "choose a writable folder") from None
            raise
        return self

    def _probe_names(self):
        """Create and remove every name the staging folder will hold, now (a name or path too
        long for the file system fails here, not after the solve): the staged files, the
        document's temporary name (FreeCAD's, longer than the document's) and the journal's."""
        names = {filename: filename for filename in self.names.values()}    # probe: shown
        if "document" in self.names:
            document = self.names["document"]
            names[document + FREECAD_TEMPORARY_TAIL] = f"{document} (saved as " \
                f"{document}.<uuid> first)"
        names.update({JOURNAL_TEMPORARY: JOURNAL_TEMPORARY, JOURNAL_NAME: JOURNAL_NAME})
        for filename, shown in names.items():
            path = os.path.join(self.staging, filename)
            try:
                os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW,
                                 0o600))
                os.unlink(path)
            except OSError as error:
                raise _unwritable(f"--out {self.out}: {shown}", "cannot write there",
                                  error, "choose a writable folder") from None

    def __exit__(self, kind, value, traceback):
        pending = False
        try:
            if self.staging is not None and self._journaled and os.path.isdir(self.staging):
                try:                     # the commit point was passed: the new set goes in
                    _roll_forward(self.out, self.staging, _read_journal(self.staging) or [])
                except OSError:
                    pending = True       # kept for the next run (or recover) to finish
            if self.staging is not None and not pending:
                shutil.rmtree(self.staging, ignore_errors=True)
        finally:
            self._release()
        # a full disk, a lost folder; not a closed stdout or stderr (no file is a pipe here)
        if kind is not None and issubclass(kind, OSError) and \
                not issubclass(kind, BrokenPipeError):
            text = getattr(value, "strerror", None) or one_line(value)
            filename = getattr(value, "filename", None)
            if filename and os.fspath(filename) not in text:     # the file, on every version
                text = f"{text}: {os.fspath(filename)}"
            text = text.replace(self.staging or "\0", self.out).replace("'", "")
            state = ("nothing was changed in the folder" if not self._journaled else
                     "the commit was cut short; the next run on this folder puts the new set "
                     "in place" if pending else "the new set is in place")
            raise TrussError(f"--out {self.out}: writing the outputs failed ({text}); {state}; "
                             "free some disk space or choose another --out") from None
        return False

    def _release(self):
        if self._lock is not None:
            _release_lock(self.out, self._lock)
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

        The steps (the old report removed first, stale files of this set that the new one does
        not have next, the new files, the new report last) are written into the staging folder
        as its journal first; from then on the new set wins, and a run killed on the way leaves
        the journal for the next one to finish (``recover``)."""
        self.check()                     # nothing replaced a target by a link meanwhile
        unknown = sorted(set(os.listdir(self.staging)) - set(self.names.values()))
        if unknown:   # a writer's file that no OUTPUTS row names: our bug (exit 1), not the input
            raise RuntimeError(f"--out {self.out}: {', '.join(unknown)} was written but is no "
                               "file of this set (output_set.OUTPUTS); nothing was changed in "
                               "the folder")
        staged = [label for label in self.names if os.path.isfile(self.path(label))]
        steps = self._steps(staged)
        _write_journal(self.staging, self.name, steps)
        self._journaled = True
        _roll_forward(self.out, self.staging, steps, after=_kill_point)
        shutil.rmtree(self.staging, ignore_errors=True)
        return {label: self.final(label) for label in self.names if label in staged}

    def _steps(self, staged):
        """The commit's steps, [("remove" | "move", file name)], in order."""
        report = set_names(self.name)["report"]                   # marks a set whole
        present = [f for f in self.names.values() if os.path.lexists(os.path.join(self.out, f))]
        moved = [self.names[label] for label in staged]
        steps = [("remove", report)] if report in present else []
        steps += [("remove", f) for f in present if f not in moved and f != report]
        steps += [("move", f) for f in moved if f != report]
        steps += [("move", report)] if report in moved else []
        return steps


# -- another set's files


def _sets_named_by(filename, name):
    """The set names other than ``name`` that ``filename`` is a file of (``x-analysis.png``:
    set ``x``'s analysis picture and set ``x-analysis``'s picture)."""
    return sorted({filename[:-len(output.suffix)] for output in OUTPUTS
                   if filename.endswith(output.suffix) and len(filename) > len(output.suffix)}
                  - {name})


def _files_of_set(out, other, ours):
    """The files in ``out`` of set ``other``: those its report lists (every file of its names
    while the report does not read), or without a report, its files there if one of them is
    no name of ours (``ours``: a file of both names belongs to ``other`` only then)."""
    names = set_names(other).values()
    present = {f for f in names if os.path.lexists(os.path.join(out, f))}
    report = set_names(other)["report"]
    if report in present:
        listed = _listed_files(os.path.join(out, report))
        return present if listed is None else present & (listed | {report})
    return present if present - set(ours) else set()


def _listed_files(report):
    """The file names a report lists under ``files``, or None if it does not read as one."""
    try:
        with open(report, encoding="utf-8") as stream:
            files = json.load(stream).get("files")
    except (OSError, ValueError, AttributeError):
        return None
    if not isinstance(files, dict):
        return None
    return {os.path.basename(path) for path in files.values() if isinstance(path, str)}


# -- the commit's journal


def _kill_point(done):
    """The recovery tests' hook: with TRUSS_TEST_KILL_IN_COMMIT=K the process kills itself
    (SIGKILL, nothing runs after it) once ``done`` == K steps of a commit are done: 0 before
    the journal is in place, 1 with the journal, 1 + n after n of its steps."""
    if os.environ.get(KILL_IN_COMMIT) == str(done):
        os.kill(os.getpid(), signal.SIGKILL)


def _write_journal(staging, name, steps):
    """The commit point: the steps written to a temporary file, flushed to disk, and put in
    place as JOURNAL_NAME by one os.replace."""
    temporary = os.path.join(staging, JOURNAL_TEMPORARY)
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump({"set": name, "steps": [list(step) for step in steps]}, stream)
        stream.flush()
        os.fsync(stream.fileno())
    _kill_point(0)
    os.replace(temporary, os.path.join(staging, JOURNAL_NAME))
    folder = os.open(staging, os.O_RDONLY)
    try:
        os.fsync(folder)
    finally:
        os.close(folder)
    _kill_point(1)


def _read_journal(staging):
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


def _roll_forward(out, staging, steps, after=None):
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


def _staging_folders(out):
    try:
        entries = os.listdir(out)
    except OSError:
        return []
    return [os.path.join(out, entry) for entry in sorted(entries)
            if entry.startswith(STAGING_PREFIX) and not os.path.islink(os.path.join(out, entry))
            and os.path.isdir(os.path.join(out, entry))]


def _recover_in(out):
    """Under the lock: finish the commit of each staging folder that has a journal, discard
    the others (a run killed before its commit point); returns how many there were."""
    folders = _staging_folders(out)
    for staging in folders:
        steps = _read_journal(staging)
        if steps is not None:
            try:
                _roll_forward(out, staging, steps)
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
    if not _staging_folders(out):
        return 0
    handle = _acquire_lock(out)
    try:
        return _recover_in(out)
    finally:
        _release_lock(out, handle)


def _release_lock(out, handle):
    with _ignored():
        os.unlink(os.path.join(out, LOCK_NAME))
    os.close(handle)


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
