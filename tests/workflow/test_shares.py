"""Regime shares (issue 23, item 2): per cell the seeds in each regime and the share that engages
the walls with its 95 % Wilson interval, in the tables, fig9, fig2's counts and the claims."""

from __future__ import annotations


import numpy as np
import pytest
from conftest import write_metrics, write_provenance

from chutewave_workflow import aggregate
from chutewave_workflow import claims
from chutewave_workflow import shares
from chutewave_workflow.figs import provenance
from chutewave_workflow.figs.fig2_regime_map import fig2_regime_map
from chutewave_workflow.figs import fig9_engagement as fig9_module
from chutewave_workflow.figs.fig9_engagement import fig9_engagement, save_figure

Z = 1.959964


def _wilson_by_roots(k, n, z=Z):
    """The Wilson interval as the two roots p of (k/n - p)^2 = z^2 p (1 - p) / n (score test
    inverted), solved as a quadratic: an independent route to the same numbers."""
    ph = k / n
    a, b, c = 1 + z * z / n, -(2 * ph + z * z / n), ph * ph
    lo, hi = sorted(np.roots([a, b, c]).real)
    return lo, hi


@pytest.mark.parametrize("k, n, published", [
    (0, 5, (0.0, 0.4345)),      # z^2 / (n + z^2)
    (1, 5, (0.0362, 0.6245)),   # the usual 4-decimal values of the 95 % Wilson interval
    (5, 5, (0.5655, 1.0)),
    (2, 5, (0.1176, 0.7693)),
])
def test_wilson_interval_against_known_values(k, n, published):
    p, lo, hi = shares.wilson(k, n)
    assert p == k / n
    r_lo, r_hi = _wilson_by_roots(k, n)
    assert lo == pytest.approx(max(0.0, r_lo), abs=1e-9) and hi == pytest.approx(min(1.0, r_hi), abs=1e-9)
    assert lo == pytest.approx(published[0], abs=5e-5) and hi == pytest.approx(published[1], abs=5e-5)
    assert 0.0 <= lo <= p <= hi <= 1.0


def test_wilson_closed_form_edges_and_bad_input():
    _, lo, hi = shares.wilson(0, 5)
    assert lo == 0.0 and hi == pytest.approx(Z ** 2 / (5 + Z ** 2), rel=1e-12)
    _, lo, hi = shares.wilson(5, 5)
    assert hi == 1.0 and lo == pytest.approx(5 / (5 + Z ** 2), rel=1e-12)
    assert shares.wilson(0, 0) is None
    with pytest.raises(ValueError, match="6 successes of 5"):
        shares.wilson(6, 5)


def _files(root, table):
    runs, mf, pf = [], [], []
    for walls, phi, seed, regime, f_hz in table:
        d = root / walls / f"phi{phi:.2f}" / f"seed{seed}"
        write_metrics(d / "metrics.json", walls, phi, seed, regime, f_hz)
        write_provenance(d / "provenance.json")
        runs.append((walls, f"{phi:.2f}", seed))
        mf.append(str(d / "metrics.json"))
        pf.append(str(d / "provenance.json"))
    return runs, mf, pf


BAND = [("FR-FR", 0.50, 1, "oscillatory", 17.0)] + [("FR-FR", 0.50, s, "accelerated", None) for s in (2, 3, 4, 5)] + [
    ("FR-FR", 0.54, 1, "steady", None), ("FR-FR", 0.54, 2, "accelerated", None), ("FR-FR", 0.54, 3, "oscillatory", 21.0),
    ("FR-FR", 0.54, 4, "decaying", 20.0), ("FR-FR", 0.54, 5, "decaying", 20.5),
    ("FR-FR", 0.60, 1, "jammed", None), ("BS-BS", 0.50, 1, "accelerated", None), ("BS-BS", 0.50, 2, "accelerated", None)]


