"""fig4, fig10 and fig12 when the snapshots or window profiles they need were asked for past the
run's actual end (issue 28: time.settle may stop a run before its t_end, and the engine writes
nothing past its end): the figure is still made, its panel says which times are missing and when
the run ended, and so does the report's caption; on small synthetic run files."""

from __future__ import annotations

import json

import h5py
import numpy as np
import yaml
from conftest import write_metrics, write_run_h5

from chutewave_workflow import report
from chutewave_workflow.figs import fig4_snapshots as f4, fig10_kymograph as k10, fig12_animation as a12, provenance, run_end
from test_animation import _snapshots
from test_kymograph import _with_profiles

BOX = (0.012, 0.012, 0.012)


def _set_config(h5, cfg: dict):
    """The run's config as the engine records it (run.h5's config_yaml)."""
    with h5py.File(h5, "a") as f:
        f.attrs["config_yaml"] = yaml.safe_dump(cfg)


def _texts(fig):
    return [t.get_text() for ax in fig.axes for t in ax.texts] + [ax.get_title() for ax in fig.axes]


def _capture(monkeypatch, module):
    seen = {}

    def fake_save(fig, png, pdf, prov):
        import matplotlib.pyplot as plt

        seen.update(texts=_texts(fig), suptitle=fig._suptitle.get_text() if fig._suptitle else "", prov=prov)
        plt.close(fig)

    monkeypatch.setattr(module, "save_figure", fake_save)
    return seen


def test_run_end_is_the_settle_record_s_end_else_the_last_series_row(tmp_path):
    h5 = write_run_h5(tmp_path / "run.h5", t_end=0.5)  # /series 0 .. 0.5 s every 1 ms
    assert run_end.run_end(str(h5)) == 0.5
    with h5py.File(h5, "a") as f:
        f.attrs["settle"] = json.dumps({"settled": True, "t_end_s": 0.4})
    assert run_end.run_end(str(h5)) == 0.4
    assert run_end.past_end([0.0, 0.4, 0.4 + 1e-12, 0.41, 2.0], 0.4) == [0.41, 2.0]
    # the engine's default snapshots follow time.t_end; a window asks for a profile every profile_window_every
    _set_config(h5, {"time": {"t_end": 3.0}, "output": {"profile_window": [0.3, 0.4], "profile_window_every": 0.025}})
    assert run_end.asked_snapshots(str(h5)) == [0.0, 1.5, 3.0]
    assert np.allclose(run_end.asked_window_times(str(h5)), [0.3, 0.325, 0.35, 0.375, 0.4])


def _fig4_run(tmp_path):
    d = tmp_path / "results/u/runs/FR-BS/phi0.35/seed1"
    # snapshots at 0, 0.1, 0.175, 0.225, 0.25, 0.3 and 0.5 s; the run ended at 0.5 s
    return str(write_run_h5(d / "run.h5", t_end=0.5))


def test_fig4_says_which_snapshot_times_lie_past_the_run_s_end(tmp_path, monkeypatch):
    h5 = _fig4_run(tmp_path)
    seen = _capture(monkeypatch, f4)
    f4.fig4_snapshots(h5, [0.0, 0.25, 0.8, 1.2], "FR-BS", "x.png", "x.pdf", {"command": ""})
    assert seen["prov"]["missing"] == [{"what": "snapshots", "times_s": [0.8, 1.2], "t_end_s": 0.5}]
    gone = [t for t in seen["texts"] if "not recorded" in t]
    assert gone == ["t = 0.8 s:\nnot recorded,\nthe run ended\nat t = 0.5 s", "t = 1.2 s:\nnot recorded,\nthe run ended\nat t = 0.5 s"]
    assert "t = 0 s" in seen["texts"] and "t = 0.25 s" in seen["texts"]  # the two it reached are drawn
    assert seen["suptitle"].endswith("\nSnapshots at t = 0.8, 1.2 s not recorded: the run ended at t = 0.5 s, before them.")


def test_fig4_within_the_run_draws_every_time_and_says_nothing_missing(tmp_path, monkeypatch):
    seen = _capture(monkeypatch, f4)
    f4.fig4_snapshots(_fig4_run(tmp_path), [0.0, 0.25, 0.5], "FR-BS", "x.png", "x.pdf", {"command": ""})
    assert "missing" not in seen["prov"]
    assert not [t for t in seen["texts"] if "not recorded" in t] and "not recorded" not in seen["suptitle"]


def test_fig4_caption_names_the_missing_times(tmp_path):
    from test_captions import _cfg

    h5 = _fig4_run(tmp_path)
    prov = provenance.figure_provenance("fig4_snapshots", "smoke", [h5], [], "c", extra={"dpi": 40})
    png = tmp_path / "fig4_snapshots.png"
    f4.fig4_snapshots(h5, [0.0, 0.25, 0.8, 1.2], "FR-BS", str(png), str(tmp_path / "f.pdf"), prov)
    caption = report._figure_entry(str(png), str(tmp_path / "f.pdf"), _cfg(), [])["caption"]
    assert caption.endswith(" Snapshots at t = 0.8, 1.2 s not recorded: the run ended at t = 0.5 s, before them."), caption


