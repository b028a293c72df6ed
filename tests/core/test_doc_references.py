"""The pages cite code by name, not by line: no `file.py:LINE` is left in README.md or docs/*.md
(line numbers rot with every edit above them), and every code span that names the package's
code by a dotted name (`core.solvers.flow.FlowSolver.step`, `cli.cmd_solve`,
`TrussWorkbench.spec.TOP_KEYS`) resolves in the source.

Names are resolved by reading the source with `ast`, never by importing it (many modules import
FreeCAD).  A dotted name is checked when its first part, after an optional `TrussWorkbench.`,
is one of the package's top-level modules or subpackages.  The module part maps to
TrussWorkbench/a/b.py or TrussWorkbench/a/b/__init__.py; each further part must then be bound
there: at module level by a def, class, assignment, annotated assignment or import (an import
from the package is followed), inside a class by a def, class or assignment of its body, inside
a def by a nested def or class (`linsolve.FreeBlockSystem.factorize.solve`, as cProfile names
it).

Spec keys share the dotted form: `economy.max_groups` is a key of the [economy] table and
`economy/` is a package too.  A name whose first part is a table of the spec (`TOP_KEYS` in
spec.py) and whose second part is neither a module nor a name of that module is read as a spec
key and not checked; every other name, `core.solverz.flow` or `cli.cmd_slove`, must resolve.

A page that records the code as it was (docs/extending.md measures the baseline `b24d4c9`) may
name what is gone since; those names are listed in GONE, and each must stay gone and cited."""

import ast
import glob
import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE = os.path.join(ROOT, "TrussWorkbench")
PAGES = sorted([os.path.join(ROOT, "README.md")] + glob.glob(os.path.join(ROOT, "docs", "*.md")))
IDS = [os.path.relpath(p, ROOT) for p in PAGES]

FENCE = re.compile(r"^ {0,3}```.*?^ {0,3}```[^\n]*$", re.M | re.S)
CODE_SPAN = re.compile(r"(`+)(.+?)\1", re.S)
# `flow.py:441`, `core/solvers/flow.py:84-89`, `make.py:143,158`; and a bare `:163` or
# `:242-262` code span, the same reference with its file named earlier in the sentence
LINE_REFERENCE = re.compile(r"[\w/.-]+\.py:\d+|`:\d+(?:[-,]\d+)*`")
DOTTED = re.compile(r"[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+")

# Names of the code at b24d4c9 that the baseline of docs/extending.md ("Known debts") cites and
# that issue 11 removed: the choice lists and truss defaults now in core.catalog, the lazy
# re-export of sphere_patch, the monkeypatching hooks.
GONE = {
    "docs/extending.md": {
        "core.layouts.bezier.LATTICES",
        "core.layouts.layout.LATTICES",
        "core.layouts.patch.__getattr__",
        "core.solvers.flow.MINIMAL_SURFACES",
        "document.run._hooks",
        # the [flow], [redistribution] and [truss] choices and properties are the rows'
        # (core/flow_inputs.py, fabrication/spec_table.py) since issue 21 item 1
        "objects.form_finding.METHODS",
        "objects.form_finding.MODELS",
        "objects.solving.solver_properties",
        "spec.DEFAULT_FAMILIES",
        "spec.TRUSS_DEFAULTS_MM",
        "spec.parse.METHODS",
        "spec.parse.MODELS",
        "spec.parse.PROFILES",
    },
}


def _read(path):
    with open(path, encoding="utf-8") as stream:
        return stream.read()


def line_references(text):
    """The `file.py:LINE` references of a page (anywhere, code blocks included)."""
    return LINE_REFERENCE.findall(text)


def dotted_spans(text):
    """The code spans outside fenced blocks that are a dotted name (a trailing `()` dropped)."""
    spans = (match.group(2).strip() for match in CODE_SPAN.finditer(FENCE.sub("", text)))
    return [span for span in (s[:-2] if s.endswith("()") else s for s in spans)
            if DOTTED.fullmatch(span)]


