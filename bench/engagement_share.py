#!/usr/bin/python3
"""How often a cold release engages the walls, at several time steps (issue 36, item 1: the cold
release of FR-FR at 0.50 is a coin flip over seeds, so the time steps are compared by the share
of seeds that engage, not by one trajectory).

A run config (a cold release of the study, e.g. results/quick/runs/FR-FR/phi0.50/seed1/config.yaml)
is run for each seed and dt for SECONDS (no settle rule, `sample_every` 1 ms, snapshots at the
ends only). Each run is then read by bench/onset.py: it engages at the first time the walls carry
half the weight over 0.1 s; it still holds at the end when its mean acceleration over the last
0.5 s is below half of g. A run the numerical guard stops (exit 4: a late engagement striking the
walls faster than the overlap the engine admits) is counted apart. Runs whose engage.json exists are skipped, so the command
resumes; two run at a time (one thread each), seeds interleaved across the time steps so that a
cut-short invocation still compares them.

The table gives, per dt, the engaged and held shares with 95 % Wilson intervals and, against the
first dt, Fisher's exact test of the two shares (two-sided p) and Newcombe's interval of their
difference; then, over the seeds run at both steps, McNemar's exact test of the paired outcomes
and whether a seed that engages at one step engages at the other more often than chance.

usage: /usr/bin/python3 bench/engagement_share.py OUT_DIR --config CONFIG.yaml [--phi 0.50]
                                                  [--seeds 1-24] [--dt 2 4] [--seconds 3] [--jobs 2] [--table-only]
                                                  [--plot PNG]"""

import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib  # noqa: E402
import onset  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BIN = os.path.join(ROOT, "build", "bin")
HOLD_WINDOW = 0.5  # s: the end window in which a held flow's mean acceleration is below g / 2


def parse_seeds(text: str) -> list[int]:
    seeds = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        seeds += list(range(int(lo), int(hi or lo) + 1))
    return seeds


def run_config(base: dict, phi: float | None, seed: int, dt_us: float, seconds: float) -> dict:
    cfg = json.loads(json.dumps(base))
    cfg["seed"] = seed
    if phi is not None:
        cfg["particles"]["phi"] = phi
    return benchlib.study_run_at(cfg, dt_us, seconds)


def held_at_end(path: str) -> tuple[bool, float]:
    """(mean acceleration over the last HOLD_WINDOW s below g / 2, that acceleration in g)."""
    with h5py.File(path, "r") as f:
        t, vy, g = f["series/t"][:], f["series/vel"][:, 1], float(f.attrs["g"])
    k = int(np.searchsorted(t, t[-1] - HOLD_WINDOW))
    accel = -(vy[-1] - vy[k]) / (t[-1] - t[k]) / g
    return bool(accel < 0.5), float(accel)


def run_one(out_dir: str, base: dict, phi, seed: int, dt_us: float, seconds: float) -> str:
    d = os.path.join(out_dir, f"dt{dt_us:g}us", f"seed{seed:02d}")
    result = os.path.join(d, "engage.json")
    if os.path.exists(result):
        return result
    os.makedirs(d, exist_ok=True)
    cfg_path = os.path.join(d, "config.yaml")
    with open(cfg_path, "w") as f:
        yaml.safe_dump(run_config(base, phi, seed, dt_us, seconds), f, sort_keys=False)
    run_h5, log = os.path.join(d, "run.h5"), os.path.join(d, "chute.log")
    t0 = time.time()
    try:
        wall = benchlib.run_chute_resumable(os.path.join(BIN, "chute"), cfg_path, run_h5, log)
    except subprocess.CalledProcessError as e:
        if e.returncode != 4:
            raise
        # the numerical guard (exit 4): a late engagement strikes the walls too fast for the
        # overlap the engine admits; a result of its own, with the engine's diagnostic
        with open(log) as f:
            why = next((line.strip() for line in f if "numerical failure" in line), "exit 4")
        rec = {"t_engage": None, "held": False, "end_accel_g": float("nan"), "unresolved": why}
        wall = time.time() - t0
    else:
        rec = onset.summary(run_h5)
        rec["held"], rec["end_accel_g"] = held_at_end(run_h5)
    rec.update(seed=seed, dt_us=dt_us, wall_s=wall)
    tmp = result + ".part"
    with open(tmp, "w") as f:
        json.dump(rec, f, indent=1)
    os.replace(tmp, result)
    te = f"engages at {rec['t_engage']:.2f} s" if rec["t_engage"] is not None else \
        f"unresolved ({rec['unresolved']})" if "unresolved" in rec else "free fall"
    print(f"dt = {dt_us:g} us seed {seed}: {te}, {'held' if rec['held'] else 'not held'} at the end "
          f"({rec['end_accel_g']:.2f} g), {wall:.0f} s", flush=True)
    return result


