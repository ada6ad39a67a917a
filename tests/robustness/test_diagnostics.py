"""Issue 30, item 4: after exit 2, 3 or 4 the last line of chute's stderr is one JSON object
(docs/engine.md, "Diagnostics"), below the English. Every kind is provoked in a real `chute`
process: a bad config key, a missing config file, SIGTERM and SIGINT during a run, an overlap
with a particle and with each flat wall, a NaN, a particle through a wall and one placed
outside the walls. workflows/scripts/outcome.py reads the same object into outcome.json."""
import json
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from robustlib import REPO, checkpoint_step, finish, run, run_config_text, start, wait_for, write
from test_numerical_guards import R, bulk, particles_csv

sys.path.insert(0, str(REPO / "workflows"))  # the chutewave_workflow package
from chutewave_workflow import outcome  # noqa: E402

EXIT4_KEYS = {"exit_code", "kind", "message", "step", "time", "overlap_d", "bound_d", "particle",
              "partner", "position", "velocity"}


def last_json(err):
    """The last line of stderr as JSON, and the English line before it."""
    lines = err.rstrip("\n").split("\n")
    assert len(lines) >= 2, f"stderr should hold the English line and the JSON line:\n{err[-2000:]}"
    try:
        diag = json.loads(lines[-1])
    except json.JSONDecodeError as e:
        pytest.fail(f"the last line of stderr is not JSON ({e}):\n{err[-2000:]}")
    return diag, lines[-2]


def guard_run(chute, tmp_path, rows, **kw):
    """A 2 ms run from the given particles (robustlib's 12 mm box); its exit code, stderr, log."""
    csv = particles_csv(tmp_path / "particles.csv", rows)
    config = write(tmp_path / "config.yaml",
                   run_config_text(0.002, initial_file=csv, snapshots=[0.0, 0.002],
                                   sample_every=1e-4, **kw))
    rc, _, err = run(chute, config, tmp_path / "run.h5")
    log = tmp_path / "simulate.log"
    log.write_text(err)  # what simulate.smk's `> {log} 2>&1` keeps (stdout is empty)
    return rc, err, log


def assert_exit4(rc, err, kind):
    assert rc == 4, f"expected exit 4, got {rc}:\n{err[-2000:]}"
    diag, english = last_json(err)
    assert set(diag) == EXIT4_KEYS, f"keys {sorted(diag)}"
    assert diag["exit_code"] == 4 and diag["kind"] == kind, diag
    assert english == "chute: numerical failure: " + diag["message"], (english, diag["message"])
    return diag


def test_bad_config_key_names_the_key(chute, tmp_path):
    text = run_config_text(0.01).replace("dt: 1e-06", "dt: -1e-06")
    assert "dt: -1e-06" in text
    for cmd in ("run", "validate"):
        config = write(tmp_path / "config.yaml", text)
        args = [chute, cmd, config] + (["--out", str(tmp_path / "run.h5")] if cmd == "run" else [])
        p = subprocess.run(args, capture_output=True, text=True, timeout=60)
        assert p.returncode == 2, f"chute {cmd}: expected exit 2, got {p.returncode}:\n{p.stderr}"
        diag, english = last_json(p.stderr)
        assert diag == {"exit_code": 2, "kind": "bad-input", "key": "time.dt",
                        "message": english.removeprefix("chute: error: ")}, diag
        assert "time.dt" in diag["message"] and str(tmp_path) in diag["message"]


def test_unknown_key_and_wall_key(chute, tmp_path):
    cases = {"output.sample_evry": run_config_text(0.01).replace("sample_every", "sample_evry"),
             "walls.hi": run_config_text(0.01, walls=("flat-rough", "flat-smooth"))}
    for key, text in cases.items():
        config = write(tmp_path / "config.yaml", text)
        p = subprocess.run([chute, "validate", config], capture_output=True, text=True, timeout=60)
        assert p.returncode == 2, p.stderr
        diag, _ = last_json(p.stderr)
        assert (diag["kind"], diag["key"]) == ("bad-input", key), diag


