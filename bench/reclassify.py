#!/usr/bin/env python3
"""Old against new regime of run files: the acceleration test of issue 21, item 3.

Each RUN.h5 is analysed twice, with an old and a new `chute-analyze` (spectrum, then classify,
with the same study config), and one row per run gives both regimes, the old test's value (the
slope of the mean flow velocity over the final window, in g) and the new one's (over the
acceleration window), beside a check of the physics from the run's own wall forces: by momentum
balance M d<v_y>/dt = -M g - (F_lo,y + F_hi,y), where F is the force of the particles on a wall
(docs/design.md §3), the walls carry the share W = -(F_lo,y + F_hi,y) / (M g) of the weight, and the mean
acceleration is (1 - W) g. The recorded forces are single steps 1 ms apart, so 1 - <W> from them
is a sampled estimate of what the velocity integrates over every step.

usage: reclassify.py --old OLD/chute-analyze --new NEW/chute-analyze --config STUDY.yaml
                     [--work DIR] RUN.h5 [RUN.h5 ...]
(prints a Markdown table; the JSON of each classification is kept in --work)"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np


def weight_share(t, fy_lo, fy_hi, mass, g, t_start, t_end):
    """Time average over t_start <= t <= t_end of the share of the weight M g the walls carry,
    from the y components of the force of the particles on each wall (negative when the walls
    hold a flow falling along -y)."""
    t = np.asarray(t, float)
    sel = (t >= t_start - 1e-9) & (t <= t_end + 1e-9)
    if not sel.any():
        raise ValueError(f"no samples between {t_start:g} and {t_end:g} s")
    return float(-(np.asarray(fy_lo, float)[sel] + np.asarray(fy_hi, float)[sel]).mean() / (mass * g))


def run_mass(f):
    """Total particle mass of a run file: rho phi_actual Lx Ly Lz (density from the resolved config,
    design's default 2500 kg/m^3 if it does not name one)."""
    import yaml

    cfg = yaml.safe_load(f.attrs["config_yaml"]) or {}
    rho = float((cfg.get("particles") or {}).get("density", 2500.0))
    box = [float(x) for x in f.attrs["box"]]
    return rho * float(f.attrs["phi_actual"]) * box[0] * box[1] * box[2]


def analyse(tool, run, config, work, tag):
    """Spectrum then classify with one chute-analyze; returns the metrics as a dict."""
    base = os.path.join(work, os.path.basename(os.path.dirname(os.path.abspath(run))) + "-" +
                        os.path.basename(run).removesuffix(".h5") + "-" + tag)
    spec, metrics = base + "-spectrum.h5", base + "-metrics.json"
    for cmd in ([tool, "spectrum", run, "--out", spec, "--config", config],
                [tool, "classify", run, spec, "--out", metrics, "--config", config]):
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    with open(metrics) as fh:
        return json.load(fh)


def row(run, old, new):
    import h5py

    # the span the acceleration was judged over: metrics v2's analysed span (issue 35), or v1's
    # acceleration (or final) window
    acc = new["span"] if "span" in new else new["window"].get("accel", new["window"]["final"])
    with h5py.File(run, "r") as f:
        s = f["series"]
        t, vy = s["t"][:], s["vel"][:, 1]
        w = weight_share(t, s["wall_force_lo"][:, 1], s["wall_force_hi"][:, 1], run_mass(f),
                         float(f.attrs["g"]), acc["t_start"], acc["t_end"])
    sel = (t >= acc["t_start"] - 1e-9) & (t <= acc["t_end"] + 1e-9)
    return {
        "run": run, "walls": new["walls"], "phi": new["phi_target"], "seed": new["seed"],
        "old": old["regime"], "new": new["regime"],
        "old_value": old["criteria"]["accelerated"]["value"],
        "new_value": new["criteria"]["accelerated"]["value"],
        "one_minus_w": 1.0 - w,
        "vy_mean": float(vy[sel].mean()), "vy_range": float(vy[sel].max() - vy[sel].min()),
        "window": (acc["t_start"], acc["t_end"]),
        "f_sqrt": new["scaled_frequency"], "amp_d": new["amplitude_m"] / new["d"],
    }


def table(rows):
    out = ["| walls | φ̄ | seed | old regime | new regime | old: −dv̄_y/dt over the final window (g) | "
           "new: over the acceleration window (g) | 1 − ⟨W⟩ from the wall forces | v̄_y (m/s) | "
           "v̄_y range (m/s) | f·sqrt(d/g) | amplitude / d |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        change = "" if r["old"] == r["new"] else " **(changed)**"
        fs = f"{r['f_sqrt']:.3f}" if r["f_sqrt"] is not None else "—"
        out.append(f"| {r['walls']} | {r['phi']:.2f} | {r['seed']} | {r['old']} | {r['new']}{change} | "
                   f"{r['old_value']:.3f} | {r['new_value']:.3f} | {r['one_minus_w']:.3f} | "
                   f"{r['vy_mean']:.2f} | {r['vy_range']:.2f} | {fs} | {r['amp_d']:.2f} |")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--old", required=True, help="chute-analyze before the change")
    ap.add_argument("--new", required=True, help="chute-analyze after it")
    ap.add_argument("--config", required=True, help="study config whose analysis: section both use")
    ap.add_argument("--work", help="directory for spectra and metrics (default: a temporary one)")
    a = ap.parse_args(argv)
    for path, what in [(a.old, "--old"), (a.new, "--new"), (a.config, "--config")] + \
            [(r, "run") for r in a.runs]:
        if not os.path.isfile(path):
            print(f"reclassify.py: {what} {path}: file not found", file=sys.stderr)
            return 2
    work = a.work or tempfile.mkdtemp(prefix="reclassify-")
    os.makedirs(work, exist_ok=True)
    rows = []
    for run in a.runs:
        try:
            old = analyse(a.old, run, a.config, work, "old")
            new = analyse(a.new, run, a.config, work, "new")
        except RuntimeError as e:
            print(f"reclassify.py: {e}", file=sys.stderr)
            return 2
        rows.append(row(run, old, new))
    rows.sort(key=lambda r: (r["walls"], r["phi"] or 0.0, r["seed"]))
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
