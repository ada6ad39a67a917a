"""Figures that state what they show (issue 23, item 5) and fig6's log axis (item 3): each figure
records the runs it draws, the report's caption names their walls, phi, seeds and protocol, and an
empty panel says why it is empty."""

from __future__ import annotations

import copy
import json

import pytest
import yaml
from conftest import REPO, write_metrics, write_run_h5

from chutewave_workflow import cwflow
from chutewave_workflow import report
from chutewave_workflow.figs import drawn, fig6_wall_temperature as fig6mod, provenance


def _cfg():
    from snakemake.utils import validate

    cfg = yaml.safe_load((REPO / "params/smoke.yaml").read_text())
    validate(cfg, str(REPO / "workflows/schemas/study.schema.yaml"))
    return cfg


def test_runs_text_names_walls_phi_seeds_and_the_cold_release():
    cfg = _cfg()
    one = drawn.runs_text([["FR-BS", "0.35", 1]], cfg, [])
    assert one == "FR-BS φ̄ 0.35 seed 1; protocol: cold release (random packing, random velocities of 0.01 m/s)."
    many = drawn.runs_text([["FR-FR", p, s] for p in ("0.25", "0.35", "0.45") for s in (1, 2)], cfg, [])
    assert many.startswith("6 runs: FR-FR φ̄ 0.25, 0.35, 0.45, seeds 1,2; protocol: cold release")
    assert drawn.runs_text("all", cfg, cwflow.grid_runs(cfg)).startswith("all 20 runs of the study: FR-FR φ̄ 0.25, 0.35, 0.45")
    # an override that changes the release speed of some runs shows as a second protocol
    cfg2 = copy.deepcopy(cfg)
    cfg2["overrides"] = [{"walls": "FR-BS", "seed": 2, "run": {"particles": {"release_speed": 1.0}}}]
    text = drawn.runs_text([["FR-BS", "0.35", 1], ["FR-BS", "0.35", 2]], cfg2, [])
    assert "random velocities of 0.01 m/s) or cold release (random packing, random velocities of 1 m/s)" in text
    assert drawn.runs_text([], cfg, []) == "no run."
    assert drawn.run_of_path("results/s/runs/FR-BS_hi.spacing0.003/phi0.35/seed2/run.h5") == ["FR-BS_hi.spacing0.003", "0.35", 2]
    assert drawn.run_of_path("elsewhere/run.h5") is None


def _capture(monkeypatch):
    seen = {}

    def fake_save(fig, png, pdf, prov):
        ax = fig.axes[0]
        seen.update(yscale=ax.get_yscale(), title=ax.get_title(), texts=[t.get_text() for t in ax.texts], prov=prov)
        import matplotlib.pyplot as plt

        plt.close(fig)

    monkeypatch.setattr(fig6mod, "save_figure", fake_save)
    return seen


def test_fig6_draws_a_log_axis_and_counts_the_samples_it_leaves_out(tmp_path, monkeypatch):
    # the synthetic run's near-wall temperatures start at exactly 0 (t = 0), then rise to 0.5 and 20
    run = tmp_path / "results/unit/runs/FR-BS/phi0.35/seed1"
    h5 = write_run_h5(run / "run.h5", t_end=0.5)
    write_metrics(run / "metrics.json", "FR-BS", 0.35, 1, "steady")
    seen = _capture(monkeypatch)
    fig6mod.fig6_wall_temperature([(str(h5), 1, str(run / "metrics.json"))], "FR-BS", "x.png", "x.pdf", {"command": ""})
    assert seen["yscale"] == "log"
    assert "2 of 1002 samples with T = 0 not drawn" in seen["title"], seen["title"]
    assert seen["prov"]["runs"] == [["FR-BS", "0.35", 1]]
    fig6mod.fig6_wall_temperature([], "FR-BS", "x.png", "x.pdf", {"command": ""})
    assert seen["texts"] == ["FR-BS is not part of this study's grid: no near-wall temperature to plot"]
    assert seen["prov"]["runs"] == []


def test_report_captions_say_which_runs_each_figure_draws(tmp_path):
    cfg = _cfg()
    run = tmp_path / "results/smoke/runs/FR-BS/phi0.35/seed1"
    h5 = write_run_h5(run / "run.h5", t_end=0.5)
    write_metrics(run / "metrics.json", "FR-BS", 0.35, 1, "steady")
    prov = provenance.figure_provenance("fig6_wall_temperature", "smoke", [str(h5)], [], "c", extra={"dpi": 50})
    png = tmp_path / "fig6_wall_temperature.png"
    fig6mod.fig6_wall_temperature([(str(h5), 1, str(run / "metrics.json"))], "FR-BS", png, tmp_path / "f.pdf", prov)
    assert json.loads(provenance.read_png_text(png)["Provenance"])["runs"] == [["FR-BS", "0.35", 1]]
    entry = report._figure_entry(str(png), str(tmp_path / "f.pdf"), cfg, [])
    assert entry["caption"].endswith("Draws FR-BS φ̄ 0.35 seed 1; protocol: cold release (random packing, random "
                                     "velocities of 0.01 m/s)."), entry["caption"]


@pytest.mark.parametrize("name", ["fig2_regime_map", "fig3_zcom", "fig4_snapshots", "fig5_scaled_frequency",
                                  "fig6_wall_temperature", "fig7_wall_ratio", "fig8_hopf", "fig9_engagement",
                                  "fig10_kymograph", "fig11_bifurcation", "fig12_animation"])
def test_every_figure_module_records_the_runs_it_draws(name):
    text = (REPO / "workflows/chutewave_workflow/figs" / f"{name}.py").read_text()
    assert "note_runs(prov" in text, f"figs/{name}.py does not record the runs it draws (figs/drawn.py note_runs)"
