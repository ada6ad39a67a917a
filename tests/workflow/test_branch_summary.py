"""phi_min, the seeds' agreement and phi_cr of the continuation branches (branch_summary.py) on
synthetic branch tables whose answers are known by construction or by hand (issue 21, item 4;
with the links' confidence, issue 35)."""

import math

import numpy as np
import pytest

from chutewave_workflow import branch_summary as bs
from chutewave_workflow import hopf

D = 0.002


def link(k, phi, regime, a2=None, f=None, walls="FR-FR", src="0.54", seed=1, rel=0.05, se=None, decided="true",
         open_="", f_se=None):
    """One row of tables/branches.csv; a2 is A² in units of d² (amplitude_d = sqrt(a2)) with standard
    error se (default rel x A); decided/open_ the regime's confidence (issue 35)."""
    a = None if a2 is None else math.sqrt(a2)
    se = se if se is not None else (None if a is None else rel * a)
    return {"walls": walls, "from": src, "seed": str(seed), "link": str(k), "phi": f"{phi:.2f}", "regime": regime,
            "amplitude_d": "" if a is None else repr(a), "amplitude_d_se": "" if se is None else repr(se),
            "scaled_frequency": "" if f is None else str(f), "scaled_frequency_se": "" if f_se is None else str(f_se),
            "decided": decided, "open": open_}


def grid(walls, phi, seed, regime, decided=""):
    return {"walls": walls, "phi": f"{phi:.2f}", "seed": str(seed), "regime": regime, "decided": decided}


def summary(rows, runs=(), d=D):
    return {(r["walls"], r["from"], r["seed"]): r for r in bs.summary_rows(rows, list(runs), d)}


def one(rows, runs=(), d=D):
    out = bs.summary_rows(rows, list(runs), d)
    assert len(out) == 1, out
    return out[0]


# ---- phi_min as an interval: (the first link decided accelerated, the lowest state decided held] ---------

def test_a_fall_brackets_phi_min_and_names_the_undecided_link_between():
    rows = [link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "decaying", 0.5),
            link(3, 0.49, "accelerated", decided="false", open_="accelerated"),   # neither held nor fallen
            link(4, 0.48, "accelerated"), link(5, 0.46, "oscillatory", 0.3)]      # held again past the fall
    rows[3]["accel_g"] = "0.41"
    s = one(rows, [grid("FR-FR", 0.54, 1, "oscillatory", "true")])
    assert (s["phi_min_lo"], s["phi_min_hi"], s["end"]) == (0.48, 0.50, "free fall")
    assert s["phi_min_note"] == ("falls (decided accelerated) at 0.48: phi_min lies in (0.48, 0.50]; undecided whether "
                                 "held: 0.49 (accelerated, accelerated open); but the branch is held again below it, at "
                                 "0.46: the link at 0.48 accelerated at 0.41 g over its span")
    assert (s["source_regime"], s["n_links"], s["phi_last"]) == ("oscillatory", 5, "0.46")


def test_no_fall_gives_an_upper_bound_and_an_undecided_fall_is_no_fall():
    rows = [link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "steady"),
            link(3, 0.48, "accelerated", decided="false", open_="accelerated")]
    s = one(rows)
    assert (s["phi_min_lo"], s["phi_min_hi"], s["end"]) == (None, 0.50, "last link accelerated")
    assert s["phi_min_note"] == ("phi_min ≤ 0.50: no link falls (decided accelerated); the branch ends at 0.48 "
                                 "(accelerated); undecided whether held: 0.48 (accelerated, accelerated open)")
    # the same link decided: a fall
    rows[2].update(decided="true", open="")
    assert (one(rows)["phi_min_lo"], one(rows)["phi_min_hi"]) == (0.48, 0.50)


