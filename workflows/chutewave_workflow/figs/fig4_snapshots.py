"""fig4, snapshots of one run in the z-y plane at the paper's times (paper fig. 4); a time past the
run's actual end (time.settle may stop it early) is a panel that says so."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from chutewave_workflow import cwflow  # noqa: E402
from chutewave_workflow.figs import common  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs, run_of_path  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402
from chutewave_workflow.figs.run_end import missing_record, missing_sentence, past_end, run_end  # noqa: E402


def fig4_snapshots(h5, times, walls, png, pdf, prov):
    """Snapshots of one run at the (scaled) paper times: particles of a slab around x = Lx/2 in
    the z-y plane, drawn to size, coloured by v_z (paper fig. 4). A time past the run's end has no
    snapshot: its panel says when the run ended, and so does the caption (prov["missing"])."""
    note_runs(prov, [run_of_path(h5)] if h5 is not None and run_of_path(h5) else [])
    if h5 is None:
        fig, ax = plt.subplots(figsize=(6, 2))
        placeholder(ax, f"{walls} is not part of this study's grid: no snapshots")
        save_figure(fig, png, pdf, prov)
        return
    snaps = common.read_snapshots(h5)
    a = cwflow.h5_root_attrs(h5)
    lx, ly, lz = (float(v) for v in a["box"])
    d = float(a["d"])
    t_end = run_end(h5)
    gone = past_end(times, t_end)
    missing = missing_record("snapshots", times, t_end)
    if missing:
        prov["missing"] = [missing]
    if not snaps and len(gone) < len(times):
        raise ValueError(f"{h5}: no /snapshots to draw")
    # the snapshot nearest each time the run reached; None for a time past its end
    chosen = [None if t in gone else min(snaps, key=lambda s: abs(s["t"] - t)) for t in (float(x) for x in times)]
    fig, axes = plt.subplots(1, len(chosen), figsize=(1.9 * len(chosen) + 0.8, 3.6), sharey=True, squeeze=False)
    vmax = max((float(np.abs(s["velocity"][:, 2]).max()) for s in chosen if s), default=0.0) or 1.0
    slab = min(lx / 2, 4 * d)  # a few layers: deeper slabs hide the structure behind overlaps
    coll = None
    for ax, t_want, s in zip(axes[0], times, chosen):
        if s is None:
            ax.text(0.5, 0.5, f"t = {float(t_want):.3g} s:\nnot recorded,\nthe run ended\nat t = {t_end:.3g} s",
                    ha="center", va="center", transform=ax.transAxes, fontsize=8)
            ax.set_title(f"t = {float(t_want):.3g} s", fontsize=8)
            ax.set_xlim(0, lz * 1e3)  # the size of a drawn panel
            ax.set_ylim(0, ly * 1e3)
            ax.set_aspect("equal")
            ax.set_xticks([])
            continue
        x, y, z = s["position"].T
        keep = np.abs(np.mod(x, lx) - lx / 2) <= slab / 2
        offsets = np.column_stack([z[keep] * 1e3, np.mod(y[keep], ly) * 1e3])
        diam = 2e3 * s["radius"][keep]
        coll = EllipseCollection(diam, diam, np.zeros_like(diam), units="xy", offsets=offsets,
                                 offset_transform=ax.transData, cmap="coolwarm", norm=plt.Normalize(-vmax, vmax))
        coll.set_array(s["velocity"][keep, 2])
        ax.add_collection(coll)
        ax.set_xlim(0, lz * 1e3)
        ax.set_ylim(0, ly * 1e3)
        ax.set_aspect("equal")
        ax.set_title(f"t = {s['t']:.3g} s" + ("" if abs(s["t"] - t_want) <= 1e-3 * max(t_want, 1e-3) else f"\n(wanted {t_want:.3g})"), fontsize=8)
        ax.set_xlabel("z (mm)")
    axes[0, 0].set_ylabel("y (mm)")
    if coll is not None:
        fig.colorbar(coll, ax=axes[0].tolist(), label=r"$v_z$ (m/s)", shrink=0.8)
    fig.suptitle(f"{walls}, lo {a['wall_lo']} / hi {a['wall_hi']}, $\\bar\\phi$ = {float(a['phi_actual']):.3f}, slab |x - Lx/2| < {slab * 500:.1f} mm"
                 + (f"\n{missing_sentence(missing)}" if missing else ""), fontsize=9)
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig4_snapshots(sm.input.h5[0] if sm.input.h5 else None, sm.params.times, sm.params.walls, png, pdf, prov)
