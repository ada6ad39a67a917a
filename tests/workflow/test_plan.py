"""The plan of a study (cwflow.plan): its table of the seeds of each cell, and the `cwflow plan`
command, which prints it and refuses a bad config."""

from __future__ import annotations

import subprocess

import yaml
from conftest import REPO
from studies import _sub, smoke

from chutewave_workflow import cwflow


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
        "  FR-FR from 0.45, seeds 1: 0.40 > 0.35 (0.16 to 0.32 s a link, until its regime is decided, checked every 0.08 s)\n")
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
            "(8 to 20 s a link, until its regime is decided, checked every 2 s)") in lines
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"study": "b", "grid": [_sub(["FR-FR"], [0.35], [1]), _sub(["FR-YY"], [0.35], [1])]}))
    res = subprocess.run(["/usr/bin/python3", script, "plan", "--configfile", str(bad)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "grid[1].walls: wall code 'YY'" in res.stderr, res.stderr
