"""Unit tests of the workflow's scripts on synthetic run files with known contents."""

from __future__ import annotations

import copy
import csv
import hashlib
import json
import math
import os
import subprocess
import tarfile

import pytest
import yaml
from conftest import REPO, write_metrics, write_provenance, write_run_h5

from chutewave_workflow import aggregate
from chutewave_workflow import archive
from chutewave_workflow import claims
from chutewave_workflow import cwflow
from chutewave_workflow.figs import common, provenance
from chutewave_workflow.figs.fig2_regime_map import fig2_regime_map
from chutewave_workflow.figs.fig3_zcom import fig3_choice, fig3_zcom
from chutewave_workflow.figs.fig4_snapshots import fig4_snapshots
from chutewave_workflow.figs.fig5_scaled_frequency import fig5_scaled_frequency
from chutewave_workflow.figs.fig6_wall_temperature import fig6_wall_temperature
from chutewave_workflow import report

SCHEMA = str(REPO / "workflows" / "schemas" / "study.schema.yaml")


def validated(cfg: dict) -> dict:
    from snakemake.utils import validate

    cfg = copy.deepcopy(cfg)
    validate(cfg, SCHEMA)
    return cfg


def smoke() -> dict:
    return validated(yaml.safe_load((REPO / "params" / "smoke.yaml").read_text()))


# ---- schema and run configs -----------------------------------------------------------------


def test_schema_fills_every_default_of_design_section_2():
    cfg = validated({"study": "s", "grid": {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1]}})
    run = cfg["run"]
    assert run["contact"] == {"kappa_n": 1.57e6, "kappa_t": 2.06e6, "gamma_n": 0.285, "gamma_t": 0.326, "mu": 0.5}
    assert run["box"] == {"lx": 0.05, "ly": 0.05, "lz": 0.05}
    assert run["time"] == {"dt": 1e-6, "t_end": 1.0}
    assert run["gravity"] == [0.0, -9.81, 0.0]
    assert run["output"]["snapshots"] == [0.0, 0.5, 1.0] and run["output"]["checkpoint_every"] == 300
    assert cfg["wall_kinds"] == {"FR": "flat-rough", "BS": "bumpy-smooth"}
    assert cfg["threads"] == 1 and cfg["figures"]["fig4_times_paper"] == [0, 20, 35, 45, 50, 60]


@pytest.mark.parametrize("bad, where", [
    ({"run": {"particles": {"phi": 0.3}}}, "phi"),               # phi comes from the grid only
    ({"run": {"time": {"dt": -1.0}}}, "dt"),
    ({"grid": {"walls": ["FR-FR"], "phi": [0.7], "seeds": [1]}}, "0.7"),
    ({"analysis": {"skipp": 1.0}}, "skipp"),
    ({"colour": "red"}, "colour"),
])
def test_schema_rejects_bad_study_configs_naming_the_key(bad, where):
    from snakemake.exceptions import WorkflowError

    cfg = {"study": "s", "grid": {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1]}}
    cfg.update(bad)
    with pytest.raises(WorkflowError) as e:
        validated(cfg)
    assert where in str(e.value), f"schema error does not name {where!r}: {e.value}"


def test_run_config_merges_study_settings_with_grid_values():
    cfg = smoke()
    rc = cwflow.make_run_config(cfg, "FR-BS", 0.35, 2)
    assert rc["seed"] == 2
    assert rc["walls"] == {"lo": "flat-rough", "hi": "bumpy-smooth"}
    assert rc["particles"]["phi"] == 0.35 and rc["particles"]["diameter"] == 0.002
    assert rc["box"] == {"lx": 0.012, "ly": 0.012, "lz": 0.012}
    assert rc["time"] == {"dt": 2e-6, "t_end": 0.25}
    assert set(rc) == {"seed", "walls", "box", "particles", "contact", "bumpy", "gravity", "time", "output"}
    assert "phi" not in cfg["run"]["particles"], "make_run_config must not modify the study config"
    # a mapping wall of wall_kinds goes to the engine as written (its defaults are the engine's)
    assert cwflow.make_run_config(cfg, "FR-BR", 0.35, 1)["walls"] == {
        "lo": "flat-rough", "hi": {"geometry": "bumpy", "friction": 0.5, "spacing": 0.0025}}


# The smoke study's grid as one mapping (params/smoke.yaml writes it as two sub-grids).
ONE_GRID = {"walls": ["FR-FR", "BS-BS", "FR-BS", "FR-BR"], "phi": [0.25, 0.35, 0.45], "seeds": [1, 2],
            "exclude": [{"walls": "FR-BR", "phi": 0.25}, {"walls": "FR-BR", "phi": 0.45}]}


def smoke_one_grid() -> dict:
    cfg = smoke()
    cfg["grid"] = copy.deepcopy(ONE_GRID)
    return cfg


def test_grid_expansion_and_unknown_wall_code():
    cfg = smoke_one_grid()
    runs = cwflow.grid_runs(cfg)
    # 3 pairs x 3 phi x 2 seeds, and FR-BR at phi 0.35 only (grid.exclude)
    assert len(runs) == 3 * 3 * 2 + 2 and runs[0] == ("FR-FR", "0.25", 1) and runs[-1] == ("FR-BR", "0.35", 2)
    cfg["grid"]["walls"].append("FR-XX")
    with pytest.raises(cwflow.StudyError, match="'XX'.*wall_kinds"):
        cwflow.grid_runs(cfg)
    cfg["grid"]["walls"].pop()
    cfg["grid"]["phi"] = [0.351, 0.349]
    with pytest.raises(cwflow.StudyError, match="collide"):
        cwflow.grid_runs(cfg)


