"""phi_min and phi_cr of a continuation branch (workflows/scripts/branch_summary.py) on synthetic
branch tables whose answers are known by construction or by hand."""

import math

import pytest

from chutewave_workflow import branch_summary as bs

D = 0.002


def link(k, phi, regime, a2=None, f=None, walls="FR-FR", src="0.54", seed=1):
    """One row of tables/branches.csv; a2 is A² in units of d² (amplitude_d = sqrt(a2))."""
    return {"walls": walls, "from": src, "seed": str(seed), "link": str(k), "phi": f"{phi:.2f}", "regime": regime,
            "amplitude_d": "" if a2 is None else str(math.sqrt(a2)), "scaled_frequency": "" if f is None else str(f)}


def grid(walls, phi, seed, regime):
    return {"walls": walls, "phi": f"{phi:.2f}", "seed": str(seed), "regime": regime}


def one(rows, runs=(), d=D):
    out = bs.summary_rows(rows, list(runs), d)
    assert len(out) == 1, out
    return out[0]


def test_falls_into_free_fall_phi_min_is_the_last_wave_and_hopf_finds_the_line():
    # A² = 50 (0.55 - phi) exactly on the links 0.52..0.48: phi_cr 0.55, zero residual
    rows = [link(1, 0.52, "oscillatory", 50 * 0.03, 0.10), link(2, 0.50, "oscillatory", 50 * 0.05, 0.11),
            link(3, 0.48, "oscillatory", 50 * 0.07, 0.12), link(4, 0.46, "accelerated", 0.01), link(5, 0.44, "accelerated", 0.01)]
    s = one(rows, [grid("FR-FR", 0.54, 1, "oscillatory")])
    assert (s["phi_min"], s["phi_fall"], s["end"]) == (0.48, 0.46, "free fall")
    assert s["phi_min_note"] == "falls into free fall at 0.46: phi_min lies in (0.46, 0.48]"
    assert s["phi_cr"] == pytest.approx(0.55, abs=1e-9) and s["phi_cr_se"] == pytest.approx(0.0, abs=1e-6)
    assert s["hopf_n"] == 3 and s["hopf_r2"] == pytest.approx(1.0)
    assert (s["source_regime"], s["n_links"], s["phi_last"]) == ("oscillatory", 5, "0.44")


def test_phi_cr_and_its_standard_error_match_the_hand_computed_x_intercept():
    # A² = 3, 2, 1.5 at 0.48, 0.50, 0.52: b = -37.5, a = 20.9167, phi_cr = xbar - ybar/b = 0.55778;
    # var(phi_cr) = s²/b² (1/n + (phi_cr - xbar)²/Sxx) with s² = 1/24 (one degree of freedom), Sxx = 0.0008
    rows = [link(1, 0.52, "oscillatory", 1.5), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "oscillatory", 3.0),
            link(4, 0.46, "accelerated")]
    s = one(rows)
    b, xbar, ybar, sxx, s2 = -37.5, 0.50, 6.5 / 3, 0.0008, 1 / 24
    phi_cr = xbar - ybar / b
    se = math.sqrt(s2 / b ** 2 * (1 / 3 + (phi_cr - xbar) ** 2 / sxx))
    assert s["phi_cr"] == pytest.approx(phi_cr, rel=1e-9) == pytest.approx(0.557778, abs=1e-6)
    assert s["phi_cr_se"] == pytest.approx(se, rel=1e-6) == pytest.approx(0.01156, abs=1e-5)
    assert s["hopf_r2"] == pytest.approx(1 - (1 / 24) / (0.03 ** 2 / 0.0008 + 1 / 24), rel=1e-9)  # 1 - SSR/SST


def test_a_decaying_link_does_not_wave_and_only_the_source_does():
    rows = [link(1, 0.52, "decaying", 0.5), link(2, 0.50, "accelerated")]
    s = one(rows, [grid("FR-FR", 0.54, 1, "oscillatory")])
    assert (s["phi_min"], s["phi_fall"]) == (0.54, 0.50)
    assert s["phi_min_note"].endswith("; only the source waves, no link")
    # without a waving source the branch has no phi_min at all
    s = one(rows, [grid("FR-FR", 0.54, 1, "accelerated")])
    assert s["phi_min"] is None and s["phi_min_note"] == "no state of the branch sustains a wave before it falls into free fall at 0.50"


