#!/usr/bin/python3
"""Correlation times of a run's mean flow and its wave's block amplitudes (issue 35;
docs/analysis.md, "Regimes decided with their confidence"): from a run file's /series after T0,
<v_y>'s mean, deviation and integrated autocorrelation time, those of its residuals about their
least-squares line (what the mean acceleration's interval rests on), and the z_COM block
amplitude's mean and error for blocks of 0.5, 1 and 2 s. tau is emcee's integrated_time (c = 5),
the estimator chute-analyze uses.

usage: /usr/bin/python3 bench/continue/correlation_times.py RUN.h5 [T0]"""

import sys
import warnings

import logging

import emcee
import h5py
import numpy as np


logging.getLogger("emcee").setLevel(logging.ERROR)  # its warning of a short chain is what this measures


def iat(x) -> float:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return float(emcee.autocorr.integrated_time(x - x.mean(), c=5, quiet=True)[0])


def main(path: str, t0: float = 1.0) -> None:
    with h5py.File(path, "r") as f:
        t, vy, z = f["series/t"][:], f["series/vel"][:, 1], f["series/com"][:, 2]
        d, g = float(f.attrs["d"]), float(f.attrs["g"])
    sel = t >= t0
    t, vy, z = t[sel], vy[sel], z[sel]
    dt = t[1] - t[0]
    print(f"span {t[0]:.2f}..{t[-1]:.2f} s, {len(t)} samples")
    tau = iat(vy)
    print(f"<v_y>: mean {vy.mean():.3f} m/s, sd {vy.std():.3f}, tau {tau * dt:.3f} s, n_eff {len(vy) / tau:.1f}")
    line = np.polyfit(t, vy, 1)
    r = vy - np.polyval(line, t)
    tau = iat(r)
    print(f"residuals: slope {-line[0] / g:+.4f} g (-d<v_y>/dt), tau {tau * dt:.3f} s, n_eff {len(r) / tau:.1f}")
    for block in (0.5, 1.0, 2.0):
        n = int(round(block / dt))
        amps = []
        for k in range(len(z) // n):
            b, s = z[k * n:(k + 1) * n], np.arange(n)
            amps.append(np.sqrt(2) * np.std(b - np.polyval(np.polyfit(s, b, 1), s)) / d)
        a = np.array(amps)
        print(f"blocks of {block} s: {len(a)}, amplitude {a.mean():.3f} d, sd {a.std(ddof=1):.3f}, "
              f"standard error {a.std(ddof=1) / np.sqrt(len(a)):.3f}")


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 1.0)
