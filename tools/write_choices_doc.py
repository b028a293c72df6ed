"""Write docs/choices.md from the catalog (TrussWorkbench/core/catalog.py), the one place the
choices are declared.  tests/core/test_catalog.py fails while the page is out of date.

    /usr/bin/python3 tools/write_choices_doc.py          # rewrite docs/choices.md
"""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from TrussWorkbench.core import catalog  # noqa: E402

PAGE = os.path.join(ROOT, "docs", "choices.md")


def choices_markdown():
    lines = ["# Choices", "",
             "Generated from `TrussWorkbench/core/catalog.py` by `tools/write_choices_doc.py`;",
             "do not edit by hand. The spec key is given first, the default is in bold. The",
             "same names are the FreeCAD enumeration properties' values and the `make_*`",
             "keywords' values. An unknown name is refused with one line listing these.", ""]
    for table in catalog.ALL:
        lines += [f"## `{table.key}`", "", "| name | label | what it is |", "|---|---|---|"]
        for row in table:
            name = f"**`{row.name}`**" if row.name == table.default else f"`{row.name}`"
            lines.append(f"| {name} | {row.label} | {row.tooltip} |")
        lines.append("")
    lines += ["## Lattice patterns in detail", "",
              "| pattern | topology | families (default in bold) | clipped outline | static "
              "remeshing |", "|---|---|---|---|---|"]
    for row in catalog.PATTERNS:
        families = ", ".join(f"**{f}**" if f in row.default_families else f
                             for f in row.families)
        lines.append(f"| `{row.name}` | {row.topology} | {families} | "
                     f"{'yes' if row.clipped else 'no'} | {'yes' if row.static else 'no'} |")
    defaults = catalog.TRUSS_DEFAULTS
    lines += ["", "## Defaults", "",
              f"- `flow.time_step` {catalog.TIME_STEP:g} (dimensionless, from "
              f"{catalog.MIN_TIME_STEP:g} to {catalog.MAX_TIME_STEP:g}), `flow.steps` "
              f"{catalog.STEPS}.",
              f"- Truss (mm, converted to the spec's units): diameter {defaults.diameter:g}, "
              f"wall {defaults.wall:g}, node_diameter {defaults.node_diameter:g} (at least 2.5 x "
              f"the diameter), group_tolerance {defaults.group_tolerance:g}.", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    with open(PAGE, "w", encoding="utf-8") as stream:
        stream.write(choices_markdown())
    print(f"wrote {PAGE}")