def test_fig10_says_which_window_profiles_lie_past_the_run_s_end(tmp_path, monkeypatch):
    d = tmp_path / "results/u/runs/FR-FR/phi0.50/seed1"
    h5 = str(write_run_h5(d / "run.h5", walls="FR-FR", phi=0.50, t_end=0.5, freq=3.0))
    write_metrics(d / "metrics.json", "FR-FR", 0.50, 1, "oscillatory", 3.0)
    # the window asked for 0.3 .. 0.8 s every 10 ms; the run ended at 0.5 s, so 0.51 .. 0.8 s (30) are missing
    _set_config(h5, {"output": {"profile_window": [0.3, 0.8], "profile_window_every": 0.01}})
    _with_profiles(h5, "profiles_window", np.round(np.arange(0.3, 0.5 + 1e-9, 0.01), 6))
    seen = _capture(monkeypatch, k10)
    k10.fig10_kymograph(("FR-FR", h5, str(d / "metrics.json")), "x.png", "x.pdf", {"command": ""})
    rec = seen["prov"]["missing"][0]
    assert rec["what"] == "window profiles (output.profile_window)" and rec["t_end_s"] == 0.5
    assert len(rec["times_s"]) == 30 and np.isclose(rec["times_s"][0], 0.51) and np.isclose(rec["times_s"][-1], 0.8)
    sentence = ("Window profiles (output.profile_window) at t = 0.51–0.8 s (30 times) not recorded: the run ended at "
                "t = 0.5 s, before them.")
    assert seen["texts"][0].endswith("\n" + sentence), seen["texts"][0]  # the kymograph's title
    assert "/profiles_window" in seen["texts"][0]  # drawn from the 21 profiles it has


def _fig12_run(tmp_path, t_end, asked):
    """An oscillating run (5 Hz) that asked for snapshots at `asked` and ended at t_end: only those
    it reached were written."""
    d = tmp_path / "results/u/runs/FR-FR/phi0.50/seed1"
    h5 = write_run_h5(d / "run.h5", walls="FR-FR", phi=0.50, t_end=t_end, freq=5.0, box=BOX)
    _snapshots(h5, [t for t in asked if t <= t_end + 1e-9])
    _set_config(h5, {"time": {"t_end": 1.0}, "output": {"snapshots": [float(t) for t in asked]}})
    write_metrics(d / "metrics.json", "FR-FR", 0.50, 1, "oscillatory", 5.0)
    return ("FR-FR", str(h5), str(d / "metrics.json"))


ASKED = [0.0, 0.25, 0.5, *np.round(np.arange(0.55, 1.5 + 1e-9, 0.025), 6)]  # every 25 ms from 0.55 to 1.5 s


def test_fig12_animates_the_snapshots_it_has_and_says_which_are_missing(tmp_path):
    from test_captions import _cfg

    choice = _fig12_run(tmp_path, 1.0, ASKED)  # ended at 1.0 s: 1.025 .. 1.5 s (20 snapshots) missing
    prov = provenance.figure_provenance("fig12_animation", "smoke", [choice[1]], [], "c", extra={"dpi": 40})
    png, gif = tmp_path / "fig12_animation.png", tmp_path / "fig12_animation.gif"
    drawn = a12.fig12_animation(choice, str(png), str(tmp_path / "f.pdf"), str(gif), prov)
    assert drawn["frames"] == 19 and drawn["t_last"] == 1.0  # 0.55 .. 1.0 s every 25 ms
    assert prov["missing"] == [{"what": "snapshots", "times_s": [float(t) for t in ASKED if t > 1.0], "t_end_s": 1.0}]
    assert len(prov["missing"][0]["times_s"]) == 20
    caption = report._figure_entry(str(png), str(tmp_path / "f.pdf"), _cfg(), [])["caption"]
    assert caption.endswith(" Snapshots at t = 1.025–1.5 s (20 times) not recorded: the run ended at t = 1 s, before them."), caption


def test_fig12_placeholder_says_the_run_ended_before_its_snapshots(tmp_path):
    choice = _fig12_run(tmp_path, 0.6, ASKED)  # ended at 0.6 s: 0.55, 0.575, 0.6 s reached, less than 2 periods
    prov = provenance.figure_provenance("fig12_animation", "smoke", [choice[1]], [], "c", extra={"dpi": 40})
    drawn = a12.fig12_animation(choice, str(tmp_path / "p.png"), str(tmp_path / "p.pdf"), str(tmp_path / "p.gif"), prov)
    assert drawn["frames"] == 1
    assert drawn["why"].endswith(". Snapshots at t = 0.625–1.5 s (36 times) not recorded: the run ended at t = 0.6 s, "
                                 "before them."), drawn["why"]
    assert prov["animation"]["placeholder"] == drawn["why"]