def test_grid_exclude_leaves_out_exactly_the_listed_combinations():
    cfg = smoke_one_grid()
    cfg["grid"]["exclude"] = [{"walls": "BS-BS", "phi": 0.45}, {"walls": "FR-BS", "phi": 0.25, "seed": 2}]
    runs = cwflow.grid_runs(cfg)
    assert len(runs) == 24 - 2 - 1  # FR-BR's own exclusions replaced: 4 pairs x 3 phi x 2 seeds
    assert ("BS-BS", "0.45", 1) not in runs and ("BS-BS", "0.45", 2) not in runs and ("FR-BS", "0.25", 2) not in runs
    assert ("FR-BS", "0.25", 1) in runs and ("FR-FR", "0.45", 1) in runs
    cfg["grid"]["exclude"] = [{"walls": "BS-FR"}]
    with pytest.raises(cwflow.StudyError, match="grid.exclude: walls 'BS-FR'"):
        cwflow.grid_runs(cfg)
    cfg["grid"]["exclude"] = [{"phi": 0.5}]
    with pytest.raises(cwflow.StudyError, match="grid.exclude: phi 0.5"):
        cwflow.grid_runs(cfg)


def test_smoke_sub_grids_plan_the_one_grid_they_replace():
    assert cwflow.grid_runs(smoke()) == cwflow.grid_runs(smoke_one_grid()), "same runs, same order"


# params/quick.yaml's plan, written out: its sub-grids' union in order (by wall design in order of
# appearance, then phi, then seed) and the run config every run gets
QUICK_RUNS = [
    ("FR-FR", "0.20", 1), ("FR-FR", "0.30", 1), ("FR-FR", "0.35", 1), ("FR-FR", "0.40", 1), ("FR-FR", "0.45", 1),
    ("FR-FR", "0.48", 1), ("FR-FR", "0.50", 1), ("FR-FR", "0.52", 1), ("FR-FR", "0.54", 1), ("FR-FR", "0.56", 1),
    ("FR-FR", "0.56", 2), ("FR-FR", "0.58", 1), ("FR-FR", "0.60", 1), ("FR-FR", "0.62", 1),
    ("BS-BS", "0.20", 1), ("BS-BS", "0.30", 1), ("BS-BS", "0.35", 1), ("BS-BS", "0.40", 1), ("BS-BS", "0.45", 1),
    ("BS-BS", "0.48", 1), ("BS-BS", "0.50", 1), ("BS-BS", "0.52", 1), ("BS-BS", "0.54", 1), ("BS-BS", "0.56", 1),
    ("BS-BS", "0.58", 1), ("BS-BS", "0.60", 1), ("BS-BS", "0.60", 2),
    ("FR-BS", "0.20", 1), ("FR-BS", "0.35", 1), ("FR-BS", "0.45", 1), ("FR-BS", "0.50", 1), ("FR-BS", "0.54", 1),
    ("FR-BS", "0.60", 1),
]
QUICK_SNAPSHOTS = [0.0, 0.2, 0.35, 0.45, 0.5, 0.6, 2.0] + [round(3.85 + 0.005 * k, 3) for k in range(31)]
QUICK_KINDS = {"FR": "flat-rough", "BS": "bumpy-smooth"}


def _quick_run_config(walls, phi, seed):
    lo, hi = walls.split("-")
    return {
        "seed": seed, "walls": {"lo": QUICK_KINDS[lo], "hi": QUICK_KINDS[hi]},
        "box": {"lx": 0.01, "ly": 0.02, "lz": 0.05},
        "particles": {"diameter": 0.002, "polydispersity": 0.1, "density": 2500, "release_speed": 0.01, "phi": float(phi)},
        "contact": {"kappa_n": 1.57e6, "kappa_t": 2.06e6, "gamma_n": 0.285, "gamma_t": 0.326, "mu": 0.5},
        "bumpy": {"diameter": 0.002, "spacing": 0.002}, "gravity": [0.0, -9.81, 0.0],
        # judged at 4 s on its last two 1 s windows, a jammed packing stopping at 2 s (issue 28)
        "time": {"dt": 2.0e-6, "t_end": 4.0, "settle": {"window": 1.0, "max": 4.0, "accel_tolerance": 0.05,
                                                          "amplitude_tolerance": 0.2, "frequency_tolerance": 0.2}},
        "output": {"sample_every": 0.001, "profile_bins": 25, "profile_every": 0.2, "profile_window": [3.0, 4.0],
                   "profile_window_every": 0.004, "snapshots": QUICK_SNAPSHOTS, "checkpoint_every": 300,
                   "wall_layer": 0.004},
        "analysis": {"skip": 2.0},
    }


def test_quick_yaml_plans_the_33_runs_written_out_here():
    """Today's params/quick.yaml against its plan written out above: the same runs in the same
    order (the tables' order), each with its run config; FR-BS at 0.35 is its one override (60 s,
    the paper's decay time, with its own profiles and snapshots)."""
    cfg = validated(yaml.safe_load((REPO / "params" / "quick.yaml").read_text()))
    assert isinstance(cfg["grid"], list) and len(cfg["grid"]) == 4, "quick.yaml is written in four sub-grids"
    assert len(QUICK_SNAPSHOTS) == 38 and QUICK_SNAPSHOTS[-1] == 4.0
    runs = cwflow.grid_runs(cfg)
    assert runs == QUICK_RUNS, f"planned {len(runs)} runs; differ: {sorted(set(runs) ^ set(QUICK_RUNS))}"
    for walls, phi, seed in runs:
        expected = _quick_run_config(walls, phi, seed)
        if (walls, phi) == ("FR-BS", "0.35"):
            expected["time"]["t_end"] = 60.0
            expected["time"]["settle"]["max"] = 60.0
            expected["output"].update(profile_every=1.0, snapshots=[0.0, 20.0, 35.0, 45.0, 50.0, 60.0],
                                      profile_window=[45.0, 50.0])
        assert cwflow.make_run_config(cfg, walls, phi, seed) == expected, (walls, phi, seed)