def test_a_stop_and_a_branch_held_only_at_its_source():
    rows = [link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "unresolved"),
            link(4, 0.46, "not run")]
    s = one(rows)
    assert (s["phi_min_lo"], s["phi_min_hi"], s["end"]) == (None, 0.50, "unresolved")
    assert s["phi_min_note"] == "phi_min ≤ 0.50: the branch stops at 0.48 (unresolved) before a link falls"
    rows = [link(1, 0.52, "steady", decided="false", open_="accelerated"), link(2, 0.50, "accelerated")]
    s = one(rows, [grid("FR-FR", 0.54, 1, "steady", "true")])
    assert (s["phi_min_lo"], s["phi_min_hi"]) == (0.50, 0.54)
    assert s["phi_min_note"].startswith("falls (decided accelerated) at 0.50: phi_min lies in (0.50, 0.54]; only the "
                                        "source is held, no link; undecided whether held: 0.52"), s["phi_min_note"]
    s = one(rows, [grid("FR-FR", 0.54, 1, "accelerated", "true")])
    assert s["phi_min_hi"] is None
    assert s["phi_min_note"] == ("no state of the branch is decided held before it falls (decided accelerated) at 0.50; "
                                 "undecided whether held: 0.52 (steady, accelerated open)")


def test_links_made_before_issue_35_are_walked_by_their_settled_column():
    # no decided column: every criterion decided, but an unsettled link's are open
    rows = [link(1, 0.52, "oscillatory", 1.0, decided=""), link(2, 0.50, "accelerated", decided=""),
            link(3, 0.48, "accelerated", decided="")]
    rows[1]["settled"] = "false"
    s = one(rows)
    assert (s["phi_min_lo"], s["phi_min_hi"]) == (0.48, 0.52)
    rows[1]["settled"] = "true"
    assert (one(rows)["phi_min_lo"], one(rows)["phi_min_hi"]) == (0.50, 0.52)


# ---- phi_cr: the weighted fit of A² over the wave points, seeds pooled ----------------------------------

def _line(phis, phi_cr=0.55, b=50.0, seed=1, rel=0.05, k0=1):
    return [link(k0 + k, p, "oscillatory", b * (phi_cr - p), seed=seed, rel=rel) for k, p in enumerate(phis)]


def test_an_exact_line_with_errors_gives_phi_cr_and_its_hand_computed_error():
    # A² = 50 (0.55 - phi) exactly on both seeds' links 0.53..0.48, sigma_A = 5 % of A
    phis = (0.53, 0.52, 0.50, 0.48)
    rows = _line(phis) + [link(5, 0.46, "accelerated")] + _line(phis, seed=2) + [link(5, 0.46, "accelerated", seed=2)]
    out = summary(rows, [grid("FR-FR", 0.54, 1, "oscillatory", "true"), grid("FR-FR", 0.54, 2, "oscillatory", "true")])
    s1, s2 = out[("FR-FR", "0.54", 1)], out[("FR-FR", "0.54", 2)]
    assert (s1["seeds_agree"], s1["pooled"], s1["fit_seeds"], s1["seeds_z_max"]) == ("true", "true", "1 2", 0.0)
    assert s1["fit_n"] == 8 and s1["fit_points"] == "0.48/1 0.48/2 0.50/1 0.50/2 0.52/1 0.52/2 0.53/1 0.53/2"
    assert s1["phi_cr"] == pytest.approx(0.55, abs=1e-12) and s1["chi2_dof"] == pytest.approx(0.0, abs=1e-18)
    # sigma(phi_cr) by hand: numpy's weighted polyfit (weights 1/sigma(A²), sigma(A²) = 2 A sigma_A =
    # 0.1 A²) with its unscaled covariance, then the delta method for -a/b
    x = np.array([float(p) for p in phis] * 2)
    y = 50 * (0.55 - x)
    (b, a), cov = np.polyfit(x, y, 1, w=1 / (0.1 * y), cov="unscaled")
    grad = np.array([a / b ** 2, -1 / b])  # d(-a/b)/db, d(-a/b)/da (polyfit orders b, a)
    assert s1["phi_cr_se"] == pytest.approx(math.sqrt(grad @ cov @ grad), rel=1e-9) and s1["phi_cr_se"] > 0
    assert (s2["phi_cr"], s2["phi_cr_se"], s2["fit_seeds"]) == (s1["phi_cr"], s1["phi_cr_se"], "1 2")
    assert s1["phi_cr_note"].startswith("seeds 1 2 pooled; weighted fit of A² over 0.48..0.53 (8 points)")


