"""The figures: the provenance every figure carries in its PNG and PDF, the run readers, fig3's choice
of run, and a module in figs/ for every figure rule."""

from __future__ import annotations

import hashlib
import json

from conftest import REPO, write_run_h5
from studies import PAPER_LIKE, _prov, _study_files

from chutewave_workflow import aggregate
from chutewave_workflow import cwflow
from chutewave_workflow.figs import common, provenance
from chutewave_workflow.figs.fig2_regime_map import fig2_regime_map
from chutewave_workflow.figs.fig3_zcom import fig3_choice, fig3_zcom
from chutewave_workflow.figs.fig4_snapshots import fig4_snapshots
from chutewave_workflow.figs.fig5_scaled_frequency import fig5_scaled_frequency
from chutewave_workflow.figs.fig6_wall_temperature import fig6_wall_temperature


def test_every_figure_carries_its_provenance_in_png_and_pdf(tmp_path):
    runs, mf, pf = _study_files(tmp_path / "runs", PAPER_LIKE)
    rc, fc = tmp_path / "regimes.csv", tmp_path / "frequencies.csv"
    aggregate.aggregate(runs, mf, pf, rc, fc)
    h5 = write_run_h5(tmp_path / "runs/FR-BS/phi0.35/seed1/run.h5")
    cfg = tmp_path / "study.yaml"
    cfg.write_text("study: unit\n")
    out = tmp_path / "fig"
    fig2_regime_map(str(fc), ["FR-FR", "BS-BS", "FR-BS"], ["0.20", "0.35", "0.50", "0.56", "0.62"],
                            out / "fig2.png", out / "fig2.pdf", _prov("fig2", [str(fc)], [str(cfg)]))
    fig3_zcom([("FR-BS", str(h5), mf[-2])], out / "fig3.png", out / "fig3.pdf", _prov("fig3", [str(h5), mf[-2]]))
    fig4_snapshots(str(h5), [0, 0.1, 0.175, 0.225, 0.25, 0.3], "FR-BS", out / "fig4.png", out / "fig4.pdf", _prov("fig4", [str(h5)]))
    fig5_scaled_frequency(str(rc), str(fc), ["FR-FR", "BS-BS"], out / "fig5.png", out / "fig5.pdf", _prov("fig5", [str(rc), str(fc)]))
    fig6_wall_temperature([(str(h5), 1, mf[-2])], "FR-BS", out / "fig6.png", out / "fig6.pdf", _prov("fig6", [str(h5)]))
    for k in range(2, 7):
        png, pdf = out / f"fig{k}.png", out / f"fig{k}.pdf"
        meta = provenance.read_png_text(png)
        info = provenance.read_pdf_info(pdf)
        for m, kind in ((meta, "PNG"), (info, "PDF")):
            prov = json.loads(m["Provenance"])
            assert prov["figure"] == f"fig{k}", kind
            assert m["Command"] == f"snakemake --force fig{k}.png", kind
            assert prov["git"]["commit"] == cwflow.git_info()["commit"], kind
            for rec in prov["inputs"] + prov["configs"]:
                assert rec["sha256"] == hashlib.sha256(open(rec["path"], "rb").read()).hexdigest(), (kind, rec["path"])
        assert json.loads(meta["Provenance"]) == json.loads(info["Provenance"])
    assert json.loads(provenance.read_png_text(out / "fig2.png")["Provenance"])["configs"][0]["path"] == str(cfg)
    assert provenance.read_pdf_info(out / "fig2.pdf")["Keywords"] == "git " + cwflow.git_info()["commit"]


def test_pdf_info_reader_undoes_pdf_string_escapes(tmp_path):
    import matplotlib.pyplot as plt

    fig, _ = plt.subplots()
    tricky = r'a (nested (parens)) back\slash "quotes" {json: [1, 2]}'
    prov = {"figure": "x", "study": "s", "git": {"commit": "c"}, "command": tricky, "inputs": []}
    provenance.save_figure(fig, tmp_path / "x.png", tmp_path / "x.pdf", prov)
    assert provenance.read_pdf_info(tmp_path / "x.pdf")["Command"] == tricky
    assert provenance.read_png_text(tmp_path / "x.png")["Command"] == tricky


def test_fig4_picks_the_snapshots_nearest_the_scaled_times(tmp_path):
    h5 = write_run_h5(tmp_path / "run.h5")
    snaps = common.read_snapshots(str(h5))
    assert [s["t"] for s in snaps] == [0.0, 0.1, 0.175, 0.225, 0.25, 0.3, 2.0]
    assert common.analysis_start({"window": {"t_start": 0.4, "t_end": 2.0}}) == 0.4


def test_fig3_shows_the_oscillating_run_nearest_its_phi(tmp_path):
    runs, mf, _ = _study_files(tmp_path, PAPER_LIKE)
    rows = [(w, p, s, f"{w}{p}.h5", m) for (w, p, s), m in zip(runs, mf)]
    chosen = {w: h5 for w, h5, _ in fig3_choice(rows, ["FR-FR", "BS-BS", "FR-BS"], 0.56)}
    # FR-FR at 0.56 is steady: its oscillatory 0.50 is shown; BS-BS oscillates at 0.56 itself;
    # FR-BS has no oscillatory run, so its decaying one is shown
    assert chosen == {"FR-FR": "FR-FR0.50.h5", "BS-BS": "BS-BS0.56.h5", "FR-BS": "FR-BS0.35.h5"}
    steady_only = [r for r in rows if r[0] == "FR-BS" and r[1] == "0.50"]
    assert fig3_choice(steady_only, ["FR-BS"], 0.35)[0][1] == "FR-BS0.50.h5", "no oscillation: nearest phi"


def test_every_figure_rule_has_its_module_in_figs():
    import importlib
    import re

    rules = re.findall(r"^rule (\w+):", (REPO / "workflows/rules/figures.smk").read_text(), re.M)
    assert len(rules) >= 7, rules
    for rule in rules:
        mod = importlib.import_module(f"chutewave_workflow.figs.{rule}")
        assert callable(getattr(mod, "from_snakemake", None)), f"figs/{rule}.py has no from_snakemake(sm, png, pdf, prov)"
