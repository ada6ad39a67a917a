"""The outcome of a simulate job (issue 21, item 6): the engine's numerical-failure diagnostics
(its JSON line, issue 30 item 4) read into time, overlap and place, and the exit codes that are a
result (0, 4) against those that fail the job."""

import json

import pytest

from chutewave_workflow import outcome


def engine_log(message, **fields):
    """A log as chute leaves it after exit 4: the English line, then the JSON diagnostic (the
    only line outcome.py reads; tests/robustness/test_diagnostics.py checks it against real runs)."""
    diag = {"exit_code": 4, "message": message, "step": None, "time": None, "overlap_d": None, "bound_d": None,
            "particle": None, "partner": None, "position": None, "velocity": None, **fields}
    return "chute: numerical failure: " + message + "\n" + json.dumps(diag) + "\n"


OVERLAP = engine_log(
    "at step 4 (t = 8e-06 s), particle 49: overlap with particle 66 is 0.3441 d, beyond the bound 0.3 d (time step "
    "too large for the impact speeds, or particles placed overlapping); position (0.007033, 0.00762, 0.006928) m, "
    "velocity (48.41, 42.87, -31.29) m/s",
    kind="overlap", step=4, time=8e-06, particle=49, partner=66, overlap_d=0.3441, bound_d=0.3,
    position=[0.007033, 0.00762, 0.006928], velocity=[48.41, 42.87, -31.29])
WALL = engine_log(
    "at step 120001 (t = 0.240002 s), particle 7: overlap with the lo wall is 0.41 d, beyond the bound 0.3 d (time "
    "step too large for the impact speeds, or particles placed overlapping); position (0.001, 0.002, 0.00018) m, "
    "velocity (0, -12, -30) m/s",
    kind="overlap", step=120001, time=0.240002, particle=7, partner="lo", overlap_d=0.41, bound_d=0.3,
    position=[0.001, 0.002, 0.00018], velocity=[0, -12, -30])
NAN = engine_log(
    "at step 77 (t = 0.000154 s), particle 3: position, velocity or spin is not finite (NaN/Inf); position "
    "(nan, 0.001, 0.002) m, velocity (nan, nan, nan) m/s, walls at z = 0 and 0.012 m",
    kind="not-finite", step=77, time=0.000154, particle=3, position=["nan", 0.001, 0.002],
    velocity=["nan", "nan", "nan"])
LEFT = engine_log(
    "at step 9 (t = 1.8e-05 s), particle 11: left the box between the walls; position (0.004, 0.005, -0.0003) m, "
    "velocity (1, 2, -300) m/s, walls at z = 0 and 0.012 m",
    kind="left-box", step=9, time=1.8e-05, particle=11, position=[0.004, 0.005, -0.0003], velocity=[1, 2, -300])
# an overlap the engine cannot place (with a bumpy wall's sphere): no partner, no position
BUMPY = engine_log(
    "at step 1 (t = 1e-06 s), particle 0: overlap with a wall is 0.4207 d, beyond the bound 0.3 d (time step too "
    "large for the impact speeds, or particles placed overlapping)",
    kind="overlap", step=1, time=1e-06, particle=0, overlap_d=0.4207, bound_d=0.3)


def test_overlap_between_particles():
    d = outcome.parse_diagnostic("progress...\n" + OVERLAP + "\n")
    assert (d["kind"], d["step"], d["t_s"], d["particle"], d["partner"]) == ("overlap", 4, 8e-06, 49, "particle 66")
    assert (d["overlap_d"], d["bound_d"], d["partner_particle"]) == (0.3441, 0.3, 66)
    assert d["position_m"] == [0.007033, 0.00762, 0.006928] and d["velocity_m_s"] == [48.41, 42.87, -31.29]
    # 6.93 mm in a 12 mm gap: 5.07 mm = 2.5 d from the hi wall
    assert outcome.place_text(d, lz=0.012, d=0.002) == "particle 49 against particle 66 at z = 6.93 mm (2.5 d from the hi wall)"


