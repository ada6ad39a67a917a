"""The workflow's own Python modules a script imports, directly or through other modules, so that a
rule can list them as inputs: editing any module a job runs then reruns that job, and nothing else.
A script is a rule's entry point in workflows/scripts/; the modules are the chutewave_workflow
package's, found under workflows/ by their import names."""


import ast
import os

PACKAGE = "chutewave_workflow"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # workflows/, which holds the package
SCRIPTS = os.path.join(ROOT, "scripts")


def module_file(name: str) -> str | None:
    """The file of a workflow module by its import name ("chutewave_workflow.tables",
    "chutewave_workflow.figs.common"); None for a module that is not the workflow's own (numpy,
    matplotlib, the standard library, and a bare `tables`, which is PyTables')."""
    if name.split(".")[0] != PACKAGE:
        return None
    base = os.path.join(ROOT, *name.split("."))
    for path in (base + ".py", os.path.join(base, "__init__.py")):
        if os.path.isfile(path):
            return path
    return None


def _package(path: str, level: int) -> str | None:
    """The import name of the package a relative import of `level` dots in `path` starts from
    ("chutewave_workflow.cwflow" for `from .grid import` in cwflow/study.py); None outside the package."""
    parts = os.path.relpath(os.path.dirname(path), ROOT).split(os.sep)
    if parts[0] != PACKAGE:
        return None
    parts = [] if parts == ["."] else parts
    if parts[:1] == [".."] or level - 1 > len(parts):
        return None
    return ".".join(parts[:len(parts) - (level - 1)])


def _imported(path: str) -> set[str]:
    tree = ast.parse(open(path).read(), filename=path)
    names = set()
    for node in ast.walk(tree):  # imports inside functions count too: they run as well
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # from .grid import x, from . import grid: relative to the file's package
                pkg = _package(path, node.level)
                if pkg is None:
                    continue
                base = ".".join(p for p in (pkg, base) if p)
            if base:
                names.add(base)
            names.update(f"{base}.{a.name}" if base else a.name for a in node.names)  # from chutewave_workflow.figs import common
    found = set()
    for name in names:
        parts = name.split(".")
        for k in range(1, len(parts) + 1):  # a package's __init__ runs before its modules
            f = module_file(".".join(parts[:k]))
            if f:
                found.add(f)
    return found


def code_closure(*scripts: str) -> list[str]:
    """Every workflow module the given scripts (paths, or names relative to workflows/scripts/) run,
    the scripts included, sorted."""
    todo = [s if os.path.isabs(s) else os.path.join(SCRIPTS, s) for s in scripts]
    seen: set[str] = set()
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        todo.extend(_imported(f) - seen)
    return sorted(seen)