def _sub(walls, phi, seeds, **more):
    return {"walls": walls, "phi": phi, "seeds": seeds, **more}


def test_sub_grids_are_a_union_a_cell_listed_twice_runs_once():
    cfg = smoke()
    cfg["grid"] = [_sub(["FR-FR", "BS-BS"], [0.35, 0.25], [1], exclude=[{"walls": "BS-BS", "phi": 0.25}]),
                   _sub(["FR-FR"], [0.35, 0.45], [1, 2, 3]),
                   _sub(["BS-BS"], [0.25], [2])]
    runs = cwflow.grid_runs(validated(cfg))
    # by wall design in order of appearance, then phi, then seed; (FR-FR, 0.35, 1) once;
    # grid[0]'s exclude leaves out its own (BS-BS, 0.25, 1) and not grid[2]'s seed 2
    assert runs == [("FR-FR", "0.25", 1), ("FR-FR", "0.35", 1), ("FR-FR", "0.35", 2), ("FR-FR", "0.35", 3),
                    ("FR-FR", "0.45", 1), ("FR-FR", "0.45", 2), ("FR-FR", "0.45", 3),
                    ("BS-BS", "0.25", 2), ("BS-BS", "0.35", 1)]
    # overrides match runs of the union: a phi of grid[1] only, a seed of grid[2] only
    cfg["overrides"] = [{"phi": 0.45, "run": {"time": {"t_end": 1.0}}}, {"walls": "BS-BS", "seed": 2, "run": {"time": {"t_end": 2.0}}}]
    assert cwflow.make_run_config(cfg, "FR-FR", 0.45, 3)["time"]["t_end"] == 1.0
    assert cwflow.make_run_config(cfg, "BS-BS", 0.25, 2)["time"]["t_end"] == 2.0
    assert cwflow.make_run_config(cfg, "FR-FR", 0.35, 1)["time"]["t_end"] == 0.25
    # wall axes per sub-grid: each sub-grid's designs join the union's
    cfg["overrides"] = []
    cfg["grid"] = [_sub(["FR-BS"], [0.35], [1]), _sub(["FR-BS"], [0.35], [1], **{"wall_hi.spacing": [0.003]})]
    assert cwflow.grid_runs(cfg) == [("FR-BS", "0.35", 1), ("FR-BS_hi.spacing0.003", "0.35", 1)]
    assert list(cwflow.wall_designs(cfg)) == ["FR-BS", "FR-BS_hi.spacing0.003"]


@pytest.mark.parametrize("second, message", [
    (_sub(["FR-XX"], [0.35], [1]), r"grid\[1\]\.walls: wall code 'XX' in 'FR-XX' is not in wall_kinds"),
    (_sub(["FR-FR"], [0.351, 0.349], [1]), r"grid\[1\]\.phi: values \[0.351, 0.349\] collide"),
    (_sub(["FR-FR"], [0.35], [1], exclude=[{"phi": 0.25}]), r"grid\[1\]\.exclude: phi 0.25 is not in grid\[1\]\.phi \[0.35\]"),
    (_sub(["FR-FR"], [0.35], [1], exclude=[{"walls": "BS-BS"}]), r"grid\[1\]\.exclude: walls 'BS-BS' is not in grid\[1\]\.walls"),
    (_sub(["FR-BS"], [0.35], [1], **{"wall_hi.spasing": [0.003]}), r"grid\[1\]\.wall_hi\.spasing: wall key 'spasing'"),
    (_sub(["FR-BS"], [0.35], [1], exclude=[{"wall_hi.spacing": 0.003}]), r"grid\[1\]\.exclude: 'wall_hi.spacing' is not a wall axis of grid\[1\]"),
])
def test_a_bad_sub_grid_is_named_with_its_key(second, message):
    cfg = smoke()
    cfg["grid"] = [_sub(["FR-FR", "BS-BS"], [0.25], [1]), second]
    with pytest.raises(cwflow.StudyError, match=message):
        cwflow.grid_runs(cfg)


def test_overrides_on_sub_grids_name_the_union():
    cfg = smoke()
    cfg["grid"] = [_sub(["FR-FR"], [0.25], [1]), _sub(["BS-BS"], [0.35], [1])]
    cfg["overrides"] = [{"walls": "FR-BS", "run": {"time": {"t_end": 1.0}}}]
    with pytest.raises(cwflow.StudyError, match=r"overrides\[0\]: walls 'FR-BS' is not in any sub-grid's walls \['FR-FR', 'BS-BS'\]"):
        cwflow.grid_runs(cfg)


def test_schema_names_the_sub_grid_of_a_bad_value():
    from snakemake.exceptions import WorkflowError

    cfg = {"study": "s", "grid": [_sub(["FR-FR"], [0.35], [1]), _sub(["FR-FR"], [0.7], [1])]}
    with pytest.raises(WorkflowError) as e:
        validated(cfg)
    assert "0.7" in str(e.value) and "['grid'][1]['phi']" in str(e.value), str(e.value)[-600:]
    cfg["grid"][1] = _sub(["FR-FR"], [0.35], [1], sedes=[2])
    with pytest.raises(WorkflowError) as e:
        validated(cfg)
    assert "'sedes'" in str(e.value) and "['grid'][1]" in str(e.value)
    assert validated({"study": "s", "grid": [_sub(["FR-FR"], [0.35], [1])]})["grid"][0]["exclude"] == [], "defaults filled"


