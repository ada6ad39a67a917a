"""How often the walls engage, per cell (walls label, which carries the wall axes, x phi): the
number of seeds in each regime, and the share of seeds that engage the walls, that is any regime
but accelerated (free fall) and jammed, with its 95 % Wilson score interval.

The onset of wall contact is a random event (docs/reductions.md), so a cell's seeds are
Bernoulli trials; Wilson's interval (Wilson 1927; Brown, Cai & DasGupta 2001) keeps its
coverage for the few seeds a study runs and at shares of 0 and 1, where the normal
approximation gives an interval of zero width. A run without a regime (an outcome such as
unresolved) is no trial: it is left out of the share's seeds and counted in n_unclassified."""


import math

from chutewave_workflow.tables import ENGAGED, REGIMES
Z95 = 1.959964  # two-sided 95 % quantile of the standard normal

# Per-cell columns (tables/regimes.csv repeats them on each run of the cell; frequencies.csv has them once).
COUNT_COLUMNS = [f"n_{r}" for r in REGIMES]
COLUMNS = ["cell_seeds", *COUNT_COLUMNS, "n_unclassified", "n_engaged", "engaged_share", "engaged_low", "engaged_high"]


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float, float] | None:
    """(k/n, low, high): the Wilson score interval of a binomial share; None for n = 0."""
    if n <= 0:
        return None
    if not 0 <= k <= n:
        raise ValueError(f"wilson: {k} successes of {n} trials")
    p, z2 = k / n, z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    # at k = 0 (k = n) the lower (upper) bound is 0 (1) exactly; centre -/+ half leaves rounding there
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return p, lo, hi


def cell_of(row: dict) -> tuple[str, str]:
    return row["walls"], f"{float(row['phi']):.2f}"


def cell_stats(regimes: list[str]) -> dict:
    """The per-cell columns from the regimes (or other outcomes) of its runs."""
    counts = {f"n_{r}": sum(1 for x in regimes if x == r) for r in REGIMES}
    n = sum(counts.values())
    k = sum(counts[f"n_{r}"] for r in ENGAGED)
    w = wilson(k, n)
    return {"cell_seeds": len(regimes), **counts, "n_unclassified": len(regimes) - n, "n_engaged": k,
            "engaged_share": w[0] if w else None, "engaged_low": w[1] if w else None, "engaged_high": w[2] if w else None}


def by_cell(rows: list[dict]) -> dict[tuple[str, str], dict]:
    """{(walls, phi): per-cell columns} over table rows (each with walls, phi and regime)."""
    groups: dict[tuple[str, str], list[str]] = {}
    for r in rows:
        groups.setdefault(cell_of(r), []).append(r["regime"])
    return {c: cell_stats(rs) for c, rs in groups.items()}


def support_text(stats: dict, regimes=("oscillatory",)) -> str:
    """How many seeds of a cell show one of the regimes, e.g. '2 of 5 seeds'."""
    k = sum(stats[f"n_{r}"] for r in regimes)
    n = stats["cell_seeds"]
    return f"{k} of {n} seed{'s' if n != 1 else ''}"
