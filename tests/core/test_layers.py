"""docs/architecture.md's layer table as a test: every module of TrussWorkbench/ has a layer,
imports (function-local ones too) only its own layer and those below, save the exceptions
named here with their reason; the page's table names the same paths in the same rows; and no
module reads another module's private (``_name``) attribute.

The import graph is test_import_graph's walk.
"""

import ast
import re

from test_import_graph import ROOT, import_graph, modules

# path under TrussWorkbench/ (a file, or a folder ending in "/") -> layer; the longest match wins
LAYERS = {
    "core/errors.py": 0,
    "core/": 1,
    "meshing/": 2, "analysis/": 2, "economy/": 2, "fabrication/": 2,
    "spec/": 3, "economy/spec_table.py": 3, "analysis/spec_table.py": 3, "output/": 3,
    "document/": 4, "headless/": 4, "fabrication/solids.py": 4,
    "fabrication/step_export.py": 4, "objects/": 4,
    "cli/": 5, "__main__.py": 5, "__init__.py": 5,
    "gui/": 6,
}
# (importer, imported) upward, each for a reason the code says at the import
UPWARD = {
    ("TrussWorkbench.document.make", "TrussWorkbench.gui.view_providers"):
        "document.make._attach: the view provider, only when FreeCAD.GuiUp",
    ("TrussWorkbench.fabrication.outputs", "TrussWorkbench.fabrication.step_export"):
        "write_outputs: Part and Import only when the STEP file is asked for (run)",
}
# x._name outside the module that defines _name: scipy's LinearOperator hooks, set on purpose
FOREIGN_PRIVATE = {("TrussWorkbench.core.solvers.linsolve", "_mul_vector"),
                   ("TrussWorkbench.core.solvers.linsolve", "_mul_multivector")}


def path_of(module, file):
    relative = file.relative_to(ROOT)
    if relative.name == "__init__.py" and len(relative.parts) > 1:
        return relative.parent.as_posix() + "/"
    return relative.as_posix()


def layer_of(path):
    matches = [key for key in LAYERS
               if path == key or (key.endswith("/") and path.startswith(key))]
    return LAYERS[max(matches, key=len)] if matches else None


def upward_imports(graph, files):
    layers = {m: layer_of(path_of(m, f)) for m, f in files.items()}
    return sorted((m, d, layers[m], layers[d]) for m, deps in graph.items() for d in deps
                  if layers[d] > layers[m] and (m, d) not in UPWARD)


def test_every_module_has_a_layer():
    files = modules()
    assert {m for m, f in files.items() if layer_of(path_of(m, f)) is None} == set()


def test_no_module_imports_a_layer_above_its_own():
    graph, _ = import_graph()
    assert upward_imports(graph, modules()) == []
    # the exceptions are real: each is an import that exists
    assert all(d in graph[m] for m, d in UPWARD), [k for k in UPWARD if k[1] not in graph[k[0]]]


def test_the_check_finds_an_upward_import():
    files = modules()
    graph = {m: set() for m in files}
    graph["TrussWorkbench.core.pipeline"] = {"TrussWorkbench.fabrication.members"}
    assert upward_imports(graph, files) == [
        ("TrussWorkbench.core.pipeline", "TrussWorkbench.fabrication.members", 1, 2)]


def layer_table():
    """{layer: text of its "where" cell without parentheses} from docs/architecture.md."""
    text = (ROOT.parent / "docs" / "architecture.md").read_text(encoding="utf-8")
    section = text.split("\n## Layers\n", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        match = re.match(r"\| (\d) [^|]+\| ([^|]+) \|", line)
        if match:
            rows[int(match.group(1))] = re.sub(r"\([^)]*\)", "", match.group(2))
    return rows


def test_the_architecture_page_names_the_same_layers():
    rows = layer_table()
    assert sorted(rows) == sorted(set(LAYERS.values()))
    for layer, cell in rows.items():
        named = set(re.findall(r"`([^`]+)`", cell))
        expected = {path for path, n in LAYERS.items() if n == layer}
        # the page writes paths under TrussWorkbench/ and may add InitGui.py beside gui/
        named = {p for p in named if p != "InitGui.py"}
        assert named == expected, (layer, sorted(named ^ expected))


def defined_private_names(tree):
    """The _names a module defines: defs, classes, assigned names and attributes."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
    return {n for n in names if n.startswith("_") and not n.startswith("__")}


def foreign_private_reads(module, tree):
    own = defined_private_names(tree)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") and \
                not node.attr.startswith("__") and node.attr not in own and \
                (module, node.attr) not in FOREIGN_PRIVATE:
            found.append(f"{module}:{node.lineno} {ast.unparse(node)}")
    return found


def test_no_module_reads_another_modules_private_attribute():
    found = []
    for module, file in modules().items():
        found += foreign_private_reads(module, ast.parse(file.read_text(encoding="utf-8")))
    assert found == []


def test_the_check_finds_a_private_read():
    tree = ast.parse("def f(side):\n    return side._points\n")
    assert foreign_private_reads("m", tree) == ["m:2 side._points"]
    own = ast.parse("class S:\n    def __init__(self):\n        self._points = 1\n"
                    "def f(side):\n    return side._points\n")
    assert foreign_private_reads("m", own) == []