def test_a_branch_that_still_waves_at_its_end_gives_an_upper_bound():
    rows = [link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "steady"), link(3, 0.48, "oscillatory", 2.0)]
    s = one(rows)
    assert (s["phi_min"], s["phi_fall"], s["end"]) == (0.48, None, "last link oscillatory")
    assert s["phi_min_note"] == "upper bound: the branch ends at 0.48 (oscillatory) without falling into free fall"


def test_an_unresolved_link_stops_the_branch_and_later_links_are_ignored():
    rows = [link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "unresolved"),
            link(4, 0.46, "not run")]
    s = one(rows)
    assert (s["phi_min"], s["phi_fall"], s["end"]) == (0.50, None, "unresolved")
    assert s["phi_min_note"] == "upper bound: the branch stops at 0.48 (unresolved) before it falls into free fall"
    assert s["phi_cr"] is None and s["phi_cr_note"].startswith("not determined: 2 solid fraction(s) with an oscillating link (0.50, 0.52)")


def test_links_past_the_fall_are_not_on_the_branch():
    rows = [link(1, 0.52, "oscillatory", 3.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "accelerated"),
            link(4, 0.46, "oscillatory", 1.0), link(5, 0.44, "oscillatory", 0.5)]
    s = one(rows)
    assert (s["phi_min"], s["phi_fall"]) == (0.50, 0.48)
    assert s["phi_cr"] is None and "2 solid fraction(s)" in s["phi_cr_note"]
    # the waves past the fall are named: the accelerated link was no free fall
    assert s["phi_min_note"].endswith("; but the branch waves again below it, at 0.46, 0.44: the link at 0.48 accelerated "
                                      "over its analysis window without falling freely, so phi_min is an upper bound"), s["phi_min_note"]
    rows[2]["accel_g"] = "0.52"
    assert "the link at 0.48 accelerated at 0.52 g over" in one(rows)["phi_min_note"]
    # a branch that never waves after its fall says nothing more
    assert "waves again" not in one(rows[:3] + [link(4, 0.46, "accelerated")])["phi_min_note"]


def test_amplitude_peaking_at_the_top_leaves_too_few_points_on_the_upper_branch():
    # A grows with phi: the largest amplitude is the first link's, so the upper branch is one point
    rows = [link(1, 0.52, "oscillatory", 3.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "oscillatory", 1.0)]
    s = one(rows)
    assert s["phi_cr"] is None
    assert s["phi_cr_note"] == ("not determined: the amplitude peaks at phi 0.52, leaving 1 solid fraction(s) on the "
                                "upper branch (0.52), the fit needs 3")


def test_cold_release_band_and_paper_band_beside_each_branch():
    runs = [grid("FR-FR", 0.48, 1, "accelerated"), grid("FR-FR", 0.50, 1, "oscillatory"), grid("FR-FR", 0.52, 2, "oscillatory"),
            grid("FR-FR", 0.54, 1, "decaying"), grid("BS-BS", 0.46, 1, "oscillatory")]
    rows = [link(1, 0.52, "oscillatory", 1.0), link(1, 0.50, "accelerated", walls="BS-BS", src="0.54", seed=2)]
    out = {r["walls"]: r for r in bs.summary_rows(rows, runs, D)}
    assert (out["FR-FR"]["cold_phi_lo"], out["FR-FR"]["cold_phi_hi"]) == (0.50, 0.52)
    assert (out["BS-BS"]["cold_phi_lo"], out["BS-BS"]["cold_phi_hi"]) == (0.46, 0.46)
    assert (out["FR-FR"]["paper_phi_lo"], out["FR-FR"]["paper_phi_hi"]) == (0.47, 0.53)
    assert out["BS-BS"]["seed"] == 2 and out["BS-BS"]["source_regime"] is None


