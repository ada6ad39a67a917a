"""codedeps.code_closure: the workflow modules a rule's script runs, so that editing any of them
reruns the rule (issue 30: figures.smk's code inputs left out tables.py, hopf.py and walldesign.py;
issue 34: the modules are chutewave_workflow's, the scripts its entry points)."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflows"))
from chutewave_workflow import codedeps  # noqa: E402

PKG = os.path.join(codedeps.ROOT, codedeps.PACKAGE)


def _names(paths):
    """Paths as the tests name them: an entry point as scripts/<name>.py, a module relative to the package."""
    return {os.path.relpath(p, PKG) if p.startswith(PKG + os.sep) else os.path.relpath(p, codedeps.ROOT) for p in paths}


def _fig(name):
    return codedeps.module_file(f"chutewave_workflow.figs.{name}")


def test_figure_closure_holds_every_module_it_imports_directly_or_not():
    got = _names(codedeps.code_closure("figures.py", _fig("fig11_bifurcation")))
    # fig11 imports branch_summary and tables; branch_summary imports hopf, which imports tables
    assert {"scripts/figures.py", "figures.py", "__init__.py", "figs/fig11_bifurcation.py", "figs/__init__.py",
            "figs/common.py", "figs/drawn.py", "figs/provenance.py", "branch_summary.py", "hopf.py", "tables.py",
            "cwflow/__init__.py"} <= got
    # a package's modules, reached through its relative imports: cwflow/__init__.py's, and theirs
    assert {"cwflow/study.py", "cwflow/walls.py", "cwflow/atomicio.py", "wallgrammar.py"} <= got
    # nothing that is not the workflow's own (numpy, matplotlib) and no unrelated figure
    assert all(os.path.isfile(os.path.join(PKG, n)) or os.path.isfile(os.path.join(codedeps.ROOT, n)) for n in got)
    assert "figs/fig2_regime_map.py" not in got and "claims/__init__.py" not in got


def test_readings_closure_reaches_walldesign_and_claims_dependencies():
    got = _names(codedeps.code_closure("readings.py"))
    assert {"scripts/readings.py", "readings.py", "claims/__init__.py", "claims/verdicts.py", "claims/cold_release.py",
            "claims/branches.py", "walldesign.py", "aggregate.py", "branch_summary.py",
            "hopf.py", "shares.py", "tables.py"} <= got


def test_a_bare_name_is_not_the_workflows_own(tmp_path):
    # `import tables` is PyTables' module, never chutewave_workflow.tables (issue 34)
    assert codedeps.module_file("tables") is None and codedeps.module_file("figs.common") is None
    assert codedeps.module_file("chutewave_workflow.tables") == os.path.join(PKG, "tables.py")


def test_every_figure_module_is_a_figure_rule_input():
    # the fig_code of figures.smk is this closure; a figure module that imports a helper the closure
    # misses would rebuild no figure when the helper changes
    figs = sorted(f[:-3] for f in os.listdir(os.path.join(PKG, "figs")) if f.startswith("fig") and f.endswith(".py"))
    assert len(figs) >= 11, figs
    for name in figs:
        got = _names(codedeps.code_closure("figures.py", _fig(name)))
        src = open(_fig(name)).read()
        for mod in ("tables", "hopf", "walldesign", "branch_summary", "cwflow"):
            if f"import {mod}" in src or f"chutewave_workflow.{mod} import" in src:
                file = "cwflow/__init__.py" if mod == "cwflow" else f"{mod}.py"
                assert file in got, f"{name} imports {mod} but its rule would not list {file}"


def test_relative_imports_resolve_inside_their_package(tmp_path, monkeypatch):
    # the package with `from .b import x` in a.py and `from . import c` in sub/__init__.py
    pkg = tmp_path / codedeps.PACKAGE / "sub"
    pkg.mkdir(parents=True)
    (pkg.parent / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("from . import c\nfrom .a import y\n")
    (pkg / "a.py").write_text("from .b import x\nfrom .. import top\ny = x\n")
    (pkg / "b.py").write_text("x = 1\n")
    (pkg / "c.py").write_text("")
    (pkg / "unused.py").write_text("")
    (pkg.parent / "top.py").write_text("import tables\n")  # a bare name: not the package's
    (tmp_path / "scripts").mkdir()
    (tmp_path / "scripts" / "entry.py").write_text("from chutewave_workflow.sub import a\n")
    monkeypatch.setattr(codedeps, "ROOT", str(tmp_path))
    monkeypatch.setattr(codedeps, "SCRIPTS", str(tmp_path / "scripts"))
    got = {os.path.relpath(p, tmp_path) for p in codedeps.code_closure("entry.py")}
    assert got == {"scripts/entry.py", "chutewave_workflow/__init__.py", "chutewave_workflow/top.py",
                   "chutewave_workflow/sub/__init__.py", "chutewave_workflow/sub/a.py", "chutewave_workflow/sub/b.py",
                   "chutewave_workflow/sub/c.py"}
