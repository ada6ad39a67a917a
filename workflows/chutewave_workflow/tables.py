"""What every table of a study shares: the regimes in docs/design.md §4's test order, the wall
parameter columns, the regime-count text of a cell, which walls label stands for each of the
paper's wall classes (Walls), and CSV reading and writing. It imports no
other workflow module, so that aggregate.py (tables/regimes.csv, frequencies.csv) and
walldesign.py (tables/wall_design.csv) both build on it without importing each other."""


import csv
import io
import math
from collections import Counter

REGIMES = ["accelerated", "jammed", "oscillatory", "decaying", "steady"]  # docs/design.md §4 test order
OSCILLATING = ("oscillatory", "decaying")  # a wave, sustained or dying out
ENGAGED = ("oscillatory", "decaying", "steady")  # the walls hold the flow and the material moves
# A run the engine's numerical guard stopped (exit code 4; workflows/scripts/outcome.py): not a
# regime of the classifier, a run's outcome, listed after the regimes wherever they are counted.
UNRESOLVED = "unresolved"
OUTCOMES = REGIMES + [UNRESOLVED]
# The wall parameter columns of tables/regimes.csv and tables/wall_design.csv, per side.
WALL_PARAM_COLUMNS = {"geometry": "geometry", "friction": "friction", "diameter": "diameter_m", "spacing": "spacing_m",
                      "lattice": "lattice"}


def regime_counts_text(regimes) -> str:
    """The regimes of a cell's seeds as "accelerated:1 oscillatory:1" (docs/design.md §4 order)."""
    counts = Counter(regimes)
    return " ".join(f"{k}:{counts[k]}" for k in OUTCOMES if k in counts)


def parse_regime_counts(text: str) -> dict[str, int]:
    """A regime_counts cell ("accelerated:1 oscillatory:1") as {regime: runs}."""
    return {k: int(v) for k, v in (kv.split(":") for kv in text.split())}


def majority(regimes: list[str]) -> str:
    """Most frequent regime among seeds; a tie goes to the regime tested first (docs/design.md §4 order)."""
    counts = Counter(regimes)
    return max(counts, key=lambda r: (counts[r], -OUTCOMES.index(r) if r in OUTCOMES else -len(OUTCOMES)))


def optional_float(x) -> float | None:
    """A table cell as a float; None where the cell is empty."""
    return None if x in (None, "") else float(x)


def _num(x):
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


# When a run ended and whether it settled (time.settle; docs/engine.md, "Settling"), from its
# metrics.json: settled is "true" or "false", "" for a run without a settle rule (judged at its
# fixed t_end) or one with no metrics (unresolved, not run).
SETTLE_COLUMNS = ["t_end_s", "settled"]


def settle_cells(m: dict) -> dict:
    s = m.get("settled")
    return {"t_end_s": m.get("t_end_s"), "settled": "" if s is None else ("true" if s else "false")}


# ---- the regime with its confidence (issue 35; metrics.json format 2, /work/spec35.md) ----------------
# chute-analyze gives every quantity as an estimate with a 95 % interval and a regime that is decided
# (every criterion on its path decided) or not (`open` names the criteria left undecided). The
# tables append, after their existing columns: decided, open, t_eq_s, then per estimate its value
# (where the table has no column for it yet), its interval <col>_lo, <col>_hi and, for the two
# quantities the branch fits weight by (amplitude_d, scaled_frequency), its standard error <col>_se;
# then n_eff_accel and collapsed_share. An estimate the engine marks `enough: false` (too few
# effective samples or blocks) gets its value and no interval: nothing is decided from it.
# (estimate key in metrics.json, its value column in regimes.csv, in branches.csv, with a se column)
ESTIMATES = [("accel_g", "accel_g", "accel_g", False),
             ("amplitude_d", "amplitude_d", "amplitude_d", True),
             ("scaled_frequency", "scaled_frequency", "scaled_frequency", True),
             ("mean_vy", "mean_vy_final", "mean_vy_final", False),
             ("temperature_lo", "temperature_lo_final", "temperature_lo_final", False),
             ("temperature_hi", "temperature_hi_final", "temperature_hi_final", False),
             ("amplitude_trend", "amplitude_trend", "amplitude_trend", False)]
# the interval columns are named after the estimate (mean_vy_lo beside mean_vy_final)
CRITERIA = ("accelerated", "jammed", "wave", "decaying")  # the classifier's tests, in their order


def estimate_columns(existing: list[str], table: str = "regimes") -> list[str]:
    """The columns a table appends for the estimates: `existing` its columns so far, `table`
    "regimes" or "branches" (which value column each estimate has there)."""
    out = ["decided", "open", "t_eq_s"]
    for key, in_runs, in_links, se in ESTIMATES:
        value = in_runs if table == "regimes" else in_links
        if value not in existing:
            out.append(value)
        out += [f"{key}_se"] * se + [f"{key}_lo", f"{key}_hi"]
    return out + ["n_eff_accel", "collapsed_share"]


def _estimate(m: dict, key: str) -> dict:
    e = (m.get("estimates") or {}).get(key)
    return e if isinstance(e, dict) else {}


