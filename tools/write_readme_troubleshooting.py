"""Write the README's "Troubleshooting" section from docs/troubleshooting.md, the one place the
tables are kept (tests/core/test_bad_inputs.py runs their rows; tests/core/test_readme.py
fails while the README's copy is out of date).

    /usr/bin/python3 tools/write_readme_troubleshooting.py      # rewrite README.md's section

The README shows the whole page because it is what a new user opens first and searches for
the message they got; editing happens in docs/ only.  The page's title is dropped, its
sections become subsections of the README's "## Troubleshooting", and relative links are
made relative to the repository root.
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


def section_markdown(page_text):
    """The README's section body (between the markers) for the page's text."""
    lines = page_text.splitlines()
    if not lines or not lines[0].startswith("# "):
        raise SystemExit("docs/troubleshooting.md must start with its '# ' title")
    body = []
    for line in lines[1:]:
        if line.startswith("#"):             # ## Boundary -> ### Boundary
            line = "#" + line
        body.append(RELATIVE_LINK.sub(lambda m: f"](docs/{m.group(1)})", line))
    while body and not body[0].strip():
        body.pop(0)
    note = ["The tables below are `docs/troubleshooting.md`, copied here so that the message you",
            "got can be found on this page."]
    return "\n".join([BEGIN, "", *note, "", *body]).rstrip() + "\n\n" + END


def readme_with_section(readme_text, page_text):
    """The README with its Troubleshooting section (from its heading to the next '## ' heading
    or the end) replaced by the generated one."""
    start = readme_text.find(f"\n{HEADING}\n")
    if start < 0:
        raise SystemExit(f"README.md has no '{HEADING}' heading")
    start += 1
    following = readme_text.find("\n## ", start + len(HEADING))
    end = len(readme_text) if following < 0 else following + 1
    tail = readme_text[end:]
    section = f"{HEADING}\n\n{section_markdown(page_text)}\n" + ("\n" if tail else "")
    return readme_text[:start] + section + tail


def _read(path):
    with open(path, encoding="utf-8") as stream:
        return stream.read()


if __name__ == "__main__":
    text = readme_with_section(_read(README), _read(PAGE))
    with open(README, "w", encoding="utf-8") as stream:
        stream.write(text)
    print(f"wrote the Troubleshooting section of {README}", file=sys.stderr)