def _module_file(parts):
    """The file of module TrussWorkbench.<parts>, or None."""
    base = os.path.join(PACKAGE, *parts)
    for path in (base + ".py", os.path.join(base, "__init__.py")):
        if os.path.isfile(path):
            return path
    return None


_TREES = {}


def _tree(path):
    if path not in _TREES:
        _TREES[path] = ast.parse(_read(path), filename=path)
    return _TREES[path]


def _statements(body):
    """The statements of a body, those inside if/try/with/for/while blocks included (a name
    bound there, as in `try: import x except ImportError: x = None`, is bound in the scope)."""
    for node in body:
        yield node
        for field in ("body", "orelse", "finalbody", "handlers"):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                yield from _statements(getattr(node, field, None) or [])


def _targets(node):
    """The names an assignment binds (tuples unpacked)."""
    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
    names = []
    for target in targets:
        names += [n.id for n in ast.walk(target) if isinstance(n, ast.Name)]
    return names


def _binding(body, name, scope):
    """What binds `name` in a body: a def or class node, "assignment", an ImportFrom node,
    or None.  `scope` is "module", "class" or "function" (a def binds only nested defs)."""
    for node in _statements(body):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            if node.name == name:
                return node
        elif scope == "function":
            continue
        elif isinstance(node, (ast.Assign, ast.AnnAssign)) and name in _targets(node):
            return "assignment"
        elif scope == "module" and isinstance(node, (ast.Import, ast.ImportFrom)):
            for alias in node.names:
                if (alias.asname or alias.name.split(".")[0]) == name:
                    return node
    return None


def _resolve_in(module_parts, names):
    """None if names[0].names[1]... is bound in module TrussWorkbench.<module_parts>, else the
    first part that is not."""
    path = _module_file(module_parts)
    if not names:
        return None
    if path is None:
        return names[0]
    if os.path.basename(path) == "__init__.py" and _module_file(module_parts + [names[0]]):
        return _resolve_in(module_parts + [names[0]], names[1:])
    node = _binding(_tree(path).body, names[0], "module")
    if isinstance(node, ast.ImportFrom):
        if not node.level:                  # numpy, FreeCAD, ...: bound, not followed
            return None
        is_package = os.path.basename(path) == "__init__.py"
        base = module_parts[:len(module_parts) - node.level + (1 if is_package else 0)]
        source = base + (node.module.split(".") if node.module else [])
        alias = next(a for a in node.names if (a.asname or a.name) == names[0])
        return _resolve_in(source, [alias.name] + names[1:])
    if isinstance(node, ast.Import):
        return None
    if node is None:
        return names[0]
    for name in names[1:]:
        if not isinstance(node, ast.AST):   # an assignment: its attributes are not read
            return name
        scope = "class" if isinstance(node, ast.ClassDef) else "function"
        node = _binding(node.body, name, scope)
        if node is None:
            return name
    return None


def _top_modules():
    """The package's top-level modules and subpackages, from its files."""
    names = set()
    for entry in os.listdir(PACKAGE):
        if entry.endswith(".py"):
            names.add(entry[:-3])
        elif os.path.isfile(os.path.join(PACKAGE, entry, "__init__.py")):
            names.add(entry)
    return names - {"__init__"}


def _spec_tables():
    """The top-level tables of a spec, read from spec.py's TOP_KEYS."""
    for node in _tree(os.path.join(PACKAGE, "spec", "parse.py")).body:
        if isinstance(node, ast.Assign) and "TOP_KEYS" in _targets(node):
            return set(ast.literal_eval(node.value))
    raise AssertionError("spec.py has no TOP_KEYS: say here how the spec's tables are named")


# the loose modules of the package root, moved into folders by layer (issue 21 item 5): a page
# that still cites one names what no longer exists there
MOVED = {"run_document": "document.run", "make": "document.make", "geometry": "document.geometry",
         "freecad_path": "document.freecad_path", "output_set": "output",
         "spec_reader": "spec.reader", "spec_layout": "spec.layout"}


