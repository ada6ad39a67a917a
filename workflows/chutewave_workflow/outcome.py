"""A run's outcome (issue 21, item 6). chute's exit code 0 is a completed run (run.h5); exit code
4 is a run the engine's numerical guard stopped (a NaN, an overlap beyond its bound, a particle
through a wall): it met an impact faster than the contact law resolves at the run's dt. That is a
result of the study, not a broken one, so the simulate job records it as the outcome `unresolved`
with the time, overlap and place read from the engine's JSON diagnostic (the last line of its
stderr, never its English), and succeeds; any other exit code still fails the job.

simulate writes outcome.json for both (completed: the hash of run.h5; unresolved: the diagnostic),
and never a run.h5 for an unresolved run (chute writes run.h5 only at the end of a run). The
`unresolved` rule turns an unresolved outcome into unresolved.json, which the tables read in
place of metrics.json.

    outcome.py record --rc RC --log LOG --out outcome.json --walls W --phi P --seed S [--h5 RUN.h5]
                      [--source RUN.h5]
exits with RC unless RC is 0 or 4 (a completed run without its run.h5 exits 1)."""


import argparse
import json
import os
import sys

from chutewave_workflow import cwflow

FORMAT = "chutewave-outcome/1"
COMPLETED, UNRESOLVED = "completed", "unresolved"
# a branch link whose source is unresolved or not run has no initial state: it is not simulated
NOT_RUN = "not-run"
UNRESOLVED_EXIT = 4  # docs/design.md §3: numerical failure with a diagnostic
GUARD_KINDS = ("overlap", "not-finite", "left-box", "outside-walls")
# the diagnostic's partner in the words of place_text and of the tables
_WALL_PARTNER = {"lo": "the lo wall", "hi": "the hi wall", None: "a wall"}


def _number(x):
    """A number of chute's JSON diagnostic: JSON has no NaN or infinity, so the engine writes
    those as the strings "nan", "inf", "-inf"."""
    return float(x) if isinstance(x, str) else x


def engine_diagnostic(text: str) -> dict:
    """The JSON object that ends chute's stderr after exit 2, 3 or 4 (docs/engine.md,
    "Diagnostics"): the last non-empty line of the log. Raises ValueError if that line is not
    one."""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise ValueError("the log is empty: no JSON diagnostic from chute")
    try:
        diag = json.loads(lines[-1])
    except json.JSONDecodeError as e:
        raise ValueError(f"the log's last line is not chute's JSON diagnostic ({e}): {lines[-1][:200]!r}")
    if not isinstance(diag, dict) or not {"exit_code", "kind", "message"} <= diag.keys():
        raise ValueError(f"the log's last line is not chute's JSON diagnostic: {lines[-1][:200]!r}")
    return diag


def parse_diagnostic(text: str) -> dict:
    """The engine's numerical-failure diagnostic (exit code 4) as outcome.json records it: kind
    (overlap, not-finite, left-box, outside-walls), step, t_s, particle, partner ('particle J',
    'the lo wall', 'the hi wall', 'a wall'), partner_particle, overlap_d and bound_d (overlaps,
    in units of d), position_m, z_m (the height between the walls) and velocity_m_s where the
    engine gives them, and the message itself. Raises ValueError if the log does not end in a
    numerical-failure diagnostic."""
    diag = engine_diagnostic(text)
    if diag["exit_code"] != UNRESOLVED_EXIT or diag["kind"] not in GUARD_KINDS:
        raise ValueError(f"chute's diagnostic is exit code {diag['exit_code']} ({diag['kind']}), "
                         f"not a numerical failure: {diag['message'][:200]}")
    out = {"message": diag["message"]}
    if diag.get("step") is not None:
        out.update(step=diag["step"], t_s=_number(diag["time"]), particle=diag["particle"])
    out["kind"] = diag["kind"]
    if diag["kind"] == "overlap" and diag.get("step") is not None:
        partner = diag.get("partner")
        out["partner"] = f"particle {partner}" if isinstance(partner, int) else _WALL_PARTNER[partner]
        out.update(overlap_d=_number(diag["overlap_d"]), bound_d=_number(diag["bound_d"]))
        if isinstance(partner, int):
            out["partner_particle"] = partner
    if diag.get("position") is not None:
        out["position_m"] = [_number(x) for x in diag["position"]]
        out["z_m"] = out["position_m"][2]
    if diag.get("velocity") is not None:
        out["velocity_m_s"] = [_number(x) for x in diag["velocity"]]
    return out


def place_text(diag: dict, lz: float | None = None, d: float | None = None) -> str:
    """Where the guard stopped the run, in words: 'particle 12 against the lo wall at z = 0.8 d'."""
    parts = [f"particle {diag['particle']}" if "particle" in diag else "unknown particle"]
    if diag.get("partner"):
        parts.append(f"against {diag['partner']}")
    if "z_m" in diag:
        z = diag["z_m"]
        if d:
            near = min(z, (lz - z) if lz else z)
            side = "lo" if not lz or z <= lz / 2 else "hi"
            parts.append(f"at z = {z * 1000:.3g} mm ({near / d:.2g} d from the {side} wall)")
        else:
            parts.append(f"at z = {z * 1000:.3g} mm")
    return " ".join(parts)