def test_plan_table_shows_the_seeds_of_each_cell():
    cfg = smoke()
    cfg["overrides"] = [{"walls": "FR-BR", "seed": 2, "run": {"time": {"t_end": 1.0}}}]
    assert cwflow.plan_table(cfg) == (
        "study smoke: 20 runs, the union of 2 sub-grids; each cell lists the seeds that run there ('.' none)\n"
        "walls \\ phi  0.25  0.35  0.45  runs\n"
        "FR-FR         1,2   1,2   1,2     6\n"
        "BS-BS         1,2   1,2   1,2     6\n"
        "FR-BS         1,2   1,2   1,2     6\n"
        "FR-BR           .  1,2*     .     2\n"
        "* overrides change the run settings of some runs of that cell\n"
        "branches: 1 entries, 2 links; each link starts from the final state of the one before\n"
        "  FR-FR from 0.45, seeds 1: 0.40 > 0.35 (0.16 to 0.32 s a link, until two 0.08 s windows agree)\n")
    assert cwflow.seeds_text([5, 1, 2, 3, 7, 8]) == "1-3,5,7,8"


def test_plan_command_prints_the_table_and_refuses_a_bad_config(tmp_path):
    script = str(REPO / "workflows/scripts/cwflow.py")  # the entry point of chutewave_workflow.cwflow.plan
    res = subprocess.run(["/usr/bin/python3", script, "plan", "--configfile", str(REPO / "params/quick.yaml")],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines[0].startswith("study quick: 33 runs, the union of 4 sub-grids")
    assert lines[2].split() == ["FR-FR", "1", "1", "1", "1", "1", "1", "1", "1", "1", "1,2", "1", "1", "1", "14"]
    assert lines[3].split() == ["BS-BS", "1", "1", "1", "1", "1", "1", "1", "1", "1", "1", "1", "1,2", ".", "13"]
    assert "branches: 2 entries, 22 links; each link starts from the final state of the one before" in lines
    assert ("  FR-FR from 0.56, seeds 1,2: 0.55 > 0.54 > 0.53 > 0.52 > 0.51 > 0.50 > 0.48 > 0.46 > 0.44 "
            "(4 to 8 s a link, until two 2 s windows agree)") in lines
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"study": "b", "grid": [_sub(["FR-FR"], [0.35], [1]), _sub(["FR-YY"], [0.35], [1])]}))
    res = subprocess.run(["/usr/bin/python3", script, "plan", "--configfile", str(bad)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "grid[1].walls: wall code 'YY'" in res.stderr, res.stderr


def test_overrides_change_exactly_the_runs_they_match():
    cfg = smoke()
    cfg["overrides"] = [{"walls": "FR-BS", "run": {"time": {"t_end": 60.0}, "output": {"snapshots": [0, 20, 60]}}},
                        {"walls": "FR-BS", "phi": 0.35, "seed": 2, "run": {"particles": {"release_speed": 1.0}}}]
    validated(cfg)
    long = cwflow.make_run_config(cfg, "FR-BS", 0.35, 1)
    assert long["time"] == {"dt": 2e-6, "t_end": 60.0}, "the override replaces t_end and keeps dt"
    assert long["output"]["snapshots"] == [0, 20, 60] and long["output"]["sample_every"] == 1e-3
    assert long["particles"]["release_speed"] == 0.01 and long["particles"]["phi"] == 0.35
    assert cwflow.make_run_config(cfg, "FR-BS", 0.35, 2)["particles"]["release_speed"] == 1.0
    assert cwflow.make_run_config(cfg, "FR-BS", 0.35, 2)["time"]["t_end"] == 60.0, "entries apply in order, both"
    assert cwflow.make_run_config(cfg, "FR-FR", 0.35, 1)["time"]["t_end"] == 0.25, "FR-FR is not matched"
    assert cfg["run"]["time"]["t_end"] == 0.25, "an override must not modify the study config"
    assert len(cwflow.grid_runs(cfg)) == len(cwflow.grid_runs(smoke())), "overrides add or drop no run"


@pytest.mark.parametrize("over, message", [
    ({"walls": "BS-FR", "run": {"time": {"t_end": 1.0}}}, r"overrides\[0\]: walls 'BS-FR'"),
    ({"phi": 0.5, "run": {"time": {"t_end": 1.0}}}, r"overrides\[0\]: phi 0.5"),
    ({"run": {"time": {"t_endd": 1.0}}}, r"overrides\[0\].run.time.t_endd: not a run setting \(valid here: dt, settle, t_end\)"),
    ({"run": {"particles": {"phi": 0.4}}}, r"overrides\[0\].run.particles.phi: not a run setting"),
    ({"run": {"time": 5}}, r"overrides\[0\].run.time: must be a mapping of dt, settle, t_end"),
])
def test_overrides_refuse_what_they_cannot_change_naming_the_key(over, message):
    cfg = smoke()
    cfg["overrides"] = [over]
    with pytest.raises(cwflow.StudyError, match=message):
        cwflow.grid_runs(cfg)


def test_fig4_times_are_the_papers_once_the_run_lasts_past_them():
    assert cwflow.fig4_times([0, 20, 35, 45, 50, 60], 60.0, 400) == [0, 20, 35, 45, 50, 60]
    assert cwflow.fig4_times([0, 20, 60], 4.0, 400) == pytest.approx([0, 0.2, 0.6])


def test_scaled_snapshot_times_and_nearest_grid_value():
    assert cwflow.scaled_times([0, 20, 35, 60], 4.0, 400) == pytest.approx([0, 0.2, 0.35, 0.6])
    assert cwflow.nearest(["0.25", "0.33", "0.45"], 0.35) == "0.33"
    assert cwflow.phi_dir(0.2) == "phi0.20"


def test_atomic_write_leaves_old_file_when_writer_fails(tmp_path):
    p = tmp_path / "x.json"
    cwflow.write_json_atomic(p, {"a": 1})
    with pytest.raises(RuntimeError):
        with cwflow.atomic_path(p) as tmp:
            open(tmp, "w").write("partial")
            raise RuntimeError("crash while writing")
    assert json.loads(p.read_text()) == {"a": 1}
    assert os.listdir(tmp_path) == ["x.json"], "temporary file left behind"


# ---- tables ---------------------------------------------------------------------------------


def _study_files(root, table):
    """Writes metrics and provenance files for rows (walls, phi, seed, regime, f_hz)."""
    runs, mfiles, pfiles = [], [], []
    for walls, phi, seed, regime, f_hz in table:
        d = root / walls / f"phi{phi:.2f}" / f"seed{seed}"
        write_metrics(d / "metrics.json", walls, phi, seed, regime, f_hz)
        write_provenance(d / "provenance.json", n=100 + seed, wall_time=2.0 * seed)
        runs.append((walls, f"{phi:.2f}", seed))
        mfiles.append(str(d / "metrics.json"))
        pfiles.append(str(d / "provenance.json"))
    return runs, mfiles, pfiles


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


# ---- the paper's claims ---------------------------------------------------------------------

PAPER_LIKE = [  # a study that behaves as the paper says
    ("FR-FR", 0.20, 1, "accelerated", None), ("FR-FR", 0.35, 1, "oscillatory", 20.0), ("FR-FR", 0.50, 1, "oscillatory", 15.0),
    ("FR-FR", 0.56, 1, "steady", None), ("FR-FR", 0.62, 1, "jammed", None),
    ("BS-BS", 0.20, 1, "accelerated", None), ("BS-BS", 0.35, 1, "oscillatory", 14.0), ("BS-BS", 0.50, 1, "oscillatory", 10.0),
    ("BS-BS", 0.56, 1, "oscillatory", 8.0), ("BS-BS", 0.62, 1, "jammed", None),
    ("FR-BS", 0.35, 1, "decaying", 12.0), ("FR-BS", 0.50, 1, "steady", None),
]


def _claims(tmp_path, table):
    runs, mf, pf = _study_files(tmp_path, table)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv")
    return {c["id"]: c for c in claims.evaluate(aggregate.read_csv(tmp_path / "r.csv"), aggregate.read_csv(tmp_path / "f.csv"))}


def test_claims_all_supported_by_a_paper_like_study(tmp_path):
    c = _claims(tmp_path, PAPER_LIKE)
    # Ref. [7]'s Hopf fit needs three solid fractions on the band's upper branch; this table has
    # fewer (tests/workflow/test_hopf.py tests the fit itself).
    assert c.pop("hopf")["verdict"] == "not testable"
    # one seed a cell decides no cell's majority (claims.py; tests/workflow/test_verdicts.py)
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


# ---- figures --------------------------------------------------------------------------------


def _prov(name, inputs, configs=()):
    return provenance.figure_provenance(name, "unit", inputs, list(configs), f"snakemake --force {name}.png", extra={"dpi": 60})


def test_every_figure_carries_its_provenance_in_png_and_pdf(tmp_path):
    runs, mf, pf = _study_files(tmp_path / "runs", PAPER_LIKE)
    rc, fc = tmp_path / "regimes.csv", tmp_path / "frequencies.csv"
    aggregate.aggregate(runs, mf, pf, rc, fc)
    h5 = write_run_h5(tmp_path / "runs/FR-BS/phi0.35/seed1/run.h5")
    cfg = tmp_path / "study.yaml"
    cfg.write_text("study: unit\n")
    out = tmp_path / "fig"
    fig2_regime_map(str(fc), ["FR-FR", "BS-BS", "FR-BS"], ["0.20", "0.35", "0.50", "0.56", "0.62"],
                            out / "fig2.png", out / "fig2.pdf", _prov("fig2", [str(fc)], [str(cfg)]))
    fig3_zcom([("FR-BS", str(h5), mf[-2])], out / "fig3.png", out / "fig3.pdf", _prov("fig3", [str(h5), mf[-2]]))
    fig4_snapshots(str(h5), [0, 0.1, 0.175, 0.225, 0.25, 0.3], "FR-BS", out / "fig4.png", out / "fig4.pdf", _prov("fig4", [str(h5)]))
    fig5_scaled_frequency(str(rc), str(fc), ["FR-FR", "BS-BS"], out / "fig5.png", out / "fig5.pdf", _prov("fig5", [str(rc), str(fc)]))
    fig6_wall_temperature([(str(h5), 1, mf[-2])], "FR-BS", out / "fig6.png", out / "fig6.pdf", _prov("fig6", [str(h5)]))
    for k in range(2, 7):
        png, pdf = out / f"fig{k}.png", out / f"fig{k}.pdf"
        meta = provenance.read_png_text(png)
        info = provenance.read_pdf_info(pdf)
        for m, kind in ((meta, "PNG"), (info, "PDF")):
            prov = json.loads(m["Provenance"])
            assert prov["figure"] == f"fig{k}", kind
            assert m["Command"] == f"snakemake --force fig{k}.png", kind
            assert prov["git"]["commit"] == cwflow.git_info()["commit"], kind
            for rec in prov["inputs"] + prov["configs"]:
                assert rec["sha256"] == hashlib.sha256(open(rec["path"], "rb").read()).hexdigest(), (kind, rec["path"])
        assert json.loads(meta["Provenance"]) == json.loads(info["Provenance"])
    assert json.loads(provenance.read_png_text(out / "fig2.png")["Provenance"])["configs"][0]["path"] == str(cfg)
    assert provenance.read_pdf_info(out / "fig2.pdf")["Keywords"] == "git " + cwflow.git_info()["commit"]


def test_pdf_info_reader_undoes_pdf_string_escapes(tmp_path):
    import matplotlib.pyplot as plt

    fig, _ = plt.subplots()
    tricky = r'a (nested (parens)) back\slash "quotes" {json: [1, 2]}'
    prov = {"figure": "x", "study": "s", "git": {"commit": "c"}, "command": tricky, "inputs": []}
    provenance.save_figure(fig, tmp_path / "x.png", tmp_path / "x.pdf", prov)
    assert provenance.read_pdf_info(tmp_path / "x.pdf")["Command"] == tricky
    assert provenance.read_png_text(tmp_path / "x.png")["Command"] == tricky


def test_fig4_picks_the_snapshots_nearest_the_scaled_times(tmp_path):
    h5 = write_run_h5(tmp_path / "run.h5")
    snaps = common.read_snapshots(str(h5))
    assert [s["t"] for s in snaps] == [0.0, 0.1, 0.175, 0.225, 0.25, 0.3, 2.0]
    assert common.analysis_start({"window": {"t_start": 0.4, "t_end": 2.0}}) == 0.4


# ---- report and archive ---------------------------------------------------------------------


def _mini_study(tmp_path):
    """A synthetic two-run study with every file the report and archive rules read."""
    table = [("FR-BS", 0.35, 1, "decaying", 3.0), ("FR-BS", 0.35, 2, "oscillatory", 3.2)]
    rdir = tmp_path / "results/unit/runs"
    runs, mf, pf = [], [], []
    for walls, phi, seed, regime, f_hz in table:
        d = rdir / walls / f"phi{phi:.2f}" / f"seed{seed}"
        h5 = write_run_h5(d / "run.h5", walls, phi, seed)
        (d / "config.yaml").write_text(f"seed: {seed}\n")
        write_metrics(d / "metrics.json", walls, phi, seed, regime, f_hz)
        from chutewave_workflow.run_provenance import run_provenance

        run_provenance(str(h5), str(d / "config.yaml"), "/bin/true", str(d / "provenance.json"), walls, f"{phi:.2f}", str(seed))
        runs.append((walls, f"{phi:.2f}", seed))
        mf.append(str(d / "metrics.json"))
        pf.append(str(d / "provenance.json"))
    t = tmp_path / "results/unit/tables"
    aggregate.aggregate(runs, mf, pf, t / "regimes.csv", t / "frequencies.csv")
    figs = []
    for k, name in enumerate(["fig2_regime_map", "fig5_scaled_frequency"]):
        png, pdf = tmp_path / f"results/unit/figures/{name}.png", tmp_path / f"results/unit/figures/{name}.pdf"
        if k == 0:
            fig2_regime_map(str(t / "frequencies.csv"), ["FR-BS"], ["0.35"], png, pdf, _prov(name, [str(t / "frequencies.csv")]))
        else:
            fig5_scaled_frequency(str(t / "regimes.csv"), str(t / "frequencies.csv"), ["FR-BS"], png, pdf, _prov(name, []))
        figs += [str(png), str(pdf)]
    cfg = validated({"study": "unit", "grid": {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1, 2]}})
    (tmp_path / "params").mkdir()
    (tmp_path / "params/unit.yaml").write_text(yaml.safe_dump({"study": "unit"}))
    (tmp_path / "results/unit/study.yaml").write_text(yaml.safe_dump(cfg))
    (tmp_path / "results/unit/analysis.yaml").write_text("analysis: {skip: 0.2}\n")
    return dict(cfg=cfg, runs=runs, metrics=mf, provenance=pf, figures=figs,
                tables=[str(t / "regimes.csv"), str(t / "frequencies.csv")],
                run_configs=[str(os.path.dirname(p)) + "/config.yaml" for p in mf])


def test_report_is_self_contained_and_shows_runs_claims_and_provenance(in_tmp):
    s = _mini_study(in_tmp)
    out = in_tmp / "reports/unit/index.html"
    ctx = report.build_report(str(REPO / "reports/index.html.j2"), out, study_cfg=s["cfg"], configfiles=["params/unit.yaml"],
                              study_yaml="results/unit/study.yaml", analysis_yaml="results/unit/analysis.yaml",
                              regimes_csv=s["tables"][0], frequencies_csv=s["tables"][1], figure_files=s["figures"],
                              provenance_files=s["provenance"], chute="/bin/true", analyze="/bin/true",
                              metrics_files=s["metrics"])
    html = out.read_text()
    assert html.count('src="data:image/png;base64,') == 3  # regime map on top + both figures
    import re

    remote = re.findall(r"""(?:src|href)\s*=\s*["']?(?!data:|#)[a-z]+:|url\(\s*["']?https?:""", html)
    assert not remote, f"report loads remote resources: {remote}"
    assert "<script" not in html and "<link" not in html
    for r in s["runs"]:
        assert f"<td>{r[0]}</td><td class=\"num\">{r[1]}</td>" in html
    assert html.count("<td class=\"r-decaying\">decaying</td>") == 1 and "oscillatory" in html
    # wall time per run (7.25 s in the synthetic run files) comes from provenance.json
    assert html.count('<td class="num">7.2</td></tr>') == 2 * len(s["runs"]), "per-run wall time missing"
    # the asymmetric claim is evaluated from the two runs: one decays, one does not
    asym = [c for c in ctx["claims"] if c["id"] == "asymmetric-decays"][0]
    assert asym["verdict"] == "partly supported" and asym["finding"] in html
    for p in [*s["tables"], *s["metrics"], "results/unit/analysis.yaml", "params/unit.yaml"]:
        assert cwflow.sha256_file(p) in html, f"sha256 of {p} missing from the report"
    assert "0123456789abcdef0123456789abcdef01234567" in html and "GNU-12.2.0" in html


def test_archive_is_an_ro_crate_with_checksums_and_a_tarball(in_tmp):
    s = _mini_study(in_tmp)
    html = in_tmp / "reports/unit/index.html"
    html.parent.mkdir(parents=True)
    html.write_text("<html>report</html>")
    crate = archive.archive("reports/unit/ro-crate-metadata.json", "reports/unit/SHA256SUMS", "reports/unit.tar.gz",
                            study_cfg=s["cfg"], report_html=str(html), study_yaml="results/unit/study.yaml",
                            analysis_yaml="results/unit/analysis.yaml", configfiles=["params/unit.yaml"], tables=s["tables"],
                            figures=s["figures"], runs=s["runs"], run_configs=s["run_configs"], provenance=s["provenance"],
                            metrics=s["metrics"], chute="/bin/true", analyze="/bin/true")
    graph = {e["@id"]: e for e in crate["@graph"]}
    assert crate["@context"] == "https://w3id.org/ro/crate/1.1/context"
    assert graph["ro-crate-metadata.json"]["conformsTo"]["@id"] == "https://w3id.org/ro/crate/1.1"
    assert graph["./"]["@type"] == "Dataset"
    assert graph["#chute"]["@type"] == "SoftwareApplication"
    sims = [e for e in crate["@graph"] if e["@type"] == "CreateAction" and e["instrument"]["@id"] == "#chute"]
    assert len(sims) == len(s["runs"])
    for a in sims:
        assert a["startTime"] == "2026-12-15T00:00:00Z" and a["endTime"] == "2026-12-15T00:00:07Z"
        assert all(o["@id"] in graph for o in a["object"] + a["result"]), "action refers to an undescribed entity"
    for part in graph["./"]["hasPart"]:
        assert os.path.exists(os.path.join("reports/unit", part["@id"])), f"hasPart {part['@id']} is not in the crate"
    # SHA256SUMS verifies with coreutils, and the tarball holds the same directory
    res = subprocess.run(["sha256sum", "-c", "--quiet", "SHA256SUMS"], cwd="reports/unit", capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    sums = open("reports/unit/SHA256SUMS").read().splitlines()
    assert any(line.endswith("  runs/FR-BS/phi0.35/seed2/provenance.json") for line in sums)
    assert any(line.endswith("  figures/fig2_regime_map.pdf") for line in sums)
    with tarfile.open("reports/unit.tar.gz") as tar:
        names = set(tar.getnames())
    for line in sums:
        assert "unit/" + line.split("  ", 1)[1] in names
    assert {"unit/SHA256SUMS", "unit/ro-crate-metadata.json", "unit/index.html"} <= names


# ---- the Snakefile refuses bad study configs before planning anything ------------------------


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["grid"][1].update(walls=["FR-XX"]), "grid[1].walls: wall code 'XX' in 'FR-XX' is not in wall_kinds"),
    (lambda c: c["run"]["time"].update(t_end="long"), "'long' is not of type 'number'"),
    (lambda c: c.update(gird=c["grid"]), "'gird' was unexpected"),
])
def test_snakemake_refuses_a_bad_study_config_naming_the_key(tmp_path, edit, message):
    cfg = yaml.safe_load((REPO / "params" / "smoke.yaml").read_text())
    edit(cfg)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    res = subprocess.run(["/usr/bin/snakemake", "-n", "--configfile", str(bad), "--directory", str(tmp_path),
                          "--snakefile", str(REPO / "Snakefile")], capture_output=True, text=True, timeout=300)
    assert res.returncode != 0, "snakemake accepted a bad study config"
    assert message in res.stdout + res.stderr, res.stdout[-2000:] + res.stderr[-2000:]
    assert not (tmp_path / "results").exists(), "a refused config must not produce outputs"


