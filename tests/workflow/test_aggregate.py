"""The tables (aggregate.py): regimes.csv holds each run, frequencies.csv the statistics of each cell
over its oscillating seeds; the majority regime and an unknown regime."""

from __future__ import annotations

import csv
import math

import pytest
from studies import _study_files

from chutewave_workflow import aggregate


def test_aggregate_tables_hold_each_run_and_statistics_over_oscillating_seeds(tmp_path):
    table = [("FR-FR", 0.35, 1, "oscillatory", 10.0), ("FR-FR", 0.35, 2, "oscillatory", 12.0),
             ("FR-FR", 0.35, 3, "steady", 30.0), ("BS-BS", 0.35, 1, "accelerated", None)]
    runs, mf, pf = _study_files(tmp_path, table)
    rows, freq = aggregate.aggregate(runs, mf, pf, tmp_path / "regimes.csv", tmp_path / "frequencies.csv")
    back = list(csv.DictReader(open(tmp_path / "regimes.csv")))
    assert [r["regime"] for r in back] == ["oscillatory", "oscillatory", "steady", "accelerated"]
    assert back[1]["n_particles"] == "102" and back[3]["frequency_hz"] == ""
    assert "wall_time_s" not in back[0], "tables must not hold machine-dependent values"
    f = {(r["walls"], r["phi"]): r for r in csv.DictReader(open(tmp_path / "frequencies.csv"))}
    fr = f[("FR-FR", "0.35")]
    s = math.sqrt(0.002 / 9.81)
    assert fr["regime"] == "oscillatory" and fr["n_oscillating"] == "2" and fr["regime_counts"] == "oscillatory:2 steady:1"
    assert float(fr["scaled_frequency_mean"]) == pytest.approx(11.0 * s)
    assert float(fr["scaled_frequency_std"]) == pytest.approx(math.sqrt(2.0) * s)  # sample std of 10, 12
    assert f[("BS-BS", "0.35")]["scaled_frequency_mean"] == ""


def test_majority_breaks_ties_by_the_design_test_order():
    assert aggregate.majority(["steady", "oscillatory"]) == "oscillatory"
    assert aggregate.majority(["decaying", "steady", "steady"]) == "steady"


def test_aggregate_refuses_an_unknown_regime(tmp_path):
    runs, mf, pf = _study_files(tmp_path, [("FR-FR", 0.35, 1, "wobbly", None)])
    with pytest.raises(ValueError, match="wobbly"):
        aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")


# ---- issue 35: the regime's confidence and each quantity's interval, appended after the old columns ----
OLD_RUN_COLUMNS = aggregate.RUN_COLUMNS[:aggregate.RUN_COLUMNS.index("decided")]


