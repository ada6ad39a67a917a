"""fig2 and fig11 ring the runs and links that ended unsettled (issue 28: settled == "false" in
regimes.csv and branches.csv), with a legend entry, and the report's caption names them, says that
none is unsettled, or that the study has no settle rule; on hand-built tables."""

from __future__ import annotations

import json

from chutewave_workflow import tables
from chutewave_workflow import branches
from chutewave_workflow import report
from chutewave_workflow.figs import fig11_bifurcation as fig11, fig2_regime_map as fig2, provenance, settled

D = 0.002
RUN_COLUMNS = ["walls", "phi", "seed", "regime", "amplitude_m", "scaled_frequency", "t_end_s", "settled"]
FREQ_COLUMNS = ["walls", "phi", "n_runs", "regime", "regime_counts"]


def _runs(settled_of):
    """Four runs: FR-FR 0.50 seeds 1 (oscillatory) and 2 (accelerated), FR-FR 0.54 seed 1
    (oscillatory) and BS-BS 0.54 seed 1 (jammed); `settled_of` gives each its settled cell."""
    rows = [{"walls": "FR-FR", "phi": "0.50", "seed": 1, "regime": "oscillatory", "amplitude_m": 1.0 * D, "scaled_frequency": 0.10},
            {"walls": "FR-FR", "phi": "0.50", "seed": 2, "regime": "accelerated", "amplitude_m": 0.2 * D, "scaled_frequency": ""},
            {"walls": "FR-FR", "phi": "0.54", "seed": 1, "regime": "oscillatory", "amplitude_m": 0.5 * D, "scaled_frequency": 0.09},
            {"walls": "BS-BS", "phi": "0.54", "seed": 1, "regime": "jammed", "amplitude_m": 0.01 * D, "scaled_frequency": ""}]
    for r in rows:
        r["settled"] = settled_of(r)
        r["t_end_s"] = 10.0 if r["settled"] == "false" else 4.0
    return rows


def _write(tmp_path, rows, columns=RUN_COLUMNS):
    (tmp_path / "regimes.csv").write_text(tables.to_csv(rows, columns))
    freq = [{"walls": "FR-FR", "phi": "0.50", "n_runs": 2, "regime": "oscillatory", "regime_counts": "accelerated:1 oscillatory:1"},
            {"walls": "FR-FR", "phi": "0.54", "n_runs": 1, "regime": "oscillatory", "regime_counts": "oscillatory:1"},
            {"walls": "BS-BS", "phi": "0.54", "n_runs": 1, "regime": "jammed", "regime_counts": "jammed:1"}]
    (tmp_path / "frequencies.csv").write_text(tables.to_csv(freq, FREQ_COLUMNS))
    return str(tmp_path / "regimes.csv"), str(tmp_path / "frequencies.csv")


def _rings(fig):
    """(panel index, x, y) of every unsettled ring drawn."""
    return [(k, round(float(l.get_xdata()[0]), 3), round(float(l.get_ydata()[0]), 3))
            for k, ax in enumerate(fig.axes) for l in ax.lines if l.get_gid() == settled.GID]


def _fig2(tmp_path, monkeypatch, rows, columns=RUN_COLUMNS):
    seen = {}
    monkeypatch.setattr(fig2, "save_figure", lambda fig, png, pdf, prov: seen.update(fig=fig, prov=prov))
    regimes, freq = _write(tmp_path, rows, columns)
    fig2.fig2_regime_map(freq, ["FR-FR", "BS-BS"], ["0.50", "0.54"], "x.png", "x.pdf", {"command": ""}, regimes_csv=regimes)
    legend = [t.get_text() for leg in seen["fig"].legends for t in leg.get_texts()]
    return seen, legend


def test_fig2_rings_the_part_of_the_cell_of_the_unsettled_run(tmp_path, monkeypatch):
    # FR-FR 0.50 seed 2 (accelerated) is unsettled: its cell is split oscillatory | accelerated, the
    # majority (table's regime) left: part 1 spans x -0.45..0, part 2 0..0.45, so the ring sits at x 0.225
    seen, legend = _fig2(tmp_path, monkeypatch, _runs(lambda r: "false" if r["seed"] == 2 else "true"))
    assert _rings(seen["fig"]) == [(0, 0.225, 0.0)]
    assert settled.LEGEND in legend
    assert seen["prov"]["settle"] == {"with_rule": 4, "drawn": 4, "unsettled_runs": [["FR-FR", "0.50", 2]],
                                      "unsettled_links": []}


def test_fig2_without_unsettled_runs_draws_no_ring_and_no_legend_entry(tmp_path, monkeypatch):
    seen, legend = _fig2(tmp_path, monkeypatch, _runs(lambda r: "true"))
    assert _rings(seen["fig"]) == [] and settled.LEGEND not in legend
    assert seen["prov"]["settle"]["with_rule"] == 4 and seen["prov"]["settle"]["unsettled_runs"] == []


def test_fig2_reads_a_table_without_the_settled_column_as_no_settle_rule(tmp_path, monkeypatch):
    columns = [c for c in RUN_COLUMNS if c not in ("t_end_s", "settled")]
    seen, legend = _fig2(tmp_path, monkeypatch, _runs(lambda r: "false"), columns)
    assert _rings(seen["fig"]) == [] and settled.LEGEND not in legend
    assert seen["prov"]["settle"] == {"with_rule": 0, "drawn": 4, "unsettled_runs": [], "unsettled_links": []}


