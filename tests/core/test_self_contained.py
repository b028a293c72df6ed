"""The repository explains itself: no file sends the reader to a document outside it.

The early design note lived beside the repository (``../shared/DESIGN.md``) and is not part of
a clone; what of it still holds is in docs/numerics.md, docs/spec.md and docs/freecad-facts.md.
"""

import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TEXT_SUFFIXES = (".py", ".md", ".toml", ".ui", ".sh", ".xml", ".txt", ".cfg")
# "../shared/..." or the note's name; this file spells them only inside the pattern
OUTSIDE = re.compile(r"\.\./shared/|DESIGN(?:\.md)?\b")


def text_files():
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if not d.startswith(".") and d != "__pycache__"]
        for name in files:
            if name.endswith(TEXT_SUFFIXES) or name in ("Makefile", "run"):
                yield os.path.join(folder, name)


def test_no_file_refers_to_a_document_outside_the_repository():
    here = os.path.abspath(__file__)
    found = []
    for path in text_files():
        if path == here:
            continue
        with open(path, encoding="utf-8", errors="replace") as handle:
            for number, line in enumerate(handle, 1):
                if OUTSIDE.search(line):
                    found.append(f"{os.path.relpath(path, ROOT)}:{number}: {line.strip()[:80]}")
    assert not found, "references to documents outside the repository:\n" + "\n".join(found)


def test_the_pattern_finds_what_it_is_for():
    assert OUTSIDE.search("see ../shared/paper/x.pdf")
    assert OUTSIDE.search("(DESIGN.md section 4)") and OUTSIDE.search("DESIGN said 1.9")
    assert not OUTSIDE.search("the old design said 1.9") and not OUTSIDE.search("DESIGNER")
