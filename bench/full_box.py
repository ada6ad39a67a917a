#!/usr/bin/env python3
"""The full box by replication (issue 21, item 5).

A cold-released full box (50 x 50 mm) falls freely for seconds before it engages the walls, if it
does, and then strikes them at tens of m/s. A developed thin-box wave tiled across the periodic
directions is a full-box state that skips that free fall. This driver takes a thin-box run that
has developed its wave, and for a target solid fraction:

1. thins its final state to `--phi` and runs it in the thin box for `--t-link` s (a branch link:
   the wave settles at the new phi);
2. runs that link's final state on for `--t-run` s in the thin box (the reference), and
3. tiles the same state `--tile NX NY` times, perturbs it by `--perturb` m/s and runs the full box
   for `--t-run` s.

Runs 2 and 3 write dense snapshots over their last `--window` s, so that bench/slab_modes.py can
tell one coherent mode across the width from a wave that breaks up. Each run is judged by the
same chute-analyze (spectrum, classify) with `analysis.skip` = `--skip`. Prints one table row per
run and writes DIR/summary.json.

usage: full_box.py --source THIN.h5 --phi 0.52 --out DIR [--tile 5 2] [--t-link 2] [--t-run 3]
                   [--skip 1] [--perturb 0.05] [--seed 1] [--threads 2] [--dt 2e-6]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

BENCH = Path(__file__).resolve().parent
sys.path.insert(0, str(BENCH))

import benchlib  # noqa: E402
import slab_modes  # noqa: E402


def source_info(h5):
    import h5py

    with h5py.File(h5, "r") as f:
        return {"box": [float(x) for x in f.attrs["box"]], "wall_lo": str(f.attrs["wall_lo"]),
                "wall_hi": str(f.attrs["wall_hi"]), "dt": float(f.attrs["dt"]), "d": float(f.attrs["d"])}


def config(*, seed, box, walls, initial, dt, t_end, snapshots):
    init = ", ".join(f"{k}: {json.dumps(v)}" for k, v in initial.items())
    return (f"seed: {seed}\n"
            f"box: {{lx: {box[0]!r}, ly: {box[1]!r}, lz: {box[2]!r}}}\n"
            f"walls: {{lo: {walls[0]}, hi: {walls[1]}}}\n"
            f"particles: {{initial: {{{init}}}}}\n"
            f"time: {{dt: {dt!r}, t_end: {t_end!r}}}\n"
            f"output: {{sample_every: 1.0e-3, profile_bins: 25, profile_every: 0.1, "
            f"snapshots: [{', '.join(repr(round(s, 6)) for s in snapshots)}], checkpoint_every: 600}}\n")


def dense(t_end, window, every):
    n = int(round(window / every))
    return [0.0] + [t_end - window + k * every for k in range(n + 1)]


def run(chute, cfg_text, path, threads):
    cfg = path.with_suffix(".yaml")
    cfg.write_text(cfg_text)
    if path.exists():
        print(f"{path}: exists, not rerun", flush=True)
        return {"wall_s": None, "cpu_s": None}
    # --resume: a run stopped by a signal goes on from its checkpoint (none: from the start)
    res = benchlib.run_timed([str(chute), "run", str(cfg), "--out", str(path), "--threads", str(threads), "--resume"])
    path.with_suffix(".log").write_text(res["stdout"] + res["stderr"])
    if res["rc"] != 0:
        raise benchlib.BenchError(f"{path}: chute exited {res['rc']}: {res['stderr'][-1500:]}")
    print(f"{path}: {res['wall_s']:.0f} s wall, {res['cpu_s']:.0f} s CPU", flush=True)
    return {"wall_s": res["wall_s"], "cpu_s": res["cpu_s"]}


def analyse(analyze, h5, skip):
    study = h5.with_suffix(".analysis.yaml")
    study.write_text(f"analysis:\n  skip: {skip!r}\n")
    spec, metrics = h5.with_suffix(".spectrum.h5"), h5.with_suffix(".metrics.json")
    for cmd in ([str(analyze), "spectrum", str(h5), "--out", str(spec), "--config", str(study)],
                [str(analyze), "classify", str(h5), str(spec), "--out", str(metrics), "--config", str(study)]):
        res = benchlib.run_timed(cmd)
        if res["rc"] != 0:
            raise benchlib.BenchError(f"{' '.join(cmd)} failed ({res['rc']}): {res['stderr'][-1500:]}")
    return json.loads(metrics.read_text())


def n_particles(h5):
    import h5py

    with h5py.File(h5, "r") as f:
        return int(f.attrs["n_particles"]), float(f.attrs["phi_actual"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", type=Path, required=True, help="thin-box run with a developed wave")
    ap.add_argument("--phi", type=float, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--tile", type=int, nargs=2, default=[5, 2])
    ap.add_argument("--t-link", type=float, default=2.0)
    ap.add_argument("--t-run", type=float, default=3.0)
    ap.add_argument("--skip", type=float, default=1.0)
    ap.add_argument("--window", type=float, default=0.6, help="dense snapshots over the last WINDOW s")
    ap.add_argument("--every", type=float, default=0.004, help="dense snapshot spacing (s)")
    ap.add_argument("--perturb", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--dt", type=float, default=None, help="default: the source's")
    ap.add_argument("--chute", type=Path, default=BENCH.parent / "build" / "bin" / "chute")
    ap.add_argument("--analyze", type=Path, default=BENCH.parent / "build" / "bin" / "chute-analyze")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    src = source_info(a.source)
    dt = a.dt or src["dt"]
    walls = (src["wall_lo"], src["wall_hi"])
    box = src["box"]
    full_box = [box[0] * a.tile[0], box[1] * a.tile[1], box[2]]
    tag = f"phi{a.phi:.2f}"
    link = a.out / f"thin-link-{tag}.h5"
    thin = a.out / f"thin-{tag}.h5"
    full = a.out / f"full-{tag}.h5"
    costs = {}
    costs["link"] = run(a.chute, config(seed=a.seed, box=box, walls=walls, dt=dt, t_end=a.t_link,
                                        initial={"file": str(a.source.resolve()), "phi": a.phi},
                                        snapshots=[0.0, a.t_link]), link, a.threads)
    snaps = dense(a.t_run, a.window, a.every)
    costs["thin"] = run(a.chute, config(seed=a.seed, box=box, walls=walls, dt=dt, t_end=a.t_run,
                                        initial={"file": str(link.resolve())}, snapshots=snaps), thin, a.threads)
    costs["full"] = run(a.chute, config(seed=a.seed, box=full_box, walls=walls, dt=dt, t_end=a.t_run,
                                        initial={"file": str(link.resolve()), "replicate": a.tile,
                                                 "perturb": a.perturb}, snapshots=snaps), full, a.threads)
    rows = []
    for name, h5 in (("thin link", link), ("thin", thin), ("full", full)):
        m = analyse(a.analyze, h5, a.skip if name != "thin link" else min(a.skip, a.t_link / 2))
        n, phi = n_particles(h5)
        key = name.split()[-1] if name != "thin link" else "link"
        rows.append({"run": name, "file": str(h5), "n": n, "phi": phi, "regime": m["regime"],
                     "frequency_hz": m.get("frequency_hz"), "scaled_frequency": m.get("scaled_frequency"),
                     "amplitude_over_d": (m.get("amplitude_m") or 0.0) / src["d"],
                     "mean_vy_final": m.get("mean_vy_final"), "temperature_lo_final": m.get("temperature_lo_final"),
                     "temperature_hi_final": m.get("temperature_hi_final"), **costs[key]})
    slabs = {ax: slab_modes.analyse(full, ax, a.tile[0] if ax == "x" else 5, a.t_run - a.window)
             for ax in ("x", "y")}
    slabs["thin-y"] = slab_modes.analyse(thin, "y", 5, a.t_run - a.window)
    summary = {"source": str(a.source), "phi": a.phi, "tile": a.tile, "perturb": a.perturb, "dt": dt,
               "rows": rows, "slabs": {k: {kk: v[kk] for kk in ("frequency_hz", "whole_std_over_d", "rows")}
                                       for k, v in slabs.items()},
               "finished": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
    (a.out / f"summary-{tag}.json").write_text(json.dumps(summary, indent=1))
    print("| run | N | phi | regime | f (Hz) | f sqrt(d/g) | A/d | v_y (m/s) | T_lo, T_hi (m^2/s^2) | wall s |")
    for r in rows:
        f = lambda v, p=3: "-" if v is None else f"{v:.{p}f}"  # noqa: E731
        print(f"| {r['run']} | {r['n']} | {r['phi']:.4f} | {r['regime']} | {f(r['frequency_hz'], 2)} | "
              f"{f(r['scaled_frequency'])} | {r['amplitude_over_d']:.2f} | {f(r['mean_vy_final'], 1)} | "
              f"{f(r['temperature_lo_final'])}, {f(r['temperature_hi_final'])} | {f(r['wall_s'], 0)} |")
    for k, v in slabs.items():
        ph = [np.degrees(r["phase_rad"]) for r in v["rows"]]
        am = [r["amplitude_ratio"] for r in v["rows"]]
        co = [r["correlation"] for r in v["rows"]]
        print(f"{k}-slabs: f {v['frequency_hz']:.2f} Hz; phase {min(ph):+.0f}..{max(ph):+.0f} deg; amplitude x"
              f"{min(am):.2f}..{max(am):.2f}; correlation {min(co):+.2f}..{max(co):+.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