def test_fig3_shows_the_oscillating_run_nearest_its_phi(tmp_path):
    runs, mf, _ = _study_files(tmp_path, PAPER_LIKE)
    rows = [(w, p, s, f"{w}{p}.h5", m) for (w, p, s), m in zip(runs, mf)]
    chosen = {w: h5 for w, h5, _ in fig3_choice(rows, ["FR-FR", "BS-BS", "FR-BS"], 0.56)}
    # FR-FR at 0.56 is steady: its oscillatory 0.50 is shown; BS-BS oscillates at 0.56 itself;
    # FR-BS has no oscillatory run, so its decaying one is shown
    assert chosen == {"FR-FR": "FR-FR0.50.h5", "BS-BS": "BS-BS0.56.h5", "FR-BS": "FR-BS0.35.h5"}
    steady_only = [r for r in rows if r[0] == "FR-BS" and r[1] == "0.50"]
    assert fig3_choice(steady_only, ["FR-BS"], 0.35)[0][1] == "FR-BS0.50.h5", "no oscillation: nearest phi"


def test_band_counts_a_solid_fraction_where_one_seed_oscillates(tmp_path):
    # the default study's FR-FR: at 0.50 one seed oscillates and the other has not engaged yet
    table = [("FR-FR", 0.48, 1, "accelerated", None), ("FR-FR", 0.50, 1, "oscillatory", 17.0),
             ("FR-FR", 0.50, 2, "accelerated", None), ("FR-FR", 0.56, 1, "steady", None),
             ("BS-BS", 0.50, 1, "accelerated", None), ("BS-BS", 0.50, 2, "accelerated", None)]
    c = _claims(tmp_path, table)["bs-wider"]
    assert c["verdict"] == "contradicted", c["finding"]
    assert c["data"]["fr"] == [0.50] and c["data"]["bs"] == [] and "FR-FR 1 (0.50 (1 of 2 seeds))" in c["finding"], c["finding"]


