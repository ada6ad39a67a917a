#!/usr/bin/python3
"""The time step the contact allows (issue 36, item 1): reference states run again from one state
at several dt, each judged by the study's own estimators, and every statistic compared with the
smallest dt's within the 95 % interval of their difference.

Each state is a run file (a link's or a cold release's run.h5, or a checkpoint): its last state is
the start of every run (`particles.initial`, optionally thinned to `phi`), its config the run's own
(or a run config, CONFIG.yaml: a cold release from its seed at every dt), with `time.dt` and `t_end` replaced, no settle rule, `sample_every` 1 ms (every dt of the grid
divides it). Each run is then analysed by `chute-analyze spectrum` and `classify` with the
thresholds of params/quick.yaml, so that its metrics.json carries the estimates with intervals
that the study decides from (docs/analysis.md). Runs are skipped when their metrics.json exists, so
the command resumes; two run at a time (one thread each). `%SEED` makes a replicate: the run
config's seed, a different thinning and a 0.01 m/s random kick, so the same state at each dt is
another realisation (a single trajectory per dt compares two noisy numbers).

usage: /usr/bin/python3 bench/dt_convergence.py OUT_DIR --state NAME=RUN.h5[@PHI][%SEED]:SECONDS | NAME=CONFIG.yaml:SECONDS ...
                                                [--dt 1 2 4 5] [--jobs 2] [--table-only] [--pool NAME=S1,S2]
Prints the table (Markdown) and writes OUT_DIR/table.md and OUT_DIR/table.json."""

import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys

import h5py
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BIN = os.path.join(ROOT, "build", "bin")
# the statistics compared, with their names in metrics.json's estimates
OBSERVABLES = [("mean_vy", "<v_y> (m/s)"), ("accel_g", "accel. (g)"), ("amplitude_d", "A/d"),
               ("scaled_frequency", "f sqrt(d/g)"), ("temperature_lo", "T_lo (m²/s²)"),
               ("temperature_hi", "T_hi (m²/s²)")]


def parse_state(text: str) -> dict:
    name, rest = text.split("=", 1)
    path, seconds = rest.rsplit(":", 1)
    phi = seed = None
    if "%" in path:
        path, seed_text = path.rsplit("%", 1)
        seed = int(seed_text)
    if "@" in path:
        path, phi_text = path.rsplit("@", 1)
        phi = float(phi_text)
    return {"name": name, "file": os.path.abspath(path), "phi": phi, "seed": seed, "seconds": float(seconds)}


def run_config(state: dict, dt_us: float) -> dict:
    if state["file"].endswith(".yaml"):
        # a run config: a cold release from its own seed at every dt
        with open(state["file"]) as f:
            cfg = yaml.safe_load(f)
    else:
        with h5py.File(state["file"]) as f:
            cfg = yaml.safe_load(f.attrs["config_yaml"])
        initial = {"file": state["file"]}
        if state["phi"] is not None:
            initial["phi"] = state["phi"]
        if state.get("seed") is not None:
            # a replicate: another thinning, and velocities kicked by 0.01 m/s (the cold
            # release's speed), so that the trajectory is another realisation of the state
            cfg["seed"] = state["seed"]
            initial["perturb"] = 0.01
        # the particles are the file's: a cold release's phi and release speed do not apply
        for key in ("phi", "release_speed"):
            cfg["particles"].pop(key, None)
        cfg["particles"]["initial"] = initial
    return benchlib.study_run_at(cfg, dt_us, state["seconds"])


def analysis_config(path: str) -> None:
    with open(os.path.join(ROOT, "params", "quick.yaml")) as f:
        analysis = yaml.safe_load(f).get("analysis", {})
    with open(path, "w") as f:
        yaml.safe_dump({"analysis": analysis}, f)


