"""fig8, ref. [7]'s Hopf bifurcation: A² of the oscillating FR-FR and BS-BS runs against solid fraction
with the fit A² = b (phi_cr - phi) (hopf.py)."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.tables import OSCILLATING  # noqa: E402
from chutewave_workflow import hopf  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402


def fig8_hopf(regimes_csv, png, pdf, prov):
    """Ref. [7]'s Hopf bifurcation (hopf.py): the squared z_COM amplitude A² of every oscillating
    run of the FR-FR and BS-BS wall classes (tables.Walls) against phi, with the line A² = b (phi_cr - phi) fitted over the band's
    upper branch and phi_cr with one standard error."""
    runs = tables.read_csv(regimes_csv)
    pairs = tables.Walls(runs).symmetric()  # the walls labels of classes FR-FR and BS-BS
    note_runs(prov, [(r["walls"], r["phi"], r["seed"]) for r in runs if r["walls"] in pairs
                     and r["regime"] in OSCILLATING and r["amplitude_m"] != ""])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    notes = []
    for k, w in enumerate(pairs):
        osc = [r for r in runs if r["walls"] == w and r["regime"] in OSCILLATING and r["amplitude_m"] != ""]
        if not osc:
            notes.append(f"{w}: no oscillating run")
            continue
        colour = f"C{k}"
        ax.plot([float(r["phi"]) for r in osc], [1e6 * float(r["amplitude_m"]) ** 2 for r in osc], "o", ms=4,
                color=colour, alpha=0.7, label=f"{w} runs")
        res = hopf.fit(osc)
        if res is None:
            notes.append(f"{w}: fewer than three phi on the upper branch, no fit")
            continue
        x0 = res["points"][0][0]
        xs = np.linspace(x0, res["phi_cr"], 50)
        ax.plot(xs, 1e6 * res["slope"] * (xs - res["phi_cr"]), "-", color=colour, lw=1,
                label=f"{w}: φ̄_cr = {res['phi_cr']:.3f} ± {res['phi_cr_se']:.3f}")
        ax.errorbar([res["phi_cr"]], [0.0], xerr=[res["phi_cr_se"]], marker="v", color=colour, capsize=3)
    if not ax.lines:
        placeholder(ax, "; ".join(notes) or f"no oscillating {pairs[0]} or {pairs[1]} run")
    else:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel(r"$\bar\phi$")
        ax.set_ylabel(r"$A^2$ (mm²), z$_{COM}$ amplitude squared")
        ax.legend(fontsize=7)
        if notes:
            ax.set_title("; ".join(notes), fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig8_hopf(sm.input.regimes, png, pdf, prov)
