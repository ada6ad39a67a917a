"""Continuation branches (issue 21, item 2): the links a branches entry expands to, their configs,
and the errors for bad entries (each names the key and what is valid)."""

import copy

import pytest

from chutewave_workflow import branches
from chutewave_workflow import cwflow

BASE = {"study": "b", "wall_kinds": {"FR": "flat-rough", "BS": "bumpy-smooth"},
        "grid": {"walls": ["FR-FR", "BS-BS"], "phi": [0.50, 0.54], "seeds": [1, 2]},
        "run": {"particles": {"diameter": 0.002, "polydispersity": 0.1, "density": 2500, "release_speed": 0.01},
                "contact": {"mu": 0.5}, "bumpy": {"diameter": 0.002, "spacing": 0.002}, "time": {"dt": 2e-6, "t_end": 1.0}},
        "overrides": [{"walls": "FR-FR", "phi": 0.50, "seed": 2, "run": {"time": {"t_end": 3.0}}}],
        "branches": [{"walls": "FR-FR", "seeds": [1, 2], "from": 0.54, "phi": [0.52, 0.50]}]}


def cfg(**branch):
    c = copy.deepcopy(BASE)
    c["branches"] = [{**c["branches"][0], **branch}]
    return c


def test_links_chain_from_the_grid_run_then_each_other():
    links = branches.branch_links(BASE)
    assert [(l["seed"], l["phi"], l["source_dir"]) for l in links] == [
        (1, "0.52", "results/b/runs/FR-FR/phi0.54/seed1"), (1, "0.50", "results/b/branches/FR-FR/from0.54/seed1/phi0.52"),
        (2, "0.52", "results/b/runs/FR-FR/phi0.54/seed2"), (2, "0.50", "results/b/branches/FR-FR/from0.54/seed2/phi0.52")]
    assert [len(c) for c in branches.chains(BASE)] == [2, 2]


def test_source_pattern_matches_the_branch_sources_run_directories_only():
    """The walls pattern of simulate_first's branch sources (workflows/rules/simulate.smk), as Snakemake
    builds a wildcard's group into the path's regex: the sources' run directories, no other."""
    import re
    pattern = re.compile(r"results/b/runs/(?P<walls>" + branches.source_walls_pattern(BASE) + r")/phi(?P<phi>[0-9.]+)/seed(?P<seed>[0-9]+)/outcome\.json$")
    assert pattern.match("results/b/runs/FR-FR/phi0.54/seed1/outcome.json")
    assert pattern.match("results/b/runs/FR-FR/phi0.54/seed2/outcome.json")
    for other in ("FR-FR/phi0.50/seed1", "BS-BS/phi0.54/seed1", "FR-FR/phi0.54/seed3", "FR-FR/phi0.54/seed12"):
        assert not pattern.match(f"results/b/runs/{other}/outcome.json"), other
    assert branches.source_walls_pattern({**BASE, "branches": []}) == ""


def test_first_runs_are_the_sources_and_the_runs_an_override_makes_longer():
    """simulate_first's walls pattern (workflows/rules/simulate.smk): the branches' sources and the
    grid runs simulating longer than the study's run (t_end or settle.max), no other."""
    import re
    c = copy.deepcopy(BASE)
    c["overrides"] += [{"walls": "BS-BS", "phi": 0.54, "seed": 1, "run": {"time": {"settle": {"window": 0.5, "max": 2.0}}}},
                       {"walls": "BS-BS", "phi": 0.50, "run": {"time": {"t_end": 0.5}}}]
    study = cwflow.Study(c)
    assert study.long_runs() == [("FR-FR", "0.50", 2), ("BS-BS", "0.54", 1)]
    first = cwflow.runs_walls_pattern(branches.source_runs(study) + study.long_runs())
    pattern = re.compile(r"results/b/runs/(?P<walls>" + first + r")/phi(?P<phi>[0-9.]+)/seed(?P<seed>[0-9]+)/outcome\.json$")
    runs = {f"{w}/phi{p}/seed{s}" for w in ("FR-FR", "BS-BS") for p in ("0.50", "0.54") for s in (1, 2)}
    chosen = {"FR-FR/phi0.54/seed1", "FR-FR/phi0.54/seed2", "FR-FR/phi0.50/seed2", "BS-BS/phi0.54/seed1"}
    assert {r for r in runs if pattern.match(f"results/b/runs/{r}/outcome.json")} == chosen
    assert cwflow.Study(BASE).long_runs() == [("FR-FR", "0.50", 2)]
    assert cwflow.runs_walls_pattern([]) == ""


