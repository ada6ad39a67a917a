#!/usr/bin/python3
"""Where each link of a study would have stopped under variants of its settle rule, from the
windows its run.h5 recorded (issue 28; docs/branches.md, "Settled links"). A window's regime,
acceleration, amplitude and frequency do not depend on the rule, so any rule with the same
windows can be replayed on them, up to the time the run reached. Variants:

- as run: the study's rule (same regime, accel, amplitude and frequency within tolerance);
- one oscillation class: oscillatory and decaying count as the same regime (their amplitudes are
  still compared across windows);
- that, with accel_tolerance 0.1 g.

usage: /usr/bin/python3 bench/continue/settle_variants.py results/quick"""

import glob
import json
import os
import sys

import h5py

OSC = ("oscillatory", "decaying")


def agree(a, b, rule):
    ra, rb = a["regime"], b["regime"]
    same = ra == rb or (rule["merge"] and ra in OSC and rb in OSC)
    if not same:
        return False
    if abs(a["accel_g"] - b["accel_g"]) > rule["accel"]:
        return False
    if ra in OSC:
        if a["frequency_hz"] is None or b["frequency_hz"] is None:
            return False
        rel = lambda x, y: abs(x - y) / max(abs(x), abs(y))
        if rel(a["amplitude_m"], b["amplitude_m"]) > rule["amp"] or rel(a["frequency_hz"], b["frequency_hz"]) > rule["freq"]:
            return False
    return True


def stop(settle, rule):
    """(time, verdict) under `rule`, or None when the record ends first."""
    ws, t_min = settle["windows"], settle["rule"]["t_min_s"]
    for i in range(1, len(ws)):
        a, b = ws[i - 1], ws[i]
        if a["regime"] == b["regime"] == "jammed":
            return b["t_end"], "jammed"
        if b["t_end"] >= t_min - 1e-9 and agree(a, b, rule):
            return b["t_end"], b["regime"]
    if abs(ws[-1]["t_end"] - settle["rule"]["t_max_s"]) < 1e-9:
        return ws[-1]["t_end"], "unsettled"
    return None


def main():
    study = sys.argv[1]
    print("| link | as run | one oscillation class | and accel ±0.1 g |")
    print("|---|---|---|---|")
    for h5 in sorted(glob.glob(os.path.join(study, "branches", "*", "*", "*", "*", "run.h5"))):
        with h5py.File(h5) as f:
            s = json.loads(f.attrs["settle"])
        r = s["rule"]
        base = {"merge": False, "accel": r["accel_tolerance_g"], "amp": r["amplitude_tolerance"], "freq": r["frequency_tolerance"]}
        cells = []
        for rule in (base, {**base, "merge": True}, {**base, "merge": True, "accel": 0.1}):
            res = stop(s, rule)
            cells.append("record ends first" if res is None else f"{res[1]} at {res[0]:.0f} s")
        name = os.path.relpath(os.path.dirname(h5), os.path.join(study, "branches"))
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
