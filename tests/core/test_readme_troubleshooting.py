"""The README's Troubleshooting section is made from docs/troubleshooting.md (one source, copied
by tools/write_readme_troubleshooting.py): its opening paragraph and the commonest rows, word
for word, and the page keeps every row issue 10 added."""

import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from write_readme_troubleshooting import (  # noqa: E402
    BEGIN, COMMON, END, github_anchor, page_sections, readme_with_section)
sys.path.pop(0)


def _read(*parts):
    with open(os.path.join(ROOT, *parts), encoding="utf-8") as stream:
        return stream.read()


README, PAGE = _read("README.md"), _read("docs", "troubleshooting.md")
COPY = README[README.index(BEGIN):README.index(END)]


def test_the_readme_section_is_made_from_the_docs_page():
    assert README == readme_with_section(README, PAGE), \
        "README.md's Troubleshooting is out of date: run " \
        "/usr/bin/python3 tools/write_readme_troubleshooting.py"


def test_every_row_in_the_readme_is_a_row_of_its_section_on_the_page():
    """Rows in the README under '**Section**' are the page's rows of that '## Section'."""
    _, sections = page_sections(PAGE)
    section, shown = None, []
    for line in COPY.splitlines():
        if line.startswith("**"):
            section = line[2:line.index("**", 2)]
            assert section in sections, f"README quotes a section the page lacks: {section}"
        elif line.startswith("|"):
            header, rows = sections[section][1], sections[section][2]
            assert line in header + rows, f"README row not on the page under {section}: {line}"
            if line not in header:
                shown.append((section, line))
    assert len(shown) == len(COMMON) == len(set(shown))


def test_a_changed_row_on_the_page_makes_the_readme_stale():
    """The test above fails when the README lies: a row edited on the page alone."""
    row = next(line for line in PAGE.splitlines() if line.startswith("| Zero omega |"))
    edited = PAGE.replace(row, row.replace("must be above 0 ", "must be above zero "))
    assert readme_with_section(README, edited) != README
    assert "must be above zero" in readme_with_section(README, edited)


def test_a_chosen_row_missing_from_the_page_is_an_error():
    with pytest.raises(SystemExit, match="0 rows named 'Zero omega'"):
        readme_with_section(README, PAGE.replace("| Zero omega |", "| No omega |"))
    with pytest.raises(SystemExit, match="no section '## Nowhere'"):
        readme_with_section(README, PAGE, common=[("Nowhere", "Zero omega")])


def test_a_section_after_it_is_kept():
    """The section runs to the next '## ' heading: what follows it is left alone."""
    readme = "# T\n\n## Troubleshooting\n\nold text\n\n## Licence\n\nMIT\n"
    page = ("# Troubleshooting\n\nIntro, see [the numbers](numerics.md).\n\nSecond paragraph.\n"
            "\n## A b (`[c]`)\n\n| x | y |\n|---|---|\n| one | 1 |\n| two | 2 |\n")
    text = readme_with_section(readme, page, common=[("A b (`[c]`)", "two")])
    assert text.startswith("# T\n\n## Troubleshooting\n\n" + BEGIN) and "old text" not in text
    assert text.endswith(f"{END}\n\n## Licence\n\nMIT\n")
    assert "[the numbers](docs/numerics.md)" in text and "Second paragraph" not in text
    assert "**A b (`[c]`)** ([all rows](docs/troubleshooting.md#a-b-c)):\n\n" \
           "| x | y |\n|---|---|\n| two | 2 |\n" in text
    assert "| one |" not in text
    assert readme_with_section(text, page, common=[("A b (`[c]`)", "two")]) == text


def test_github_anchor_of_the_pages_headings():
    """By hand, as GitHub makes them: lower case, punctuation gone, spaces to hyphens."""
    assert github_anchor("Structural check (`[analysis]`)") == "structural-check-analysis"
    assert github_anchor("In FreeCAD") == "in-freecad"
    assert github_anchor("Curve networks and imported meshes") == \
        "curve-networks-and-imported-meshes"


# what issue 10 added (a spec of tests/data/bad_specs or the words of an "Output paths" row);
# the page, the one source, keeps them (the README shows the commonest rows only)
ISSUE_10_ROWS = [
    "`huge_problem.toml`", "`huge_two_phase.toml`", "`huge_run_time.toml`",
    "`omega_beyond_float.toml`", "`tiny_diameter.toml`", "`huge_diameter.toml`",
    "`node_equal_diameter.toml`", "`formula_comment.toml`", "`formula_pole.toml`",
    "`formula_even_pole.toml`", "`huge_ply_mesh.toml`", "`truncated_ply_mesh.toml`",
    "`garbage_ply_mesh.toml`", "`nan_stl_mesh.toml`", "`huge_group_tolerance.toml`",
    "| A device node, FIFO or socket as the report |", "| A symbolic link as an output |",
    "| An input given as the report |", "| A folder named like an output file |",
    "| A folder that cannot be created |", "| A second run on the same `--out` |",
    "| A full disk |", "| A spec that is not a regular file |",
    "| A STEP surface that does not read |", "| A pipe whose reader has gone |",
    "| Divisions too large to solve |", "| A two-phase refinement too large |",
    "| A saved file with a value beyond a property's range (`Steps = 999999999`) |",
]


@pytest.mark.parametrize("row", ISSUE_10_ROWS)
def test_every_row_of_issue_10_is_on_the_page(row):
    assert any(line.startswith("|") and row in line for line in PAGE.splitlines())
