"""fig11, the bifurcation diagram, and the report's branch section (issue 21, item 4), on synthetic
tables: what is drawn where, the caption's runs and links, the φ̄_min / φ̄_cr table and the claims'
protocols."""

from __future__ import annotations

import json

import pytest
from conftest import REPO

from chutewave_workflow import branch_summary
from chutewave_workflow import branches
from chutewave_workflow import report
from chutewave_workflow import tables
from chutewave_workflow.figs import fig11_bifurcation as fig11, provenance

D = 0.002
REGIME_COLUMNS = ["walls", "phi", "seed", "regime", "amplitude_m", "scaled_frequency"]


def _tables(tmp_path):
    runs = [{"walls": "FR-FR", "phi": "0.54", "seed": 1, "regime": "oscillatory", "amplitude_m": 0.5 * D, "scaled_frequency": 0.09},
            {"walls": "FR-FR", "phi": "0.50", "seed": 1, "regime": "accelerated", "amplitude_m": 0.1 * D, "scaled_frequency": ""},
            {"walls": "FR-FR", "phi": "0.50", "seed": 2, "regime": "unresolved", "amplitude_m": "", "scaled_frequency": ""},
            {"walls": "BS-BS", "phi": "0.54", "seed": 1, "regime": "jammed", "amplitude_m": 0.01 * D, "scaled_frequency": ""}]
    links = [{"walls": "FR-FR", "from": "0.54", "seed": 1, "link": k + 1, "phi": p, "regime": reg, "amplitude_d": a,
              "scaled_frequency": f, "source": "x"} for k, (p, reg, a, f) in enumerate(
        [("0.52", "oscillatory", 1.0, 0.10), ("0.50", "oscillatory", 1.5, 0.11), ("0.48", "decaying", 0.6, 0.12),
         ("0.46", "unresolved", "", ""), ("0.44", "not run", "", "")])]
    (tmp_path / "regimes.csv").write_text(tables.to_csv(runs, REGIME_COLUMNS))
    (tmp_path / "branches.csv").write_text(tables.to_csv(links, branches.BRANCH_COLUMNS))
    branch_summary.write(str(tmp_path / "branches.csv"), str(tmp_path / "regimes.csv"), str(tmp_path / "summary.csv"), D)
    return [str(tmp_path / n) for n in ("regimes.csv", "branches.csv", "summary.csv")]


def _capture(monkeypatch):
    seen = {}
    monkeypatch.setattr(fig11, "save_figure", lambda fig, png, pdf, prov: seen.update(fig=fig, prov=prov))
    return seen


def test_branch_drawn_as_arrows_in_the_order_followed_with_hollow_and_stop_marks(tmp_path, monkeypatch):
    regimes, links, summary = _tables(tmp_path)
    seen = _capture(monkeypatch)
    fig11.fig11_bifurcation(regimes, links, summary, D, "x.png", "x.pdf", {"command": ""})
    axes = seen["fig"].axes
    assert len(axes) == 4  # FR-FR (with a branch) and BS-BS (cold release only), amplitude over frequency
    amp, freq = axes[0], axes[2]
    arrows = [(a.xyann, a.xy) for a in amp.texts if getattr(a, "arrow_patch", None) is not None]
    # source 0.54 -> 0.52 -> 0.50 -> 0.48: one arrow per step, each pointing to lower phi
    assert [(round(x0, 2), round(x1, 2)) for (x0, _), (x1, _) in arrows] == [(0.54, 0.52), (0.52, 0.50), (0.50, 0.48)]
    assert arrows[0][0][1] == pytest.approx(0.5) and arrows[-1][1][1] == pytest.approx(0.6)  # amplitude / d
    squares = {round(float(l.get_xdata()[0]), 2): l.get_markerfacecolor() for l in amp.lines if l.get_marker() == "s"}
    assert squares[0.48] == "none" and squares[0.52] != "none", squares  # the decaying link hollow
    marks = {l.get_marker(): round(float(l.get_xdata()[0]), 2) for l in amp.lines if l.get_marker() in ("X", "|")}
    assert marks == {"X": 0.46, "|": 0.44}
    # the frequency panel draws the oscillating states: source and three links, three arrows
    assert len([a for a in freq.texts if getattr(a, "arrow_patch", None) is not None]) == 3
    assert "no branch in this study" in axes[1].get_title()
    assert seen["prov"]["links"] == [["FR-FR", "0.54", 1, p] for p in ("0.52", "0.50", "0.48", "0.46", "0.44")]
    assert seen["prov"]["runs"] == [["FR-FR", "0.54", 1], ["FR-FR", "0.50", 1], ["BS-BS", "0.54", 1]]


