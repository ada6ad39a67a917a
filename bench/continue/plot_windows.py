#!/usr/bin/python3
"""Mean flow velocity and z_COM of continued links against time, with their settle windows
(issue 28; docs/branches.md, "Settled links"): one row per run file, its windows shaded by regime
and labelled with their acceleration in g.

usage: /usr/bin/python3 bench/continue/plot_windows.py OUT.png RUN.h5[:LABEL] ..."""

import json
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"oscillatory": "#1b9e77", "decaying": "#7570b3", "accelerated": "#d95f02", "steady": "#66a61e",
           "jammed": "#666666"}


def main():
    out, runs = sys.argv[1], sys.argv[2:]
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 3.2 * len(runs)), squeeze=False)
    for ax, spec in zip(axes[:, 0], runs):
        path, _, label = spec.partition(":")
        with h5py.File(path) as f:
            t, vy, z = f["series/t"][:], f["series/vel"][:, 1], f["series/com"][:, 2]
            settle = json.loads(f.attrs["settle"]) if "settle" in f.attrs else None
            d = float(f.attrs["d"])
        ax.plot(t, vy, color="black", lw=0.8, label="v̄_y (m/s)")
        ax.set_ylabel("v̄_y (m/s)")
        ax2 = ax.twinx()
        ax2.plot(t, (z - z.mean()) / d, color="#1f78b4", lw=0.4, alpha=0.7)
        ax2.set_ylabel("z_COM − mean (d)", color="#1f78b4")
        title = label or path
        if settle:
            for w in settle.get("windows", []):  # the two-window rule's record (before issue 35)
                ax.axvspan(w["t_start"], w["t_end"], color=COLOURS.get(w["regime"], "white"), alpha=0.15, lw=0)
                ax.text(0.5 * (w["t_start"] + w["t_end"]), 0.04, f"{w['regime']}\n{w['accel_g']:+.2f} g",
                        transform=ax.get_xaxis_transform(), ha="center", fontsize=8)
            title += (f": {'settled' if settle['settled'] else 'unsettled'} ({settle['reason']}) at "
                      f"t = {settle['t_end_s']:.1f} s")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("t since the continuation started (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
