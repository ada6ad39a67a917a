#!/usr/bin/python3
"""Standard errors of a run's mean acceleration -d<v_y>/dt / g three ways (issue 35;
docs/analysis.md, "The batch line"), over its whole /series: the least-squares slope's error
with the integrated autocorrelation time of its residuals (emcee's integrated_time, c = 5:
sigma_r sqrt(tau_r / S_tt)), and the line through B batch means (B = 10, 20, 40) with the error
of its residuals on B - 2. Also <v_y>'s deviation and tau, and the residuals' tau.

usage: /usr/bin/python3 bench/continue/slope_errors.py RUN.h5 [RUN.h5 ...]"""

import logging
import sys

import h5py
import numpy as np
from emcee.autocorr import integrated_time

G = 9.81


def batch_line_se(t: np.ndarray, v: np.ndarray, batches: int) -> float:
    """Error of the slope of the line through `batches` batch means, in m/s^2."""
    n = len(v) // batches
    tm = t[:n * batches].reshape(batches, n).mean(1)
    vm = v[:n * batches].reshape(batches, n).mean(1)
    slope, icept = np.polyfit(tm, vm, 1)
    r = vm - (slope * tm + icept)
    return float(np.sqrt(r @ r / (batches - 2) / ((tm - tm.mean()) ** 2).sum()))


def main() -> None:
    logging.getLogger("emcee").setLevel(logging.ERROR)  # its warning for chains under 50 tau
    print("run | T (s) | sd v_y (m/s) | tau v_y (s) | tau_r (s) | -dv/dt (g) | SE lsq+tau (g) | SE batch 10 | 20 | 40")
    for path in sys.argv[1:]:
        with h5py.File(path) as f:
            t, v = f["series/t"][:], f["series/vel"][:, 1]
        dt = (t[-1] - t[0]) / (len(t) - 1)
        slope, icept = np.polyfit(t, v, 1)
        r = v - (slope * t + icept)
        tau_r = integrated_time(r, c=5, quiet=True)[0]
        tau_v = integrated_time(v, c=5, quiet=True)[0]
        se = np.sqrt(r.var() * tau_r / ((t - t.mean()) ** 2).sum())
        cells = [path, f"{t[-1] - t[0]:.0f}", f"{v.std():.2f}", f"{tau_v * dt:.2f}", f"{tau_r * dt:.2f}",
                 f"{-slope / G:+.3f}", f"{se / G:.3f}"] + [f"{batch_line_se(t, v, b) / G:.3f}" for b in (10, 20, 40)]
        print(" | ".join(cells))


if __name__ == "__main__":
    main()
