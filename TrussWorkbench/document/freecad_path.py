"""Make FreeCAD's modules importable from a plain /usr/bin/python3 (headless use, tests, CLI)."""

import os
import sys

FREECAD_LIB_DIRS = (
    os.environ.get("FREECAD_LIB", ""),
    "/usr/lib/freecad-python3/lib",
    "/usr/lib/freecad/lib",
    "/usr/local/lib/freecad/lib",
)


def ensure_freecad():
    """Import and return the FreeCAD module, extending sys.path with the known install folders.

    Raises:
        ImportError: with the folders tried, when FreeCAD is not installed.
    """
    try:
        import FreeCAD  # noqa: F401
        return FreeCAD
    except ImportError:
        pass
    for folder in FREECAD_LIB_DIRS:
        if folder and os.path.isdir(folder) and folder not in sys.path:
            sys.path.append(folder)
    try:
        import FreeCAD  # found only once its folder is on sys.path (above)
    except ImportError as error:
        raise ImportError("FreeCAD is not importable; install Debian's freecad-python3 "
                          "(run `make setup`) or set FREECAD_LIB "
                          f"(tried {FREECAD_LIB_DIRS})") from error
    return FreeCAD
