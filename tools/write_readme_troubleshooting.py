"""Write the README's "Troubleshooting" section from docs/troubleshooting.md, the one place the
tables are kept (tests/core/test_bad_inputs.py runs their rows; tests/core/
test_readme_troubleshooting.py fails while the README's copy is out of date).

    /usr/bin/python3 tools/write_readme_troubleshooting.py      # rewrite README.md's section

The README holds the page's opening paragraph and the commonest rows (COMMON below), each
copied word for word under its section's table header, with a link to that section of the
page: a new user finds the usual messages on the first page they open, and the README stays
short enough to read in one sitting (the whole page is over 200 lines).  Editing happens in
docs/ only; relative links are made relative to the repository root.
"""

import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")
PAGE = os.path.join(ROOT, "docs", "troubleshooting.md")
HEADING = "## Troubleshooting"
BEGIN = ("<!-- generated from docs/troubleshooting.md by tools/write_readme_troubleshooting.py; "
         "edit the tables there -->")
END = "<!-- end of the copy of docs/troubleshooting.md -->"
# a markdown link or image target that is a relative path: ](name.md) or ](images/x.png)
RELATIVE_LINK = re.compile(r"\]\((?![a-z]+:|/|#)([^)\s]+)\)")

# The rows the README shows: (the page's "## " section, the row's first cell).  Chosen as the
# messages a new user meets first: a boundary that does not close, a lattice that needs a
# spacing, a problem too large, omega and the target length, code in a formula, a typo in a
# key, a busy output folder, and the same gap and a cancelled solve in FreeCAD.
COMMON = [
    ("Boundary", "A gap between two sides"),
    ("Boundary", "Divisions for a disk that is not four-sided"),
    ("Numbers and ranges", "A problem too large to solve"),
    ("Numbers and ranges", "Zero omega"),
    ("Numbers and ranges", "A target length that cannot be reached"),
    ("Numbers and ranges", "A target length reached only approximately"),
    ("Coordinates and formulas", "Python code in a formula"),
    ("The spec file itself", "An unknown key"),
    ("Output paths", "A second run on the same `--out`"),
    ("In FreeCAD", "A gap between two sides"),
    ("In FreeCAD", "Cancel during a solve"),
]


def github_anchor(heading):
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to '-'."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def page_sections(page_text):
    """The page read as {section title: (opening paragraph lines, table header lines, rows)}:
    the header is the first two '|' lines of the section's first table."""
    lines = page_text.splitlines()
    if not lines or not lines[0].startswith("# "):
        raise SystemExit("docs/troubleshooting.md must start with its '# ' title")
    opening, sections, current = [], {}, None
    for line in lines[1:]:
        if line.startswith("## "):
            current = line[3:].strip()
            sections[current] = ([], [], [])
            continue
        if current is None:
            opening.append(line)
            continue
        _, header, rows = sections[current]
        if line.startswith("|"):
            (header if len(header) < 2 else rows).append(line)
    return opening, sections


def first_cell(row):
    return re.split(r"(?<!\\)\|", row.strip())[1].strip()


def _relative_to_root(line):
    return RELATIVE_LINK.sub(lambda m: f"](docs/{m.group(1)})", line)


def section_markdown(page_text, common=COMMON):
    """The README's section body (between the markers) for the page's text."""
    opening, sections = page_sections(page_text)
    while opening and not opening[0].strip():
        opening.pop(0)
    first_paragraph = opening[:opening.index("")] if "" in opening else opening
    body = [BEGIN, "", *map(_relative_to_root, first_paragraph), "",
            "The commonest messages are below, copied from "
            "[docs/troubleshooting.md](docs/troubleshooting.md),",
            "which has every bad input (over a hundred), its message and its fix.", ""]
    chosen = {}
    for section, name in common:
        if section not in sections:
            raise SystemExit(f"docs/troubleshooting.md has no section '## {section}'")
        matches = [row for row in sections[section][2] if first_cell(row) == name]
        if len(matches) != 1:
            raise SystemExit(f"docs/troubleshooting.md '## {section}': {len(matches)} rows "
                             f"named {name!r}, need exactly one; fix COMMON in {__file__}")
        chosen.setdefault(section, []).append(matches[0])
    for section, rows in chosen.items():
        link = f"docs/troubleshooting.md#{github_anchor(section)}"
        body += [f"**{section}** ([all rows]({link})):", "",
                 *map(_relative_to_root, sections[section][1] + rows), ""]
    return "\n".join(body).rstrip() + "\n\n" + END


def readme_with_section(readme_text, page_text, common=COMMON):
    """The README with its Troubleshooting section (from its heading to the next '## ' heading
    or the end) replaced by the generated one."""
    start = readme_text.find(f"\n{HEADING}\n")
    if start < 0:
        raise SystemExit(f"README.md has no '{HEADING}' heading")
    start += 1
    following = readme_text.find("\n## ", start + len(HEADING))
    end = len(readme_text) if following < 0 else following + 1
    tail = readme_text[end:]
    section = f"{HEADING}\n\n{section_markdown(page_text, common)}\n" + ("\n" if tail else "")
    return readme_text[:start] + section + tail


def _read(path):
    with open(path, encoding="utf-8") as stream:
        return stream.read()


if __name__ == "__main__":
    text = readme_with_section(_read(README), _read(PAGE))
    with open(README, "w", encoding="utf-8") as stream:
        stream.write(text)
    print(f"wrote the Troubleshooting section of {README}", file=sys.stderr)
