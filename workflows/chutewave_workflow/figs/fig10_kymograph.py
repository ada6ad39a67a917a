"""fig10, the wave in space and time: a kymograph of the solid fraction phi(z, t) and the
streamwise velocity v_y(z, t) across the gap of the oscillating run fig3 shows (the first wall
configuration that has one), with z_COM(t) drawn over it. It reads /profiles_window, the
instantaneous profiles the engine records inside output.profile_window; a run without them has
only /profiles, whose windows (output.profile_every) are drawn with a note when they are too
long to resolve the wave (fewer than 10 per period). Window profiles asked for past the run's
actual end (time.settle may stop it early) are not written: the title and the caption say which."""


import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from chutewave_workflow.figs import common  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs, run_of_path  # noqa: E402
from chutewave_workflow.figs.fig3_zcom import fig3_choice  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402
from chutewave_workflow.figs.run_end import asked_window_times, missing_record, missing_sentence, run_end  # noqa: E402


def read_profiles(h5: str) -> dict | None:
    """/profiles_window if the run has it, else /profiles: z_edges, t, phi, vy and which group."""
    import h5py

    with h5py.File(h5, "r") as f:
        for group in ("profiles_window", "profiles"):
            if group in f and len(f[group]["t"]) > 0:
                g = f[group]
                return {"group": group, "z_edges": np.asarray(g["z_edges"]), "t": np.asarray(g["t"]),
                        "phi": np.asarray(g["phi"]), "vy": np.asarray(g["vy"])}
    return None


def kymograph_choice(chosen):
    """Of fig3's runs [(walls, h5, metrics)], the first that oscillates (oscillatory, else
    decaying); where none does, fig3's first run, as fig3 itself falls back (its title says the
    regime)."""
    regimes = []
    for walls, h5, mfile in chosen:
        with open(mfile) as f:
            regimes.append((json.load(f)["regime"], walls, h5, mfile))
    for want in ("oscillatory", "decaying"):
        for regime, walls, h5, mfile in regimes:
            if regime == want:
                return walls, h5, mfile
    return tuple(chosen[0]) if chosen else None


def fig10_kymograph(choice, png, pdf, prov):
    note_runs(prov, [run_of_path(choice[1])] if choice and run_of_path(choice[1]) else [])
    if choice is None:
        fig, ax = plt.subplots(figsize=(7, 2.5))
        placeholder(ax, "this study has no run of fig3's wall configurations: nothing to draw in space and time")
        save_figure(fig, png, pdf, prov)
        return
    walls, h5, mfile = choice
    with open(mfile) as f:
        m = json.load(f)
    prof = read_profiles(h5)
    missing = missing_record("window profiles (output.profile_window)", asked_window_times(h5), run_end(h5))
    gap = f" {missing_sentence(missing)}" if missing else ""
    if missing:
        prov["missing"] = [missing]
    if prof is None:
        fig, ax = plt.subplots(figsize=(7, 2.5))
        placeholder(ax, f"{walls}: the run recorded no profiles.{gap}")
        save_figure(fig, png, pdf, prov)
        return
    s = common.read_series(h5)
    d, lz = float(s["attrs"]["d"]), float(s["attrs"]["box"][2])
    t, z_edges = prof["t"], prof["z_edges"] / d
    # cells centred on the profiles' times: edges halfway between them
    dt = np.diff(t) if len(t) > 1 else np.array([1.0])
    t_edges = np.concatenate([[t[0] - dt[0] / 2], t[:-1] + dt / 2, [t[-1] + dt[-1] / 2]])
    period = 1.0 / float(m["frequency_hz"]) if m.get("frequency_hz") else None
    per_period = period / float(np.median(dt)) if period and len(t) > 1 else None
    keep = (s["t"] >= t_edges[0]) & (s["t"] <= t_edges[-1])
    zc = s["com"][keep, 2] / d
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, key, label, cmap in ((axes[0], "phi", r"solid fraction $\phi$", "viridis"),
                                 (axes[1], "vy", r"$v_y$ (m/s)", "magma")):
        mesh = ax.pcolormesh(t_edges, z_edges, prof[key].T, cmap=cmap, shading="flat")
        fig.colorbar(mesh, ax=ax, label=label)
        ax.plot(s["t"][keep], zc, color="w", lw=0.8, label=r"$z_{COM}$")
        ax.set_ylabel("z / d")
        ax.set_ylim(0, lz / d)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[1].set_xlabel("t (s)")
    res = (f"{per_period:.1f} profiles per period of {period:.3g} s" if per_period else "no measured period")
    coarse = per_period is not None and per_period < 10
    axes[0].set_title(f"{walls}, $\\bar\\phi$ = {float(s['attrs']['phi_actual']):.3f}, {m['regime']}: /{prof['group']}, {res}"
                      + (" (too coarse to resolve the wave: set output.profile_window)" if coarse else "")
                      + (f"\n{gap.strip()}" if gap else ""), fontsize=8)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    runs = [(w, phi, seed, h5, mf) for (w, phi, seed), h5, mf in zip(sm.params.runs, sm.input.h5, sm.input.metrics)]
    fig10_kymograph(kymograph_choice(fig3_choice(runs, sm.params.walls, sm.params.target)), png, pdf, prov)