def test_table_columns(tmp_path):
    from chutewave_workflow import tables

    b, r = tmp_path / "branches.csv", tmp_path / "regimes.csv"
    b.write_text(tables.to_csv([link(1, 0.52, "oscillatory", 1.0)], ["walls", "from", "seed", "link", "phi", "regime",
                                                                      "amplitude_d", "scaled_frequency"]))
    r.write_text(tables.to_csv([grid("FR-FR", 0.54, 1, "oscillatory")], ["walls", "phi", "seed", "regime"]))
    bs.write(str(b), str(r), str(tmp_path / "s.csv"), D)
    rows = tables.read_csv(tmp_path / "s.csv")
    assert list(rows[0]) == bs.COLUMNS and rows[0]["phi_min"] == "0.52" and rows[0]["phi_cr"] == ""


# ---- claims bs-wider, frequency-decreases and fr-faster on the branches (chutewave_workflow.claims) ----------------
def _claims(rows, runs=()):
    from chutewave_workflow import claims

    out = claims.evaluate(list(runs), [], rows)
    return out, {c["id"]: c for c in out if c["protocol"] == "branch"}


def test_branch_claims_without_a_bs_bs_branch_say_so():
    rows = [link(1, 0.52, "oscillatory", 1.0, 0.10), link(2, 0.50, "oscillatory", 2.0, 0.12), link(3, 0.48, "accelerated")]
    out, c = _claims(rows)
    assert c["bs-wider"]["verdict"] == c["fr-faster"]["verdict"] == "not testable"
    assert c["bs-wider"]["finding"] == "No BS-BS branch in this study (its branches: FR-FR from 0.54 seed 1)."
    fd = c["frequency-decreases"]
    assert fd["verdict"] == "partly supported" and fd["data"]["slopes"]["FR-FR"] == pytest.approx(-1.0)
    assert "BS-BS: no branch in this study" in fd["finding"]
    # each branch verdict follows the cold-release verdict of the same claim; all others are cold release
    ids = [(x["id"], x["protocol"]) for x in out]
    for cid in ("regime-order", "bs-wider", "frequency-decreases", "fr-faster"):
        assert ids[ids.index((cid, "cold release")) + 1] == (cid, "branch")
    assert sum(p == "branch" for _, p in ids) == 4 and len(ids) == 12


def test_branch_claims_with_both_symmetric_pairs():
    fr = [link(1, 0.52, "oscillatory", 1.0, 0.10), link(2, 0.50, "oscillatory", 2.0, 0.12), link(3, 0.48, "accelerated"),
          link(4, 0.46, "oscillatory", 1.0, 0.5)]  # past the fall: not on the wave branch
    bs = [link(k + 1, p, "oscillatory", 1.0, f, walls="BS-BS", src="0.58") for k, (p, f) in
          enumerate([(0.56, 0.07), (0.52, 0.08), (0.50, 0.09), (0.46, 0.10)])]
    runs = [grid("FR-FR", 0.54, 1, "oscillatory"), grid("BS-BS", 0.58, 1, "jammed")]
    _, c = _claims(fr + bs, runs)
    w = c["bs-wider"]
    assert w["verdict"] == "supported" and w["data"]["spans"] == pytest.approx({"FR-FR": 0.04, "BS-BS": 0.10})
    assert "FR-FR: waves from 0.54 down to 0.50" in w["finding"] and "(1 of 1 branches end before free fall)" in w["finding"]
    f = c["fr-faster"]
    assert f["verdict"] == "supported" and f["data"]["common"] == [0.50, 0.52]
    assert "phi 0.50: FR-FR 0.12 (1 link(s)), BS-BS 0.09 (1 link(s))" in f["finding"]
    d = c["frequency-decreases"]
    assert d["verdict"] == "supported" and d["data"]["slopes"]["BS-BS"] < 0 and d["data"]["slopes"]["FR-FR"] == pytest.approx(-1.0)
    # a branch that waves faster at higher phi contradicts the claim
    bs_up = [dict(r, scaled_frequency=str(0.2 + float(r["phi"]))) for r in bs]
    fr_up = [dict(r, scaled_frequency=str(0.2 + float(r["phi"])) if r["scaled_frequency"] else "") for r in fr]
    assert _claims(fr_up + bs_up, runs)[1]["frequency-decreases"]["verdict"] == "contradicted"


