"""fig5, the scaled frequency f sqrt(d/g) against solid fraction (paper fig. 5)."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402


def fig5_scaled_frequency(regimes_csv, frequencies_csv, walls_list, png, pdf, prov):
    """Scaled frequency f sqrt(d/g) against phi for the given wall configurations (paper fig. 5):
    each oscillating seed as a point, the mean over seeds with its standard deviation as a line."""
    runs = tables.read_csv(regimes_csv)
    freq = tables.read_csv(frequencies_csv)
    note_runs(prov, [(r["walls"], r["phi"], r["seed"]) for r in runs if r["walls"] in walls_list
                     and r["regime"] in tables.OSCILLATING and r["scaled_frequency"] != ""])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    markers = ["o", "s", "^", "D", "v"]
    plotted = 0
    for k, walls in enumerate(walls_list):
        pts = [(float(r["phi"]), float(r["scaled_frequency"])) for r in runs
               if r["walls"] == walls and r["regime"] in tables.OSCILLATING and r["scaled_frequency"] != ""]
        if pts:
            ax.scatter(*zip(*pts), marker=markers[k % len(markers)], s=14, alpha=0.5, label=f"{walls} (seeds)")
        mean = sorted((float(r["phi"]), float(r["scaled_frequency_mean"]), float(r["scaled_frequency_std"] or 0))
                      for r in freq if r["walls"] == walls and r["scaled_frequency_mean"] != "")
        if mean:
            p, m, s = zip(*mean)
            ax.errorbar(p, m, yerr=s, marker=markers[k % len(markers)], capsize=3, label=f"{walls} (mean ± std)")
            plotted += 1
    if not plotted:
        placeholder(ax, f"no {' or '.join(walls_list)} run oscillates in this study: no frequency to plot")
    else:
        ax.set_xlabel(r"solid fraction $\bar\phi$")
        ax.set_ylabel(r"$f\sqrt{d/g}$")
        ax.legend(fontsize=8)
    ax.set_title("scaled frequency of the z_COM oscillation", fontsize=9)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig5_scaled_frequency(sm.input.regimes, sm.input.frequencies, sm.params.walls, png, pdf, prov)