def test_overlap_with_a_wall_nan_and_left_box():
    w = outcome.parse_diagnostic(WALL)
    assert (w["kind"], w["partner"], w["overlap_d"], w["z_m"], w["t_s"]) == ("overlap", "the lo wall", 0.41, 0.00018, 0.240002)
    assert "partner_particle" not in w
    assert outcome.place_text(w, lz=0.05, d=0.002) == "particle 7 against the lo wall at z = 0.18 mm (0.09 d from the lo wall)"
    n = outcome.parse_diagnostic(NAN)
    assert (n["kind"], n["step"], n["particle"]) == ("not-finite", 77, 3) and "overlap_d" not in n
    assert n["position_m"][1] == 0.001
    lb = outcome.parse_diagnostic(LEFT)
    assert (lb["kind"], lb["z_m"], lb["velocity_m_s"][2]) == ("left-box", -0.0003, -300.0)


def test_unplaced_wall_overlap():
    b = outcome.parse_diagnostic(BUMPY)
    assert b == {"message": b["message"], "step": 1, "t_s": 1e-06, "particle": 0, "kind": "overlap",
                 "partner": "a wall", "overlap_d": 0.4207, "bound_d": 0.3}


def test_no_diagnostic_is_an_error():
    with pytest.raises(ValueError, match="not chute's JSON diagnostic"):
        outcome.parse_diagnostic("chute: numerical failure: at step 9 (t = 1.8e-05 s), particle 11: left the box\n")
    with pytest.raises(ValueError, match="the log is empty"):
        outcome.parse_diagnostic("\n")
    bad_input = json.dumps({"exit_code": 2, "kind": "bad-input", "message": "config.yaml: time.dt ...", "key": "time.dt"})
    with pytest.raises(ValueError, match=r"exit code 2 \(bad-input\), not a numerical failure"):
        outcome.parse_diagnostic("chute: error: config.yaml: time.dt ...\n" + bad_input + "\n")


def test_record_by_exit_code(tmp_path):
    log = tmp_path / "simulate.log"
    log.write_text(OVERLAP + "\n")
    out = tmp_path / "outcome.json"
    rec = outcome.record(4, str(log), str(out), "FR-FR", "0.25", "2", h5=str(tmp_path / "run.h5"))
    assert rec["outcome"] == "unresolved" and json.load(open(out))["diagnostic"]["overlap_d"] == 0.3441
    assert outcome.read(out)["run"] == {"walls": "FR-FR", "phi": 0.25, "seed": 2}
    # exit 4 with a run.h5 present would be a half-written result: refused
    (tmp_path / "run.h5").write_bytes(b"x")
    with pytest.raises(SystemExit) as e:
        outcome.record(4, str(log), str(tmp_path / "o2.json"), "FR-FR", "0.25", "2", h5=str(tmp_path / "run.h5"))
    assert e.value.code == 1 and not (tmp_path / "o2.json").exists()
    rec = outcome.record(0, str(log), str(tmp_path / "o3.json"), "FR-FR", "0.25", "2", h5=str(tmp_path / "run.h5"))
    assert rec["outcome"] == "completed" and rec["run_h5"]["bytes"] == 1
    for rc in (1, 2, 3):  # every other exit code fails the job, and records nothing
        with pytest.raises(SystemExit) as e:
            outcome.record(rc, str(log), str(tmp_path / f"x{rc}.json"), "FR-FR", "0.25", "2", h5=str(tmp_path / "run.h5"))
        assert e.value.code == rc and not (tmp_path / f"x{rc}.json").exists()
    with pytest.raises(SystemExit):  # 0 without run.h5
        outcome.record(0, str(log), str(tmp_path / "o4.json"), "FR-FR", "0.25", "2", h5=str(tmp_path / "none.h5"))
