"""The README's Troubleshooting section is docs/troubleshooting.md (one source, copied by
tools/write_readme_troubleshooting.py), and it holds every row issue 10 added."""

import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from write_readme_troubleshooting import BEGIN, END, readme_with_section  # noqa: E402
sys.path.pop(0)


def _read(*parts):
    with open(os.path.join(ROOT, *parts), encoding="utf-8") as stream:
        return stream.read()


README, PAGE = _read("README.md"), _read("docs", "troubleshooting.md")


def test_the_readme_section_is_the_docs_page():
    assert README == readme_with_section(README, PAGE), \
        "README.md's Troubleshooting is out of date: run " \
        "/usr/bin/python3 tools/write_readme_troubleshooting.py"


def test_the_copy_keeps_every_row_and_only_moves_the_headings():
    copy = README[README.index(BEGIN):README.index(END)]
    rows = [line for line in PAGE.splitlines() if line.startswith("|")]
    assert rows and all(row in copy.splitlines() for row in rows)
    sections = [line for line in PAGE.splitlines() if line.startswith("## ")]
    assert [f"#{line}" for line in sections] == \
        [line for line in copy.splitlines() if line.startswith("### ")]


def test_a_section_after_it_is_kept():
    """The section runs to the next '## ' heading: what follows it is left alone."""
    readme = "# T\n\n## Troubleshooting\n\nold text\n\n## Licence\n\nMIT\n"
    page = "# Troubleshooting\n\nIntro, see [the numbers](numerics.md).\n\n## A\n\n| x |\n"
    text = readme_with_section(readme, page)
    assert text.startswith("# T\n\n## Troubleshooting\n\n" + BEGIN) and "old text" not in text
    assert text.endswith(f"{END}\n\n## Licence\n\nMIT\n")
    assert "### A\n" in text and "[the numbers](docs/numerics.md)" in text
    assert readme_with_section(text, page) == text


# what issue 10 added (a spec of tests/data/bad_specs or the words of an "Output paths" row)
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
def test_every_row_of_issue_10_is_in_the_readme(row):
    assert row in README[README.index(BEGIN):README.index(END)]