def test_caption_names_the_cold_release_runs_and_the_branch_links(tmp_path):
    from test_captions import _cfg

    regimes, links, summary = _tables(tmp_path)
    prov = provenance.figure_provenance("fig11_bifurcation", "smoke", [regimes, links], [], "c", extra={"dpi": 40})
    png = tmp_path / "fig11_bifurcation.png"
    fig11.fig11_bifurcation(regimes, links, summary, D, str(png), str(tmp_path / "f.pdf"), prov)
    assert json.loads(provenance.read_png_text(png)["Provenance"])["links"][0] == ["FR-FR", "0.54", 1, "0.52"]
    caption = report._figure_entry(str(png), str(tmp_path / "f.pdf"), _cfg(), [])["caption"]
    assert caption.startswith("Bifurcation diagram")
    assert ("Branch links (5): FR-FR from φ̄ 0.54 seed 1 through φ̄ 0.52, 0.50, 0.48, 0.46, 0.44; protocol: continuation"
            in caption), caption
    assert "protocol: cold release" in caption


def test_without_branches_the_diagram_shows_the_cold_release(tmp_path, monkeypatch):
    regimes, _, _ = _tables(tmp_path)
    seen = _capture(monkeypatch)
    fig11.fig11_bifurcation(regimes, None, None, D, "x.png", "x.pdf", {"command": ""})
    assert all("no branch in this study" in ax.get_title() for ax in seen["fig"].axes[:2])
    assert seen["prov"]["links"] == []


def test_report_shows_the_branch_tables_and_each_claims_protocol(in_tmp):
    from studies import _mini_study

    s = _mini_study(in_tmp)
    regimes, links, summary = _tables(in_tmp)
    out = in_tmp / "index.html"
    ctx = report.build_report(str(REPO / "reports/index.html.j2"), out, study_cfg=s["cfg"], configfiles=[],
                              study_yaml="results/unit/study.yaml", analysis_yaml="results/unit/analysis.yaml",
                              regimes_csv=s["tables"][0], frequencies_csv=s["tables"][1], figure_files=s["figures"],
                              provenance_files=s["provenance"], chute="/bin/true", analyze="/bin/true",
                              metrics_files=s["metrics"], branches_csv=links, branch_summary_csv=summary)
    html = out.read_text()
    assert 'id="branches"' in html and html.count('<td class="r-not-run">not run</td>') == 1
    row = tables.read_csv(summary)[0]
    # held down to the decaying 0.48, stopped before any link falls: phi_min <= 0.48
    assert row["phi_min_hi"] == "0.48" and row["phi_min_lo"] == "" and row["end"] == "unresolved" and row["phi_cr"] == ""
    assert '<td class="num">≤ 0.48</td>' in html
    assert row["phi_min_note"] in html and row["phi_cr_note"] in html
    assert [(c["id"], c["protocol"]) for c in ctx["claims"] if c["protocol"] == "branch"] == [
        ("regime-order", "branch"), ("bs-wider", "branch"), ("frequency-decreases", "branch"), ("fr-faster", "branch")]
    assert '<td><a href="#claim-bs-wider-branch">bs-wider</a></td><td>branch</td>' in html
    assert 'id="claim-bs-wider-branch"' in html and "No BS-BS branch in this study" in html
    # each verdict with the runs it rests on and how many settled (tables without a settle column: none did)
    order = next(c for c in ctx["claims"] if c["id"] == "regime-order" and c["protocol"] == "branch")
    assert order["n_runs"] > 0 and order["runs_text"] == f"{order['n_runs']}, no settle rule", order
    assert (f'<td><a href="#claim-regime-order-branch">regime-order</a></td><td>branch</td><td>{order["verdict"]}</td>'
            f'<td>{order["deciding"]}</td><td>{order["runs_text"]}</td></tr>') in html


