"""fig9, how often the walls engage: per wall configuration, the share of seeds whose flow the walls
hold (any regime but accelerated and jammed) against solid fraction, with its 95 % Wilson interval
(shares.py; tables/frequencies.csv), each point labelled k/n seeds."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402


def fig9_engagement(frequencies_csv: str, walls_order, png, pdf, prov, labels=None):
    note_runs(prov, "all")
    rows = [r for r in tables.read_csv(frequencies_csv) if r.get("engaged_share", "") != ""]
    labels = dict(zip(walls_order, labels or walls_order))
    fig, ax = plt.subplots(figsize=(6.5, 4))
    shown = [w for w in walls_order if any(r["walls"] == w for r in rows)]
    if not shown:
        placeholder(ax, "no cell with a classified run: no share to draw")
        save_figure(fig, png, pdf, prov)
        return
    # a small sideways offset per configuration keeps intervals at the same phi apart
    step = 0.0015 if len(shown) > 1 else 0.0
    for k, walls in enumerate(shown):
        pts = sorted((float(r["phi"]), r) for r in rows if r["walls"] == walls)
        x = [p + (k - (len(shown) - 1) / 2) * step for p, _ in pts]
        y = [float(r["engaged_share"]) for _, r in pts]
        lo = [v - float(r["engaged_low"]) for v, (_, r) in zip(y, pts)]
        hi = [float(r["engaged_high"]) - v for v, (_, r) in zip(y, pts)]
        colour = f"C{k % 10}"
        ax.errorbar(x, y, yerr=[lo, hi], marker="o", ms=4, lw=0.9, capsize=3, color=colour, label=labels[walls])
        for xi, yi, (_, r) in zip(x, y, pts):
            n = int(r["n_engaged"]), int(r["n_engaged"]) + sum(int(r[f"n_{g}"]) for g in ("accelerated", "jammed"))
            ax.annotate(f"{n[0]}/{n[1]}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=6, color=colour)
    ax.set_ylim(-0.05, 1.1)
    ax.set_xlabel(r"solid fraction $\bar\phi$")
    ax.set_ylabel("share of seeds the walls hold")
    ax.set_title("walls engaged (oscillatory, decaying or steady) over seeds; bars: 95 % Wilson interval; k/n seeds",
                 fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig9_engagement(sm.input.frequencies, sm.params.walls, png, pdf, prov, labels=sm.params.labels)
