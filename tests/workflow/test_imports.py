"""The workflow package's modules import one another without a circle."""

from __future__ import annotations

from conftest import REPO


def _imports(path) -> set[str]:
    """The chutewave_workflow modules a module imports (at any depth of its code), by their names
    in the package: `from chutewave_workflow import tables` and `from chutewave_workflow.tables import x`."""
    import ast

    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and not node.level:
            parts = node.module.split(".")
            if parts[0] == "chutewave_workflow":
                names |= {parts[1]} if len(parts) > 1 else {a.name for a in node.names}
    return names


def test_workflow_modules_import_no_circle():
    pkg = REPO / "workflows" / "chutewave_workflow"
    mods = {p.stem: p for p in pkg.glob("*.py") if p.stem != "__init__"}
    graph = {m: _imports(p) & set(mods) for m, p in mods.items()}
    # every module reachable from each module; a module that reaches itself sits on a circle
    for m in graph:
        seen, todo = set(), list(graph[m])
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                todo += graph[n]
        assert m not in seen, f"chutewave_workflow/{m}.py imports itself through {sorted(seen & set(graph))}"
    assert "aggregate" not in graph["walldesign"] and "walldesign" in graph["aggregate"]