def run_one(out_dir: str, state: dict, dt_us: float) -> str:
    d = os.path.join(out_dir, state["name"], f"dt{dt_us:g}us")
    metrics = os.path.join(d, "metrics.json")
    if os.path.exists(metrics):
        return metrics
    os.makedirs(d, exist_ok=True)
    cfg_path = os.path.join(d, "config.yaml")
    with open(cfg_path, "w") as f:
        yaml.safe_dump(run_config(state, dt_us), f, sort_keys=False)
    run_h5 = os.path.join(d, "run.h5")
    wall = benchlib.run_chute_resumable(os.path.join(BIN, "chute"), cfg_path, run_h5, os.path.join(d, "chute.log"))
    acfg = os.path.join(d, "analysis.yaml")
    analysis_config(acfg)
    spectrum = os.path.join(d, "spectrum.h5")
    subprocess.run([os.path.join(BIN, "chute-analyze"), "spectrum", run_h5, "--out", spectrum, "--config", acfg],
                   check=True, stdout=subprocess.DEVNULL)
    tmp = metrics + ".part"
    subprocess.run([os.path.join(BIN, "chute-analyze"), "classify", run_h5, spectrum, "--out", tmp, "--config", acfg],
                   check=True, stdout=subprocess.DEVNULL)
    with open(tmp) as f:
        rec = json.load(f)
    rec["dt_study"] = {"wall_s": wall, "dt_us": dt_us, "state": state}
    with open(tmp, "w") as f:
        json.dump(rec, f, indent=1)
    os.replace(tmp, metrics)
    print(f"{state['name']} dt = {dt_us:g} us: {rec['regime']} (decided {rec['decided']}), {wall:.0f} s",
          flush=True)
    return metrics


def compare(rec: dict, ref: dict, key: str) -> dict:
    """x and its 95 % half-width; whether it agrees with the reference: |x - x_ref| within the
    95 % interval of the difference, sqrt(hw^2 + hw_ref^2) (independent runs after their first
    correlation time; both intervals allow for autocorrelation)."""
    e, r = rec["estimates"].get(key), ref["estimates"].get(key)
    if not e or e.get("value") is None or e.get("half_width") is None or not math.isfinite(e["half_width"]):
        return {"value": None}
    out = {"value": e["value"], "half_width": e["half_width"], "enough": e.get("enough", False)}
    if r and r.get("value") is not None and r.get("half_width") is not None and math.isfinite(r["half_width"]):
        diff = e["value"] - r["value"]
        allowed = math.hypot(e["half_width"], r["half_width"])
        out.update(diff=diff, allowed=allowed, agrees=abs(diff) <= allowed)
    return out


def cell(c: dict) -> str:
    if c.get("value") is None:
        return "–"
    text = f"{c['value']:.3g} ± {c['half_width']:.2g}"
    if c.get("agrees") is False:
        text += " **≠**"
    return text


def table(out_dir: str, states: list[dict], dts: list[float]) -> tuple[str, list[dict]]:
    rows, lines = [], []
    lines.append("| state | dt (µs) | regime | decided | " + " | ".join(n for _, n in OBSERVABLES) +
                 " | sim. s | wall s |")
    lines.append("|" + "---|" * (len(OBSERVABLES) + 6))
    for s in states:
        ref_path = os.path.join(out_dir, s["name"], f"dt{min(dts):g}us", "metrics.json")
        if not os.path.exists(ref_path):
            continue
        with open(ref_path) as f:
            ref = json.load(f)
        for dt in sorted(dts):
            p = os.path.join(out_dir, s["name"], f"dt{dt:g}us", "metrics.json")
            if not os.path.exists(p):
                continue
            with open(p) as f:
                rec = json.load(f)
            cells = {k: compare(rec, ref, k) for k, _ in OBSERVABLES}
            row = {"state": s["name"], "dt_us": dt, "regime": rec["regime"], "decided": rec["decided"],
                   # a regime is compared where both runs decided it: an open one is a best guess
                   "same_regime": (rec["regime"] == ref["regime"]) if rec["decided"] and ref["decided"] else None,
                   "prominence": rec.get("prominence"), "t_eq_s": rec.get("t_eq_s"),
                   "t_end_s": rec.get("t_end_s"), "wall_s": rec["dt_study"]["wall_s"], "cells": cells}
            row["agrees"] = row["same_regime"] is not False and all(c.get("agrees", True) for c in cells.values())
            rows.append(row)
            regime = rec["regime"] + (" **≠**" if row["same_regime"] is False else "")
            open_text = "yes" if rec["decided"] else "no: " + ", ".join(rec.get("open", []))
            lines.append(f"| {s['name']} | {dt:g} | {regime} | {open_text} | " +
                         " | ".join(cell(cells[k]) for k, _ in OBSERVABLES) +
                         f" | {rec.get('t_end_s', 0):g} | {row['wall_s']:.0f} |")
    return "\n".join(lines), rows


