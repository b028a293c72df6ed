"""The public seams carry type hints (issue 21 item 7): every public function and method of
core/pipeline.py, core/mesh/operators.py and objects/base.py, and the make_* factories of
document/make.py, annotates each parameter (but self/cls) and its return.  Read with ast, so that
objects/base.py and document/make.py need no FreeCAD here."""

import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2] / "TrussWorkbench"

# file -> the prefix a function's name needs to be checked (None: every public name)
SEAMS = {"core/pipeline.py": None, "core/mesh/operators.py": None, "objects/base.py": None,
         "document/make.py": "make_"}


def public_functions(tree, prefix=None):
    """(qualified name, def) of the module's public functions and its classes' public methods
    (nested functions are private to their function)."""
    found = []
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and not node.name.startswith("_") and prefix is None:
            found += [(f"{node.name}.{item.name}", item) for item in node.body
                      if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef))
                      and not item.name.startswith("_")]
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) \
                and not node.name.startswith("_") and node.name.startswith(prefix or ""):
            found.append((node.name, node))
    return found


def missing_hints(function, method):
    """The parameters without an annotation (and "return" when the return has none)."""
    args = function.args
    positional = args.posonlyargs + args.args
    if method and positional and positional[0].arg in ("self", "cls"):
        positional = positional[1:]
    every = positional + args.kwonlyargs + [a for a in (args.vararg, args.kwarg) if a]
    missing = [a.arg for a in every if a.annotation is None]
    return missing + (["return"] if function.returns is None else [])


def offenders(source, prefix=None):
    return [f"{name}: {', '.join(missing)}"
            for name, function in public_functions(ast.parse(source), prefix)
            if (missing := missing_hints(function, "." in name))]


def test_every_public_seam_function_is_annotated():
    found, bad = 0, []
    for path, prefix in SEAMS.items():
        functions = public_functions(ast.parse((ROOT / path).read_text(encoding="utf-8")),
                                     prefix)
        found += len(functions)
        bad += [f"{path} {line}" for line in
                offenders((ROOT / path).read_text(encoding="utf-8"), prefix)]
    assert found > 50           # the walk saw the seams
    assert bad == [], "missing type hints:\n" + "\n".join(bad)


def test_the_check_finds_a_missing_hint():
    source = ("def a(x: int) -> int: ...\n"
              "def b(x, *, y: int = 0): ...\n"
              "def _private(x): ...\n"
              "def make_c(x: int): ...\n"
              "class K:\n"
              "    def m(self, z) -> None: ...\n"
              "    @classmethod\n"
              "    def k(cls) -> None: ...\n"
              "    def _hidden(self, z): ...\n")
    assert offenders(source) == ["b: x, return", "make_c: return", "K.m: z"]
    assert offenders(source, "make_") == ["make_c: return"]
