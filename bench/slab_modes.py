#!/usr/bin/env python3
"""Does a wide chute's wave stay one coherent mode across its width? (issue 21, item 5)

A full box built by tiling a thin-box wave nx x ny times starts as nx x ny copies of one mode.
If the copies lock together, every slab of the box swings across the wall gap in phase; if the
mode breaks up laterally, slabs drift apart in phase or amplitude. `slab_series` cuts the box
into `nslab` slabs along x (or y) and returns, for each snapshot, the z centre of mass of each
slab; `coherence` compares every slab's z_COM(t) with the whole box's: its correlation
coefficient, its phase lag at the box's dominant frequency and its amplitude ratio.

The snapshots must be dense enough to resolve the wave (>= 8 a period): a run for this writes
output.snapshots every few ms over its last few tenths of a second.

usage: slab_modes.py RUN.h5 [--axis x|y] [--slabs N] [--after T] [--plot FIG.png] [--json OUT]
"""

import argparse
import json
import sys

import numpy as np


def slab_series(times, positions, radii, length, nslab, axis=0):
    """z_COM of each of `nslab` equal slabs along `axis` (0 = x, 1 = y) of a periodic box of
    that `length`, mass-weighted (radius cubed), at each snapshot: array [S, nslab]."""
    out = np.empty((len(times), nslab))
    for k, (pos, r) in enumerate(zip(positions, radii)):
        m = np.asarray(r, float) ** 3
        c = np.asarray(pos, float)[:, axis] % length
        slab = np.minimum((c / length * nslab).astype(int), nslab - 1)
        mass = np.bincount(slab, weights=m, minlength=nslab)
        mz = np.bincount(slab, weights=m * np.asarray(pos, float)[:, 2], minlength=nslab)
        out[k] = np.where(mass > 0, mz / np.where(mass > 0, mass, 1.0), np.nan)
    return out


def dominant_frequency(t, z):
    """Peak of the Hann-windowed periodogram of z - mean(z), with parabolic sub-bin
    interpolation; t must be evenly spaced."""
    t, z = np.asarray(t, float), np.asarray(z, float)
    dt = (t[-1] - t[0]) / (len(t) - 1)
    y = (z - z.mean()) * np.hanning(len(z))
    p = np.abs(np.fft.rfft(y)) ** 2
    f = np.fft.rfftfreq(len(z), dt)
    k = int(np.argmax(p[1:])) + 1
    if 1 <= k < len(p) - 1:
        a, b, c = np.log(p[k - 1] + 1e-300), np.log(p[k] + 1e-300), np.log(p[k + 1] + 1e-300)
        denom = a - 2 * b + c
        shift = 0.5 * (a - c) / denom if denom != 0 else 0.0
        return float((k + shift) * (f[1] - f[0]))
    return float(f[k])


def coherence(t, slabs, whole):
    """Per slab: correlation with the whole box's z_COM, phase lag (rad, in (-pi, pi]) and
    amplitude ratio of the slab's component at the box's dominant frequency, and that frequency."""
    t = np.asarray(t, float)
    f0 = dominant_frequency(t, whole)
    basis = np.exp(-2j * np.pi * f0 * t)
    w = np.hanning(len(t))

    def component(z):
        z = np.asarray(z, float)
        return np.sum(w * (z - z.mean()) * basis)

    ref = component(whole)
    rows = []
    for j in range(slabs.shape[1]):
        z = slabs[:, j]
        cz = component(z)
        corr = float(np.corrcoef(z, whole)[0, 1]) if np.std(z) > 0 and np.std(whole) > 0 else float("nan")
        rows.append({"slab": j, "correlation": corr,
                     "phase_rad": float(np.angle(cz / ref)),
                     "amplitude_ratio": float(abs(cz) / abs(ref)),
                     "std_m": float(np.std(z))})
    return f0, rows


def read_snapshots(path, after=0.0):
    import h5py

    with h5py.File(path, "r") as f:
        box = [float(x) for x in f.attrs["box"]]
        d = float(f.attrs["d"])
        snaps = []
        for name in f["snapshots"]:
            g = f["snapshots"][name]
            t = float(g.attrs["t"])
            if t >= after:
                snaps.append((t, g["position"][:], g["radius"][:]))
    snaps.sort(key=lambda s: s[0])
    return box, d, snaps


def analyse(path, axis="x", nslab=5, after=0.0):
    box, d, snaps = read_snapshots(path, after)
    if len(snaps) < 16:
        raise SystemExit(f"{path}: {len(snaps)} snapshots after t = {after} s; need >= 16 evenly "
                         "spaced ones (output.snapshots every few ms) to resolve the wave")
    ax = {"x": 0, "y": 1}[axis]
    t = np.array([s[0] for s in snaps])
    slabs = slab_series(t, [s[1] for s in snaps], [s[2] for s in snaps], box[ax], nslab, ax)
    whole = slab_series(t, [s[1] for s in snaps], [s[2] for s in snaps], box[ax], 1, ax)[:, 0]
    f0, rows = coherence(t, slabs, whole)
    return {"path": str(path), "axis": axis, "slabs": nslab, "t0": float(t[0]), "t1": float(t[-1]),
            "snapshots": len(t), "frequency_hz": f0, "whole_std_over_d": float(np.std(whole) / d),
            "rows": rows, "t": t.tolist(), "slab_z": slabs.tolist(), "whole_z": whole.tolist(), "d": d}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--axis", choices=["x", "y"], default="x")
    ap.add_argument("--slabs", type=int, default=5)
    ap.add_argument("--after", type=float, default=0.0)
    ap.add_argument("--plot")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    results = [analyse(p, a.axis, a.slabs, a.after) for p in a.runs]
    for r in results:
        print(f"{r['path']}: {r['snapshots']} snapshots {r['t0']:.3f}-{r['t1']:.3f} s, f = "
              f"{r['frequency_hz']:.2f} Hz, std(z_COM) = {r['whole_std_over_d']:.3f} d, {r['slabs']} "
              f"{r['axis']}-slabs:")
        for row in r["rows"]:
            print(f"  slab {row['slab']}: corr {row['correlation']:+.3f}, phase "
                  f"{np.degrees(row['phase_rad']):+6.1f} deg, amplitude x{row['amplitude_ratio']:.2f}, "
                  f"std {row['std_m'] / r['d']:.3f} d")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(len(results), 1, figsize=(7, 2.6 * len(results)), squeeze=False)
        for ax, r in zip(axes[:, 0], results):
            t = np.array(r["t"])
            for j, z in enumerate(np.array(r["slab_z"]).T):
                ax.plot(t, (z - np.mean(r["whole_z"])) / r["d"], lw=0.9, label=f"{r['axis']}-slab {j}")
            ax.plot(t, (np.array(r["whole_z"]) - np.mean(r["whole_z"])) / r["d"], "k--", lw=1.2, label="whole box")
            ax.set_xlabel("t (s)")
            ax.set_ylabel("z_COM - mean (d)")
            ax.set_title(r["path"], fontsize=8)
            ax.legend(fontsize=6, ncol=3)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
