"""The study's tables: tables/regimes.csv (one row per run) and tables/frequencies.csv (one row
per wall configuration x phi, statistics over seeds of the runs that oscillate). The tables hold
results only (no wall times or hosts), so that the same runs give byte-identical tables on any
machine or scheduler; how long a run took is in its provenance.json."""


import csv
import io
import json
import math
from collections import Counter

import cwflow

REGIMES = ["accelerated", "jammed", "oscillatory", "decaying", "steady"]  # design §4 test order
OSCILLATING = ("oscillatory", "decaying")
RUN_COLUMNS = ["walls", "phi", "seed", "n_particles", "phi_actual", "regime", "frequency_hz", "scaled_frequency",
               "amplitude_m", "mean_vy_final", "temperature_lo_final", "temperature_hi_final"]
FREQ_COLUMNS = ["walls", "phi", "n_runs", "regime", "regime_counts", "n_oscillating", "scaled_frequency_mean",
                "scaled_frequency_std", "scaled_frequency_min", "scaled_frequency_max", "frequency_hz_mean"]


def majority(regimes: list[str]) -> str:
    """Most frequent regime among seeds; a tie goes to the regime tested first (design §4 order)."""
    counts = Counter(regimes)
    return max(counts, key=lambda r: (counts[r], -REGIMES.index(r) if r in REGIMES else -len(REGIMES)))


def _num(x):
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


def run_rows(runs, metrics_files, provenance_files) -> list[dict]:
    rows = []
    for (walls, phi, seed), mf, pf in zip(runs, metrics_files, provenance_files):
        with open(mf) as f:
            m = json.load(f)
        with open(pf) as f:
            p = json.load(f)
        if m.get("regime") not in REGIMES:
            raise ValueError(f"{mf}: regime {m.get('regime')!r} is not one of {REGIMES}")
        rows.append({
            "walls": walls, "phi": f"{float(phi):.2f}", "seed": int(seed),
            "n_particles": p.get("n_particles"), "phi_actual": p.get("phi_actual"), "regime": m["regime"],
            "frequency_hz": m.get("frequency_hz"), "scaled_frequency": m.get("scaled_frequency"),
            "amplitude_m": m.get("amplitude_m"), "mean_vy_final": m.get("mean_vy_final"),
            "temperature_lo_final": m.get("temperature_lo_final"), "temperature_hi_final": m.get("temperature_hi_final"),
        })
    return rows


def frequency_rows(rows: list[dict]) -> list[dict]:
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((r["walls"], r["phi"]), []).append(r)
    out = []
    for (walls, phi), rs in groups.items():
        regimes = [r["regime"] for r in rs]
        counts = Counter(regimes)
        osc = [r for r in rs if r["regime"] in OSCILLATING and r["scaled_frequency"] is not None]
        sf = [float(r["scaled_frequency"]) for r in osc]
        fh = [float(r["frequency_hz"]) for r in osc]
        mean = sum(sf) / len(sf) if sf else None
        # Sample standard deviation over seeds (n-1); a single oscillating seed has none.
        std = math.sqrt(sum((x - mean) ** 2 for x in sf) / (len(sf) - 1)) if len(sf) > 1 else None
        out.append({
            "walls": walls, "phi": phi, "n_runs": len(rs), "regime": majority(regimes),
            "regime_counts": " ".join(f"{k}:{counts[k]}" for k in REGIMES if k in counts),
            "n_oscillating": len(osc), "scaled_frequency_mean": mean, "scaled_frequency_std": std,
            "scaled_frequency_min": min(sf) if sf else None, "scaled_frequency_max": max(sf) if sf else None,
            "frequency_hz_mean": sum(fh) / len(fh) if fh else None,
        })
    return out


def to_csv(rows: list[dict], columns: list[str]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: _num(r.get(k)) for k in columns})
    return buf.getvalue()


def read_csv(path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def aggregate(runs, metrics_files, provenance_files, regimes_csv, frequencies_csv) -> tuple[list, list]:
    rows = run_rows(runs, metrics_files, provenance_files)
    freq = frequency_rows(rows)
    cwflow.write_text_atomic(regimes_csv, to_csv(rows, RUN_COLUMNS))
    cwflow.write_text_atomic(frequencies_csv, to_csv(freq, FREQ_COLUMNS))
    return rows, freq


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    aggregate(sm.params.runs, list(sm.input.metrics), list(sm.input.provenance), sm.output.regimes, sm.output.frequencies)
