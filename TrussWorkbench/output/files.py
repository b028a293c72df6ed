"""The names and files of an output set: which files a run writes (OUTPUTS), the checks that
a target may be written (a regular file, never an input, a writable folder for names as long as
the real ones) and the atomic writes (``write_text_atomic``) and probes they use.

Rules (checked before any work, so a long solve never ends in an error about its files):

- a target that exists must be a regular file: a device node, a FIFO, a folder or a symbolic
  link is refused, never replaced or followed (``--report /dev/null`` as root would otherwise
  destroy ``/dev/null``);
- no output may be one of the inputs (the spec, its mesh or STEP file);
- the folder must be writable, for names as long as every real one; ``probe_writable`` creates
  a name as long as the real temporary one of ``write_text_atomic``.
"""

import errno
import os
import secrets
import stat
import zipfile
from dataclasses import dataclass

from ..core.errors import TrussError, one_line


def spec_inputs(spec):
    """The files a spec reads (never to be overwritten by an output)."""
    return [path for path in (spec.path, spec.surface.file if spec.surface else None) if path]

# FreeCAD saves a document as <file>.<uuid> and renames it (App::Document::saveToFile)
FREECAD_TEMPORARY_TAIL = "." + "0" * 36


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
    Output("ifc", ".ifc"),
    Output("cutlist", "-cutlist.csv"),
    Output("nodes", "-nodes.csv"),
    Output("picture", ".png"),
    Output("convergence", "-convergence.png"),
    Output("analysis", "-analysis.csv"),
    Output("reactions", "-reactions.csv"),
    Output("analysis_picture", "-analysis.png"),
    Output("report", "-report.json"),
)


def output_labels(freecad=True):
    """The labels of every output, or (``freecad`` False) of those written without FreeCAD."""
    return tuple(output.label for output in OUTPUTS if freecad or not output.freecad)


def set_names(name):
    """The file names of one set of ``name`` (keys: the labels the commands print)."""
    return {output.label: name + output.suffix for output in OUTPUTS}


def same_file(a, b):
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
        raise unwritable(what, "cannot be checked", error) from None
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
        if source and same_file(path, source):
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


def unwritable(what, doing, error, fix="choose a writable path"):
    """The one line for an OSError at ``what``: a name too long for its file system asks for a
    shorter one (of the option it came from), anything else for a writable path."""
    if error.errno == errno.ENAMETOOLONG:
        fix = ("give --report a shorter file name or folder" if what.startswith("--report")
               else "choose a shorter --out folder or give the spec a shorter name")
        return TrussError(f"{what}: the name is too long for the file system ({error.strerror})"
                          f"; {fix}")
    return TrussError(f"{what}: {doing} ({error.strerror}); {fix}")


def temporary_name(basename):
    """The temporary name of ``basename`` in write_text_atomic: ``.<name>.<8 random>``, the
    name's head cut so that it is exactly as long as the name itself (at most 10 longer for a
    name under 20 characters): a legal name has a legal temporary name, and a probe of it
    tests the real name's length too."""
    head = basename if len(basename) < 20 else basename[:len(basename) - 10]
    return f".{head}.{secrets.token_hex(4)}"


def create_temporary(folder, basename):
    """A new empty file named temporary_name(basename) in ``folder``: (descriptor, path)."""
    for _ in range(100):
        path = os.path.join(folder, temporary_name(basename))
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
        handle, temporary = create_temporary(folder, os.path.basename(path))
    except OSError as error:
        raise unwritable(what, f"cannot write in {folder}", error) from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        with ignored():
            os.unlink(temporary)
        raise


def probe_writable(path, what):
    """Create and remove, beside ``path``, the temporary file write_text_atomic will write
    (before the solve, not after it): same folder, same name length, which is at least the
    length of ``path``'s own name, so an over-long name is refused here."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        handle, probe = create_temporary(folder, os.path.basename(path))
        os.close(handle)
        os.unlink(probe)
    except OSError as error:
        raise unwritable(what, f"cannot write in {folder}", error) from None


class ignored:
    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        return kind is not None and issubclass(kind, OSError)


def naming_the_file(error, path):
    """``error`` (an OSError of a writer that did not say which file) as one that names
    ``path``; OutputSet turns it into the run's one line."""
    words = one_line(error)
    return OSError(words if os.fspath(path) in words else f"{words.rstrip(': ')}: {path}")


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