def test_link_config_starts_from_the_source_and_takes_matching_overrides():
    link = branches.find_link(BASE, "FR-FR", "0.54", 2, "0.50")
    run = branches.make_link_config(BASE, link)
    assert run["particles"]["initial"] == {"file": "../phi0.52/run.h5", "phi": 0.5}
    assert "phi" not in run["particles"] and "release_speed" not in run["particles"]
    assert run["time"]["t_end"] == 3.0 and run["seed"] == 2  # the override for FR-FR 0.50 seed 2
    first = branches.make_link_config(BASE, branches.find_link(BASE, "FR-FR", "0.54", 1, "0.52"))
    assert first["particles"]["initial"]["file"] == "../../../../../runs/FR-FR/phi0.54/seed1/run.h5"
    assert first["time"]["t_end"] == 1.0


def test_a_branch_run_section_reaches_its_links_only():
    c = cfg(run={"time": {"t_end": 2.0}, "contact": {"mu": 0.4}})
    for link in branches.branch_links(c):
        run = branches.make_link_config(c, link)
        assert run["time"] == {"dt": 2e-6, "t_end": 2.0}, link  # over the override for FR-FR 0.50 seed 2 too
        assert run["contact"] == {"mu": 0.4}
    assert cwflow.make_run_config(c, "FR-FR", 0.54, 1)["time"]["t_end"] == 1.0  # the grid run keeps the study's


@pytest.mark.parametrize("branch, message", [
    ({"phis": [0.5]}, r"branches\[0\]\.phis: not a branch key \(valid: walls, seeds, from, phi, run, perturb\)"),
    ({"run": {"time": {"t_ends": 2.0}}}, r"branches\[0\]\.run\.time\.t_ends: not a run setting \(valid here: dt, settle, t_end\)"),
    ({"run": {}}, r"branches\[0\]\.run: must be a non-empty mapping of run settings"),
    ({"walls": "FR-BS"}, r"branches\[0\]\.walls: 'FR-BS' is not a walls label of the grid's runs \(valid: BS-BS, FR-FR\)"),
    ({"from": 0.52}, r"branches\[0\]\.from: FR-FR phi 0.52 seed 1 is not a run of the grid .*phi 0.50, 0.54"),
    ({"seeds": [3]}, r"branches\[0\]\.from: FR-FR phi 0.54 seed 3 is not a run of the grid"),
    ({"phi": [0.56]}, r"branches\[0\]\.phi: 0.56 must lie below from \(0.54\)"),
    ({"phi": [0.52, 0.53]}, r"branches\[0\]\.phi: 0.53 must lie below the link before it \(0.52\)"),
    ({"phi": [0.52, 0.521]}, r"0.521 must lie below the link before it \(0.52\) at 2 decimals"),
])
def test_bad_entries_name_the_key(branch, message):
    with pytest.raises(cwflow.StudyError, match=message):
        branches.check_branches(cfg(**branch))


def test_missing_key_and_duplicate_branch():
    c = cfg()
    del c["branches"][0]["from"]
    with pytest.raises(cwflow.StudyError, match=r"branches\[0\]: from is required \(keys: walls, seeds, from, phi\)"):
        branches.check_branches(c)
    c = copy.deepcopy(BASE)
    c["branches"].append({"walls": "FR-FR", "seeds": [2], "from": 0.54, "phi": [0.50]})
    with pytest.raises(cwflow.StudyError, match=r"branches\[1\]: FR-FR from 0.54 seed 2 is already a branch"):
        branches.check_branches(c)


