"""Run configs: the study's run settings merged with the grid values, the overrides that change
some runs' settings, a Study that serves them once checked, and the analysis a settling run carries."""

from __future__ import annotations

import pytest
from studies import _sub, smoke, validated

from chutewave_workflow import cwflow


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


def test_overrides_on_sub_grids_name_the_union():
    cfg = smoke()
    cfg["grid"] = [_sub(["FR-FR"], [0.25], [1]), _sub(["BS-BS"], [0.35], [1])]
    cfg["overrides"] = [{"walls": "FR-BS", "run": {"time": {"t_end": 1.0}}}]
    with pytest.raises(cwflow.StudyError, match=r"overrides\[0\]: walls 'FR-BS' is not in any sub-grid's walls \['FR-FR', 'BS-BS'\]"):
        cwflow.grid_runs(cfg)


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
    analysis = {"skip": 2.0, "accel_slope": 0.05, "block": 1.0}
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
