"""The bumpy-wall readings table (issue 22, item 3; workflows/scripts/readings.py) and fig6 with a
panel per FR-X pair, on synthetic rows with known answers."""

from __future__ import annotations

import math

from chutewave_workflow import aggregate
from chutewave_workflow import claims
from chutewave_workflow import readings
from chutewave_workflow.figs import fig6_wall_temperature as fig6mod
from conftest import write_metrics, write_run_h5


def run(walls, phi, seed, regime, f=None, t_lo=None, t_hi=None):
    return {"walls": walls, "phi": f"{phi:.2f}", "seed": str(seed), "regime": regime,
            "scaled_frequency": f, "frequency_hz": None if f is None else 10 * f,
            "temperature_lo_final": "" if t_lo is None else str(t_lo),
            "temperature_hi_final": "" if t_hi is None else str(t_hi)}


def rows():
    """FR-FR waves at 0.50 and 0.52 (0.26, 0.25); BS-BS falls up to 0.54 and jams at 0.60, FR-BS free fall; the
    random reading BD waves at 0.50-0.54 (0.20, slower), jams at 0.60, and FR-BD decays, hotter at
    the bumpy wall by 100 and 10000 times in its two seeds."""
    out = [run("FR-FR", 0.50, 1, "oscillatory", 0.26), run("FR-FR", 0.50, 2, "accelerated"),
           run("FR-FR", 0.52, 1, "oscillatory", 0.25), run("FR-FR", 0.60, 1, "jammed")]
    out += [run("BS-BS", p, 1, "accelerated") for p in (0.50, 0.52, 0.54)] + [run("BS-BS", 0.60, 1, "jammed")]
    out += [run("FR-BS", 0.35, s, "accelerated", t_lo=1e-6, t_hi=1e-5) for s in (1, 2)]
    out += [run("BD-BD", 0.50, 1, "oscillatory", 0.20), run("BD-BD", 0.50, 2, "accelerated"),
            run("BD-BD", 0.52, 1, "oscillatory", 0.20), run("BD-BD", 0.54, 1, "oscillatory", 0.21),
            run("BD-BD", 0.56, 1, "steady"), run("BD-BD", 0.60, 1, "jammed")]
    out += [run("FR-BD", 0.35, 1, "decaying", 0.3, t_lo=0.01, t_hi=1.0),
            run("FR-BD", 0.35, 2, "decaying", 0.3, t_lo=0.001, t_hi=10.0)]
    return out


def test_each_bumpy_code_is_a_reading_and_its_row_holds_the_known_answers():
    runs = rows()
    freq = aggregate.frequency_rows(runs)
    kinds = {"FR": "flat-rough", "BS": "bumpy-smooth", "BD": {"geometry": "bumpy", "friction": 0, "lattice": "random"}}
    assert readings.codes(runs) == ["BS", "BD"]
    bs, bd = readings.reading_rows(runs, freq, kinds)
    assert bs["wall"] == "bumpy-smooth" and bd["wall"] == "geometry bumpy, friction 0, lattice random"
    assert bs["sym_held"] == "none" and bs["sym_waves"] == "none" and bs["sym_jammed"] == "0.60 (1 of 1 seed)"
    assert bd["sym_waves"] == "0.50 (1 of 2 seeds), 0.52 (1 of 1 seed), 0.54 (1 of 1 seed)", bd["sym_waves"]
    assert bd["sym_held"].endswith("0.56 (1 of 1 seed)") and bd["sym_jammed"] == "0.60 (1 of 1 seed)"
    assert bd["asym_phi"] == "0.35" and bd["asym_regimes"] == "decaying:2"
    assert math.isclose(bd["asym_T_ratio"], 1000.0, rel_tol=1e-12)  # geometric mean of 100 and 10000
    assert math.isclose(bs["asym_T_ratio"], 10.0, rel_tol=1e-12)
    # BD waves at three phi against FR-FR's two, slower where both wave, hotter at the bumpy wall, decays
    assert bd["verdict_bs_wider"] == "supported"
    assert bd["verdict_fr_faster"] == "supported"
    assert bd["verdict_bs_hotter"] == "supported"
    assert bd["verdict_asymmetric_decays"] == "supported"
    # BS: no wave, FR-BS still accelerating: nothing to test, as the report's claims table says
    assert [bs[f"verdict_{c}"] for c in ("bs_wider", "fr_faster", "bs_hotter", "asymmetric_decays")] == \
        ["contradicted", "not testable", "not testable", "not testable"]


