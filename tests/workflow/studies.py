"""Study configs and synthetic studies the workflow's unit tests share: the schema-validated
smoke study, sub-grids, run files with metrics and provenance, a paper-like table of regimes,
figure provenance, and a two-run study with every file the report and archive read."""

from __future__ import annotations

import copy
import os

import yaml
from conftest import REPO, write_metrics, write_provenance, write_run_h5

from chutewave_workflow import aggregate
from chutewave_workflow.figs import provenance
from chutewave_workflow.figs.fig2_regime_map import fig2_regime_map
from chutewave_workflow.figs.fig5_scaled_frequency import fig5_scaled_frequency


SCHEMA = str(REPO / "workflows" / "schemas" / "study.schema.yaml")


def validated(cfg: dict) -> dict:
    from snakemake.utils import validate

    cfg = copy.deepcopy(cfg)
    validate(cfg, SCHEMA)
    return cfg


def smoke() -> dict:
    return validated(yaml.safe_load((REPO / "params" / "smoke.yaml").read_text()))


def _sub(walls, phi, seeds, **more):
    return {"walls": walls, "phi": phi, "seeds": seeds, **more}


def _study_files(root, table):
    """Writes metrics and provenance files for rows (walls, phi, seed, regime, f_hz)."""
    runs, mfiles, pfiles = [], [], []
    for walls, phi, seed, regime, f_hz in table:
        d = root / walls / f"phi{phi:.2f}" / f"seed{seed}"
        write_metrics(d / "metrics.json", walls, phi, seed, regime, f_hz)
        write_provenance(d / "provenance.json", n=100 + seed, wall_time=2.0 * seed)
        runs.append((walls, f"{phi:.2f}", seed))
        mfiles.append(str(d / "metrics.json"))
        pfiles.append(str(d / "provenance.json"))
    return runs, mfiles, pfiles


PAPER_LIKE = [  # a study that behaves as the paper says
    ("FR-FR", 0.20, 1, "accelerated", None), ("FR-FR", 0.35, 1, "oscillatory", 20.0), ("FR-FR", 0.50, 1, "oscillatory", 15.0),
    ("FR-FR", 0.56, 1, "steady", None), ("FR-FR", 0.62, 1, "jammed", None),
    ("BS-BS", 0.20, 1, "accelerated", None), ("BS-BS", 0.35, 1, "oscillatory", 14.0), ("BS-BS", 0.50, 1, "oscillatory", 10.0),
    ("BS-BS", 0.56, 1, "oscillatory", 8.0), ("BS-BS", 0.62, 1, "jammed", None),
    ("FR-BS", 0.35, 1, "decaying", 12.0), ("FR-BS", 0.50, 1, "steady", None),
]


def _prov(name, inputs, configs=()):
    return provenance.figure_provenance(name, "unit", inputs, list(configs), f"snakemake --force {name}.png", extra={"dpi": 60})


def _mini_study(tmp_path):
    """A synthetic two-run study with every file the report and archive rules read."""
    table = [("FR-BS", 0.35, 1, "decaying", 3.0), ("FR-BS", 0.35, 2, "oscillatory", 3.2)]
    rdir = tmp_path / "results/unit/runs"
    runs, mf, pf = [], [], []
    for walls, phi, seed, regime, f_hz in table:
        d = rdir / walls / f"phi{phi:.2f}" / f"seed{seed}"
        h5 = write_run_h5(d / "run.h5", walls, phi, seed)
        (d / "config.yaml").write_text(f"seed: {seed}\n")
        write_metrics(d / "metrics.json", walls, phi, seed, regime, f_hz)
        from chutewave_workflow.run_provenance import run_provenance

        run_provenance(str(h5), str(d / "config.yaml"), "/bin/true", str(d / "provenance.json"), walls, f"{phi:.2f}", str(seed))
        runs.append((walls, f"{phi:.2f}", seed))
        mf.append(str(d / "metrics.json"))
        pf.append(str(d / "provenance.json"))
    t = tmp_path / "results/unit/tables"
    aggregate.aggregate(runs, mf, pf, t / "regimes.csv", t / "frequencies.csv")
    figs = []
    for k, name in enumerate(["fig2_regime_map", "fig5_scaled_frequency"]):
        png, pdf = tmp_path / f"results/unit/figures/{name}.png", tmp_path / f"results/unit/figures/{name}.pdf"
        if k == 0:
            fig2_regime_map(str(t / "frequencies.csv"), ["FR-BS"], ["0.35"], png, pdf, _prov(name, [str(t / "frequencies.csv")]))
        else:
            fig5_scaled_frequency(str(t / "regimes.csv"), str(t / "frequencies.csv"), ["FR-BS"], png, pdf, _prov(name, []))
        figs += [str(png), str(pdf)]
    cfg = validated({"study": "unit", "grid": {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1, 2]}})
    (tmp_path / "params").mkdir()
    (tmp_path / "params/unit.yaml").write_text(yaml.safe_dump({"study": "unit"}))
    (tmp_path / "results/unit/study.yaml").write_text(yaml.safe_dump(cfg))
    (tmp_path / "results/unit/analysis.yaml").write_text("analysis: {skip: 0.2}\n")
    return dict(cfg=cfg, runs=runs, metrics=mf, provenance=pf, figures=figs,
                tables=[str(t / "regimes.csv"), str(t / "frequencies.csv")],
                run_configs=[str(os.path.dirname(p)) + "/config.yaml" for p in mf])
