"""The study schema (workflows/schemas/study.schema.yaml): the defaults it fills, and the bad study
configs it refuses, by itself and when the Snakefile validates them, naming the key."""

from __future__ import annotations

import subprocess

import pytest
import yaml
from conftest import REPO
from studies import _sub, validated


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


def test_schema_takes_the_settle_precision_and_the_block_analysis_keys_and_refuses_the_old_ones():
    """Issue 35: time.settle {window, max, precision}; analysis block, min_n_eff, min_blocks; the
    settle tolerances and the windowed analysis keys are gone."""
    from snakemake.exceptions import WorkflowError

    base = {"study": "s", "grid": {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1]}}
    cfg = validated({**base, "run": {"time": {"settle": {"window": 1.0, "max": 4.0}}},
                     "analysis": {"skip": 0.5, "block": 1.0, "min_n_eff": 50, "min_blocks": 5}})
    assert cfg["run"]["time"]["settle"] == {"window": 1.0, "max": 4.0, "precision": 0.1}
    assert cfg["analysis"] == {"skip": 0.5, "block": 1.0, "min_n_eff": 50, "min_blocks": 5}
    for bad in ({"run": {"time": {"settle": {"window": 1.0, "max": 4.0, "frequency_tolerance": 0.2}}}},
                {"analysis": {"skip_fraction": 0.1}}, {"analysis": {"final_window": 1.0}},
                {"analysis": {"accel_window": 1.0}}, {"analysis": {"windows": 5}}, {"analysis": {"min_periods": 2}}):
        key = next(iter(bad["analysis"])) if "analysis" in bad else "frequency_tolerance"
        with pytest.raises(WorkflowError) as e:
            validated({**base, **bad})
        assert key in str(e.value), str(e.value)[-400:]
