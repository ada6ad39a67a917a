"""fig6, the near-wall granular temperature against t (paper fig. 6)."""


import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figs import common  # noqa: E402
from figs.common import placeholder  # noqa: E402
from figs.provenance import save_figure  # noqa: E402


def fig6_wall_temperature(runs, walls, png, pdf, prov):
    """Granular temperature in the layers next to each wall against t (paper fig. 6)."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    if not runs:
        placeholder(ax, f"{walls} is not part of this study's grid")
        save_figure(fig, png, pdf, prov)
        return
    positive = True
    for k, (h5, seed, metrics_file) in enumerate(runs):
        s = common.read_series(h5)
        a = s["attrs"]
        with open(metrics_file) as f:
            regime = json.load(f)["regime"]
        for key, side, ls in (("temperature_lo", "lo", "-"), ("temperature_hi", "hi", "--")):
            ax.plot(s["t"], s[key], ls, lw=0.8, color=f"C{k}", label=f"{side}: {a['wall_' + side]} (seed {seed}, {regime})")
            positive = positive and bool(np.all(s[key] > 0))
    if positive:
        ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\bar T$ (m$^2$/s$^2$)")
    ax.set_title(f"near-wall granular temperature, {walls}, $\\bar\\phi$ = {float(a['phi_actual']):.3f}", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig6_wall_temperature(list(zip(sm.input.h5, sm.params.seeds, sm.input.metrics)), sm.params.walls, png, pdf, prov)