def test_a_file_rather_than_a_key_gives_key_null(chute, tmp_path):
    missing = str(tmp_path / "nowhere.yaml")
    p = subprocess.run([chute, "validate", missing], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    diag, _ = last_json(p.stderr)
    assert diag == {"exit_code": 2, "kind": "bad-input", "key": None,
                    "message": missing + ": cannot open the config file for reading"}, diag


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal(chute, tmp_path, sig):
    config = write(tmp_path / "config.yaml", run_config_text(2.0, checkpoint_every=0.05))
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    proc = start(chute, config, out)
    # a periodic checkpoint exists only once the run loop (and its signal handler) is running
    wait_for(lambda: checkpoint_step(ckpt) is not None, 60, proc, "a checkpoint")
    proc.send_signal(sig)
    rc, _, err = finish(proc, 60)
    assert rc == 3, f"expected exit 3, got {rc}:\n{err[-2000:]}"
    diag, english = last_json(err)
    assert diag == {"exit_code": 3, "kind": "signal",
                    "message": f"stopped by a signal; checkpoint written to {ckpt} (continue with --resume)"}, diag
    assert english.startswith("chute: stopped by a signal at step "), english


def test_overlap_with_a_particle(chute, tmp_path):
    # Particles 6 and 7 placed 1.2 mm apart (overlap 0.4 d > the 0.3 d bound); gravity along -y
    # and the contact push them apart for one step before the check.
    rows = bulk() + [[0.006, 0.0105, 0.003, 0, 0, 0, 0, 0, 0, R],
                     [0.006, 0.0105, 0.0042, 0, 0, 0, 0, 0, 0, R]]
    rc, err, log = guard_run(chute, tmp_path, rows)
    diag = assert_exit4(rc, err, "overlap")
    assert {k: diag[k] for k in ("step", "time", "particle", "partner", "overlap_d", "bound_d")} == {
        "step": 1, "time": 1e-06, "particle": 6, "partner": 7, "overlap_d": 0.3983, "bound_d": 0.3}
    assert diag["position"] == [0.006, 0.0105, 0.002998] and diag["velocity"] == [0.0, -9.81e-06, -3.374]
    # outcome.json's diagnostic, read from that object
    rec = outcome.record(4, str(log), str(tmp_path / "outcome.json"), "FR-BS", "0.3", "3",
                         h5=str(tmp_path / "run.h5"))
    assert rec["diagnostic"] == {
        "message": diag["message"], "step": 1, "t_s": 1e-06, "particle": 6, "kind": "overlap",
        "partner": "particle 7", "overlap_d": 0.3983, "bound_d": 0.3, "partner_particle": 7,
        "position_m": [0.006, 0.0105, 0.002998], "z_m": 0.002998, "velocity_m_s": [0.0, -9.81e-06, -3.374]}
    assert json.loads((tmp_path / "outcome.json").read_text())["diagnostic"] == rec["diagnostic"]


@pytest.mark.parametrize("z,side", [(0.0003, "lo"), (0.0117, "hi")])
def test_overlap_with_a_flat_wall(chute, tmp_path, z, side):
    rows = bulk() + [[0.006, 0.0105, z, 0, 0, 0, 0, 0, 0, R]]  # 0.35 d into the wall
    rc, err, log = guard_run(chute, tmp_path, rows, walls=("flat-rough", "flat-rough"))
    diag = assert_exit4(rc, err, "overlap")
    assert (diag["step"], diag["particle"], diag["partner"], diag["overlap_d"]) == (1, 6, side, 0.3493), diag
    d = outcome.parse_diagnostic(log.read_text())
    assert (d["partner"], d["overlap_d"], d["z_m"]) == (f"the {side} wall", 0.3493, diag["position"][2])
    assert "partner_particle" not in d


def test_not_finite(chute, tmp_path):
    # Two coincident centres: the contact normal is 0/0, the state becomes NaN in one step.
    rows = bulk() + [[0.006, 0.0105, 0.004, 0, 0, 0, 0, 0, 0, R]] * 2
    rc, err, log = guard_run(chute, tmp_path, rows)
    diag = assert_exit4(rc, err, "not-finite")
    # JSON has no NaN: the engine writes the string "nan"
    assert (diag["step"], diag["particle"], diag["position"], diag["partner"]) == (1, 6, ["nan"] * 3, None)
    d = outcome.parse_diagnostic(log.read_text())
    assert d["kind"] == "not-finite" and all(x != x for x in d["position_m"] + d["velocity_m_s"])


def test_left_box(chute, tmp_path):
    # 4000 m/s downwards from 1.5 mm: 4 mm in the first step, from no contact to below z = 0.
    rows = bulk() + [[0.006, 0.0105, 0.0015, 0, 0, -4000.0, 0, 0, 0, R]]
    rc, err, log = guard_run(chute, tmp_path, rows)
    diag = assert_exit4(rc, err, "left-box")
    assert (diag["step"], diag["time"], diag["particle"], diag["overlap_d"]) == (1, 1e-06, 6, None)
    assert diag["position"] == [0.006, 0.0105, -0.0025] and diag["velocity"][2] == -4000.0
    assert outcome.parse_diagnostic(log.read_text())["z_m"] == -0.0025


def test_outside_walls(chute, tmp_path):
    rows = bulk() + [[0.006, 0.006, -0.0004, 0, 0, 0, 0, 0, 0, R]]  # centre below z = 0
    rc, err, log = guard_run(chute, tmp_path, rows)
    diag = assert_exit4(rc, err, "outside-walls")
    assert (diag["step"], diag["time"], diag["particle"]) == (0, 0.0, 6)
    assert diag["position"] == [0.006, 0.006, -0.0004] and diag["velocity"] == [0.0, 0.0, 0.0]
    assert outcome.parse_diagnostic(log.read_text())["kind"] == "outside-walls"


def test_outcome_refuses_a_log_without_the_json_line(tmp_path):
    # The English alone (a reworded or truncated log) is not read: no guessing from the words.
    log = tmp_path / "simulate.log"
    log.write_text("chute: numerical failure: at step 1 (t = 1e-06 s), particle 6: left the box\n")
    with pytest.raises(ValueError, match="not chute's JSON diagnostic"):
        outcome.parse_diagnostic(log.read_text())
