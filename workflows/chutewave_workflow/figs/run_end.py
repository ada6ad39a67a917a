"""When a run ended, and which of the times a figure needs lie past that end (issue 28).

With time.settle a run ends when its state has settled, which may be before or after its config's
t_end (a packing jammed in two consecutive windows stops at once), and the engine writes no
snapshot and no window profile asked for past its actual end. A figure that needed them is still
made: it compares the times it needs with the run's end and says which are missing and when the
run ended (`missing_record`, recorded in the figure's provenance; the report's caption turns it
into words with figs.drawn.missing_text)."""


import json

import yaml

from chutewave_workflow import cwflow

# A snapshot is written at its step, rounded to time.dt; a time within this of the end is not past it.
_REL_TOL = 1e-9


def run_end(h5: str) -> float:
    """The time (s) the run ended: its settle record's t_end_s where the run has one, else the last
    /series row (recorded at the last step)."""
    import h5py

    settle = cwflow.h5_root_attrs(h5).get("settle")
    if settle:
        rec = json.loads(settle)
        if rec.get("t_end_s") is not None:
            return float(rec["t_end_s"])
    with h5py.File(h5, "r") as f:
        t = f["series"]["t"]
        return float(t[-1]) if len(t) else 0.0


def run_config(h5: str) -> dict:
    """The run's config (run.h5's config_yaml attribute) as a mapping; {} where it holds none."""
    cfg = yaml.safe_load(cwflow.h5_root_attrs(h5).get("config_yaml") or "") or {}
    return cfg if isinstance(cfg, dict) else {}


def asked_snapshots(h5: str) -> list[float] | None:
    """The snapshot times the run's config asked for (output.snapshots; the engine's default
    [0, t_end/2, t_end] without a list); None where the config says neither."""
    cfg = run_config(h5)
    out = cfg.get("output") or {}
    if out.get("snapshots") is not None:
        return [float(t) for t in out["snapshots"]]
    t_end = (cfg.get("time") or {}).get("t_end")
    return None if t_end is None else [0.0, 0.5 * float(t_end), float(t_end)]


def asked_profile_window(h5: str) -> tuple[float, float] | None:
    """[t0, t1] of output.profile_window in the run's config; None where it asks for none."""
    w = (run_config(h5).get("output") or {}).get("profile_window")
    return None if w is None else (float(w[0]), float(w[1]))


def asked_window_times(h5: str) -> list[float]:
    """The times of the instantaneous profiles output.profile_window asks for: every
    output.profile_window_every (the engine's default 1 ms) from t0 to t1; [] without a window."""
    w = asked_profile_window(h5)
    if w is None:
        return []
    every = float((run_config(h5).get("output") or {}).get("profile_window_every", 1.0e-3))
    n = int(round((w[1] - w[0]) / every))
    return [w[0] + k * every for k in range(n + 1)]


def past_end(times, t_end: float) -> list[float]:
    """Those of `times` later than the run's end."""
    return [float(t) for t in times if float(t) > float(t_end) * (1 + _REL_TOL) + 1e-12]


def missing_record(what: str, times, t_end: float) -> dict | None:
    """The provenance entry of a figure that needed `what` at `times` (s) the run did not reach:
    {"what", "times_s", "t_end_s"}; None where every time lies within the run."""
    gone = past_end(times, t_end)
    return {"what": what, "times_s": gone, "t_end_s": float(t_end)} if gone else None


def times_text(times) -> str:
    """Times in words, a long list as its range and count."""
    ts = sorted(float(t) for t in times)
    if len(ts) <= 4:
        return "t = " + ", ".join(f"{t:.4g}" for t in ts) + " s"
    return f"t = {ts[0]:.4g}–{ts[-1]:.4g} s ({len(ts)} times)"


def missing_sentence(rec: dict) -> str:
    """The sentence a figure's panel and caption give for a missing_record."""
    return (f"{rec['what'][:1].upper()}{rec['what'][1:]} at {times_text(rec['times_s'])} not recorded: the run ended at t = {rec['t_end_s']:.4g} s, "
            f"before {'it' if len(rec['times_s']) == 1 else 'them'}.")