def _branch_tables(tmp_path, link_settled):
    rows = _runs(lambda r: "false" if (r["walls"], r["phi"]) == ("FR-FR", "0.54") else "true")
    regimes, _ = _write(tmp_path, rows)
    links = [{"walls": "FR-FR", "from": "0.54", "seed": 1, "link": k + 1, "phi": p, "regime": reg, "amplitude_d": a,
              "scaled_frequency": f, "source": "x", "t_end_s": 4.0, "settled": st}
             for k, (p, reg, a, f, st) in enumerate([("0.52", "oscillatory", 1.0, 0.10, "true"),
                                                     ("0.50", "oscillatory", 1.5, 0.11, link_settled),
                                                     ("0.48", "unresolved", "", "", "")])]
    (tmp_path / "branches.csv").write_text(tables.to_csv(links, branches.BRANCH_COLUMNS + ["t_end_s", "settled"]))
    return regimes, str(tmp_path / "branches.csv")


def test_fig11_rings_the_unsettled_cold_release_run_and_link_in_both_panels(tmp_path, monkeypatch):
    seen = {}
    monkeypatch.setattr(fig11, "save_figure", lambda fig, png, pdf, prov: seen.update(fig=fig, prov=prov))
    regimes, links = _branch_tables(tmp_path, "false")
    fig11.fig11_bifurcation(regimes, links, None, D, "x.png", "x.pdf", {"command": ""})
    # axes: FR-FR amplitude, BS-BS amplitude, FR-FR frequency, BS-BS frequency. The unsettled cold
    # release FR-FR 0.54 (A/d 0.5, f 0.09) and the link at 0.50 (A/d 1.5, f 0.11) are ringed in both
    assert sorted(_rings(seen["fig"])) == [(0, 0.5, 1.5), (0, 0.54, 0.5), (2, 0.5, 0.11), (2, 0.54, 0.09)]
    legend = [t.get_text() for leg in seen["fig"].legends for t in leg.get_texts()]
    assert settled.LEGEND in legend
    assert seen["prov"]["settle"]["unsettled_runs"] == [["FR-FR", "0.54", 1]]
    assert seen["prov"]["settle"]["unsettled_links"] == [["FR-FR", "0.54", 1, "0.50"]]
    # the unresolved link is not drawn as a state and has no settle record: not counted
    assert seen["prov"]["settle"]["drawn"] == 4 + 2 and seen["prov"]["settle"]["with_rule"] == 6


def _caption(tmp_path, name, draw):
    from test_captions import _cfg

    prov = provenance.figure_provenance(name, "smoke", [], [], "c", extra={"dpi": 40})
    png = tmp_path / f"{name}.png"
    draw(str(png), str(tmp_path / "f.pdf"), prov)
    assert json.loads(provenance.read_png_text(png)["Provenance"])["settle"] == prov["settle"]
    return report._figure_entry(str(png), str(tmp_path / "f.pdf"), _cfg(), [])["caption"]


def test_fig11_caption_names_the_unsettled_run_and_link(tmp_path):
    regimes, links = _branch_tables(tmp_path, "false")
    caption = _caption(tmp_path, "fig11_bifurcation", lambda png, pdf, prov: fig11.fig11_bifurcation(regimes, links, None, D, png, pdf, prov))
    assert ("Ringed: 2 of the 6 runs with a settle rule ended unsettled at settle.max (their last two windows "
            "disagree), judged on their last window: FR-FR φ̄ 0.54 seed 1; FR-FR branch from φ̄ 0.54 seed 1, link at "
            "φ̄ 0.50.") in caption, caption


def test_fig2_caption_says_none_is_unsettled_or_that_there_is_no_settle_rule(tmp_path):
    regimes, freq = _write(tmp_path, _runs(lambda r: "true"))
    draw = lambda png, pdf, prov: fig2.fig2_regime_map(freq, ["FR-FR", "BS-BS"], ["0.50", "0.54"], png, pdf, prov,  # noqa: E731
                                                       regimes_csv=regimes)
    caption = _caption(tmp_path, "fig2_regime_map", draw)
    assert "None of the 4 runs with a settle rule is unsettled: each ended settled." in caption, caption
    assert "Ringed" not in caption
    regimes, freq = _write(tmp_path, _runs(lambda r: ""))  # the smoke study: no settle rule
    caption = _caption(tmp_path, "fig2_regime_map", draw)
    assert "No run drawn has a settle rule (time.settle): each was judged at its t_end." in caption, caption
    regimes, freq = _write(tmp_path, _runs(lambda r: "false" if r["walls"] == "BS-BS" else ""))
    caption = _caption(tmp_path, "fig2_regime_map", draw)
    assert caption.endswith("Ringed: 1 of the 1 runs with a settle rule ended unsettled at settle.max (their last two "
                            "windows disagree), judged on their last window: BS-BS φ̄ 0.54 seed 1. 3 more drawn "
                            "without a settle rule, judged at their t_end."), caption