def test_perturb_kicks_each_link_or_the_links_listed():
    every = cfg(perturb=0.05)
    assert [branches.make_link_config(every, l)["particles"]["initial"].get("perturb") for l in branches.branch_links(every)] == [0.05] * 4
    one = cfg(perturb=[0, 60.0])
    assert [branches.make_link_config(one, l)["particles"]["initial"].get("perturb") for l in branches.branch_links(one)] == [None, 60.0] * 2
    # without perturb a link's config has none (configs of existing branches do not change)
    assert "perturb" not in branches.make_link_config(BASE, branches.branch_links(BASE)[0])["particles"]["initial"]
    with pytest.raises(cwflow.StudyError, match=r"branches\[0\]\.perturb: a list needs one value per phi \(2\), not 1"):
        branches.check_branches(cfg(perturb=[1.0]))
    with pytest.raises(cwflow.StudyError, match=r"branches\[0\]\.perturb: -1 is not a speed >= 0"):
        branches.check_branches(cfg(perturb=-1))


def test_source_is_relative_to_the_study_directory():
    assert branches.study_dir("results/b/branches/FR-FR/from0.54/seed1/phi0.52") == "results/b"
    with pytest.raises(ValueError, match="not a branch link directory"):
        branches.study_dir("results/b/runs/FR-FR/phi0.54/seed1")


def test_branches_table_appends_the_regimes_confidence_and_intervals(tmp_path):
    """tables/branches.csv (issue 35): the columns it had, then decided, open, t_eq_s and each
    estimate's interval; accel_g and amplitude_d keep their place, from the estimates."""
    import csv
    import json

    from conftest import write_metrics

    from chutewave_workflow import tables

    old = branches.BRANCH_COLUMNS[:branches.BRANCH_COLUMNS.index("decided")]
    assert old[-2:] == ["t_end_s", "settled"] and old.index("accel_g") == 11
    # the values of accel_g, amplitude_d and scaled_frequency stay in the columns the table had
    assert branches.BRANCH_COLUMNS[len(old):] == [
        "decided", "open", "t_eq_s", "accel_g_lo", "accel_g_hi", "amplitude_d_se", "amplitude_d_lo", "amplitude_d_hi",
        "scaled_frequency_se", "scaled_frequency_lo", "scaled_frequency_hi", "mean_vy_lo", "mean_vy_hi",
        "temperature_lo_lo", "temperature_lo_hi", "temperature_hi_lo", "temperature_hi_hi", "amplitude_trend",
        "amplitude_trend_lo", "amplitude_trend_hi", "n_eff_accel", "collapsed_share"]
    assert tables.estimate_columns(old, "branches") == branches.BRANCH_COLUMNS[len(old):]
    base = "results/b/branches/FR-FR/from0.54/seed1"
    recs = [write_metrics(tmp_path / "m1.json", "FR-FR", 0.52, 1, "oscillatory", 20.0, amp=1e-3, version=2,
                          accel=0.02, estimates={"amplitude_d": (0.5, 0.03)}),
            write_metrics(tmp_path / "m2.json", "FR-FR", 0.50, 1, "accelerated", version=2, decided=False,
                          open_=["accelerated"], accel=0.3)]
    chain = {"links": [{"walls": "FR-FR", "src": "0.54", "seed": 1, "phi": p, "index": k, "dir": f"{base}/phi{p}",
                        "source_dir": "results/b/runs/FR-FR/phi0.54/seed1", "regime": r["regime"], "record": r}
                       for k, (p, r) in enumerate(zip(("0.52", "0.50"), recs))]
             + [{"walls": "FR-FR", "src": "0.54", "seed": 1, "phi": "0.48", "index": 2, "dir": f"{base}/phi0.48",
                 "source_dir": f"{base}/phi0.50", "regime": "not run", "record": {}}]}
    (tmp_path / "chain.json").write_text(json.dumps(chain))
    branches.branches_table([str(tmp_path / "chain.json")], str(tmp_path / "b.csv"), 0.002)
    rows = list(csv.DictReader(open(tmp_path / "b.csv")))
    assert list(rows[0]) == branches.BRANCH_COLUMNS
    one, two, three = rows
    assert float(one["accel_g"]) == 0.02 and float(one["accel_g_hi"]) == pytest.approx(0.02 + 1.96 * 0.01)
    assert float(one["amplitude_d"]) == pytest.approx(0.5) and float(one["amplitude_d_se"]) == 0.03
    assert (one["decided"], two["decided"], two["open"]) == ("true", "false", "accelerated")
    assert float(two["accel_g"]) == 0.3 and two["scaled_frequency_se"] == ""
    assert three["regime"] == "not run" and all(three[c] == "" for c in branches.BRANCH_COLUMNS[len(old):])