def _imports(path) -> set[str]:
    """The chutewave_workflow modules a module imports (at any depth of its code), by their names
    in the package: `from chutewave_workflow import tables` and `from chutewave_workflow.tables import x`."""
    import ast

    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and not node.level:
            parts = node.module.split(".")
            if parts[0] == "chutewave_workflow":
                names |= {parts[1]} if len(parts) > 1 else {a.name for a in node.names}
    return names


def test_workflow_modules_import_no_circle():
    pkg = REPO / "workflows" / "chutewave_workflow"
    mods = {p.stem: p for p in pkg.glob("*.py") if p.stem != "__init__"}
    graph = {m: _imports(p) & set(mods) for m, p in mods.items()}
    # every module reachable from each module; a module that reaches itself sits on a circle
    for m in graph:
        seen, todo = set(), list(graph[m])
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                todo += graph[n]
        assert m not in seen, f"chutewave_workflow/{m}.py imports itself through {sorted(seen & set(graph))}"
    assert "aggregate" not in graph["walldesign"] and "walldesign" in graph["aggregate"]


def test_every_figure_rule_has_its_module_in_figs():
    import importlib
    import re

    rules = re.findall(r"^rule (\w+):", (REPO / "workflows/rules/figures.smk").read_text(), re.M)
    assert len(rules) >= 7, rules
    for rule in rules:
        mod = importlib.import_module(f"chutewave_workflow.figs.{rule}")
        assert callable(getattr(mod, "from_snakemake", None)), f"figs/{rule}.py has no from_snakemake(sm, png, pdf, prov)"