def test_the_reading_claims_are_the_report_claims_with_the_code_in_place_of_bs():
    runs = rows()
    freq = aggregate.frequency_rows(runs)
    # relabelled BD as BS, the default claims give the BD verdicts
    relabel = [{**r, "walls": r["walls"].replace("BD", "XX")} for r in runs if "BS" not in r["walls"]]
    relabel = [{**r, "walls": r["walls"].replace("XX", "BS")} for r in relabel]
    as_bs = claims.bumpy_wider(aggregate.frequency_rows(relabel), claims.Walls(relabel))
    as_bd = claims.bumpy_wider(freq, claims.Walls(runs, bumpy="BD"))
    assert as_bs["verdict"] == as_bd["verdict"] == "supported"
    assert as_bd["finding"] == as_bs["finding"].replace("BS-BS", "BD-BD")
    hot = claims.bumpy_hotter(runs, bumpy="BD")
    assert "FR-BD at phi 0.35" in hot["finding"] and "bumpy (BD) 10" in hot["finding"], hot["finding"]
    none = claims.asymmetric_decays([r for r in runs if r["walls"] != "FR-BD"], bumpy="BD")
    assert none["verdict"] == "not testable" and none["finding"] == "FR-BD is not in this study's grid."


def test_fig6_draws_one_panel_per_fr_x_pair(tmp_path, monkeypatch):
    seen = {}

    def fake_save(fig, png, pdf, prov):
        seen.update(n=len(fig.axes), titles=[a.get_title() for a in fig.axes], texts=[[t.get_text() for t in a.texts] for a in fig.axes],
                    prov=prov)
        import matplotlib.pyplot as plt

        plt.close(fig)

    monkeypatch.setattr(fig6mod, "save_figure", fake_save)
    d = tmp_path / "results/unit/runs/FR-BD/phi0.35/seed1"
    h5 = write_run_h5(d / "run.h5", t_end=0.5)
    write_metrics(d / "metrics.json", "FR-BD", 0.35, 1, "decaying")
    fig6mod.fig6_wall_temperature([[(str(h5), 1, str(d / "metrics.json"))], []], ["FR-BD", "FR-BQ"], "x.png", "x.pdf",
                                  {"command": ""})
    assert seen["n"] == 2
    assert "FR-BD" in seen["titles"][0] and seen["texts"][1] == ["FR-BQ is not part of this study's grid: no near-wall temperature to plot"]
    assert seen["prov"]["runs"] == [["FR-BD", "0.35", 1]]


def test_a_readings_branch_column_lists_its_links_in_the_order_followed():
    links = [{"walls": "BD-BD", "from": "0.6", "seed": "1", "link": "2", "phi": "0.52", "regime": "accelerated"},
             {"walls": "BD-BD", "from": "0.6", "seed": "1", "link": "1", "phi": "0.56", "regime": "steady"},
             {"walls": "BS-BS", "from": "0.6", "seed": "1", "link": "1", "phi": "0.56", "regime": "accelerated"}]
    runs = rows()
    bs, bd = readings.reading_rows(runs, aggregate.frequency_rows(runs), {}, branch_rows=links)
    assert bd["sym_branches"] == "from 0.60 seed 1: 0.56 steady, 0.52 accelerated"
    assert bs["sym_branches"] == "from 0.60 seed 1: 0.56 accelerated"
    assert readings.reading_rows(runs, aggregate.frequency_rows(runs), {})[0]["sym_branches"] == ""


def test_the_claims_name_the_bs_wall_they_were_evaluated_on_with_its_fitted_lattice():
    runs = rows()
    assert readings.evaluated_wall(runs) == ""  # no wall columns: nothing to name
    bs = next(r for r in runs if r["walls"] == "BS-BS")
    bs.update({"wall_hi": "bumpy-smooth (bumpy a=1d d_w=1d μ=0 hex)", "hi_lattice": "hex",
               "hi_ax_m": "0.002", "hi_ay_m": "0.002", "hi_coverage": "0.7853981633974483"})
    assert readings.evaluated_wall(runs) == ("BS = bumpy-smooth (bumpy a=1d d_w=1d μ=0 hex); hex lattice as fitted to "
                                             "the box, spacings a_x × a_y 2.00 × 2.00 mm, coverage 78.5 %")
    assert readings.evaluated_wall(runs, "BD") == ""
