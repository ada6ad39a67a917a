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
