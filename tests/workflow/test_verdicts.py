"""The verdict states of the claims (chutewave_workflow.claims): supported, partly supported, contradicted,
undecided and not testable, each on small hand-built rows of regimes.csv and branches.csv whose
answer is known, for regime-order by cold release and on the branches, and for the rule that a
verdict resting on an unsettled run is undecided (symmetric-sustained, bs-wider on branches)."""

from __future__ import annotations

from chutewave_workflow import claims
from chutewave_workflow import shares
from chutewave_workflow import tables

Z2 = shares.Z95 ** 2


def run(phi, regime, seed=1, walls="FR-FR", settled=None):
    """One row of regimes.csv; settled None leaves the column out (a table made before time.settle)."""
    r = {"walls": walls, "phi": f"{phi:.2f}", "seed": str(seed), "regime": regime, "wall_class": walls}
    if settled is not None:
        r["settled"] = settled
    return r


def cell(phi, regime, n, walls="FR-FR", settled=None, first=1):
    return [run(phi, regime, s, walls, settled) for s in range(first, first + n)]


def order(runs):
    return claims.regime_order(runs, tables.Walls(runs))


# ---- regime-order by cold release: a cell's majority is decided when the 95 % Wilson interval of
# its class's share of the seeds lies wholly above 0.5 -----------------------------------------------

def test_wilson_decides_from_four_agreeing_seeds():
    # unanimous n of n: Wilson's lower bound n / (n + z²); 3/6.84 = 0.439, 4/7.84 = 0.510
    assert shares.wilson(3, 3)[1] < 0.5 < shares.wilson(4, 4)[1]
    assert abs(shares.wilson(4, 4)[1] - 4 / (4 + Z2)) < 1e-12
    cells = {c["phi"]: c for c in claims._cells(cell(0.50, "steady", 3) + cell(0.54, "jammed", 4), "FR-FR")}
    assert (cells[0.50]["decided"], cells[0.54]["decided"]) == (False, True)


def test_regime_order_supported_when_every_cell_is_decided_in_the_paper_order():
    runs = (cell(0.20, "accelerated", 4) + cell(0.35, "oscillatory", 3) + cell(0.35, "decaying", 1, first=4)
            + cell(0.50, "steady", 4) + cell(0.62, "jammed", 4))
    c = order(runs)
    assert c["verdict"] == "supported", c["finding"]
    assert c["data"]["undecided_cells"] == [] and c["protocol"] == "cold release"
    # no settle column: 16 runs judged at their fixed t_end
    assert (c["n_runs"], c["n_settled"], c["n_unsettled"], c["runs_text"]) == (16, 0, 0, "16, no settle rule")


def test_regime_order_partly_supported_over_two_decided_classes():
    c = order(cell(0.50, "oscillatory", 4, settled="true") + cell(0.56, "steady", 5, settled="true"))
    assert c["verdict"] == "partly supported", c["finding"]
    assert c["runs_text"] == "9 of 9 settled"


def test_regime_order_contradicted_by_decided_cells():
    c = order(cell(0.35, "oscillatory", 4) + cell(0.50, "accelerated", 4) + cell(0.62, "steady", 4))
    assert c["verdict"] == "contradicted", c["finding"]
    assert "The regimes do not follow the paper's order" in c["finding"]


def test_one_cold_release_seed_in_a_coin_flip_cell_leaves_regime_order_undecided():
    # issue 28's case: a single seed at 0.52 falls freely between waving 0.50 and steady 0.54
    runs = cell(0.50, "oscillatory", 4) + [run(0.52, "accelerated")] + cell(0.54, "steady", 4)
    c = order(runs)
    assert c["verdict"] == "undecided", c["finding"]
    assert c["data"]["decided_verdict"] == "partly supported" and c["data"]["undecided_cells"] == [0.52]
    assert ("0.52: accelerated in 1 of 1 seed, 95 % interval [0.21, 1.00] (walls engaged in 0 of 1, [0.00, 0.79])"
            in c["finding"]), c["finding"]
    assert "the decided cells alone (0.50, 0.54) give partly supported" in c["finding"]
    assert "more seeds in those cells" in c["finding"] and "or the branch verdict" in c["finding"]
    # the claims table's line: one number, not the cells' intervals (those are in the evidence table)
    assert c["deciding"] == "2 of 3 cells decided (Wilson 95 % lower bound > 0.5), they give partly supported"
    assert [r[0] for r in c["evidence"]["rows"]] == ["0.50", "0.52", "0.54"]
    assert c["evidence"]["rows"][1][3:] == ["1", "[0.21, 1.00]", "no"]
    # four seeds at 0.52 that fall freely decide it: contradicted
    decided = order(cell(0.50, "oscillatory", 4) + cell(0.52, "accelerated", 4) + cell(0.54, "steady", 4))
    assert decided["verdict"] == "contradicted"


