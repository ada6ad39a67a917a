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
