"""fig6, the near-wall granular temperature against t (paper fig. 6)."""


import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from chutewave_workflow.figs import common  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs, run_of_path  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402


def _panel(ax, runs, walls) -> tuple[int, int]:
    """One walls label's seeds on one axis; returns (samples left out, samples)."""
    left_out, total = 0, 0
    for k, (h5, seed, metrics_file) in enumerate(runs):
        s = common.read_series(h5)
        a = s["attrs"]
        with open(metrics_file) as f:
            regime = json.load(f)["regime"]
        for key, side, ls in (("temperature_lo", "lo", "-"), ("temperature_hi", "hi", "--")):
            temp = np.asarray(s[key], dtype=float)
            shown = np.where(np.isfinite(temp) & (temp > 0), temp, np.nan)
            left_out += int(np.isnan(shown).sum())
            total += len(temp)
            ax.plot(s["t"], shown, ls, lw=0.8, color=f"C{k}", label=f"{side}: {a['wall_' + side]} (seed {seed}, {regime})")
    if left_out == total:
        placeholder(ax, f"{walls}: no positive near-wall temperature in any sample (the wall layers stayed empty or at rest)")
        return left_out, total
    ax.set_yscale("log")
    ax.set_ylabel(r"$\bar T$ (m$^2$/s$^2$), log axis")
    note = f"; {left_out} of {total} samples with T = 0 not drawn" if left_out else ""
    ax.set_title(f"near-wall granular temperature, {walls}, $\\bar\\phi$ = {float(a['phi_actual']):.3f}{note}", fontsize=9)
    ax.legend(fontsize=7)
    return left_out, total


def fig6_wall_temperature(runs, walls, png, pdf, prov):
    """Granular temperature in the layers next to each wall against t (paper fig. 6), on a log
    axis: a flow that never engages the walls stays at 1e-6 to 1e-2 m²/s², which a linear axis
    flattens onto zero. Samples with T <= 0 (no particle in the layer, or one at rest in it) have
    no place on it: they are left out, and the title counts them.

    `walls` is one walls label with `runs` its seeds as (run.h5, seed, metrics.json), or a list of
    labels (figures.fig6_walls as a list, e.g. FR-X of every bumpy reading) with `runs` one list
    of seeds per label: one panel each, stacked."""
    groups = [(walls, runs)] if isinstance(walls, str) else list(zip(walls, runs))
    note_runs(prov, [run_of_path(h5) for _, rs in groups for h5, _, _ in rs if run_of_path(h5)])
    fig, axes = plt.subplots(max(1, len(groups)), 1, figsize=(6.5, 4 if len(groups) <= 1 else 2.6 * len(groups)),
                             squeeze=False)  # not sharex: an empty panel's cleared ticks would clear them all
    for ax, (w, rs) in zip(axes[:, 0], groups):
        if not rs:
            placeholder(ax, f"{w} is not part of this study's grid: no near-wall temperature to plot")
            continue
        _panel(ax, rs, w)
    if not groups:
        placeholder(axes[0, 0], "no wall configuration chosen (figures.fig6_walls): no near-wall temperature to plot")
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it): params.walls is one
# label or a list, params.seeds the seeds of each completed run, params.run_walls their labels.
def from_snakemake(sm, png, pdf, prov):
    runs = list(zip(sm.input.h5, sm.params.seeds, sm.input.metrics))
    if isinstance(sm.params.walls, str):
        fig6_wall_temperature(runs, sm.params.walls, png, pdf, prov)
        return
    per = [[r for r, w in zip(runs, sm.params.run_walls) if w == label] for label in sm.params.walls]
    fig6_wall_temperature(per, list(sm.params.walls), png, pdf, prov)