def test_an_unsettled_seed_counts_against_its_cell_decision():
    runs = cell(0.35, "oscillatory", 4, settled="true") + cell(0.50, "steady", 3, settled="true") + \
        [run(0.50, "steady", 4, settled="false")]
    c = order(runs)
    # 0.50: 3 settled of 4 steady seeds, [0.30, 0.95]; the decided 0.35 alone has one class
    assert c["verdict"] == "undecided", c["finding"]
    assert "0.50: steady in 4 of 4 seeds (1 unsettled), 95 % interval [0.30, 0.95]" in c["finding"], c["finding"]
    assert (c["n_runs"], c["n_settled"], c["n_unsettled"]) == (8, 7, 1)
    assert c["runs_text"] == "7 of 8 settled, 1 unsettled"
    # the same seed settled: partly supported
    settled = order([{**r, "settled": "true"} for r in runs])
    assert settled["verdict"] == "partly supported"


def test_regime_order_not_testable_without_the_walls_or_with_one_class():
    assert order(cell(0.50, "oscillatory", 4, walls="BS-BS"))["verdict"] == "not testable"
    one = order(cell(0.50, "accelerated", 4) + cell(0.54, "accelerated", 1, settled="false"))
    assert one["verdict"] == "not testable" and one["finding"].startswith("Only one regime class")


# ---- regime-order on the branches ------------------------------------------------------------------

def link(k, phi, regime, settled="", src="0.56", seed=1, walls="FR-FR"):
    return {"walls": walls, "from": src, "seed": str(seed), "link": str(k), "phi": f"{phi:.2f}", "regime": regime,
            "amplitude_d": "", "scaled_frequency": "", "settled": settled}


def on_branches(rows, runs):
    out = claims.evaluate(runs, [], rows)
    return {c["id"]: c for c in out if c["protocol"] == "branch"}


SOURCE = [run(0.56, "steady", settled="true")]


def test_branch_regime_order_supported_steady_through_waves_to_free_fall():
    rows = [link(1, 0.54, "oscillatory", "true"), link(2, 0.52, "decaying", "true"), link(3, 0.50, "accelerated", "true")]
    c = on_branches(rows, SOURCE)["regime-order"]
    assert c["verdict"] == "supported", c["finding"]
    assert c["finding"].startswith("FR-FR branch states in the order followed (source first): from 0.56 seed 1: "
                                   "0.56 steady, 0.54 oscillatory, 0.52 decaying, 0.50 accelerated."), c["finding"]
    assert (c["n_runs"], c["n_settled"], c["runs_text"]) == (4, 4, "4 of 4 settled")


def test_branch_regime_order_partly_supported_and_contradicted():
    partly = [link(1, 0.54, "oscillatory"), link(2, 0.52, "accelerated")]
    c = on_branches(partly, [run(0.56, "oscillatory")])["regime-order"]
    assert c["verdict"] == "partly supported" and c["runs_text"] == "3, no settle rule", c
    # a settled wave below a settled free fall: the class rises as phi falls
    broken = [link(1, 0.54, "oscillatory", "true"), link(2, 0.52, "accelerated", "true"), link(3, 0.50, "oscillatory", "true")]
    c = on_branches(broken, SOURCE)["regime-order"]
    assert c["verdict"] == "contradicted" and "They do not follow the paper's order." in c["finding"], c["finding"]


def test_branch_regime_order_undecided_where_the_link_that_breaks_it_did_not_settle():
    rows = [link(1, 0.54, "oscillatory", "true"), link(2, 0.52, "accelerated", "false"), link(3, 0.50, "oscillatory", "true")]
    c = on_branches(rows, SOURCE)["regime-order"]
    assert c["verdict"] == "undecided", c["finding"]
    assert "0.52 accelerated (unsettled)" in c["finding"]
    assert ("Undecided: 1 of the 4 states did not settle (FR-FR link 2 at 0.52 (from 0.56, seed 1)); the settled states "
            "alone give partly supported.") in c["finding"], c["finding"]
    assert (c["n_settled"], c["n_unsettled"]) == (3, 1)


