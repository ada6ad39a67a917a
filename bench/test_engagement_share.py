"""engagement_share.py: the shares' intervals against statsmodels, the end-of-run hold test on a
series with a known acceleration, and the table from run records."""

import json

import h5py
import numpy as np
import pytest
from statsmodels.stats.proportion import confint_proportions_2indep, proportion_confint

import engagement_share as es


@pytest.mark.parametrize("k,n", [(0, 24), (2, 24), (12, 24), (24, 24), (3, 7)])
def test_wilson_interval_is_statsmodels(k, n):
    assert es.wilson(k, n) == pytest.approx(proportion_confint(k, n, method="wilson"), abs=1e-12)


@pytest.mark.parametrize("k1,n1,k2,n2", [(5, 24, 2, 24), (2, 24, 2, 24), (0, 40, 9, 40), (30, 64, 12, 64)])
def test_newcombe_difference_interval_is_statsmodels(k1, n1, k2, n2):
    ref = confint_proportions_2indep(k1, n1, k2, n2, compare="diff", method="newcomb")
    assert es.newcombe(k1, n1, k2, n2) == pytest.approx(ref, abs=1e-12)


def write_series(path, t, vy, g=9.81):
    with h5py.File(path, "w") as f:
        f.attrs["g"] = g
        f["series/t"] = t
        vel = np.zeros((t.size, 3))
        vel[:, 1] = vy
        f["series/vel"] = vel


@pytest.mark.parametrize("accel_g,held", [(1.0, False), (0.6, False), (0.4, True), (0.0, True), (-1.2, True)])
def test_held_at_end_reads_the_last_half_second(tmp_path, accel_g, held):
    # free fall for 1 s, then the given acceleration: only the end window counts
    t = np.arange(0.0, 3.0005, 1e-3)
    vy = np.where(t < 1.0, -9.81 * t, -9.81 - 9.81 * accel_g * (t - 1.0))
    write_series(tmp_path / "run.h5", t, vy)
    got, a = es.held_at_end(str(tmp_path / "run.h5"))
    assert got is held
    assert a == pytest.approx(accel_g, abs=1e-9)


def test_table_counts_the_records_and_compares_with_the_first_dt(tmp_path):
    def record(dt, seed, t_engage, held, **extra):
        d = tmp_path / f"dt{dt:g}us" / f"seed{seed:02d}"
        d.mkdir(parents=True)
        (d / "engage.json").write_text(json.dumps({"seed": seed, "dt_us": dt, "t_engage": t_engage,
                                                   "held": held, "wall_s": 10.0, **extra}))

    for s in range(1, 11):
        record(2.0, s, 1.2 if s <= 4 else None, s <= 3)  # 4 engage, 3 still held
        record(4.0, s, 0.9 if s <= 1 else None, s <= 1)
    record(4.0, 11, None, False, unresolved="numerical failure at t = 5.1 s")  # the guard stopped it
    text, rows = es.table(str(tmp_path), [2.0, 4.0], list(range(1, 13)))  # seed 12 not run
    assert [(r["n"], r["engaged"], r["held"], r["unresolved"]) for r in rows] == [(10, 4, 3, 0), (11, 1, 1, 1)]
    assert rows[1]["diff_interval"] == pytest.approx(es.newcombe(1, 11, 4, 10))
    assert rows[1]["fisher_p"] == pytest.approx(0.1486, abs=1e-3)  # scipy's two-sided Fisher test
    assert "| 2 | 10 | 4 | 0.40" in text


def test_paired_counts_match_statsmodels_mcnemar():
    from statsmodels.stats.contingency_tables import mcnemar

    rows = [{"dt_us": 2.0, "seeds": list(range(1, 21)), "engaged_seeds": [1, 2, 3, 4, 5, 6]},
            {"dt_us": 4.0, "seeds": list(range(1, 19)), "engaged_seeds": [1, 2, 7]}]  # 19, 20 not run
    (pr,) = es.paired(rows)
    assert (pr["n"], pr["both"], pr["first_only"], pr["this_only"], pr["neither"]) == (18, 2, 4, 1, 11)
    ref = mcnemar([[2, 4], [1, 11]], exact=True).pvalue
    assert pr["mcnemar_p"] == pytest.approx(ref, rel=1e-12)
    # engaged at both 2 of 18 where independent coins (6/18 and 3/18) expect 1: not significant
    assert 0.05 < pr["association_p"] < 1.0
    # a seed that decides: every engaged seed engages at both steps
    (pr,) = es.paired([rows[0], {**rows[1], "engaged_seeds": [1, 2, 3]}])
    assert pr["first_only"] == 3 and pr["this_only"] == 0 and pr["association_p"] < 0.05


def test_plot_draws_each_dt_from_the_records(tmp_path):
    for dt, times in ((2.0, [1.2, 3.1]), (4.0, [0.9])):
        for s in range(1, 5):
            d = tmp_path / f"dt{dt:g}us" / f"seed{s:02d}"
            d.mkdir(parents=True)
            t = times[s - 1] if s <= len(times) else None
            (d / "engage.json").write_text(json.dumps({"seed": s, "dt_us": dt, "t_engage": t, "held": t is not None,
                                                       "wall_s": 1.0}))
    png = tmp_path / "share.png"
    es.plot_times(str(tmp_path), [2.0, 4.0], [1, 2, 3, 4], str(png), "test")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