def record(rc: int, log: str, out: str, walls: str, phi, seed, h5: str | None = None, source: str | None = None) -> dict:
    """outcome.json of one simulate job; returns it. Raises SystemExit(rc) for an exit code that is
    neither 0 nor 4, so that the job fails as before."""
    where = cwflow.run_label(walls, phi, seed)
    run = {"walls": walls, "phi": float(phi), "seed": int(seed)}
    rec = {"format": FORMAT, "run": run, "exit_code": rc, "log": log, "recorded": cwflow.now_iso()}
    if source:
        rec["source"] = cwflow.file_record(source)
    if rc == 0:
        if not h5 or not os.path.exists(h5):
            print(f"simulate FAILED for run {where}: chute exited 0 but left no {h5}", file=sys.stderr)
            raise SystemExit(1)
        rec.update(outcome=COMPLETED, run_h5=cwflow.file_record(h5))
    elif rc == UNRESOLVED_EXIT:
        if h5 and os.path.exists(h5):  # chute never writes run.h5 for a stopped run; make sure
            print(f"simulate FAILED for run {where}: chute exit code 4 but {h5} exists", file=sys.stderr)
            raise SystemExit(1)
        with open(log, errors="replace") as f:
            text = f.read()
        try:
            diag = parse_diagnostic(text)
        except ValueError as e:
            print(f"simulate FAILED for run {where}: chute exit code 4 and {log}: {e}", file=sys.stderr)
            raise SystemExit(rc)
        rec.update(outcome=UNRESOLVED, diagnostic=diag)
    else:
        raise SystemExit(rc)
    cwflow.write_json_atomic(out, rec)
    return rec


def not_run(out: str, walls: str, phi, seed, source_outcome: str) -> dict:
    """outcome.json of a branch link that cannot start: its source has no final state."""
    src = read(source_outcome)
    rec = {"format": FORMAT, "run": {"walls": walls, "phi": float(phi), "seed": int(seed)}, "outcome": NOT_RUN,
           "regime": "not run", "reason": f"its source {os.path.dirname(source_outcome)} is {src['outcome']}: no final state to start from",
           "source_outcome": cwflow.file_record(source_outcome), "recorded": cwflow.now_iso()}
    cwflow.write_json_atomic(out, rec)
    return rec


def read(path) -> dict:
    """outcome.json, checked: its format and outcome must be known."""
    with open(path) as f:
        rec = json.load(f)
    if rec.get("format") != FORMAT or rec.get("outcome") not in (COMPLETED, UNRESOLVED, NOT_RUN):
        raise ValueError(f"{path}: not a {FORMAT} record with outcome {COMPLETED}, {UNRESOLVED} or {NOT_RUN}")
    return rec


def unresolved_record(outcome_path: str, config_path: str, out: str) -> dict:
    """unresolved.json, read by the tables in place of metrics.json: the keys of metrics.json
    that an unresolved run has (walls as the run's wall class is unknown without run.h5: its label),
    regime `unresolved`, and the diagnostic's time, overlap and place."""
    import yaml

    rec = read(outcome_path)
    if rec["outcome"] != UNRESOLVED:
        raise ValueError(f"{outcome_path}: outcome is {rec['outcome']}, not {UNRESOLVED}")
    with open(config_path) as f:
        cfg = yaml.safe_load(f)
    diag = rec["diagnostic"]
    lz = float(cfg.get("box", {}).get("lz", 0.05))
    d = float(cfg.get("particles", {}).get("diameter", 0.002))
    res = {
        "format": "chutewave-unresolved/1", **rec["run"], "regime": UNRESOLVED,
        "t_stop_s": diag.get("t_s"), "step": diag.get("step"), "failure": diag.get("kind"),
        "overlap_d": diag.get("overlap_d"), "bound_d": diag.get("bound_d"), "particle": diag.get("particle"),
        "partner": diag.get("partner"), "position_m": diag.get("position_m"), "z_m": diag.get("z_m"),
        "velocity_m_s": diag.get("velocity_m_s"), "place": place_text(diag, lz, d), "message": diag.get("message"),
        "dt": cfg.get("time", {}).get("dt"), "t_end": cfg.get("time", {}).get("t_end"),
        "outcome": cwflow.file_record(outcome_path), "config": cwflow.file_record(config_path),
    }
    cwflow.write_json_atomic(out, res)
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    for k in ("--rc", "--log", "--out", "--walls", "--phi", "--seed"):
        r.add_argument(k, required=True)
    r.add_argument("--h5")
    r.add_argument("--source")
    n = sub.add_parser("not-run")
    for k in ("--out", "--walls", "--phi", "--seed", "--source-outcome"):
        n.add_argument(k, required=True)
    a = ap.parse_args(argv)
    if a.cmd == "not-run":
        not_run(a.out, a.walls, a.phi, a.seed, a.source_outcome)
    else:
        record(int(a.rc), a.log, a.out, a.walls, a.phi, a.seed, h5=a.h5, source=a.source)
    return 0
