"""Every relative link in README.md and docs/*.md resolves: the file exists, and an anchor
(#section) names a heading of that file as GitHub spells it.  Also every `docs/NAME.md` the
pages mention in code spans exists, so a page that was split or renamed leaves no stale name."""

import glob
import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAGES = sorted([os.path.join(ROOT, "README.md")] + glob.glob(os.path.join(ROOT, "docs", "*.md")))

FENCE = re.compile(r"^ {0,3}```.*?^ {0,3}```[^\n]*$", re.M | re.S)
CODE_SPAN = re.compile(r"(`+)(.+?)\1", re.S)
# [text](target) and ![alt](target), with an optional "title"
LINK = re.compile(r"!?\[[^\]]*\]\(\s*([^)\s]+)(?:\s+\"[^\"]*\")?\s*\)")
HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$", re.M)
DOCS_MENTION = re.compile(r"\bdocs/[\w.-]+\.md\b")


def _read(path):
    with open(path, encoding="utf-8") as stream:
        return stream.read()


def prose(text):
    """The text without fenced code blocks and code spans (a ']( ' in code is no link)."""
    return CODE_SPAN.sub("", FENCE.sub("", text))


def anchor(heading):
    """GitHub's anchor of a heading: lower case, every character but letters, digits, '_', '-'
    and spaces dropped (code marks and links keep their words), spaces to hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = re.sub(r"[^\w\- ]", "", text.lower())
    return text.replace(" ", "-")


def anchors(text):
    """The anchors of a page's headings; a repeated one gets -1, -2, ... as on GitHub."""
    seen, result = {}, set()
    for match in HEADING.finditer(FENCE.sub("", text)):
        name = anchor(match.group(2))
        count = seen.get(name, 0)
        seen[name] = count + 1
        result.add(name if count == 0 else f"{name}-{count}")
    return result


def broken_links(path, text):
    """The links of one page that do not resolve, as 'target: why'."""
    problems = []
    for target in LINK.findall(prose(text)):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):        # http:, https:, mailto:
            continue
        file_part, _, fragment = target.partition("#")
        resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) \
            if file_part else path
        if not os.path.exists(resolved):
            problems.append(f"{target}: no file {os.path.relpath(resolved, ROOT)}")
        elif fragment and resolved.endswith(".md") and fragment not in anchors(_read(resolved)):
            problems.append(f"{target}: no heading #{fragment} in "
                            f"{os.path.relpath(resolved, ROOT)}")
    return problems


@pytest.mark.parametrize("path", PAGES, ids=[os.path.relpath(p, ROOT) for p in PAGES])
def test_every_relative_link_resolves(path):
    assert broken_links(path, _read(path)) == []


@pytest.mark.parametrize("path", PAGES, ids=[os.path.relpath(p, ROOT) for p in PAGES])
def test_every_docs_page_named_exists(path):
    named = set(DOCS_MENTION.findall(_read(path)))
    assert sorted(n for n in named if not os.path.exists(os.path.join(ROOT, n))) == []


def test_the_readme_links_every_docs_page():
    """A page nobody links is a page nobody reads: the README's list names each one."""
    readme = _read(os.path.join(ROOT, "README.md"))
    pages = sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "*.md")))
    assert [p for p in pages if f"]({p})" not in readme] == []


def test_anchors_as_github_spells_them():
    """Anchors worked out by hand from GitHub's rule for headings of these pages."""
    assert anchor("One orchestration, two front ends") == "one-orchestration-two-front-ends"
    assert anchor("A lattice pattern: 2 source files (10 at `b24d4c9`)") == \
        "a-lattice-pattern-2-source-files-10-at-b24d4c9"
    assert anchor("n-sided outlines (**new**, `core/layouts/outline_patch.py`)") == \
        "n-sided-outlines-new-corelayoutsoutline_patchpy"
    assert anchor("The two-phase truss of 6501 members (`x.py --flow`, 2026-12-16 19:39)") == \
        "the-two-phase-truss-of-6501-members-xpy---flow-2026-12-16-1939"
    assert anchors("# A\n\n## A\n\n```\n# not a heading\n```\n") == {"a", "a-1"}


def test_a_broken_link_or_anchor_is_found(tmp_path):
    """The check can fail: a missing file, a missing heading; a link in code is no link."""
    page = tmp_path / "page.md"
    (tmp_path / "other.md").write_text("# Other\n\n## Real part\n", encoding="utf-8")
    text = ("# Page\n\n[ok](other.md#real-part) [self](#page) [web](https://x.org/a.md)\n"
            "[gone](missing.md) [bad anchor](other.md#unreal-part) [bad self](#nowhere)\n"
            "`[code](missing2.md)`\n\n```\n[fenced](missing3.md)\n```\n")
    page.write_text(text, encoding="utf-8")
    problems = broken_links(str(page), text)
    assert [p.split(":")[0] for p in problems] == \
        ["missing.md", "other.md#unreal-part", "#nowhere"]
