"""fig3, z_COM(t) of one run per wall configuration (paper fig. 3), with a ten-period zoom."""


import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.figs import common  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs, run_of_path  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402


def fig3_choice(runs, walls_list, target):
    """Per wall configuration, the run fig3 shows, as (walls, h5, metrics file): among its runs
    [(walls, phi, seed, h5, metrics)], those classified oscillatory, else decaying, else all;
    of these the phi nearest target, then the lowest seed."""
    chosen = []
    for walls in walls_list:
        mine = []
        for w, phi, seed, h5, mfile in runs:
            if w == walls:
                with open(mfile) as f:
                    mine.append((json.load(f)["regime"], float(phi), int(seed), h5, mfile))
        for pool in ([r for r in mine if r[0] == "oscillatory"], [r for r in mine if r[0] == "decaying"], mine):
            if pool:
                _, _, _, h5, mfile = min(pool, key=lambda r: (abs(r[1] - float(target)), r[1], r[2]))
                chosen.append((walls, h5, mfile))
                break
    return chosen

def fig3_zcom(runs, png, pdf, prov):
    """z_COM(t) - Lz/2 in units of d for each wall configuration (paper fig. 3), with the run's
    regime and the start of the analysis window: the whole run, and beside it its last ten
    periods (of the measured frequency; the last 0.5 s when there is none) so that the waves show."""
    note_runs(prov, [run_of_path(h5) for _, h5, _ in runs if run_of_path(h5)])
    fig, axes = plt.subplots(len(runs), 2, figsize=(10, 1.2 + 1.6 * len(runs)), squeeze=False,
                             gridspec_kw={"width_ratios": [3, 2]})
    for (ax, zoom), (walls, h5, metrics_file) in zip(axes, runs):
        s = common.read_series(h5)
        a = s["attrs"]
        d, lz = float(a["d"]), float(a["box"][2])
        t, z = s["t"], (s["com"][:, 2] - lz / 2) / d
        ax.plot(t, z, lw=0.6, color="k")
        with open(metrics_file) as f:
            m = json.load(f)
        t0 = common.analysis_start(m)
        if t0 is not None:
            ax.axvspan(float(t[0]), t0, color="0.9", lw=0, label="transient (not analysed)")
        oscillating = m.get("frequency_hz") is not None and m["regime"] in tables.OSCILLATING
        f_txt = f", f = {m['frequency_hz']:.3g} Hz" if oscillating else ""
        ax.set_title(f"{walls}, $\\bar\\phi$ = {float(a['phi_actual']):.3f}: {m['regime']}{f_txt}", fontsize=9, loc="left")
        ax.set_ylabel(r"$(z_{COM}-L_z/2)/d$")
        span = 10.0 / float(m["frequency_hz"]) if oscillating else 0.5
        keep = t >= float(t[-1]) - span
        zoom.plot(t[keep], z[keep], lw=0.8, color="k", marker=".", ms=2)
        zoom.set_title(f"last {span:.2g} s" + (" (10 periods)" if oscillating else ""), fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    runs = [(w, phi, seed, h5, mf) for (w, phi, seed), h5, mf in zip(sm.params.runs, sm.input.h5, sm.input.metrics)]
    fig3_zcom(fig3_choice(runs, sm.params.walls, sm.params.target), png, pdf, prov)
