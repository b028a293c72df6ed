"""`solve SPEC --out DIR` and `run SPEC --out DIR` write reports with the same keys (issue 21,
item 3): for every examples/*.toml the nested key paths of the two reports are compared, list
items by the keys of each dict item, and only the FreeCAD-only keys (docs/spec.md, "The
report") and the one documented exception may differ.

Both commands run in this process (``cli.main``) on a copy of the example with fewer flow
steps: the keys do not depend on the step count, and every other table ([analysis],
[economy], ...) is kept.
"""

import glob
import json
import os
import re
import time

import pytest

from TrussWorkbench.document.freecad_path import ensure_freecad

FreeCAD = ensure_freecad()

from TrussWorkbench import cli  # noqa: E402
from TrussWorkbench.core.solvers.two_phase import phases_report  # noqa: E402
from TrussWorkbench.objects.form_finding import (  # noqa: E402
    TYPE as FORM_FINDING, phase_columns_of)
from TrussWorkbench.spec import load_spec  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml")))
STEPS = 50

# What only `run` writes: the FreeCAD document and the STEP file it exports.
FREECAD_ONLY = {"files.document", "files.step", "truss.step_bytes"}
# The one known difference (docs/spec.md, "The report"): `solve` measures the economy's moved
# nodes against the finer reference surface of a two-phase or static solve; the document keeps
# no such surface (a FormFinding stores its result, not the fine minimal surface it remeshed
# onto), so `run` leaves the key out rather than report a number measured otherwise.
SOLVE_ONLY = {"economy.max_distance_to_reference"}


def key_paths(value, prefix=""):
    """The dotted key paths of a report: a dict's keys (recursively); a list's dict items
    give their keys under the list's path (``phases.name``), so every item is compared."""
    paths = set()
    if isinstance(value, dict):
        for key, item in value.items():
            path = f"{prefix}.{key}" if prefix else str(key)
            paths.add(path)
            paths |= key_paths(item, path)
    elif isinstance(value, list):
        for item in value:
            paths |= key_paths(item, prefix)
    return paths


def item_keys(value, prefix="", found=None):
    """{list path: the distinct key lists of its dict items, in order}: a key that only some
    items have (the first phase's ``vertices``) must be so on both paths; how many items a
    list has (cut-list groups) is a number, not a key."""
    found = {} if found is None else found
    if isinstance(value, dict):
        for key, item in value.items():
            item_keys(item, f"{prefix}.{key}" if prefix else str(key), found)
    elif isinstance(value, list):
        kinds = found.setdefault(prefix, [])
        for item in value:
            if isinstance(item, dict) and sorted(item) not in kinds:
                kinds.append(sorted(item))
            item_keys(item, prefix, found)
    return found


def fewer_steps(text, steps=STEPS):
    """The spec's text with ``steps`` flow steps ([flow] steps replaced, or added)."""
    lines = text.splitlines()
    table, flow_at = None, None
    for index, line in enumerate(lines):
        header = re.match(r"\s*\[([^\[\]]+)\]\s*(#.*)?$", line)
        if header:
            table = header.group(1).strip()
            if table == "flow":
                flow_at = index
            continue
        if table == "flow" and re.match(r"\s*steps\s*=", line):
            lines[index] = f"steps = {steps}"
            return "\n".join(lines) + "\n"
    if flow_at is None:
        return text + f"\n[flow]\nsteps = {steps}\n"
    lines.insert(flow_at + 1, f"steps = {steps}")
    return "\n".join(lines) + "\n"


def absolute_files(text, folder):
    """``file = "..."`` paths (a [surface] mesh or STEP face) made absolute: they are read
    relative to the spec's folder, and the copy lives elsewhere."""
    def absolute(match):
        path = match.group(2)
        return f'{match.group(1)}"{os.path.join(folder, path)}"' if not os.path.isabs(path) \
            else match.group(0)
    return re.sub(r'^(\s*file\s*=\s*)"([^"]*)"', absolute, text, flags=re.MULTILINE)


def quick_copy(example, folder):
    with open(example, encoding="utf-8") as stream:
        text = absolute_files(fewer_steps(stream.read()), os.path.dirname(example))
    path = os.path.join(folder, os.path.basename(example))
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(text)
    return path


