"""fig7, the wall design's near-wall temperature ratio T_hi/T_lo against each wall parameter
(tables/wall_design.csv, walldesign.py)."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow import walldesign  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402


def fig7_wall_ratio(wall_design_csv, d, png, pdf, prov):
    """T_hi/T_lo (log axis; error bars one standard error over seeds, walldesign.py) of each wall
    design against each wall parameter the designs vary, one panel per parameter, with the line
    T_hi/T_lo = 1. A line joins the designs that differ in that parameter alone."""
    note_runs(prov, "all")
    rows = [r for r in tables.read_csv(wall_design_csv) if r["ratio"] != ""]
    params = walldesign.varied(rows)
    if not rows:
        fig, ax = plt.subplots(figsize=(6, 2.5))
        placeholder(ax, "no wall design with a positive near-wall temperature on both walls: T_hi/T_lo undefined")
        save_figure(fig, png, pdf, prov)
        return
    panels = params or [None]
    ncol = min(3, len(panels))
    nrow = -(-len(panels) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow + 0.4), sharey=True, squeeze=False)
    phis = sorted({r["phi"] for r in rows}, key=float)
    for ax, p in zip(axes.ravel(), panels):
        if p is None:  # one design, or designs that differ in nothing the table records
            cats = [r["walls"] for r in rows]
        elif p.split("_", 1)[1] in walldesign.NUMERIC:
            cats = None
        else:
            cats = sorted({walldesign.param_key(r[p]) for r in rows})
        def xof(r):
            if p is None:
                return cats.index(r["walls"])
            return walldesign.param_x(p, r[p], d) if cats is None else cats.index(walldesign.param_key(r[p]))
        groups = {}
        for r in rows:
            if p is not None and r[p] == "":
                continue
            others = tuple(walldesign.param_key(r[c]) for c in params if c != p)
            groups.setdefault((r["phi"], others), []).append(r)
        name_lines = len(phis) == 1 and 1 < len(groups) <= 8
        for k, ((phi, _), rs) in enumerate(sorted(groups.items())):
            rs = sorted(rs, key=xof)
            x = [xof(r) for r in rs]
            y = np.array([float(r["ratio"]) for r in rs])
            lo = np.array([float(r["ratio_low"]) if r["ratio_low"] != "" else float(r["ratio"]) for r in rs])
            hi = np.array([float(r["ratio_high"]) if r["ratio_high"] != "" else float(r["ratio"]) for r in rs])
            colour = f"C{phis.index(phi) % 10}" if len(phis) > 1 else f"C{k % 10}"
            if len(phis) > 1:
                label = f"φ̄ = {phi}"
            elif name_lines:
                label = walldesign.params_text({c: rs[0][c] for c in params if c != p}, d)
            else:
                label = None
            ax.errorbar(x, y, yerr=[y - lo, hi - y], marker="o", ms=4, lw=0.8, capsize=2, color=colour, alpha=0.8,
                        label=label or None)
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_yscale("log")
        if cats is not None:
            ax.set_xlim(-0.5, len(cats) - 0.5)
        if p is None:
            ax.set_xticks(range(len(cats)), cats, rotation=30, ha="right", fontsize=7)
        elif cats is not None:
            ax.set_xticks(range(len(cats)), cats)
            ax.set_xlabel(walldesign.param_name(p))
        else:
            ax.set_xlabel(walldesign.param_name(p) + (" / d" if p.split("_", 1)[1] in walldesign.LENGTHS else ""))
        ax.set_ylabel(r"$T_{hi}/T_{lo}$")
        handles, labels = ax.get_legend_handles_labels()
        if handles:
            uniq = dict(zip(labels, handles))
            ax.legend(uniq.values(), uniq.keys(), fontsize=6)
    for ax in axes.ravel()[len(panels):]:
        ax.set_visible(False)
    fig.suptitle("near-wall temperature ratio of each wall design (dashed: T_hi = T_lo; bars: one s.e. over seeds)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig7_wall_ratio(sm.input.wall_design, sm.params.d, png, pdf, prov)