def test_a_study_is_checked_once_and_then_serves_its_run_configs(monkeypatch):
    from chutewave_workflow.cwflow import study as cwflow_study
    built = []
    real = cwflow_study.design
    monkeypatch.setattr(cwflow_study, "design", lambda *a: built.append(a[1:]) or real(*a))
    st = cwflow.Study(smoke())
    assert len(built) == 4 and [b[0] for b in built] == ["FR-FR", "BS-BS", "FR-BS", "FR-BR"]  # one per design
    configs = [st.run_config(w, float(p), s) for w, p, s in st.runs]
    assert len(built) == 4, "serving 20 run configs builds no design again"
    assert len(configs) == 20 and configs[0]["walls"] == {"lo": "flat-rough", "hi": "flat-rough"}
    assert configs == [cwflow.make_run_config(smoke(), w, float(p), s) for w, p, s in st.runs]
    w, p, s = st.runs[-1]  # FR-BR: its hi wall is a mapping
    assert isinstance(configs[-1]["walls"]["hi"], dict)
    configs[-1]["walls"]["hi"]["friction"] = 9.0  # a served config is the caller's own
    assert st.run_config(w, float(p), s)["walls"]["hi"]["friction"] != 9.0
    with pytest.raises(cwflow.StudyError, match="'XX'.*wall_kinds"):
        cwflow.Study({**smoke(), "grid": {"walls": ["FR-XX"], "phi": [0.35], "seeds": [1]}})


