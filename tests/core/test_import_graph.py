"""The import graph of TrussWorkbench/ has no cycle and no module imports (or reaches through
an imported module) another's private name, and no source file is over 600 lines (issue 11).
The same walk as docs/architecture.md's cycle check: every import counts, function-local ones
too; an import of a parent package's __init__ does not (it is always imported first)."""

import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2] / "TrussWorkbench"


def modules():
    return {".".join(p.relative_to(ROOT.parent).with_suffix("").parts).removesuffix(".__init__"): p
            for p in ROOT.rglob("*.py")}


def import_graph():
    mods = modules()
    graph = {m: set() for m in mods}
    private = []
    for m, p in mods.items():
        package = m if p.name == "__init__.py" else m.rpartition(".")[0]
        tree = ast.parse(p.read_text(encoding="utf-8"))
        bound = set()       # names bound to one of the package's modules in this file
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")
                    base = ".".join(parts[:len(parts) - node.level + 1]
                                    + ([node.module] if node.module else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
                private += [f"{p.relative_to(ROOT.parent)}:{node.lineno} {a.name}"
                            for a in node.names
                            if a.name.startswith("_") and not a.name.startswith("__")]
                bound |= {a.asname or a.name for a in node.names if f"{base}.{a.name}" in mods}
            for t in targets:
                if t in mods and t != m and not m.startswith(t + "."):
                    graph[m].add(t)
        # module.private_name through an imported module counts as importing it
        private += [f"{p.relative_to(ROOT.parent)}:{node.lineno} {node.value.id}.{node.attr}"
                    for node in ast.walk(tree)
                    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in bound and node.attr.startswith("_")
                    and not node.attr.startswith("__")]
    return graph, private


def cycles(graph):
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
                on.discard(component[-1])
            if len(component) > 1:
                found.append(sorted(component))
    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_the_check_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles():
    graph, _ = import_graph()
    assert len(graph) > 100 and graph["TrussWorkbench.cli"]    # the walk saw the package
    assert cycles(graph) == []


def test_no_private_name_is_imported_across_modules():
    assert import_graph()[1] == []


SOURCE_LINE_LIMIT = 600      # issue 11: a file stays small enough to read in one sitting


def test_no_source_file_is_over_the_line_limit():
    lengths = {str(p.relative_to(ROOT.parent)): len(p.read_text(encoding="utf-8").splitlines())
               for p in list(ROOT.rglob("*.py")) + list(ROOT.parent.glob("Init*.py"))}
    assert len(lengths) > 100 and lengths["TrussWorkbench/cli/commands.py"] > 0
    assert {path: n for path, n in lengths.items() if n > SOURCE_LINE_LIMIT} == {}