def pooled(rows: list[dict], pools: list[str], dts: list[float]) -> str:
    """Realisations of one state pooled at each dt: the mean of their values, its 95 % half-width
    sqrt(sum hw^2) / n, compared with the smallest dt's pool as a single run is."""
    lines = ["| pool | dt (µs) | " + " | ".join(n for _, n in OBSERVABLES) + " |",
             "|" + "---|" * (len(OBSERVABLES) + 2)]
    for spec in pools:
        name, members = spec.split("=", 1)
        names = members.split(",")
        pool = {}
        for dt in sorted(dts):
            got = [r for r in rows if r["dt_us"] == dt and r["state"] in names]
            if len(got) != len(names):
                continue
            pool[dt] = {}
            for k, _ in OBSERVABLES:
                cs = [r["cells"][k] for r in got]
                if any(c.get("value") is None for c in cs):
                    pool[dt][k] = {"value": None}
                    continue
                pool[dt][k] = {"value": sum(c["value"] for c in cs) / len(cs),
                               "half_width": math.sqrt(sum(c["half_width"] ** 2 for c in cs)) / len(cs)}
        if not pool:
            continue
        ref = pool[min(pool)]
        for dt, cells in pool.items():
            for k, c in cells.items():
                r = ref[k]
                if c.get("value") is not None and r.get("value") is not None:
                    c["agrees"] = abs(c["value"] - r["value"]) <= math.hypot(c["half_width"], r["half_width"])
            lines.append(f"| {name} | {dt:g} | " + " | ".join(cell(cells[k]) for k, _ in OBSERVABLES) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--state", action="append", required=True, type=parse_state,
                    help="NAME=RUN.h5[@PHI][%%SEED]:SECONDS or NAME=CONFIG.yaml:SECONDS")
    ap.add_argument("--dt", type=float, nargs="+", default=[1.0, 2.0, 4.0, 5.0], help="time steps, µs")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--table-only", action="store_true")
    ap.add_argument("--pool", action="append", default=[], help="NAME=STATE1,STATE2: realisations pooled")
    a = ap.parse_args()
    for dt in a.dt:
        if abs(1000.0 / dt - round(1000.0 / dt)) > 1e-9:
            sys.exit(f"--dt {dt:g}: sample_every = 1 ms must be a whole number of steps (1, 2, 2.5, 4, 5 µs, ...)")
    for s in a.state:
        if not os.path.exists(s["file"]):
            sys.exit(f"--state {s['name']}: {s['file']} does not exist")
    if not a.table_only:
        # longest first, so that the two workers finish together
        jobs = sorted(((s, dt) for s in a.state for dt in a.dt), key=lambda j: -j[0]["seconds"] / j[1])
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            futures = [pool.submit(run_one, a.out_dir, s, dt) for s, dt in jobs]
            for fut in futures:
                fut.result()
    text, rows = table(a.out_dir, a.state, a.dt)
    with open(os.path.join(a.out_dir, "table.md"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(a.out_dir, "table.json"), "w") as f:
        json.dump(rows, f, indent=1)
    if a.pool:
        pool_text = pooled(rows, a.pool, a.dt)
        text += "\n\nPooled realisations:\n\n" + pool_text
        with open(os.path.join(a.out_dir, "table.md"), "w") as f:
            f.write(text + "\n")
    print(text)
    for dt in sorted(a.dt):
        bad = [r["state"] for r in rows if r["dt_us"] == dt and not r["agrees"]]
        print(f"dt = {dt:g} us: " + ("every state agrees with the smallest dt" if not bad else
                                     "differs in " + ", ".join(bad)))


if __name__ == "__main__":
    main()
