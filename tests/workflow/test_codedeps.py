"""codedeps.code_closure: the workflow modules a rule's script runs, so that editing any of them
reruns the rule (issue 30: figures.smk's code inputs left out tables.py, hopf.py and walldesign.py)."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflows", "scripts"))
import codedeps  # noqa: E402


def _names(paths):
    return {os.path.relpath(p, codedeps.SCRIPTS) for p in paths}


def test_figure_closure_holds_every_module_it_imports_directly_or_not():
    got = _names(codedeps.code_closure("figures.py", "figs/fig11_bifurcation.py"))
    # fig11 imports branch_summary and tables; branch_summary imports hopf, which imports tables
    assert {"figures.py", "figs/fig11_bifurcation.py", "figs/__init__.py", "figs/common.py", "figs/drawn.py",
            "figs/provenance.py", "branch_summary.py", "hopf.py", "tables.py", "cwflow/__init__.py"} <= got
    # a package's modules, reached through its relative imports: cwflow/__init__.py's, and theirs
    assert {"cwflow/study.py", "cwflow/walls.py", "cwflow/atomicio.py", "wallgrammar.py"} <= got
    # nothing that is not the workflow's own (numpy, matplotlib) and no unrelated figure
    assert all(os.path.isfile(os.path.join(codedeps.SCRIPTS, n)) for n in got)
    assert "figs/fig2_regime_map.py" not in got and "claims.py" not in got


def test_readings_closure_reaches_walldesign_and_claims_dependencies():
    got = _names(codedeps.code_closure("readings.py"))
    assert {"readings.py", "claims.py", "walldesign.py", "aggregate.py", "branch_summary.py", "hopf.py", "shares.py",
            "tables.py"} <= got


def test_every_figure_module_is_a_figure_rule_input():
    # the fig_code of figures.smk is this closure; a figure module that imports a helper the closure
    # misses would rebuild no figure when the helper changes
    figs = sorted(f[:-3] for f in os.listdir(os.path.join(codedeps.SCRIPTS, "figs")) if f.startswith("fig") and f.endswith(".py"))
    for name in figs:
        got = _names(codedeps.code_closure("figures.py", f"figs/{name}.py"))
        src = open(os.path.join(codedeps.SCRIPTS, "figs", f"{name}.py")).read()
        for mod in ("tables", "hopf", "walldesign", "branch_summary", "cwflow"):
            if f"import {mod}" in src or f"from {mod} import" in src:
                file = "cwflow/__init__.py" if mod == "cwflow" else f"{mod}.py"
                assert file in got, f"{name} imports {mod} but its rule would not list {file}"


def test_relative_imports_resolve_inside_their_package(tmp_path, monkeypatch):
    # a package pkg with `from .b import x` in a.py and `from . import c` in __init__.py
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("from . import c\nfrom .a import y\n")
    (pkg / "a.py").write_text("from .b import x\ny = x\n")
    (pkg / "b.py").write_text("x = 1\n")
    (pkg / "c.py").write_text("")
    (pkg / "unused.py").write_text("")
    (tmp_path / "top.py").write_text("import pkg\n")
    monkeypatch.setattr(codedeps, "SCRIPTS", str(tmp_path))
    got = {os.path.relpath(p, tmp_path) for p in codedeps.code_closure("top.py")}
    assert got == {"top.py", "pkg/__init__.py", "pkg/a.py", "pkg/b.py", "pkg/c.py"}
