#!/usr/bin/python3
"""What a study's simulations cost (issue 28, item 4), from Snakemake's benchmark files.

Each simulate and branch_simulate job writes benchmark.tsv beside its run; its `s` column is the
job's wall-clock seconds (`cpu_time` is sampled by Snakemake and coarse, so it is not used). The
runs are grouped by kind: cold release by the regime it was judged, FR-BS at phi 0.35 on its own
(the paper's 60 s decay), and branch links by walls. Prints a Markdown table:
kind, runs, job seconds (total and median), simulated seconds (mean; from metrics.json's t_end_s,
else /series in run.h5), and how many settled.

usage: /usr/bin/python3 bench/job_costs.py results/quick [--label before]"""

import argparse
import csv
import glob
import json
import os
import statistics


def seconds(tsv: str) -> float:
    with open(tsv, newline="") as f:
        return float(next(csv.DictReader(f, delimiter="\t"))["s"])


def record(run_dir: str) -> dict:
    for name in ("metrics.json", "unresolved.json"):
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            with open(p) as f:
                return json.load(f)
    return {}


def simulated(run_dir: str, rec: dict):
    if rec.get("t_end_s") is not None:
        return float(rec["t_end_s"])
    h5 = os.path.join(run_dir, "run.h5")
    if os.path.exists(h5):
        import h5py

        with h5py.File(h5) as f:
            return float(f["series/t"][-1])
    return None


def kind(rel: str, rec: dict) -> str:
    parts = rel.split(os.sep)
    if parts[0] == "branches":
        return f"link {parts[1]}"
    walls, phi = parts[1], parts[2][3:]
    if walls.startswith("FR-BS") and phi == "0.35":
        return "FR-BS 0.35 (60 s decay)"
    return f"cold release, {rec.get('regime', 'no record')}"


def rows(study_dir: str) -> list[dict]:
    out = []
    for tsv in sorted(glob.glob(os.path.join(study_dir, "runs", "*", "*", "*", "benchmark.tsv")) +
                      glob.glob(os.path.join(study_dir, "branches", "*", "*", "*", "*", "benchmark.tsv"))):
        d = os.path.dirname(tsv)
        rec = record(d)
        out.append({"kind": kind(os.path.relpath(d, study_dir), rec), "s": seconds(tsv), "t": simulated(d, rec),
                    "settled": rec.get("settled"), "dir": os.path.relpath(d, study_dir)})
    return out


def table(rs: list[dict], label: str) -> str:
    kinds = sorted({r["kind"] for r in rs}, key=lambda k: (k.startswith("link"), k.startswith("FR-BS"), k))
    lines = [f"| kind ({label}) | runs | job s, total | job s, median | simulated s, mean | settled |",
             "|---|---:|---:|---:|---:|---:|"]
    for k in kinds:
        g = [r for r in rs if r["kind"] == k]
        ts = [r["t"] for r in g if r["t"] is not None]
        n_rule = sum(r["settled"] is not None for r in g)
        settled = f"{sum(r['settled'] is True for r in g)} of {n_rule}" if n_rule else "no rule"
        lines.append(f"| {k} | {len(g)} | {sum(r['s'] for r in g):.0f} | {statistics.median(r['s'] for r in g):.0f} | "
                     f"{statistics.mean(ts):.2f} | {settled} |" if ts else
                     f"| {k} | {len(g)} | {sum(r['s'] for r in g):.0f} | {statistics.median(r['s'] for r in g):.0f} | | {settled} |")
    lines.append(f"| **all simulations** | {len(rs)} | {sum(r['s'] for r in rs):.0f} | | | |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_dir")
    ap.add_argument("--label", default="")
    ap.add_argument("--runs", action="store_true", help="also list every run")
    a = ap.parse_args()
    rs = rows(a.study_dir)
    if not rs:
        raise SystemExit(f"{a.study_dir}: no benchmark.tsv under runs/ or branches/")
    print(table(rs, a.label or os.path.basename(os.path.normpath(a.study_dir))))
    if a.runs:
        for r in rs:
            print(f"{r['dir']}\t{r['kind']}\t{r['s']:.1f}\t{r['t']}\t{r['settled']}")


if __name__ == "__main__":
    main()
