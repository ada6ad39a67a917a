"""Which runs of a figure ended unsettled (issue 28): the mark fig2 and fig11 draw on them, the
record a figure keeps in its provenance and the caption's sentence about it.

The tables' `settled` column (regimes.csv, branches.csv) is "true", "false", or empty for a run
without a settle rule (time.settle); a table from before the column reads as empty. An unsettled
run reached settle.max with its last two windows still disagreeing: it is drawn with its regime
as today, and ringed."""


import matplotlib.patheffects as pe
from matplotlib.lines import Line2D

# One mark in both figures: a black ring with a white halo, seen on every regime's colour.
RING = {"marker": "o", "ls": "", "mfc": "none", "mec": "k", "mew": 1.6, "zorder": 6,
        "path_effects": [pe.withStroke(linewidth=3.2, foreground="w")]}
GID = "unsettled"  # the ring's artists carry it, so that a test can find them
LEGEND = "unsettled at settle.max (ring)"


def status(row: dict) -> str:
    """'true', 'false' or '' (no settle rule) of a table row."""
    return str(row.get("settled") or "").strip().lower()


def ring(ax, x, y, ms, **kw):
    """The unsettled mark at (x, y)."""
    return ax.plot([x], [y], ms=ms, gid=GID, **{**RING, **kw})


def legend_handle():
    return Line2D([], [], ms=8, label=LEGEND, **RING)


def note_settle(prov: dict, runs, links=()) -> dict:
    """Records in the figure's provenance how its runs (walls, phi, seed, settled) and branch links
    (walls, from, seed, phi, settled) ended: how many had a settle rule, and the unsettled ones."""
    runs, links = list(runs), list(links)
    prov["settle"] = {
        "with_rule": sum(1 for *_, s in runs + links if s in ("true", "false")),
        "drawn": len(runs) + len(links),
        "unsettled_runs": [[str(w), f"{float(p):.2f}", int(s)] for w, p, s, st in runs if st == "false"],
        "unsettled_links": [[str(w), f"{float(src):.2f}", int(s), f"{float(p):.2f}"]
                            for w, src, s, p, st in links if st == "false"],
    }
    return prov


def settle_text(rec: dict | None) -> str:
    """The caption's sentence on a note_settle record: the unsettled runs and links by name, that
    none is unsettled, or that the study has no settle rule."""
    if not rec:
        return ""
    if not rec["with_rule"]:
        return "No run drawn has a settle rule (time.settle): each was judged at its t_end."
    runs = [f"{w} φ̄ {p} seed {s}" for w, p, s in rec["unsettled_runs"]]
    runs += [f"{w} branch from φ̄ {src} seed {s}, link at φ̄ {p}" for w, src, s, p in rec["unsettled_links"]]
    without = rec["drawn"] - rec["with_rule"]
    tail = f" {without} more drawn without a settle rule, judged at their t_end." if without else ""
    if not runs:
        return f"None of the {rec['with_rule']} runs with a settle rule is unsettled: each ended settled.{tail}"
    return (f"Ringed: {len(runs)} of the {rec['with_rule']} runs with a settle rule ended unsettled at settle.max "
            f"(their last two windows disagree), judged on their last window: {'; '.join(runs)}.{tail}")