def test_a_run_with_time_settle_carries_the_study_analysis_and_one_without_does_not():
    """time.settle judges windows with the study's analysis thresholds (issue 28): the run's
    config.yaml carries them; a run without settle gets none, so its config is as before."""
    from chutewave_workflow import cwflow
    from chutewave_workflow import tables

    run = {"particles": {}, "time": {"dt": 2e-6, "t_end": 4.0, "settle": {"window": 1.0, "max": 8.0}}}
    analysis = {"skip": 2.0, "accel_slope": 0.05, "windows": 5}
    cfg = cwflow.with_analysis(cwflow.run_config(run, "flat-rough", "flat-rough", 0.5, 1), analysis)
    assert cfg["analysis"] == analysis
    assert cfg["time"]["settle"] == {"window": 1.0, "max": 8.0}
    plain = {"particles": {}, "time": {"dt": 2e-6, "t_end": 4.0}}
    assert "analysis" not in cwflow.with_analysis(cwflow.run_config(plain, "flat-rough", "flat-rough", 0.5, 1), analysis)
    # an override may add time.settle although the study's run has none (it has no default)
    cwflow.check_run_keys("overrides[0].run", {"time": {"settle": {"window": 1.0, "max": 8.0}}}, {"time": {"dt": 1, "t_end": 1}})
    with pytest.raises(cwflow.StudyError, match=r"overrides\[0\]\.run\.time\.settle\.windw: not a run setting"):
        cwflow.check_run_keys("overrides[0].run", {"time": {"settle": {"windw": 1.0}}}, {"time": {"dt": 1, "t_end": 1}})
    # the tables' cells: "true"/"false", and "" for a run without a settle rule
    assert tables.settle_cells({"t_end_s": 5.0, "settled": False}) == {"t_end_s": 5.0, "settled": "false"}
    assert tables.settle_cells({"t_end_s": 4.0, "settled": None})["settled"] == ""
