"""The paper's claims (chutewave_workflow.claims) evaluated from the tables of synthetic studies: supported by a study
that behaves as the paper says, contradicted or not testable where the data say so."""

from __future__ import annotations

from conftest import write_metrics
from studies import PAPER_LIKE, _study_files

from chutewave_workflow import aggregate
from chutewave_workflow import claims


def _claims(tmp_path, table):
    runs, mf, pf = _study_files(tmp_path, table)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")
    return {c["id"]: c for c in claims.evaluate(aggregate.read_csv(tmp_path / "r.csv"), aggregate.read_csv(tmp_path / "f.csv"))}


def test_claims_all_supported_by_a_paper_like_study(tmp_path):
    c = _claims(tmp_path, PAPER_LIKE)
    # Ref. [7]'s Hopf fit needs three solid fractions on the band's upper branch; this table has
    # fewer (tests/workflow/test_hopf.py tests the fit itself).
    assert c.pop("hopf")["verdict"] == "not testable"
    # one seed a cell decides no cell's majority (chutewave_workflow.claims; tests/workflow/test_verdicts.py)
    order = c.pop("regime-order")
    assert (order["verdict"], order["data"]["decided_verdict"]) == ("undecided", "not testable"), order["finding"]
    assert {k: v["verdict"] for k, v in c.items()} == {k: "supported" for k in c}, {k: v["finding"] for k, v in c.items()}
    assert "-0.0" in c["frequency-decreases"]["finding"] or "-" in c["frequency-decreases"]["finding"]
    assert c["bs-wider"]["data"]["bs"] == [0.35, 0.50, 0.56] and c["bs-wider"]["data"]["fr"] == [0.35, 0.50]


def test_claims_contradicted_when_the_data_say_otherwise(tmp_path):
    table = [list(r) for r in PAPER_LIKE]
    for r in table:
        if r[0] == "BS-BS" and r[4]:
            r[4] = 40.0 - r[4]           # BS-BS frequency now grows with phi and exceeds FR-FR
        if r[0] == "FR-BS" and r[3] == "decaying":
            r[3] = "oscillatory"         # the asymmetric run sustains its oscillation
        if r[0] == "FR-FR" and r[1] == 0.62:
            r[3] = "accelerated"         # regime order broken
    c = _claims(tmp_path, [tuple(r) for r in table])
    assert c["regime-order"]["verdict"] == "undecided"  # one seed a cell: contradicted as observed, not decided
    assert "The regimes do not follow the paper's order" in c["regime-order"]["finding"]
    assert c["asymmetric-decays"]["verdict"] == "contradicted"
    assert c["fr-faster"]["verdict"] == "contradicted"
    assert c["frequency-decreases"]["verdict"] == "partly supported"  # FR-FR still decreases, BS-BS grows


def test_claims_not_testable_without_the_wall_configurations(tmp_path):
    c = _claims(tmp_path, [("FR-FR", 0.35, 1, "accelerated", None), ("FR-FR", 0.45, 1, "accelerated", None)])
    for cid in ("bs-wider", "asymmetric-decays", "fr-faster", "bs-hotter", "regime-order", "frequency-decreases"):
        assert c[cid]["verdict"] == "not testable", (cid, c[cid]["finding"])


def test_claim_bumpy_wall_hotter_uses_the_near_wall_temperatures(tmp_path):
    c = _claims(tmp_path, PAPER_LIKE)
    assert c["bs-hotter"]["data"]["pairs"] == [(1, 0.5, 20.0)]
    d = tmp_path / "cold"
    runs, mf, pf = _study_files(d, [("FR-BS", 0.35, 1, "steady", None)])
    write_metrics(mf[0], "FR-BS", 0.35, 1, "steady", t_lo=30.0, t_hi=2.0)
    aggregate.aggregate(runs, mf, pf, d / "r.csv", d / "f.csv")
    assert claims.bumpy_hotter(aggregate.read_csv(d / "r.csv"))["verdict"] == "contradicted"
    # a run still in free fall says nothing about the settled flow the paper describes
    d = tmp_path / "falling"
    runs, mf, pf = _study_files(d, [("FR-BS", 0.35, 1, "accelerated", None)])
    aggregate.aggregate(runs, mf, pf, d / "r.csv", d / "f.csv")
    falling = claims.bumpy_hotter(aggregate.read_csv(d / "r.csv"))
    assert falling["verdict"] == "not testable" and "still accelerating" in falling["finding"]


def test_band_counts_a_solid_fraction_where_one_seed_oscillates(tmp_path):
    # the default study's FR-FR: at 0.50 one seed oscillates and the other has not engaged yet
    table = [("FR-FR", 0.48, 1, "accelerated", None), ("FR-FR", 0.50, 1, "oscillatory", 17.0),
             ("FR-FR", 0.50, 2, "accelerated", None), ("FR-FR", 0.56, 1, "steady", None),
             ("BS-BS", 0.50, 1, "accelerated", None), ("BS-BS", 0.50, 2, "accelerated", None)]
    c = _claims(tmp_path, table)["bs-wider"]
    assert c["verdict"] == "contradicted", c["finding"]
    assert c["data"]["fr"] == [0.50] and c["data"]["bs"] == [] and "FR-FR 1 (0.50 (1 of 2 seeds))" in c["finding"], c["finding"]