Z95 = 1.959963984540054  # the normal quantile of 0.975


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def newcombe(k1: int, n1: int, k2: int, n2: int) -> tuple[float, float]:
    """95 % interval of p1 - p2 from the two Wilson intervals (Newcombe 1998, method 10)."""
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson(k1, n1)
    l2, u2 = wilson(k2, n2)
    return (p1 - p2 - math.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2),
            p1 - p2 + math.sqrt((u1 - p1) ** 2 + (p2 - l2) ** 2))


def table(out_dir: str, dts: list[float], seeds: list[int]) -> tuple[str, list[dict]]:
    from scipy.stats import fisher_exact

    rows = []
    for dt in dts:
        recs = []
        for s in seeds:
            p = os.path.join(out_dir, f"dt{dt:g}us", f"seed{s:02d}", "engage.json")
            if os.path.exists(p):
                with open(p) as f:
                    recs.append(json.load(f))
        n = len(recs)
        engaged = [r for r in recs if r["t_engage"] is not None]
        held = [r for r in recs if r["held"]]
        unresolved = [r for r in recs if "unresolved" in r]
        rows.append({"dt_us": dt, "n": n, "seeds": [r["seed"] for r in recs], "engaged": len(engaged), "held": len(held),
                     "unresolved": len(unresolved),
                     "engaged_seeds": [r["seed"] for r in engaged], "held_seeds": [r["seed"] for r in held],
                     "t_engage": sorted(r["t_engage"] for r in engaged),
                     "wall_s_median": float(np.median([r["wall_s"] for r in recs])) if recs else None})
    lines = ["| dt (µs) | runs | engaged | share (95 %) | held at the end | share (95 %) | engagement times (s) "
             "| engaged − first dt (95 %), Fisher p | stopped by the guard | median wall s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    ref = rows[0]
    for r in rows:
        if r["n"] == 0:
            continue
        le, ue = wilson(r["engaged"], r["n"])
        lh, uh = wilson(r["held"], r["n"])
        if r is ref or ref["n"] == 0:
            cmp = "–"
        else:
            lo, hi = newcombe(r["engaged"], r["n"], ref["engaged"], ref["n"])
            _, p = fisher_exact([[r["engaged"], r["n"] - r["engaged"]], [ref["engaged"], ref["n"] - ref["engaged"]]])
            r["diff_interval"], r["fisher_p"] = [lo, hi], float(p)
            cmp = f"{lo:+.2f} to {hi:+.2f}, p = {p:.2f}"
        times = ", ".join(f"{t:.2f}" for t in r["t_engage"]) or "–"
        lines.append(f"| {r['dt_us']:g} | {r['n']} | {r['engaged']} | {r['engaged'] / r['n']:.2f} ({le:.2f}–{ue:.2f}) "
                     f"| {r['held']} | {r['held'] / r['n']:.2f} ({lh:.2f}–{uh:.2f}) | {times} | {cmp} "
                     f"| {r['unresolved']} | {r['wall_s_median']:.0f} |")
    pairs = paired(rows)
    if pairs:
        lines += ["", "The same seeds at both steps (each seed is one initial packing and release):", "",
                  "| dt (µs) | seeds run at both | engaged at both | only at the first dt | only at this dt | "
                  "neither | McNemar p (exact) | does the seed decide? Fisher p, both vs. apart |",
                  "|---|---|---|---|---|---|---|---|"]
        for pr in pairs:
            lines.append(f"| {pr['dt_us']:g} | {pr['n']} | {pr['both']} | {pr['first_only']} | {pr['this_only']} "
                         f"| {pr['neither']} | {pr['mcnemar_p']:.2f} | {pr['association_p']:.3g} |")
    return "\n".join(lines), rows


def paired(rows: list[dict]) -> list[dict]:
    """Per dt after the first, over the seeds run at both: the 2 x 2 table of engagement at the
    first dt against this one. McNemar's exact test (the discordant seeds, binomial at 1/2) asks
    whether the share moved with dt; Fisher's exact test of the table (one-sided, engaged at both
    more often than independent coins would) whether a seed's packing decides its engagement."""
    from scipy.stats import binomtest, fisher_exact

    out = []
    ref = rows[0]
    for r in rows[1:]:
        common = sorted(set(r["seeds"]) & set(ref["seeds"]))
        if not common:
            continue
        a, b = set(ref["engaged_seeds"]), set(r["engaged_seeds"])
        both = sum(1 for s in common if s in a and s in b)
        first = sum(1 for s in common if s in a and s not in b)
        this = sum(1 for s in common if s not in a and s in b)
        neither = len(common) - both - first - this
        mc = binomtest(first, first + this, 0.5).pvalue if first + this else 1.0
        _, assoc = fisher_exact([[both, first], [this, neither]], alternative="greater")
        out.append({"dt_us": r["dt_us"], "n": len(common), "both": both, "first_only": first, "this_only": this,
                    "neither": neither, "mcnemar_p": float(mc), "association_p": float(assoc)})
        r["paired"] = out[-1]
    return out


def plot_times(out_dir: str, dts: list[float], seeds: list[int], png: str, label: str = "") -> None:
    """The engaged share against time, one step per engagement, for each dt (the share at the
    run's end is the table's)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _, rows = table(out_dir, dts, seeds)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for r in rows:
        if r["n"] == 0:
            continue
        t = [0.0] + r["t_engage"]
        share = [k / r["n"] for k in range(len(t))]
        ax.step(t + [max(t[-1], 4.0)], share + [share[-1]], where="post",
                label=f"dt = {r['dt_us']:g} µs: {r['engaged']} of {r['n']} seeds")
    ax.set_xlabel("t (s) at which the walls engage")
    ax.set_ylabel("share of seeds engaged")
    ax.set_title(label or out_dir, fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--config", required=True, help="a cold release's run config")
    ap.add_argument("--phi", type=float, help="solid fraction (default: the config's)")
    ap.add_argument("--seeds", type=parse_seeds, default=parse_seeds("1-24"), help="e.g. 1-24 or 1,3,5-9")
    ap.add_argument("--dt", type=float, nargs="+", default=[2.0, 4.0], help="time steps, µs; the first is the reference")
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--table-only", action="store_true")
    ap.add_argument("--plot", help="PNG: the engaged share against the time of engagement, per dt")
    a = ap.parse_args()
    if not os.path.exists(a.config):
        sys.exit(f"--config {a.config}: no such file")
    with open(a.config) as f:
        base = yaml.safe_load(f)
    if "release_speed" not in base.get("particles", {}):
        sys.exit(f"--config {a.config}: not a cold release (particles.release_speed is missing)")
    for dt in a.dt:
        if abs(1000.0 / dt - round(1000.0 / dt)) > 1e-9:
            sys.exit(f"--dt {dt:g}: sample_every = 1 ms must be a whole number of steps (1, 2, 2.5, 4, 5 µs, ...)")
    if not a.table_only:
        jobs = [(s, dt) for s in a.seeds for dt in a.dt]
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            for fut in [pool.submit(run_one, a.out_dir, base, a.phi, s, dt, a.seconds) for s, dt in jobs]:
                fut.result()
    text, rows = table(a.out_dir, a.dt, a.seeds)
    with open(os.path.join(a.out_dir, "table.md"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(a.out_dir, "table.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(text)
    if a.plot:
        phi = a.phi if a.phi is not None else base["particles"].get("phi")
        plot_times(a.out_dir, a.dt, a.seeds, a.plot, f"{base['walls']['lo']} / {base['walls']['hi']} walls, cold "
                   f"release, φ̄ = {phi}, {a.seconds:g} s")


if __name__ == "__main__":
    main()
