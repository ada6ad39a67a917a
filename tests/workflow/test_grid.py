"""The grid: its expansion into runs, grid.exclude, sub-grids and their union, and the runs
params/smoke.yaml and params/quick.yaml plan."""

from __future__ import annotations

import copy

import pytest
import yaml
from conftest import REPO
from studies import _sub, smoke, validated

from chutewave_workflow import cwflow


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
        # judged at 4 s over its span after the transient, a packing decided jammed stopping earlier (issue 35)
        "time": {"dt": 4.0e-6, "t_end": 4.0, "settle": {"window": 1.0, "max": 4.0, "precision": 0.1}},
        "output": {"sample_every": 0.001, "profile_bins": 25, "profile_every": 0.2, "profile_window": [3.0, 4.0],
                   "profile_window_every": 0.004, "snapshots": QUICK_SNAPSHOTS, "checkpoint_every": 300,
                   "wall_layer": 0.004},
        "analysis": {"skip": 0.0},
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
