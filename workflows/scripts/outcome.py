"""A run's outcome (issue 21, item 6). chute's exit code 0 is a completed run (run.h5); exit code
4 is a run the engine's numerical guard stopped (a NaN, an overlap beyond its bound, a particle
through a wall): it met an impact faster than the contact law resolves at the run's dt. That is a
result of the study, not a broken one, so the simulate job records it as the outcome `unresolved`
with the time, overlap and place parsed from the engine's diagnostic, and succeeds; any other
exit code still fails the job.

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
import re
import sys

import cwflow

FORMAT = "chutewave-outcome/1"
COMPLETED, UNRESOLVED = "completed", "unresolved"
# a branch link whose source is unresolved or not run has no initial state: it is not simulated
NOT_RUN = "not-run"
UNRESOLVED_EXIT = 4  # design §3: numerical failure with a diagnostic
_NUM = r"[-+0-9.eE]+|nan|-?inf"
_WHERE = re.compile(r"at step (\d+) \(t = (" + _NUM + r") s\), particle (\d+): (.*)")
_OVERLAP = re.compile(r"overlap with (particle (\d+)|the lo wall|the hi wall|a wall) is (" + _NUM +
                      r") d, beyond the bound (" + _NUM + r") d")
_VEC = r"\((" + _NUM + r"), (" + _NUM + r"), (" + _NUM + r")\)"
_POSITION = re.compile(r"position " + _VEC + " m")
_VELOCITY = re.compile(r"velocity " + _VEC + " m/s")


def _float(x: str) -> float:
    return float(x)


def parse_diagnostic(text: str) -> dict:
    """The engine's numerical-failure diagnostic (the line after `chute: numerical failure: `,
    engine/integrator/simulation.cpp) as fields: kind (overlap, not-finite, left-box,
    outside-walls), step, t_s, particle, partner ('particle J', 'the lo wall', ...), overlap_d and
    bound_d (overlaps, in units of d), position_m and velocity_m_s where the engine gives them
    (z_m: the height between the walls), and the message itself. Raises ValueError if the text
    holds no diagnostic."""
    line = next((ln.split("chute: numerical failure: ", 1)[1] for ln in text.splitlines()
                 if "chute: numerical failure: " in ln), None)
    if line is None:
        raise ValueError("no 'chute: numerical failure:' line in the log")
    out = {"message": line.strip()}
    m = _WHERE.search(line)
    if not m:
        out["kind"] = "unknown"
        return out
    out.update(step=int(m.group(1)), t_s=_float(m.group(2)), particle=int(m.group(3)))
    rest = m.group(4)
    ov = _OVERLAP.search(rest)
    if ov:
        out.update(kind="overlap", partner=ov.group(1), overlap_d=_float(ov.group(3)), bound_d=_float(ov.group(4)))
        if ov.group(2) is not None:
            out["partner_particle"] = int(ov.group(2))
    elif "not finite" in rest and "initial position" not in rest:
        out["kind"] = "not-finite"
    elif "left the box" in rest:
        out["kind"] = "left-box"
    elif "outside the walls" in rest:
        out["kind"] = "outside-walls"
    else:
        out["kind"] = "unknown"
    pos = _POSITION.search(rest)
    if pos:
        out["position_m"] = [_float(x) for x in pos.groups()]
        out["z_m"] = out["position_m"][2]
    vel = _VELOCITY.search(rest)
    if vel:
        out["velocity_m_s"] = [_float(x) for x in vel.groups()]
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


if __name__ == "__main__":
    if "snakemake" in globals():
        sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
        unresolved_record(sm.input.outcome, sm.input.config, sm.output[0])
    else:
        sys.exit(main())