# ---- time.settle (issue 28): an unsettled link ends the walk, settled links count as before ------
def test_an_unsettled_link_ends_the_walk_as_an_upper_bound_and_stays_out_of_the_hopf_fit():
    rows = [link(1, 0.52, "oscillatory", 50 * 0.03), link(2, 0.50, "oscillatory", 50 * 0.05),
            link(3, 0.48, "oscillatory", 50 * 0.07), link(4, 0.46, "accelerated"), link(5, 0.44, "accelerated")]
    for r in rows:
        r.update(settled="true", t_end_s="4.0")
    rows[2].update(settled="false", t_end_s="10.0")  # 0.48 never agreed: its "oscillatory" is no verdict
    s = one(rows, [grid("FR-FR", 0.54, 1, "oscillatory")])
    assert (s["phi_min"], s["phi_fall"], s["end"]) == (0.50, None, "unsettled")
    assert s["phi_min_note"] == ("upper bound: the branch stops at 0.48 (unsettled at t = 10.0 s, last judged "
                                 "oscillatory) before it falls into free fall")
    # the fit leaves 0.48 out: only 0.52 and 0.50 are settled oscillations before the free fall
    # at 0.46, not determined, where all three links gave 0.55
    assert s["phi_cr"] is None and s["hopf_n"] == 2
    # the same table with 0.48 settled walks on to the free fall at 0.46
    rows[2].update(settled="true")
    s = one(rows, [grid("FR-FR", 0.54, 1, "oscillatory")])
    assert (s["phi_min"], s["phi_fall"], s["end"]) == (0.48, 0.46, "free fall")
    assert s["phi_cr"] == pytest.approx(0.55, abs=1e-9)


def test_links_without_a_settle_rule_are_walked_as_before():
    rows = [link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "accelerated")]
    rows[0].update(settled="", t_end_s="3.0")
    s = one(rows, [grid("FR-FR", 0.54, 1, "oscillatory")])
    assert (s["phi_min"], s["phi_fall"], s["end"]) == (0.52, 0.50, "free fall")


def test_a_branch_that_stops_at_an_unsettled_link_before_any_wave_says_so():
    rows = [link(1, 0.55, "steady"), link(2, 0.54, "oscillatory", 0.02)]
    rows[0].update(settled="true", t_end_s="6.0")
    rows[1].update(settled="false", t_end_s="8.0")
    s = one(rows, [grid("FR-FR", 0.56, 1, "steady")])
    assert (s["phi_min"], s["end"]) == (None, "unsettled")
    assert s["phi_min_note"] == ("no state of the branch sustains a wave before it stops at 0.54 "
                                 "(unsettled at t = 8.0 s, last judged oscillatory)")


def test_the_hopf_fit_takes_the_settled_links_on_both_sides_of_an_unsettled_one():
    # A² = 50 (0.55 - phi) at 0.53, 0.52, 0.50; 0.51 unsettled (its amplitude off the line): phi_min
    # stops at 0.51, the fit goes on through it and finds 0.55 from the other three
    rows = [link(1, 0.53, "oscillatory", 50 * 0.02), link(2, 0.52, "oscillatory", 50 * 0.03),
            link(3, 0.51, "oscillatory", 9.0), link(4, 0.50, "oscillatory", 50 * 0.05), link(5, 0.48, "accelerated")]
    for r in rows:
        r.update(settled="true", t_end_s="6.0")
    rows[2].update(settled="false", t_end_s="8.0")
    s = one(rows, [grid("FR-FR", 0.54, 1, "steady")])
    assert (s["phi_min"], s["end"]) == (0.52, "unsettled")
    assert s["phi_cr"] == pytest.approx(0.55, abs=1e-9) and s["hopf_n"] == 3
