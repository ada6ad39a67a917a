"""The script of every figure rule (workflows/rules/figures.smk): builds the figure's provenance
record and hands the rule to the module of the same name in figs/ (figs/__init__.py lists them),
which draws it and saves PNG and PDF with that record in their metadata."""


import importlib
import os

from chutewave_workflow import cwflow
from chutewave_workflow import figs
from chutewave_workflow.figs.provenance import figure_provenance


def _code_record(path) -> dict:
    """A code file's record with its path in the repository (the rule names it absolutely)."""
    repo = os.path.abspath(os.path.join(os.path.dirname(figs.__file__), "..", "..", ".."))
    return {**cwflow.file_record(path), "path": os.path.relpath(os.path.abspath(path), repo)}


def figure_module(rule: str):
    """The module of figs/ that draws a figure rule, named as the rule."""
    name = f"{figs.__name__}.{rule}"
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as e:
        if e.name != name:  # a module it imports is missing: that is the error to show
            raise
        raise ValueError(f"figures.py: no module figs/{rule}.py draws rule {rule}") from e


def run(sm) -> None:
    p = sm.params
    module = figure_module(sm.rule)
    code = [str(x) for x in sm.input.code]
    inputs = [str(x) for x in sm.input if not str(x).endswith((".yaml", ".yml")) and str(x) not in code]
    prov = figure_provenance(sm.rule, p.study, inputs, [str(x) for x in sm.input.configs] + list(p.configfiles),
                             p.command, extra={"dpi": p.dpi, "code": [_code_record(c) for c in code]})
    module.from_snakemake(sm, sm.output.png, sm.output.pdf, prov)