def test_noisy_lines_hold_phi_cr_within_two_of_their_sigmas_about_95_percent_of_the_time():
    rng = np.random.default_rng(35)
    phis, hits, n = (0.54, 0.53, 0.52, 0.51, 0.50, 0.48), 0, 200
    for _ in range(n):
        pts = []
        for p in phis:
            a = math.sqrt(50 * (0.555 - p))
            sigma = 0.04 * a + 0.01
            pts.append((p, a + rng.normal(0, sigma), sigma, 1))
        res = hopf.weighted_fit(pts)
        hits += abs(res["phi_cr"] - 0.555) <= 2 * res["phi_cr_se"]
    assert 0.88 * n <= hits <= 0.995 * n, hits


def test_a_small_undecided_wave_near_phi_cr_counts_and_a_decided_steady_link_does_not():
    # A² = 5 (0.545 - phi): at 0.54 A = 0.16 d, below the old 0.25 d cut: steady, its wave open
    rows = [link(1, 0.54, "steady", 5 * 0.005, decided="false", open_="wave", src="0.56"),
            link(2, 0.52, "oscillatory", 5 * 0.025, src="0.56"), link(3, 0.50, "oscillatory", 5 * 0.045, src="0.56"),
            link(4, 0.48, "oscillatory", 5 * 0.065, src="0.56")]
    above = link(0, 0.55, "steady", 0.0025, se=0.0005, src="0.56")  # the noise floor above the edge, decided wave-less
    s = one([above] + rows)
    assert s["fit_points"] == "0.48/1 0.50/1 0.52/1 0.54/1" and s["phi_cr"] == pytest.approx(0.545, abs=1e-12)
    # the noise floor, if it were a wave point, would pull phi_cr off the line
    above.update(decided="false", open="wave")
    assert one([above] + rows)["phi_cr"] != pytest.approx(0.545, abs=1e-3)
    # an amplitude without its error (or a link in free fall, or undecided about it) is no wave point
    rows[0]["amplitude_d_se"] = ""
    assert bs.wave_point(rows[0]) is None and bs.wave_point(link(1, 0.5, "accelerated", 1.0)) is None
    assert bs.wave_point(link(1, 0.5, "oscillatory", 1.0, decided="false", open_="accelerated")) is None
    assert bs.wave_point(link(1, 0.5, "decaying", 1.0, decided="false", open_="decaying")) == (0.5, 1.0, 0.05)


def test_two_seeds_that_disagree_are_flagged_and_fitted_alone():
    phis = (0.53, 0.52, 0.50, 0.48)
    one_ = _line(phis)
    two = _line(phis, phi_cr=0.55, seed=2)
    # seed 2 at 0.50: A = 1.8 d against seed 1's 1.58 ± 0.079: z = 0.219 / hypot(0.079, 0.09) = 1.83, agree;
    # at 0.48: 2.4 against 1.87 ± 0.094: z = 0.529 / hypot(0.094, 0.12) = 3.47, disagree
    two[2].update(amplitude_d="1.8", amplitude_d_se="0.09")
    two[3].update(amplitude_d="2.4", amplitude_d_se="0.12")
    out = summary(one_ + two)
    s1, s2 = out[("FR-FR", "0.54", 1)], out[("FR-FR", "0.54", 2)]
    a48 = math.sqrt(50 * 0.07)
    z48 = (2.4 - a48) / math.hypot(0.05 * a48, 0.12)
    assert (s1["seeds_compared"], s1["seeds_agree"], s1["pooled"], s1["seeds_disagree"]) == (4, "false", "false", "0.48")
    assert s1["seeds_z_max"] == pytest.approx(z48) and s1["seeds_z_max_phi"] == pytest.approx(0.48)
    assert (s1["fit_seeds"], s2["fit_seeds"]) == ("1", "2") and s1["phi_cr"] == pytest.approx(0.55, abs=1e-12)
    assert s2["phi_cr"] != pytest.approx(0.55, abs=1e-3)
    assert s1["phi_cr_note"].startswith("fitted alone: the seeds disagree at 0.48 (largest |z| = 3.4")
    # within their errors they agree: pooled, the largest |z| reported
    two[3].update(amplitude_d=repr(a48 + 0.1), amplitude_d_se="0.12")
    s1 = summary(one_ + two)[("FR-FR", "0.54", 1)]
    assert (s1["seeds_agree"], s1["pooled"], s1["fit_seeds"]) == ("true", "true", "1 2")
    assert s1["seeds_z_max"] == pytest.approx((1.8 - math.sqrt(2.5)) / math.hypot(0.05 * math.sqrt(2.5), 0.09))