def test_every_point_with_an_interval_gets_its_bar_and_a_pooled_phi_cr_is_drawn_once(tmp_path, monkeypatch):
    """Issue 35: amplitude and frequency bars per run, link and seed; two pooled seeds share one
    phi_cr triangle."""
    import math

    from matplotlib.collections import LineCollection

    def est(a, f, rel=0.1):
        return {"amplitude_d_lo": a * (1 - rel), "amplitude_d_hi": a * (1 + rel), "amplitude_d_se": a * rel / 1.96,
                "scaled_frequency_lo": f - 0.01, "scaled_frequency_hi": f + 0.01, "scaled_frequency_se": 0.01 / 1.96}
    runs = [{"walls": "FR-FR", "phi": "0.56", "seed": s, "regime": "oscillatory", "amplitude_m": 0.2 * D,
             "scaled_frequency": 0.09, "decided": "true", **est(0.2, 0.09)} for s in (1, 2)]
    links = [{"walls": "FR-FR", "from": "0.56", "seed": s, "link": k + 1, "phi": p, "regime": "oscillatory",
              "amplitude_d": math.sqrt(50 * (0.55 - float(p))), "scaled_frequency": 0.1 + k / 100, "source": "x",
              "decided": "true", **est(math.sqrt(50 * (0.55 - float(p))), 0.1 + k / 100)}
             for s in (1, 2) for k, p in enumerate(("0.54", "0.52", "0.50"))]
    cols = ["walls", "phi", "seed", "regime", "amplitude_m", "scaled_frequency", "decided", *est(1, 1)]
    (tmp_path / "regimes.csv").write_text(tables.to_csv(runs, cols))
    (tmp_path / "branches.csv").write_text(tables.to_csv(links, branches.BRANCH_COLUMNS))
    branch_summary.write(str(tmp_path / "branches.csv"), str(tmp_path / "regimes.csv"), str(tmp_path / "summary.csv"), D)
    summary = tables.read_csv(tmp_path / "summary.csv")
    assert {r["pooled"] for r in summary} == {"true"} and summary[0]["phi_cr"] == summary[1]["phi_cr"] != ""
    seen = _capture(monkeypatch)
    fig11.fig11_bifurcation(*(str(tmp_path / n) for n in ("regimes.csv", "branches.csv", "summary.csv")), D,
                            "x.png", "x.pdf", {"command": ""})
    amp, freq = seen["fig"].axes[:2]  # one wall pair: amplitude over frequency
    for ax, key in ((amp, "amplitude_d"), (freq, "scaled_frequency")):
        bars = [c for c in ax.collections if isinstance(c, LineCollection) and c.get_gid() == fig11.INTERVAL_GID]
        assert len(bars) == 8, (key, len(bars))  # 2 cold-release runs and 6 links
        spans = sorted((round(float(b.get_segments()[0][0][1]), 6), round(float(b.get_segments()[0][1][1]), 6)) for b in bars)
        want = sorted((round(float(r[f"{key}_lo"]), 6), round(float(r[f"{key}_hi"]), 6)) for r in runs + links)
        assert spans == want
    # one triangle for the pooled pair of seeds
    assert len([l for l in amp.lines if l.get_marker() == "v"]) == 1
