#!/usr/bin/python3
"""Per-window statistics of a recorded run for several window lengths (issue 28; docs/branches.md,
"Settled links"): for windows [k W, (k+1) W] of /series, the acceleration the classifier's
acceleration test measures (-d<v_y>/dt by least squares over the window, in g), the mean v_y, and
the dominant z_COM peak (detrended, Hann window, 8x zero padding, as chute-analyze does) with the
power-weighted width of the wave's line between 10 and 30 Hz; the differences between neighbours
are what a settle rule's tolerances are held against.

usage: /usr/bin/python3 bench/continue/window_stats.py RUN.h5 W [W ...]"""

import sys

import h5py
import numpy as np


def window(t, vy, z, a, b, g, d):
    m = (t >= a - 1e-9) & (t <= b + 1e-9)
    tt, v, zz = t[m], vy[m], z[m]
    accel = -np.polyfit(tt, v, 1)[0] / g
    x = zz - np.polyval(np.polyfit(tt, zz, 1), tt)
    w = np.hanning(len(x))
    n = 8 * len(x)
    power = (2 * np.abs(np.fft.rfft(x * w, n)) / w.sum()) ** 2
    f = np.fft.rfftfreq(n, tt[1] - tt[0])
    k = np.argmax(power[5:]) + 5
    band = (f > 10) & (f < 30)
    centre = (f[band] * power[band]).sum() / power[band].sum()
    width = np.sqrt(((f[band] - centre) ** 2 * power[band]).sum() / power[band].sum())
    return {"accel": accel, "amp": np.sqrt(power[k]) / d, "f": f[k], "width": width, "centre": centre, "vy": v.mean()}


def main():
    path, lengths = sys.argv[1], [float(x) for x in sys.argv[2:]]
    with h5py.File(path) as h:
        t, vy, z = h["series/t"][:], h["series/vel"][:, 1], h["series/com"][:, 2]
        g, d = float(h.attrs["g"]), float(h.attrs["d"])
    for W in lengths:
        print(f"W = {W:g} s")
        prev, k = None, 1
        while k * W <= t[-1] + 1e-9:
            s = window(t, vy, z, (k - 1) * W, k * W, g, d)
            line = (f"  [{(k - 1) * W:.1f}, {k * W:.1f}] accel {s['accel']:+.3f} g, v_y {s['vy']:.2f} m/s, "
                    f"A {s['amp']:.2f} d at {s['f']:.1f} Hz, line {s['centre']:.1f} +- {s['width']:.1f} Hz")
            if prev:
                line += (f"; from the last: accel {abs(s['accel'] - prev['accel']):.3f} g, "
                         f"A {abs(s['amp'] - prev['amp']) / max(s['amp'], prev['amp']):.2f}, "
                         f"f {abs(s['f'] - prev['f']) / max(s['f'], prev['f']):.3f}")
            print(line)
            prev, k = s, k + 1


if __name__ == "__main__":
    main()