def test_v2_metrics_append_decided_open_and_intervals_after_the_existing_columns(tmp_path):
    from conftest import estimate, write_metrics, write_provenance

    # the existing columns keep their positions: the new ones start after the cell's shares
    assert OLD_RUN_COLUMNS[-1] == "engaged_high" and OLD_RUN_COLUMNS[:6] == ["walls", "phi", "seed", "n_particles",
                                                                             "phi_actual", "regime"]
    assert aggregate.RUN_COLUMNS[len(OLD_RUN_COLUMNS):] == [
        "decided", "open", "t_eq_s", "accel_g", "accel_g_lo", "accel_g_hi", "amplitude_d", "amplitude_d_se",
        "amplitude_d_lo", "amplitude_d_hi", "scaled_frequency_se", "scaled_frequency_lo", "scaled_frequency_hi",
        "mean_vy_lo", "mean_vy_hi", "temperature_lo_lo", "temperature_lo_hi", "temperature_hi_lo", "temperature_hi_hi",
        "amplitude_trend", "amplitude_trend_lo", "amplitude_trend_hi", "n_eff_accel", "collapsed_share"]
    d = tmp_path / "r"
    mf, pf = [], []
    specs = [  # a decided wave; an undecided one (its amplitude's n_eff too small); a format-1 run
        dict(regime="oscillatory", f_hz=20.0, amp=1e-3, version=2, estimates={"amplitude_d": (0.5, 0.02)}),
        dict(regime="oscillatory", f_hz=18.0, amp=0.4e-3, version=2, decided=False, open_=["wave", "decaying"],
             estimates={"amplitude_d": estimate(0.2, 0.05, n_eff=12, enough=False), "accel_g": (0.01, 0.004)},
             collapsed_share=0.25),
        dict(regime="steady", amp=1e-4)]
    for k, spec in enumerate(specs):
        mf.append(str(d / f"m{k}.json"))
        pf.append(str(d / f"p{k}.json"))
        write_metrics(mf[-1], "FR-FR", 0.50, k + 1, **spec)
        write_provenance(pf[-1])
    aggregate.aggregate([("FR-FR", "0.50", k + 1) for k in range(3)], mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")
    back = list(csv.DictReader(open(tmp_path / "r.csv")))
    assert list(back[0]) == aggregate.RUN_COLUMNS
    a, b, c = back
    assert (a["decided"], a["open"], a["t_eq_s"]) == ("true", "", "0.4")
    assert float(a["amplitude_d"]) == 0.5 and float(a["amplitude_d_se"]) == 0.02
    assert float(a["amplitude_d_lo"]) == pytest.approx(0.5 - 1.96 * 0.02) and float(a["amplitude_d_hi"]) == pytest.approx(0.5392)
    sf = 20.0 * math.sqrt(0.002 / 9.81)
    assert float(a["scaled_frequency"]) == pytest.approx(sf) and float(a["scaled_frequency_se"]) == pytest.approx(0.05 * sf)
    assert float(a["mean_vy_lo"]) == pytest.approx(-1.5 * 1.098) and float(a["n_eff_accel"]) == 100.0
    assert a["collapsed_share"] == "0.0" and a["amplitude_trend"] == "0.0"
    # undecided: its open criteria; an estimate without enough samples keeps its value, no interval
    assert (b["decided"], b["open"], b["collapsed_share"]) == ("false", "wave decaying", "0.25")
    assert (b["amplitude_d"], b["amplitude_d_se"], b["amplitude_d_lo"], b["amplitude_d_hi"]) == ("0.2", "", "", "")
    assert float(b["accel_g"]) == 0.01 and float(b["accel_g_hi"]) == pytest.approx(0.01 + 1.96 * 0.004)
    # format 1: the new columns empty, amplitude_d from amplitude_m
    assert all(c[k] == "" for k in aggregate.RUN_COLUMNS[len(OLD_RUN_COLUMNS):] if k != "amplitude_d"), c
    assert float(c["amplitude_d"]) == pytest.approx(0.05)


def test_estimates_that_are_null_leave_their_cells_empty():
    from conftest import estimate

    from chutewave_workflow import tables

    m = {"format": "chutewave-metrics/2", "regime": "steady", "decided": True, "open": None, "t_eq_s": None,
         "estimates": {"scaled_frequency": estimate(None), "amplitude_d": None, "accel_g": {"value": 0.02}},
         "collapsed_share": None}
    cells = tables.estimate_cells(m)
    assert cells["decided"] == "true" and cells["open"] == "" and cells["scaled_frequency_se"] is None
    assert cells["amplitude_d"] is None and cells["accel_g"] == 0.02 and cells["accel_g_lo"] is None
    assert cells["n_eff_accel"] is None


def test_a_rows_criteria_from_its_regime_and_open_cells():
    from chutewave_workflow import tables

    def row(regime, decided="", open_="", settled=""):
        return {"regime": regime, "decided": decided, "open": open_, "settled": settled}
    wave = row("oscillatory", "false", "decaying")
    assert [tables.criterion(wave, c) for c in tables.CRITERIA] == ["not met", "not met", "met", "undecided"]
    small = row("steady", "false", "wave")
    assert [tables.criterion(small, c) for c in tables.CRITERIA] == ["not met", "not met", "undecided", None]
    falling = row("accelerated", "false", "accelerated")
    assert tables.criterion(falling, "accelerated") == "undecided" and tables.criterion(falling, "wave") is None
    assert tables.criterion(row("accelerated", "true"), "accelerated") == "met"
    assert tables.criterion(row("not run"), "accelerated") is None
    # before issue 35: decided unless unsettled
    assert tables.criterion(row("steady"), "accelerated") == "not met"
    assert tables.criterion(row("steady", settled="false"), "accelerated") == "undecided"
    assert [tables.decides(r) for r in (wave, row("steady", "true", settled="false"), row("steady", settled="false"),
                                         row("steady"))] == [False, True, False, True]