def unresolved(name, modules=None, tables=None):
    """Why a dotted name of a page does not resolve, or None (resolved, or not a name of the
    package's code: a spec key, `cli.py`, `numpy.linalg`)."""
    modules = _top_modules() if modules is None else modules
    tables = _spec_tables() if tables is None else tables
    parts = name.split(".")
    if parts[0] == "TrussWorkbench":
        parts = parts[1:]
    if parts and parts[0] in MOVED and parts[-1] not in ("py", "md", "toml"):
        return f"moved to {MOVED[parts[0]]}"
    if not parts or parts[0] not in modules or parts[-1] in ("py", "md", "toml"):
        return None
    missing = _resolve_in(parts[:1], parts[1:])
    if missing is None:
        return None
    if parts[0] in tables and missing == parts[1]:
        return None                         # `economy.max_groups`: a key of the [economy] table
    return f"no {missing!r}"


@pytest.mark.parametrize("path", PAGES, ids=IDS)
def test_no_line_numbers(path):
    """A line number is right only until the next edit above it: name the function instead."""
    found = line_references(_read(path))
    assert not found, f"{os.path.relpath(path, ROOT)} cites code by line number: {found}"


def test_every_dotted_name_resolves():
    """Every `module.name` of the pages names a module, class, def or constant that exists."""
    modules, tables = _top_modules(), _spec_tables()
    problems = []
    for path, page in zip(PAGES, IDS):
        for name in sorted(set(dotted_spans(_read(path)))):
            why = unresolved(name, modules, tables)
            if why and name not in GONE.get(page, ()):
                problems.append(f"{page}: `{name}`: {why}")
    assert not problems, "names in the docs that the source does not define:\n" + \
        "\n".join(problems)


def test_gone_names_stay_gone():
    """A GONE name that exists again, or that its page no longer cites, leaves the list."""
    stale = []
    for page, names in sorted(GONE.items()):
        cited = set(dotted_spans(_read(os.path.join(ROOT, page))))
        stale += [f"{page}: `{name}`: " + ("not cited" if name not in cited else "exists")
                  for name in sorted(names) if name not in cited or not unresolved(name)]
    assert not stale, "take these off GONE:\n" + "\n".join(stale)


def test_the_checks_can_fail():
    """Names that exist pass, wrong ones are found, spec keys and file names are left alone."""
    assert line_references("see `core/solvers/flow.py:441` and (`:98`, `:242-262`)") == \
        ["core/solvers/flow.py:441", "`:98`", "`:242-262`"]
    text = ("`core.solvers.flow.FlowSolver.step` `TrussWorkbench.cli.commands.cmd_solve()` "
            "`spec.parse.TOP_KEYS` `document.run.run_spec` `output.OutputSet.commit`"
            " `core.solvers.linsolve.FreeBlockSystem.factorize.solve` `fabrication.fabricate`"
            " `economy.max_groups` `analysis.supports` `flow.time_step` `cli.py` `numpy.linalg`"
            " `core.solvers.flow.FlowSolver.stepp` `cli.cmd_slove` `core.solverz.flow`"
            " `economy.step.nothing` `spec.parse.TOP_KEYS.count` `run_document.run_spec`"
            "\n```\n`cli.fenced`\n```\n")
    found = {name: unresolved(name) for name in dotted_spans(text)}
    assert "cli.fenced" not in found
    assert {name: why for name, why in found.items() if why} == {
        "core.solvers.flow.FlowSolver.stepp": "no 'stepp'",
        "cli.cmd_slove": "no 'cmd_slove'",
        "core.solverz.flow": "no 'solverz'",
        "economy.step.nothing": "no 'nothing'",
        "spec.parse.TOP_KEYS.count": "no 'count'",
        "run_document.run_spec": "moved to document.run",
    }