def estimate_cells(m: dict, table: str = "regimes", d: float | None = None) -> dict:
    """The estimate columns of one run or link from its metrics.json (format 2), empty where the
    record has no such field (format 1, an unresolved run, a link not run; any field may be null).
    The value columns the table had before keep their source; accel_g and amplitude_d fall back to
    format 1's slope_vy_accel and amplitude_m (d: the run's particle diameter, else metrics' d)."""
    dec = m.get("decided")
    out = {"decided": "" if dec is None else ("true" if dec else "false"),
           "open": " ".join(m.get("open") or []), "t_eq_s": m.get("t_eq_s")}
    for key, in_runs, in_links, se in ESTIMATES:
        e = _estimate(m, key)
        value = in_runs if table == "regimes" else in_links
        if value in ("accel_g", "amplitude_d", "amplitude_trend"):
            out[value] = e.get("value")
        ok = e.get("enough") is not False
        out[f"{key}_lo"], out[f"{key}_hi"] = (e.get("lower"), e.get("upper")) if ok else (None, None)
        if se:
            out[f"{key}_se"] = e.get("standard_error") if ok else None
    g, dd = m.get("g"), d or m.get("d")
    if out["accel_g"] is None and m.get("slope_vy_accel") is not None and g:
        out["accel_g"] = -float(m["slope_vy_accel"]) / float(g)
    if out["amplitude_d"] is None and m.get("amplitude_m") is not None and dd:
        out["amplitude_d"] = float(m["amplitude_m"]) / float(dd)
    out["n_eff_accel"] = _estimate(m, "accel_g").get("n_eff")
    out["collapsed_share"] = m.get("collapsed_share")
    return out


# ---- a row's criteria, from its regime, decided and open cells ----------------------------------------
def decided_cell(row: dict) -> str:
    """'true', 'false', or '' for a row without the column (made before issue 35) or without a regime."""
    v = str(row.get("decided", "") or "").strip().lower()
    return v if v in ("true", "false") else ""


def open_criteria(row: dict) -> list[str]:
    return str(row.get("open", "") or "").split()


def criterion(row: dict, name: str) -> str | None:
    """The state of one classifier criterion of a table row: "met", "not met" or "undecided", or
    None where the row has no regime (unresolved, not run) or the criterion is not on its regime's
    path (accelerated, jammed, wave, decaying, tested in that order: a jammed run is never asked
    about a wave). Read from the regime (the best estimate), `open` (the criteria left undecided)
    and `decided`; a row made before issue 35 (no decided cell) is judged by the rule of its time:
    every criterion decided, unless the run ended unsettled (settled "false"), then undecided."""
    regime = row.get("regime")
    if regime not in REGIMES:
        return None
    path = {"accelerated": 1, "jammed": 2, "steady": 3, "oscillatory": 4, "decaying": 4}[regime]
    k = CRITERIA.index(name)
    if k >= path:
        return None
    # the best estimate: the regime's own criterion met, every one before it not met; a wave's
    # decaying criterion says which of the two waves it is
    if name == "decaying":
        best = regime == "decaying"
    elif name == "wave":
        best = regime in OSCILLATING
    else:
        best = regime == name
    if decided_cell(row):
        undecided = name in open_criteria(row) or (decided_cell(row) == "false" and not open_criteria(row))
    else:
        undecided = str(row.get("settled", "") or "").strip().lower() == "false"
    return "undecided" if undecided else ("met" if best else "not met")


def decides(row: dict) -> bool:
    """Whether a row's regime may decide a verdict: its regime is decided (issue 35); a row made
    before issue 35 (no decided cell) when it did not end unsettled."""
    d = decided_cell(row)
    if d:
        return d == "true"
    return str(row.get("settled", "") or "").strip().lower() != "false"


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


# The classes of the paper's configurations: both walls flat-rough, both bumpy-smooth, one of each.
FLAT, BUMPY, MIXED = "FR-FR", "BS-BS", "FR-BS"


class Walls:
    """Which walls label each claim reads, from the rows of regimes.csv: for a class, the first
    walls label in table order that has that class and no wall axes (a plain pair: designs that
    vary a wall parameter are fig7's, not the paper's). A row without a wall class (a table
    aggregated without designs) is read by its pair code in the paper's naming. `bumpy` names a
    bumpy wall code (a reading of params/bumpy-readings.yaml, e.g. BD) to use in place of the
    bumpy-smooth class: its symmetric pair X-X, and the pair of a flat-rough lo wall with it."""

    def __init__(self, runs, bumpy: str | None = None):
        self.classes: dict[str, str] = {}
        for r in runs:
            if "_" not in r["walls"]:
                self.classes.setdefault(r["walls"], r.get("wall_class") or r["walls"])
        self.flat = self.of_class(FLAT)
        if bumpy is None:
            self.bumpy, self.mixed = self.of_class(BUMPY), self.of_class(MIXED)
        else:
            self.bumpy = f"{bumpy}-{bumpy}"
            lo = self.flat.split("-")[0] if self.flat else "FR"
            self.mixed = next((w for w, c in self.classes.items() if w.split("-")[1] == bumpy and c.split("-")[0] == "FR"),
                              f"{lo}-{bumpy}")

    def of_class(self, wall_class: str) -> str | None:
        return next((w for w, c in self.classes.items() if c == wall_class), None)

    def symmetric(self) -> tuple[str, str]:
        """The flat-rough and the bumpy pair, each its class where the table has none of it."""
        return self.flat or FLAT, self.bumpy or BUMPY
