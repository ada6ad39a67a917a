"""Issue 34: the workflow's Python is one package, chutewave_workflow, that no installed distribution
can stand in for. PyTables' `tables`, installed ahead of workflows/scripts on the import path, once
broke every study (`module 'tables' has no attribute 'settle_cells'`). Here a decoy module of every
name the workflow's modules and entry points have, or had as bare top-level modules, stands ahead of
the project on the import path, and every rule's entry point is imported as Snakemake runs it (its
folder appended to sys.path, as Snakemake's script preamble does)."""

import json
import os
import re
import subprocess
import textwrap

from conftest import REPO

WORKFLOWS = REPO / "workflows"
PACKAGE = WORKFLOWS / "chutewave_workflow"
SCRIPTS = WORKFLOWS / "scripts"
# The top-level modules of workflows/scripts/ before issue 34: decoys even if a module is renamed.
FORMER_TOP_LEVEL = ("aggregate archive branch_jobs branch_summary branches claims codedeps cwflow figs figures "
                    "fingerprint hopf outcome readings report run_provenance shares tables walldesign wallgrammar "
                    "write_config").split()


def _entry_points():
    """Every script a rule runs (script: or a *_TOOL path), and the scripts folder's other commands."""
    rules = "".join(p.read_text() for p in (WORKFLOWS / "rules").glob("*.smk"))
    named = set(re.findall(r'"\.\./scripts/(\w+)\.py"', rules))
    named |= set(re.findall(r'"workflows", "scripts", "(\w+)\.py"', rules))
    assert {"aggregate", "figures", "outcome", "fingerprint", "report"} <= named, named
    present = {p.stem for p in SCRIPTS.glob("*.py")}
    assert named <= present, f"rules name scripts that are missing: {sorted(named - present)}"
    return sorted(present)


def _decoy_names():
    mods = {p.stem for p in PACKAGE.rglob("*.py") if p.stem != "__init__"}
    pkgs = {p.parent.name for p in PACKAGE.rglob("__init__.py")} - {"chutewave_workflow"}
    return sorted(mods | pkgs | set(FORMER_TOP_LEVEL) | set(_entry_points()))


def _figure_modules():
    return re.findall(r"^rule (\w+):", (WORKFLOWS / "rules" / "figures.smk").read_text(), re.M)


CHECK = textwrap.dedent("""
    import json, os, runpy, sys
    scripts, entries, figures = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
    sys.path.append(scripts)  # as Snakemake's script preamble appends the script's folder
    for e in entries:
        runpy.run_path(os.path.join(scripts, e + ".py"), run_name="entry_point_check")
    from chutewave_workflow.figures import figure_module
    for f in figures:  # figures.py imports the module of its rule's name when the rule runs
        figure_module(f)
    loaded = {n: getattr(m, "__file__", None) for n, m in sys.modules.items() if n.split(".")[0] == "chutewave_workflow"}
    print(json.dumps(loaded))
""")


def test_every_entry_point_imports_the_package_with_a_decoy_of_every_bare_name_ahead(tmp_path):
    decoys = tmp_path / "decoys"
    decoys.mkdir()
    names = _decoy_names()
    for name in names:
        (decoys / f"{name}.py").write_text(
            f'raise RuntimeError("decoy module {name} imported: a bare top-level name, not chutewave_workflow")\n')
    entries, figures = _entry_points(), _figure_modules()
    env = dict(os.environ, PYTHONPATH=str(decoys))
    res = subprocess.run(["/usr/bin/python3", "-c", CHECK, str(SCRIPTS), json.dumps(entries), json.dumps(figures)],
                         capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, f"an entry point reached a decoy ({len(names)} decoys: {names}):\n{res.stderr[-3000:]}"
    loaded = json.loads(res.stdout.splitlines()[-1])
    assert "chutewave_workflow.tables" in loaded and "chutewave_workflow.figs.fig11_bifurcation" in loaded
    outside = {n: f for n, f in loaded.items() if f and not os.path.abspath(f).startswith(str(PACKAGE) + os.sep)}
    assert not outside, f"modules of the package loaded from elsewhere: {outside}"


def test_the_package_is_the_only_importable_name_beside_the_entry_points():
    # workflows/ goes on sys.path: anything importable there besides the package could shadow a
    # distribution (a folder without __init__.py is a namespace portion, which never does)
    importable = sorted(p.name for p in WORKFLOWS.iterdir()
                        if (p.suffix == ".py" and p.is_file()) or (p / "__init__.py").is_file())
    assert importable == ["chutewave_workflow"], importable
    assert not (SCRIPTS / "__init__.py").exists()


def test_entry_points_take_their_own_folder_off_the_import_path():
    # run directly, a script's folder is sys.path[0]: its file names (report, figures, outcome, ...)
    # would shadow installed modules of the same names for everything the script imports
    res = subprocess.run(["/usr/bin/python3", "-c", textwrap.dedent(f"""
        import runpy, sys
        sys.path.insert(0, {str(SCRIPTS)!r})
        runpy.run_path({str(SCRIPTS / 'outcome.py')!r}, run_name="entry_point_check")
        print(sys.path[0], any(p.rstrip('/') == {str(SCRIPTS)!r} for p in sys.path))
    """)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    first, scripts_on_path = res.stdout.split()
    assert first == str(WORKFLOWS) and scripts_on_path == "False", res.stdout


def test_pytables_is_installed_so_the_smoke_study_runs_beside_it():
    # tests/run-all.sh installs python3-tables, whose top-level `tables` comes before workflows/ on a
    # bare import; the e2e test's real Snakemake run of the smoke study then runs beside it
    res = subprocess.run(["/usr/bin/python3", "-c", "import tables; print(tables.__file__, tables.__version__)"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, f"python3-tables (PyTables) is not installed; tests/run-all.sh installs it:\n{res.stderr}"
    assert "/dist-packages/tables/" in res.stdout, res.stdout