def test_tables_carry_the_counts_and_the_engaged_share_of_each_cell(tmp_path):
    runs, mf, pf = _files(tmp_path / "runs", BAND)
    rows, freq = aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")
    table = aggregate.read_csv(tmp_path / "r.csv")
    # the cell's columns, then the estimates' (issue 35)
    cols = list(table[0])
    assert cols[cols.index("cell_seeds"):cols.index("decided")] == shares.COLUMNS
    at50 = [r for r in table if r["walls"] == "FR-FR" and r["phi"] == "0.50"]
    assert len(at50) == 5 and all(r["n_accelerated"] == "4" and r["n_oscillatory"] == "1" and r["n_engaged"] == "1" for r in at50)
    lo, hi = _wilson_by_roots(1, 5)
    assert float(at50[0]["engaged_share"]) == pytest.approx(0.2) and float(at50[0]["engaged_low"]) == pytest.approx(lo, abs=1e-9)
    assert float(at50[0]["engaged_high"]) == pytest.approx(hi, abs=1e-9)
    f = {(r["walls"], r["phi"]): r for r in aggregate.read_csv(tmp_path / "f.csv")}
    c54 = f[("FR-FR", "0.54")]  # steady, oscillatory and two decaying engage; one seed falls freely
    assert (c54["n_steady"], c54["n_oscillatory"], c54["n_decaying"], c54["n_accelerated"], c54["n_engaged"]) == ("1", "1", "2", "1", "4")
    assert float(c54["engaged_share"]) == pytest.approx(0.8)
    jam = f[("FR-FR", "0.60")]  # jammed does not engage: 0 of 1, Wilson's upper bound z^2 / (1 + z^2)
    assert jam["n_engaged"] == "0" and float(jam["engaged_high"]) == pytest.approx(Z ** 2 / (1 + Z ** 2), rel=1e-9)
    assert float(f[("BS-BS", "0.50")]["engaged_high"]) == pytest.approx(Z ** 2 / (2 + Z ** 2), rel=1e-9)


def test_a_run_without_a_regime_is_no_trial():
    stats = shares.cell_stats(["oscillatory", "accelerated", "unresolved"])
    assert stats["cell_seeds"] == 3 and stats["n_unclassified"] == 1 and stats["n_engaged"] == 1
    assert stats["engaged_share"] == 0.5
    assert shares.cell_stats(["unresolved"])["engaged_share"] is None


def test_claims_say_how_many_seeds_support_a_wave(tmp_path):
    runs, mf, pf = _files(tmp_path / "runs", BAND)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")
    c = {x["id"]: x for x in claims.evaluate(aggregate.read_csv(tmp_path / "r.csv"), aggregate.read_csv(tmp_path / "f.csv"))}
    assert "FR-FR 2 (0.50 (1 of 5 seeds), 0.54 (1 of 5 seeds))" in c["bs-wider"]["finding"], c["bs-wider"]["finding"]
    # the frequency trend: 0.50 from one oscillating seed, 0.54 from three (oscillatory and decaying)
    assert "0.50 1 of 5 seeds, 0.54 3 of 5 seeds" in c["frequency-decreases"]["finding"], c["frequency-decreases"]["finding"]


def test_fig9_and_fig2_draw_the_shares_and_counts(tmp_path, monkeypatch):
    runs, mf, pf = _files(tmp_path / "runs", BAND)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")
    fc = str(tmp_path / "f.csv")
    drawn = []

    def keep_axes(fig, png, pdf, prov):  # what each fig9 draws, then the real save
        ax = fig.axes[0]
        drawn.append({"texts": [t.get_text() for t in ax.texts],
                      "series": {c.get_label(): (list(c.lines[0].get_xdata()), list(c.lines[0].get_ydata()))
                                 for c in ax.containers}})
        save_figure(fig, png, pdf, prov)

    monkeypatch.setattr(fig9_module, "save_figure", keep_axes)
    prov = provenance.figure_provenance("fig9", "unit", [fc], [], "snakemake --force fig9.png", extra={"dpi": 60})
    fig9_engagement(fc, ["FR-FR", "BS-BS"], tmp_path / "fig9.png", tmp_path / "fig9.pdf", prov)
    assert provenance.read_png_text(tmp_path / "fig9.png")["Provenance"]
    # BAND's shares: FR-FR 1/5 at 0.50, 4/5 at 0.54, 0/1 at 0.60; BS-BS 0/2 at 0.50; the two
    # configurations drawn 0.0015 apart in phi
    series = drawn[0]["series"]
    assert sorted(series) == ["BS-BS", "FR-FR"], series
    fr_x, fr_y = series["FR-FR"]
    assert fr_x == pytest.approx([0.49925, 0.53925, 0.59925]) and fr_y == pytest.approx([0.2, 0.8, 0.0])
    assert series["BS-BS"][0] == pytest.approx([0.50075]) and series["BS-BS"][1] == pytest.approx([0.0])
    assert sorted(drawn[0]["texts"]) == ["0/1", "0/2", "1/5", "4/5"], drawn[0]["texts"]
    fig2_regime_map(fc, ["FR-FR", "BS-BS"], ["0.50", "0.54", "0.60"], tmp_path / "fig2.png", tmp_path / "fig2.pdf", prov)
    # an empty table draws a placeholder that says why, and no share
    empty = tmp_path / "empty.csv"
    empty.write_text(",".join(aggregate.FREQ_COLUMNS) + "\n")
    fig9_engagement(str(empty), ["FR-FR"], tmp_path / "e.png", tmp_path / "e.pdf", prov)
    assert (tmp_path / "e.png").stat().st_size > 0
    assert drawn[1] == {"texts": ["no cell with a classified run: no share to draw"], "series": {}}, drawn[1]