def reports(example, folder):
    """(solve's report, run's report) of ``example`` with fewer steps, both written into
    folders under ``folder`` by ``cli.main``."""
    spec_path = quick_copy(example, str(folder))
    name = load_spec(spec_path).name
    found = []
    for command in ("solve", "run"):
        out = os.path.join(str(folder), command)
        assert cli.main([command, spec_path, "--out", out, "--quiet"]) == 0, command
        with open(os.path.join(out, f"{name}-report.json"), encoding="utf-8") as stream:
            found.append(json.load(stream))
    return found


def differences(solve, run):
    """(keys only in solve, keys only in run, list items whose keys differ) after the allowed
    differences."""
    solve_keys, run_keys = key_paths(solve), key_paths(run)
    only_solve = solve_keys - run_keys - SOLVE_ONLY
    only_run = run_keys - solve_keys - FREECAD_ONLY
    solve_items, run_items = item_keys(solve), item_keys(run)
    items = {path: (solve_items.get(path), run_items.get(path))
             for path in set(solve_items) | set(run_items)
             if [_allowed(path, keys) for keys in solve_items.get(path) or []] !=
             [_allowed(path, keys) for keys in run_items.get(path) or []]}
    return only_solve, only_run, items


def _allowed(path, keys):
    """A list item's keys without the allowed differences."""
    return [k for k in keys if f"{path}.{k}" not in FREECAD_ONLY | SOLVE_ONLY]


@pytest.mark.parametrize("example", EXAMPLES, ids=[os.path.basename(p) for p in EXAMPLES])
def test_solve_and_run_reports_have_the_same_keys(example, tmp_path):
    started = time.perf_counter()
    solve, run = reports(example, tmp_path)
    only_solve, only_run, items = differences(solve, run)
    assert not only_solve and not only_run and not items, \
        (f"only in solve: {sorted(only_solve)}; only in run: {sorted(only_run)}; "
         f"list items: {items}")
    # the FreeCAD-only keys are there, and `files` names exactly the files in --out
    assert FREECAD_ONLY <= key_paths(run)
    for command, report in (("solve", solve), ("run", run)):
        out = tmp_path / command
        assert report["files"]["report"] == str(out / f"{solve['name']}-report.json")
        assert sorted(report["files"].values()) == sorted(str(p) for p in out.iterdir())
    if "phases" in solve:
        check_phases(solve, run, tmp_path / "run" / f"{solve['name']}.FCStd")
    print(f"{os.path.basename(example)}: {time.perf_counter() - started:.1f} s")


def check_phases(solve, run, document):
    """A two-phase run reports the phases of `solve` (all but the seconds are the same
    numbers), and its saved FormFinding gives them back after a reopen."""
    def untimed(phases):
        return [{k: v for k, v in row.items() if k != "seconds"} for row in phases]
    assert untimed(run["phases"]) == untimed(solve["phases"])
    doc = FreeCAD.openDocument(str(document))
    try:
        form = next(o for o in doc.Objects
                    if getattr(getattr(o, "Proxy", None), "Type", "") == FORM_FINDING)
        assert phases_report(**phase_columns_of(form)) == run["phases"]
    finally:
        FreeCAD.closeDocument(doc.Name)


def test_a_key_on_one_path_only_is_found():
    """The comparison sees a key that one path adds (at the top, nested, in one list item)."""
    report = {"name": "x", "truss": {"members": 1}, "phases": [{"name": "a", "vertices": 3},
                                                               {"name": "b"}]}
    same = json.loads(json.dumps(report))
    assert differences(report, same) == (set(), set(), {})
    for change in (lambda r: r.update(extra=1), lambda r: r["truss"].update(extra=1),
                   lambda r: r["phases"][1].update(vertices=1)):
        other = json.loads(json.dumps(report))
        change(other)
        assert differences(report, other) != (set(), set(), {})
        assert differences(other, report) != (set(), set(), {})
    other = json.loads(json.dumps(report))
    other["truss"]["step_bytes"] = 10                   # FreeCAD-only: allowed
    assert differences(report, other) == (set(), set(), {})
