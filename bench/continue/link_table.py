#!/usr/bin/python3
"""The link table of a study's branches (docs/branches.md), from each link's metrics.json and
Snakemake's benchmark.tsv: walls, seed, phi, regime, decided (or what is open), t_eq, t_end,
A/d, f sqrt(d/g) and the mean acceleration, each +- its 95 % half-width, and the job's wall time.

usage: /usr/bin/python3 bench/continue/link_table.py results/quick"""

import csv
import glob
import json
import os
import sys


def pm(est: dict, key: str, digits: int) -> str:
    e = est.get(key) or {}
    if e.get("value") is None:
        return "–"
    hw = e.get("half_width")
    return f"{e['value']:.{digits}f} ± {hw:.{digits}f}" if hw is not None else f"{e['value']:.{digits}f}"


def main() -> None:
    study = sys.argv[1]
    print("| walls | seed | φ̄ | regime | decided | t_eq (s) | t_end (s) | A (d) | f·sqrt(d/g) | −d⟨v_y⟩/dt (g) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for m in glob.glob(os.path.join(study, "branches", "*", "*", "*", "*", "metrics.json")):
        d = os.path.dirname(m)
        walls, _src, seed, phi = d.split(os.sep)[-4:]
        with open(m) as f:
            rec = json.load(f)
        wall = "–"
        tsv = os.path.join(d, "benchmark.tsv")
        if os.path.exists(tsv):
            with open(tsv, newline="") as f:
                wall = f"{float(next(csv.DictReader(f, delimiter=chr(9)))['s']):.0f}"
        decided = "yes" if rec["decided"] else "no: " + ", ".join(rec.get("open", []))
        est = rec["estimates"]
        rows.append((walls, int(seed[4:]), -float(phi[3:]),
                     f"| {walls} | {seed[4:]} | {phi[3:]} | {rec['regime']} | {decided} | {rec['t_eq_s']:.2f} | "
                     f"{rec['t_end_s']:g} | {pm(est, 'amplitude_d', 2)} | {pm(est, 'scaled_frequency', 3)} | "
                     f"{pm(est, 'accel_g', 3)} | {wall} |"))
    for *_, line in sorted(rows):
        print(line)


if __name__ == "__main__":
    main()
