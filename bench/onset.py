#!/usr/bin/env python3
"""When does a released packing engage the walls? (issue 16, item 1)

A packing released with small random velocities first falls freely: the mean flow velocity
follows v_y = v_y(0) - g t. The walls engage when friction and collisions with them start to carry
the weight. `engagement_time` reads a run file's /series and returns the first time at which the
mean flow's acceleration, over the preceding `window` seconds, falls below `share` of g (default:
the walls carry half the weight, over 0.1 s), with the flow speed then and the near-wall
temperatures. Early collisions of a fast release slow the flow by a fixed amount and are not an
engagement; a flow held back by the walls is.

usage: onset.py RUN.h5 [RUN.h5 ...] [--share 0.5] [--window 0.1] [--plot FIG.png]
(prints one line per run; --plot draws v_y + g t and z_COM of every run against t)

Each line also says whether a wall was touched at all after `--after` seconds (default 1 s): the
share of /series samples with a non-zero wall force on each side and the last time one was. A
packing in free fall may still brush a wall; one that never does cannot be engaged by it."""


import argparse
import sys

import numpy as np


def engagement_time(t, vy, g, share=0.5, window=0.1):
    """First t at which -(vy(t) - vy(t - window)) / window < share * g, i.e. the mean flow gains
    speed at less than `share` of free fall's rate over the last `window` s; None if it never does."""
    t, vy = np.asarray(t, float), np.asarray(vy, float)
    dt = (t[-1] - t[0]) / (len(t) - 1)
    k = max(1, int(round(window / dt)))
    if len(t) <= k:
        return None
    accel = -(vy[k:] - vy[:-k]) / (t[k:] - t[:-k])
    slow = np.flatnonzero(accel < share * g)
    return float(t[k + slow[0]]) if slow.size else None


def wall_touches(t, force, after):
    """(share of samples at t >= after with a non-zero wall force, last such t or None)."""
    t = np.asarray(t, float)
    touched = np.linalg.norm(np.asarray(force, float), axis=1) > 0
    late = t >= after
    if not late.any():
        return 0.0, None
    hits = np.flatnonzero(touched & late)
    return float(touched[late].mean()), (float(t[hits[-1]]) if hits.size else None)


def summary(path, share=0.5, window=0.1, after=1.0):
    import h5py

    with h5py.File(path, "r") as f:
        s = f["series"]
        t, vy = s["t"][:], s["vel"][:, 1]
        tlo, thi = s["temperature_lo"][:], s["temperature_hi"][:]
        g = float(f.attrs["g"])
        touches = {side: wall_touches(t, s[f"wall_force_{side}"][:], after) for side in ("lo", "hi")}
        out = {"path": str(path), "n": int(f.attrs["n_particles"]), "box": [float(x) for x in f.attrs["box"]],
               "t_end": float(t[-1]), "vy_end": float(vy[-1]), "free_fall_end": float(vy[0] - g * (t[-1] - t[0]))}
    te = engagement_time(t, vy, g, share, window)
    out["t_engage"] = te
    out["after"] = after
    for side, (share_touched, last) in touches.items():
        out[f"touched_{side}"], out[f"last_touch_{side}"] = share_touched, last
    if te is not None:
        i = int(np.searchsorted(t, te))
        out["vy_engage"] = float(vy[i])
        out["T_lo_engage"], out["T_hi_engage"] = float(tlo[i]), float(thi[i])
    return out


def plot(runs, png) -> None:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for p in runs:
        with h5py.File(p, "r") as f:
            s = f["series"]
            t, vy, z = s["t"][:], s["vel"][:, 1], s["com"][:, 2]
            g, d = float(f.attrs["g"]), float(f.attrs["d"])
        label = str(p).rsplit("/", 1)[-1].removesuffix(".h5")
        a1.plot(t, vy + g * t, lw=0.8, label=label)
        a2.plot(t, (z - z[0]) / d, lw=0.6, label=label)
    a1.set_ylabel(r"$\bar v_y + g t$ (m/s): lag behind free fall")
    a2.set_ylabel(r"$z_{COM}(t) - z_{COM}(0)$ (d)")
    a2.set_xlabel("t (s)")
    a1.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--share", type=float, default=0.5, help="engaged when the flow accelerates at less than this share of g")
    ap.add_argument("--window", type=float, default=0.1, help="s over which the acceleration is measured")
    ap.add_argument("--after", type=float, default=1.0, help="s from which wall touches are counted")
    ap.add_argument("--plot", help="PNG: v_y + g t (the lag behind free fall) and z_COM against t")
    a = ap.parse_args(argv)
    if a.plot:
        plot(a.runs, a.plot)
    for p in a.runs:
        s = summary(p, a.share, a.window, a.after)
        te = f"{s['t_engage']:.3f} s at v_y = {s['vy_engage']:.2f} m/s" if s["t_engage"] is not None else \
            f"not within {s['t_end']:.2f} s (v_y = {s['vy_end']:.2f} m/s, free fall {s['free_fall_end']:.2f})"
        walls = "; ".join(f"{side} wall touched in {100 * s[f'touched_{side}']:.3g} % of samples after {s['after']:g} s"
                          + (f", last at {s[f'last_touch_{side}']:.3f} s" if s[f"last_touch_{side}"] is not None else "")
                          for side in ("lo", "hi"))
        print(f"{p}: N = {s['n']}, box {s['box']}: engages {te}; {walls}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