def test_branch_regime_order_stops_at_a_link_without_a_final_state_and_needs_a_branch():
    rows = [link(1, 0.54, "oscillatory"), link(2, 0.52, "unresolved"), link(3, 0.50, "jammed")]
    c = on_branches(rows, [run(0.56, "oscillatory")])["regime-order"]
    assert c["verdict"] == "not testable" and c["n_runs"] == 2, c  # the jammed 0.50 is past the stop
    bs = [link(1, 0.54, "oscillatory", walls="BS-BS")]
    c = on_branches(bs, [run(0.56, "oscillatory"), run(0.56, "oscillatory", walls="BS-BS")])["regime-order"]
    assert (c["verdict"], c["finding"]) == ("not testable", "No FR-FR branch in this study (its branches: BS-BS from 0.56 seed 1).")


def test_regime_order_on_branches_follows_its_cold_release_verdict():
    ids = [(c["id"], c["protocol"]) for c in claims.evaluate(SOURCE, [], [link(1, 0.54, "oscillatory")])]
    assert ids[:2] == [("regime-order", "cold release"), ("regime-order", "branch")]


# ---- any other claim: a verdict that rests on an unsettled run is undecided ----------------------

def test_symmetric_sustained_in_each_verdict_state():
    def sustained(rows):
        return claims.symmetric_sustained(rows, tables.Walls(rows))
    both = [run(0.50, "oscillatory", 1, settled="true"), run(0.50, "oscillatory", 1, "BS-BS", settled="true")]
    assert sustained(both)["verdict"] == "supported" and sustained(both)["runs_text"] == "2 of 2 settled"
    assert sustained(both + [run(0.52, "decaying", settled="true")])["verdict"] == "partly supported"
    assert sustained([run(0.50, "decaying", settled="")])["verdict"] == "contradicted"
    assert sustained([run(0.50, "steady", settled="false")])["verdict"] == "not testable"
    c = sustained(both + [run(0.52, "oscillatory", 2, settled="false")])
    assert c["verdict"] == "undecided" and c["data"]["verdict_as_ended"] == "supported", c
    assert ("Undecided: 1 of the 3 runs it rests on did not settle (FR-FR 0.52 seed 2); with them as they ended it "
            "would be supported.") in c["finding"], c["finding"]
    # an unsettled run the claim does not rest on (it does not oscillate) leaves it decided
    assert sustained(both + [run(0.52, "steady", 2, settled="false")])["verdict"] == "supported"


def test_bs_wider_on_branches_undecided_when_a_link_it_walks_did_not_settle():
    runs = [run(0.54, "oscillatory"), run(0.58, "jammed", walls="BS-BS")]
    fr = [link(1, 0.52, "oscillatory", "true", src="0.54"), link(2, 0.50, "accelerated", "true", src="0.54")]
    bs = [link(k + 1, p, "oscillatory", "true", src="0.58", walls="BS-BS") for k, p in enumerate((0.56, 0.52, 0.48))]
    c = on_branches(fr + bs, runs)["bs-wider"]
    assert c["verdict"] == "supported" and c["n_runs"] == 5, c
    # the link at which FR-FR's wave branch ends did not settle: the span it bounds is not decided
    fr[1]["settled"] = "false"
    c = on_branches(fr + bs, runs)["bs-wider"]
    assert c["verdict"] == "undecided" and "FR-FR link 2 at 0.50 (from 0.54, seed 1)" in c["finding"], c["finding"]
    assert c["data"]["verdict_as_ended"] == "supported"


# ---- issue 35: verdicts from intervals; an undecided regime decides nothing ------------------------

import math  # noqa: E402

import pytest  # noqa: E402


def wlink(k, phi, f, se, walls="FR-FR", seed=1, src="0.56", regime="oscillatory", decided="true", open_=""):
    """A link of branches.csv with its frequency's standard error and the regime's confidence."""
    return {"walls": walls, "from": src, "seed": str(seed), "link": str(k), "phi": f"{phi:.2f}", "regime": regime,
            "amplitude_d": "0.5", "amplitude_d_se": "0.02", "scaled_frequency": repr(f), "scaled_frequency_se": repr(se),
            "decided": decided, "open": open_, "settled": "true"}


def falling(walls, se, slope=-0.5, phis=(0.54, 0.52, 0.50), seed=1, src="0.56"):
    return [wlink(k + 1, p, 0.3 + slope * (p - 0.5), se, walls, seed, src) for k, p in enumerate(phis)]


BOTH = [run(0.56, "steady", settled="true"), run(0.56, "steady", walls="BS-BS", settled="true")]


