#!/usr/bin/python3
"""A run file of another run's /series over [T0, T1], its time shifted to start at 0: a developed
state's record as a link started from it would see it, for `chute-analyze spectrum` and `classify`
(issue 35; docs/analysis.md). Only /series and the attributes the analysis reads are copied.

usage: /usr/bin/python3 bench/continue/slice_run.py RUN.h5 OUT.h5 T0 T1"""

import sys, h5py, numpy as np
src, out, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
with h5py.File(src, "r") as f:
    s = f["series"]; t = s["t"][:]; sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    data = {k: s[k][:][sel] for k in ("t", "com", "vel", "temperature_lo", "temperature_hi")}
    attrs = dict(f.attrs)
data["t"] = data["t"] - data["t"][0]
with h5py.File(out, "w") as g:
    for k in ("format", "config_yaml", "wall_lo", "wall_hi", "seed", "phi_actual", "d", "g"):
        g.attrs[k] = attrs[k]
    gs = g.create_group("series")
    for k, v in data.items(): gs[k] = v
