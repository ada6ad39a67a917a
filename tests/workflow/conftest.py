"""Fixtures of the workflow tests: paths into the repository and synthetic run files in the
formats of docs/design.md §3 (run.h5) and §4 (metrics.json), with known contents, for the unit tests
of the figure, table, report and archive scripts."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "workflows" / "scripts"  # the rules' entry points
PACKAGE = REPO / "workflows" / "chutewave_workflow"
sys.path.insert(0, str(PACKAGE.parent))  # the package's parent, not SCRIPTS: no bare module names

WALL_KIND = {"FR": "flat-rough", "BS": "bumpy-smooth"}


def write_run_h5(path, walls="FR-BS", phi=0.35, seed=1, t_end=2.0, dt_sample=1e-3, freq=3.0, amp=2e-3,
                 decay=0.0, vy_final=-1.5, t_lo=0.5, t_hi=20.0, n=40, box=(0.012, 0.012, 0.012), d=0.002):
    """A run file whose z_COM oscillates at `freq` Hz with amplitude `amp` (m), decaying at rate
    `decay` (1/s), near-wall temperatures settling at t_lo and t_hi."""
    import h5py

    lo, hi = (WALL_KIND[c] for c in walls.split("-"))
    t = np.arange(0.0, t_end + dt_sample / 2, dt_sample)
    s = len(t)
    com = np.zeros((s, 3))
    com[:, 0] = box[0] / 2
    com[:, 1] = box[1] / 2
    com[:, 2] = box[2] / 2 + amp * np.exp(-decay * t) * np.sin(2 * np.pi * freq * t)
    vel = np.zeros((s, 3))
    vel[:, 1] = vy_final * (1 - np.exp(-t / 0.2))
    tlo = t_lo * (1 - np.exp(-t / 0.3))
    thi = t_hi * (1 - np.exp(-t / 0.3))
    config = f"seed: {seed}\nparticles:\n  phi: {phi}\n"
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    with h5py.File(path, "w") as f:
        a = f.attrs
        a["format"] = "chutewave-run/1"
        a["engine_version"] = "0.1.0"
        a["git_commit"] = "0123456789abcdef0123456789abcdef01234567"
        a["created"] = "2026-12-15T00:00:00Z"
        a["host"] = "testhost"
        a["threads"] = np.int64(1)
        a["config_yaml"] = config
        import hashlib

        a["config_sha256"] = hashlib.sha256(config.encode()).hexdigest()
        a["seed"] = np.uint64(seed)
        a["n_particles"] = np.int64(n)
        a["phi_actual"] = float(phi) + 0.001
        a["dt"] = 1e-6
        a["wall_lo"], a["wall_hi"] = lo, hi
        a["box"] = np.array(box, dtype=float)
        a["d"], a["g"] = d, 9.81
        a["compiler"] = "GNU-12.2.0"
        a["compiler_flags"] = "-O3 -DNDEBUG"
        a["started"] = "2026-12-15T00:00:00Z"
        a["finished"] = "2026-12-15T00:00:07Z"
        a["wall_time_s"] = 7.25
        g = f.create_group("series")
        g["t"], g["com"], g["vel"] = t, com, vel
        g["ke"] = 0.5 * vel[:, 1] ** 2
        g["temperature"] = 0.5 * (tlo + thi)
        g["temperature_lo"], g["temperature_hi"] = tlo, thi
        g["wall_force_lo"] = np.zeros((s, 3))
        g["wall_force_hi"] = np.zeros((s, 3))
        g["contacts"] = np.zeros(s, dtype=np.int64)
        g["max_overlap"] = np.zeros(s)
        sn = f.create_group("snapshots")
        for k, ts in enumerate([0.0, 0.1, 0.175, 0.225, 0.25, 0.3, t_end]):
            sg = sn.create_group(str(k))
            sg.attrs["t"] = ts
            sg["position"] = rng.uniform(0, 1, (n, 3)) * np.array(box)
            sg["velocity"] = rng.normal(0, 0.1, (n, 3))
            sg["omega"] = np.zeros((n, 3))
            sg["radius"] = np.full(n, d / 2)
    return path


def estimate(value, se=None, n_eff=100.0, enough=True, t=1.96):
    """One estimate of metrics.json format 2 (/work/spec35.md): value with standard error se and the
    95 % interval value -+ t se (None: the run has no such quantity, every field null)."""
    if value is None:
        return {k: None for k in ("value", "standard_error", "half_width", "lower", "upper", "n", "n_eff", "tau_s",
                                  "enough", "reason")}
    se = 0.0 if se is None else float(se)
    return {"value": float(value), "standard_error": se, "half_width": t * se, "lower": value - t * se,
            "upper": value + t * se, "n": int(4 * n_eff), "n_eff": float(n_eff), "tau_s": 0.01, "enough": bool(enough),
            "reason": None if enough else f"n_eff {n_eff} below analysis.min_n_eff"}


def write_metrics(path, walls, phi, seed, regime, f_hz=None, d=0.002, t_lo=0.5, t_hi=20.0, vy=-1.5, amp=1e-3,
                  version=1, decided=True, open_=(), rel_se=0.05, accel=None, settled=None, estimates=None, **more):
    """metrics.json of one run. version 1: the fields the tables read before issue 35. version 2
    (chutewave-metrics/2): also `decided`, `open`, `t_eq_s`, `span`, `collapsed_share` and every
    quantity as an estimate with standard error rel_se x |value| (accel_g: `accel`, by default 1 for
    an accelerated run and 0 else, with se 0.01); `estimates` replaces single estimates (key ->
    dict, or (value, se)); `more` adds or replaces top-level keys."""
    g = 9.81
    m = {
        "format": "chutewave-metrics/1", "walls": walls, "phi": phi + 0.001, "phi_target": phi, "seed": seed,
        "regime": regime, "frequency_hz": f_hz, "scaled_frequency": None if f_hz is None else f_hz * (d / g) ** 0.5,
        "amplitude_m": amp, "mean_vy_final": vy, "temperature_lo_final": t_lo, "temperature_hi_final": t_hi,
        "window": {"t_start": 0.2, "t_end": 2.0}, "d": d, "g": g,
    }
    if settled is not None:
        m["settled"] = settled
    if version == 2:
        a = (1.0 if regime == "accelerated" else 0.0) if accel is None else float(accel)
        sf = m["scaled_frequency"]
        est = {"accel_g": estimate(a, 0.01), "mean_vy": estimate(vy, rel_se * abs(vy)),
               "speed": estimate(abs(vy) / (g * d) ** 0.5, rel_se * abs(vy) / (g * d) ** 0.5),
               "amplitude_d": estimate(None if amp is None else amp / d, None if amp is None else rel_se * amp / d),
               "amplitude_trend": estimate(0.0, 0.01),
               "frequency_hz": estimate(f_hz, None if f_hz is None else rel_se * f_hz),
               "scaled_frequency": estimate(sf, None if sf is None else rel_se * sf),
               "temperature_lo": estimate(t_lo, rel_se * abs(t_lo)), "temperature_hi": estimate(t_hi, rel_se * abs(t_hi))}
        for k, v in (estimates or {}).items():
            est[k] = v if isinstance(v, dict) else estimate(*v)
        m.update({"format": "chutewave-metrics/2", "decided": bool(decided), "open": [] if decided else list(open_),
                  "t_eq_s": 0.4, "span": {"t_start": 0.4, "t_end": 2.0, "n_samples": 1601}, "estimates": est,
                  "collapsed_share": 0.0 if regime in ("oscillatory", "decaying") else None,
                  "slope_vy_accel": -a * g})
    m.update(more)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(m))
    return m


def write_provenance(path, n=40, phi_actual=0.351, wall_time=7.25, threads=1):
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    rec = {"n_particles": n, "phi_actual": phi_actual, "wall_time_s": wall_time, "threads": threads,
           "run": {"walls": "FR-FR", "phi": phi_actual, "seed": 1}, "engine": {"engine_version": "0.1.0", "git_commit": "0123", "compiler": "GNU", "flags": "-O3"},
           "outputs": [{"path": "run.h5", "sha256": "0" * 64, "bytes": 1}], "config": {"file": {"sha256": "1" * 64}, "resolved_sha256": "2" * 64},
           "host": "testhost", "created": "2026-12-15T00:00:00Z", "started": "2026-12-15T00:00:00Z",
           "finished": "2026-12-15T00:00:07Z"}
    Path(path).write_text(json.dumps(rec))
    return rec


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def pytest_configure(config):
    config.addinivalue_line("markers", "e2e: runs the real workflow (needs the engine to build)")
    os.environ.setdefault("MPLBACKEND", "Agg")