def test_frequency_decreases_on_branches_supported_from_the_weighted_slopes_intervals():
    # exact lines, slope -0.5, se 0.005: sigma_b = 0.005 / sqrt(sum (phi - mean)²) = 0.005 / sqrt(0.0008)
    c = on_branches(falling("FR-FR", 0.005) + falling("BS-BS", 0.005, slope=-0.4), BOTH)["frequency-decreases"]
    sb = 0.005 / math.sqrt(0.0008)
    assert c["verdict"] == "supported", c["finding"]
    assert c["data"]["slopes"] == pytest.approx({"FR-FR": -0.5, "BS-BS": -0.4})
    lo, hi = -0.5 - 1.959964 * sb, -0.5 + 1.959964 * sb
    assert c["deciding"].startswith(f"FR-FR slope -0.5 [{lo:.3g}, {hi:.3g}]"), c["deciding"]
    assert "not testable" not in c["finding"] and "falls" in c["finding"]
    # the evidence: one row per link with its interval
    assert c["evidence"]["columns"][2] == "f·sqrt(d/g) [95 %]" and len(c["evidence"]["rows"]) == 6
    # rising on both: contradicted
    up = on_branches(falling("FR-FR", 0.005, slope=0.5) + falling("BS-BS", 0.005, slope=0.4), BOTH)
    assert up["frequency-decreases"]["verdict"] == "contradicted"


def test_frequency_decreases_undecided_when_a_slopes_interval_holds_zero():
    # BS-BS's errors four times larger: sigma_b = 0.707, the interval [-1.9, 0.89] holds 0
    c = on_branches(falling("FR-FR", 0.005) + falling("BS-BS", 0.02, slope=-0.5), BOTH)["frequency-decreases"]
    assert c["verdict"] == "undecided", c["finding"]
    assert "the BS-BS slope's interval holds 0" in c["finding"]
    assert "the verdicts it allows: partly supported, supported" in c["finding"]
    assert "narrower frequency intervals (longer links)" in c["finding"]
    # one pair alone, decided: partly supported, as before issue 35
    assert on_branches(falling("FR-FR", 0.005), BOTH)["frequency-decreases"]["verdict"] == "partly supported"


def test_an_undecided_wave_that_would_change_the_trend_leaves_it_undecided():
    fr = falling("FR-FR", 0.005) + falling("BS-BS", 0.005, slope=-0.4)
    # a fourth FR-FR link whose wave is undecided, far above the line: counted, the slope rises
    odd = wlink(4, 0.48, 0.9, 0.005, regime="steady", decided="false", open_="wave")
    c = on_branches(fr + [odd], BOTH)["frequency-decreases"]
    assert c["verdict"] == "undecided", c["finding"]
    assert "with the 1 undecided wave(s) counted (FR-FR link 4 at 0.48 (from 0.56, seed 1): undecided (open: wave))" in c["finding"]
    assert "the undecided waves change it" in c["finding"] and "and the undecided waves decided" in c["finding"]
    # on the line it changes nothing: supported
    odd["scaled_frequency"] = repr(0.3 - 0.5 * (0.48 - 0.5))
    assert on_branches(fr + [odd], BOTH)["frequency-decreases"]["verdict"] == "supported"
    # a link decided in free fall is no point at all
    fallen = wlink(4, 0.48, 0.9, 0.005, regime="accelerated")
    assert on_branches(fr + [fallen], BOTH)["frequency-decreases"]["verdict"] == "supported"


def test_fr_faster_on_branches_from_the_difference_and_its_interval():
    fr = falling("FR-FR", 0.005)
    bs = [dict(r, scaled_frequency=repr(float(r["scaled_frequency"]) - 0.05)) for r in falling("BS-BS", 0.005)]
    c = on_branches(fr + bs, BOTH)["fr-faster"]
    # FR-FR 0.05 higher at each phi, se hypot(0.005, 0.005): [0.036, 0.064]
    assert c["verdict"] == "supported", c["finding"]
    half = 1.959964 * math.hypot(0.005, 0.005)
    assert c["deciding"].startswith("FR-FR−BS-BS at 0.5"), c["deciding"]
    assert c["deciding"].endswith(f": 0.05 [{0.05 - half:.3g}, {0.05 + half:.3g}] (nearest 0 of 3 φ̄)"), c["deciding"]
    close = [dict(r, scaled_frequency=repr(float(r["scaled_frequency"]) - 0.005)) for r in falling("BS-BS", 0.005)]
    close[0]["scaled_frequency"] = repr(float(close[0]["scaled_frequency"]) - 0.045)  # 0.54 decided higher
    c = on_branches(fr + close, BOTH)["fr-faster"]
    # the deciding number is the open one at 0.50 or 0.52, not the decided 0.54
    assert c["deciding"].startswith(("FR-FR−BS-BS at 0.50: 0.005 [", "FR-FR−BS-BS at 0.52: 0.005 [")), c["deciding"]
    assert c["verdict"] == "undecided" and "the difference's interval holds 0 at φ̄ 0.50, 0.52 (" in c["finding"], c["finding"]


