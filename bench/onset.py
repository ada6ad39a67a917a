#!/usr/bin/env python3
"""When does a released packing engage the walls? (issue 16, item 1)

A packing released with small random velocities first falls freely: the mean flow velocity
follows v_y = v_y(0) - g t. The walls engage when friction and collisions with them start to hold
the material back. `engagement_time` reads a run file's /series and returns the first time at
which the mean v_y lags free fall by more than `fraction` of the free-fall speed gained (default
1 %), with the flow speed then and the near-wall temperatures.

usage: onset.py RUN.h5 [RUN.h5 ...] [--fraction 0.01]   (prints one line per run)"""


import argparse
import sys

import numpy as np


def engagement_time(t, vy, g, fraction=0.01):
    """First t > 0 at which vy - vy0 > -(1 - fraction) g t, i.e. the flow has lost more than
    `fraction` of the speed free fall would have given it; None if it never does."""
    t, vy = np.asarray(t, float), np.asarray(vy, float)
    gained = -(vy - vy[0])
    free = g * (t - t[0])
    lag = np.flatnonzero((free > 0) & (gained < (1.0 - fraction) * free))
    # Ignore the first samples, where g t is below the release velocities' noise.
    lag = lag[free[lag] > 0.05]
    return float(t[lag[0]]) if lag.size else None


def summary(path, fraction=0.01):
    import h5py

    with h5py.File(path, "r") as f:
        s = f["series"]
        t, vy = s["t"][:], s["vel"][:, 1]
        tlo, thi = s["temperature_lo"][:], s["temperature_hi"][:]
        g = float(f.attrs["g"])
        out = {"path": str(path), "n": int(f.attrs["n_particles"]), "box": [float(x) for x in f.attrs["box"]],
               "t_end": float(t[-1]), "vy_end": float(vy[-1]), "free_fall_end": float(vy[0] - g * (t[-1] - t[0]))}
    te = engagement_time(t, vy, g, fraction)
    out["t_engage"] = te
    if te is not None:
        i = int(np.searchsorted(t, te))
        out["vy_engage"] = float(vy[i])
        out["T_lo_engage"], out["T_hi_engage"] = float(tlo[i]), float(thi[i])
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--fraction", type=float, default=0.01)
    a = ap.parse_args(argv)
    for p in a.runs:
        s = summary(p, a.fraction)
        te = f"{s['t_engage']:.3f} s at v_y = {s['vy_engage']:.2f} m/s" if s["t_engage"] is not None else \
            f"not within {s['t_end']:.2f} s (v_y = {s['vy_end']:.2f} m/s, free fall {s['free_fall_end']:.2f})"
        print(f"{p}: N = {s['n']}, box {s['box']}: engages {te}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
