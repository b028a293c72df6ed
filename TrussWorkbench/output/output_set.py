"""An output set: every file of one run (document, STEP, cut list, node schedule, pictures,
report) written into a staging folder inside ``--out`` and committed whole (files.py names and
checks them, journal.py journals the commit and locks the folder).

- no output may be a file of another set in the same folder (set ``x``'s ``x-analysis.png`` is
  set ``x-analysis``'s picture): a set only ever removes or replaces files of its own;
- the folder is created, locked and a staging folder made in it at once, and every staged name
  (and a temporary one as long as the document's) is created there once.

``commit`` writes the list of its steps (remove the old report, remove this set's stale files,
move each new file, the report last) into the staging folder as a journal, put in place by one
``os.replace``: that is the commit point.  A run killed before it left ``out`` untouched (the
next run discards the staging folder); one killed after it left a journal that the next run on
the folder, or ``recover``, replays to the end (every step can be replayed), so the folder
always ends with exactly the old set or exactly the new one.  Meanwhile a killed commit never
leaves a report over a mix: the old report goes first, the new one last.  A lock file
(``.trussworkbench.lock``, holding the owner's pid and command) refuses a second run on the same
``--out``; the kernel releases it when its process dies, even by kill -9.
"""

import json
import os
import shutil
import tempfile

from ..core.errors import TrussError, one_line
from .files import (OUTPUTS, FREECAD_TEMPORARY_TAIL, check_folder, check_target, set_names,
                    unwritable)
from .journal import (JOURNAL_NAME, JOURNAL_TEMPORARY, STAGING_PREFIX, acquire_lock, kill_point,
                      read_journal, recover_in, release_lock, roll_forward, write_journal)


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
        self._lock = acquire_lock(self.out)
        try:
            recover_in(self.out)          # a killed run's commit: ours under the lock
            self.check()
            self.staging = tempfile.mkdtemp(prefix=STAGING_PREFIX, dir=self.out)
            self._probe_names()
        except BaseException as error:
            if self.staging is not None:
                shutil.rmtree(self.staging, ignore_errors=True)
                self.staging = None
            self._release()
            if isinstance(error, OSError):
                raise unwritable(f"--out {self.out}", "cannot write there", error,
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
                raise unwritable(f"--out {self.out}: {shown}", "cannot write there",
                                  error, "choose a writable folder") from None

    def __exit__(self, kind, value, traceback):
        pending = False
        try:
            if self.staging is not None and self._journaled and os.path.isdir(self.staging):
                try:                     # the commit point was passed: the new set goes in
                    roll_forward(self.out, self.staging, read_journal(self.staging) or [])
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
            release_lock(self.out, self._lock)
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
        write_journal(self.staging, self.name, steps)
        self._journaled = True
        roll_forward(self.out, self.staging, steps, after=kill_point)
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
