"""fig6, the near-wall granular temperature against t (paper fig. 6)."""


import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figs import common  # noqa: E402
from figs.common import placeholder  # noqa: E402
from figs.drawn import note_runs, run_of_path  # noqa: E402
from figs.provenance import save_figure  # noqa: E402


def fig6_wall_temperature(runs, walls, png, pdf, prov):
    """Granular temperature in the layers next to each wall against t (paper fig. 6), on a log
    axis: a flow that never engages the walls stays at 1e-6 to 1e-2 m²/s², which a linear axis
    flattens onto zero. Samples with T <= 0 (no particle in the layer, or one at rest in it) have
    no place on it: they are left out, and the title counts them."""
    note_runs(prov, [run_of_path(h5) for h5, _, _ in runs if run_of_path(h5)])
    fig, ax = plt.subplots(figsize=(6.5, 4))
    if not runs:
        placeholder(ax, f"{walls} is not part of this study's grid: no near-wall temperature to plot")
        save_figure(fig, png, pdf, prov)
        return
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
        save_figure(fig, png, pdf, prov)
        return
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\bar T$ (m$^2$/s$^2$), log axis")
    note = f"; {left_out} of {total} samples with T = 0 not drawn" if left_out else ""
    ax.set_title(f"near-wall granular temperature, {walls}, $\\bar\\phi$ = {float(a['phi_actual']):.3f}{note}", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig6_wall_temperature(list(zip(sm.input.h5, sm.params.seeds, sm.input.metrics)), sm.params.walls, png, pdf, prov)