def test_phi_cr_not_determined_with_too_few_points_or_an_amplitude_peaking_at_the_top():
    s = one([link(1, 0.52, "oscillatory", 1.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "accelerated")])
    assert s["phi_cr"] is None and s["phi_cr_note"] == ("not determined: 2 solid fraction(s) with a wave amplitude and "
                                                        "its error, the fit needs 3")
    s = one([link(1, 0.52, "oscillatory", 3.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "oscillatory", 1.0)])
    assert s["phi_cr"] is None and s["phi_cr_note"] == ("not determined: the amplitude peaks at phi 0.52, leaving 1 "
                                                        "solid fraction(s) on the upper branch (0.52), the fit needs 3")
    # links past the fall are not on the wave branch
    rows = [link(1, 0.52, "oscillatory", 3.0), link(2, 0.50, "oscillatory", 2.0), link(3, 0.48, "accelerated"),
            link(4, 0.46, "oscillatory", 1.0), link(5, 0.44, "oscillatory", 0.5)]
    assert "2 solid fraction(s)" in one(rows)["phi_cr_note"]


def test_cold_release_band_and_paper_band_beside_each_branch():
    runs = [grid("FR-FR", 0.48, 1, "accelerated"), grid("FR-FR", 0.50, 1, "oscillatory"), grid("FR-FR", 0.52, 2, "oscillatory"),
            grid("FR-FR", 0.54, 1, "decaying"), grid("BS-BS", 0.46, 1, "oscillatory")]
    rows = [link(1, 0.52, "oscillatory", 1.0), link(1, 0.50, "accelerated", walls="BS-BS", src="0.54", seed=2)]
    out = {r["walls"]: r for r in bs.summary_rows(rows, runs, D)}
    assert (out["FR-FR"]["cold_phi_lo"], out["FR-FR"]["cold_phi_hi"]) == (0.50, 0.52)
    assert (out["BS-BS"]["cold_phi_lo"], out["BS-BS"]["cold_phi_hi"]) == (0.46, 0.46)
    assert (out["FR-FR"]["paper_phi_lo"], out["FR-FR"]["paper_phi_hi"]) == (0.47, 0.53)
    assert out["BS-BS"]["seed"] == 2 and out["BS-BS"]["source_regime"] is None
    assert out["BS-BS"]["pooled"] == "false" and out["BS-BS"]["seeds_agree"] == ""  # one seed: nothing to pool


def test_table_columns(tmp_path):
    from chutewave_workflow import tables

    b, r = tmp_path / "branches.csv", tmp_path / "regimes.csv"
    row = link(1, 0.52, "oscillatory", 1.0)
    b.write_text(tables.to_csv([row], list(row)))
    r.write_text(tables.to_csv([grid("FR-FR", 0.54, 1, "oscillatory")], ["walls", "phi", "seed", "regime"]))
    bs.write(str(b), str(r), str(tmp_path / "s.csv"), D)
    rows = tables.read_csv(tmp_path / "s.csv")
    assert list(rows[0]) == bs.COLUMNS and rows[0]["phi_min_hi"] == "0.52" and rows[0]["phi_cr"] == ""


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