def test_an_undecided_regime_counts_as_an_unsettled_run_and_is_named():
    def sustained(rows):
        return claims.symmetric_sustained(rows, tables.Walls(rows))
    both = [run(0.50, "oscillatory", 1), run(0.50, "oscillatory", 1, "BS-BS")]
    for r in both:
        r.update(decided="true", open="")
    open_ = dict(run(0.52, "oscillatory", 2), decided="false", open="decaying")
    c = sustained(both + [open_])
    assert c["verdict"] == "undecided" and c["data"]["verdict_as_ended"] == "supported", c
    assert ("Undecided: 1 of the 3 runs it rests on decide nothing (FR-FR 0.52 seed 2: undecided (open: decaying)); "
            "with their best estimates it would be supported.") in c["finding"], c["finding"]
    assert c["n_undecided"] == 1 and c["runs_text"] == "3, no settle rule; 1 undecided"
    # decided but unsettled (only its precision failed): it decides
    assert sustained(both + [dict(open_, decided="true", open="", settled="false")])["verdict"] == "supported"


def test_an_undecided_seed_counts_against_its_cells_decision():
    runs = cell(0.35, "oscillatory", 4) + cell(0.50, "steady", 4)
    for r in runs:
        r.update(decided="true")
    runs[-1].update(decided="false", open="wave")
    c = order(runs)
    assert c["verdict"] == "undecided", c["finding"]
    assert "0.50: steady in 4 of 4 seeds (1 undecided), 95 % interval [0.30, 0.95]" in c["finding"], c["finding"]
    assert c["deciding"] == "1 of 2 cells decided (Wilson 95 % lower bound > 0.5), they give not testable"
    assert c["evidence"]["rows"][1] == ["0.50", "steady", "4 of 4", "3", "[0.30, 0.95]", "no"]


def test_cold_release_frequency_and_temperature_claims_from_the_runs_intervals():
    def wave(walls, phi, seed, f, se, t_lo=1.0, t_hi=100.0, t_se=1.0):
        r = run(phi, "oscillatory", seed, walls)
        r.update(decided="true", open="", scaled_frequency=repr(f), scaled_frequency_se=repr(se),
                 temperature_lo_final=repr(t_lo), temperature_hi_final=repr(t_hi),
                 temperature_lo_lo=repr(t_lo - 2 * t_se), temperature_lo_hi=repr(t_lo + 2 * t_se),
                 temperature_hi_lo=repr(t_hi - 2 * t_se), temperature_hi_hi=repr(t_hi + 2 * t_se))
        return r
    runs = [wave(w, p, s, 0.3 - 0.5 * (p - 0.5) - (0.05 if w == "BS-BS" else 0), 0.005)
            for w in ("FR-FR", "BS-BS") for p in (0.46, 0.50, 0.54) for s in (1, 2)]
    c = claims.frequency_decreases([], tables.Walls(runs), runs)
    assert c["verdict"] == "supported" and c["data"]["slopes"] == pytest.approx({"FR-FR": -0.5, "BS-BS": -0.5}), c["finding"]
    assert "over 6 decided waves (runs)" in c["finding"] and c["protocol"] == "cold release"
    f = claims.flat_rough_faster([], tables.Walls(runs), runs)
    assert f["verdict"] == "supported" and f["data"]["common"] == pytest.approx([0.46, 0.50, 0.54]), f["finding"]
    # bs-hotter: FR-BS at 0.35, the bumpy wall's interval above the flat one's, then overlapping
    mixed = [wave("FR-BS", 0.35, 1, 0.2, 0.01, t_lo=1.0, t_hi=100.0)]
    assert claims.bumpy_hotter(mixed)["verdict"] == "supported"
    mixed = [wave("FR-BS", 0.35, 1, 0.2, 0.01, t_lo=10.0, t_hi=11.0, t_se=1.0)]
    h = claims.bumpy_hotter(mixed)
    assert h["verdict"] == "undecided" and "intervals overlap for seed(s) 1" in h["finding"], h["finding"]
