"""fig2, the regime map (paper fig. 2b): wall configuration x solid fraction, one colour per regime,
cells split by runs where seeds disagree, a ring on the part of a cell whose runs ended unsettled."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.figs import common  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402
from chutewave_workflow.figs.settled import legend_handle, note_settle, ring, status  # noqa: E402


def fig2_regime_map(frequencies_csv: str, walls_order, phis, png, pdf, prov, labels=None, regimes_csv=None):
    """Regime map: wall configuration (any wall design of the grid, one row each, labelled by
    `labels` where given) x phi, one colour per regime (paper fig. 2b). The runs of regimes.csv
    that ended unsettled (settled == "false") ring the part of their cell of the regime they got."""
    note_runs(prov, "all")
    rows = tables.read_csv(frequencies_csv)
    cell = {(r["walls"], r["phi"]): r for r in rows}
    runs = [r for r in tables.read_csv(regimes_csv) if r["walls"] in walls_order] if regimes_csv else []
    if regimes_csv:
        note_settle(prov, [(r["walls"], r["phi"], r["seed"], status(r)) for r in runs])
    unsettled: dict[tuple, int] = {}  # (walls, phi, regime): runs that ended unsettled
    for r in runs:
        if status(r) == "false":
            key = (r["walls"], f"{float(r['phi']):.2f}", r["regime"])
            unsettled[key] = unsettled.get(key, 0) + 1
    labels = list(labels) if labels else list(walls_order)
    width = max(6.0, 1.6 + 0.6 * len(phis) + 0.07 * max((len(t) for t in labels), default=0))
    fig, ax = plt.subplots(figsize=(width, 2.2 + 0.4 * max(len(walls_order), 1.5)))
    for j, walls in enumerate(walls_order):
        for i, phi in enumerate(phis):
            r = cell.get((walls, phi))
            if r is None:
                continue
            # Where seeds disagree the cell is split, the majority regime first, each part as wide
            # as its share of the runs: a stochastic onset shows as a split, not as one colour.
            counts = tables.parse_regime_counts(r["regime_counts"])
            parts = [(r["regime"], counts.get(r["regime"], 0))] + sorted(
                ((k, n) for k, n in counts.items() if k != r["regime"]), key=lambda kn: (-kn[1], kn[0]))
            total, x0 = max(sum(counts.values()), 1), i - 0.45
            for regime, n in parts:
                if n:
                    w = 0.9 * n / total
                    ax.add_patch(plt.Rectangle((x0, j - 0.4), w, 0.8, color=common.REGIME_COLOURS[regime]))
                    # the seeds of each part, printed on the part they count (a cell of one seed needs none)
                    if total > 1:
                        ax.text(x0 + w / 2, j, str(n), ha="center", va="center", fontsize=7, color="white")
                    if unsettled.get((walls, f"{float(phi):.2f}", regime)):
                        ring(ax, x0 + w / 2, j, ms=min(16.0, 4 + 40 * w))
                    x0 += w
    ax.set_xlim(-0.6, len(phis) - 0.4)
    ax.set_ylim(-0.6, len(walls_order) - 0.4)
    ax.set_xticks(range(len(phis)), phis, rotation=60 if len(phis) > 10 else 0)
    ax.set_yticks(range(len(walls_order)), labels, fontsize=8 if len(walls_order) > 6 else None)
    ax.set_xlabel(r"solid fraction $\bar\phi$")
    ax.set_title("flow regime over seeds: a cell is split where seeds disagree (majority left), "
                 "each part with its seeds", fontsize=8)
    handles = [Patch(color=common.REGIME_COLOURS[k], label=common.REGIME_LABELS[k]) for k in common.REGIME_COLOURS]
    if unsettled:
        handles.append(legend_handle())
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, min(0.14, 0.75 / fig.get_figheight()), 1, 1))  # the legend needs about 0.75 in
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig2_regime_map(sm.input.frequencies, sm.params.walls, sm.params.phis, png, pdf, prov, labels=sm.params.labels,
                    regimes_csv=sm.input.regimes)
