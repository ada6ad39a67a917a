"""fig12, the wave as it moves (issue 23, item 3): an animation (GIF) of a cross-section of the
snapshots of the oscillating run fig3 and fig10 show, over at least two periods of its wave, and a
still (PNG, PDF) of one period of it as a strip of frames.

The cross-section is a slab across x, |x - Lx/2| < w/2 with fig4's w = min(Lx/2, 4 d), drawn to
size in the (y, z) plane with the gap z vertical: the cross-stream wave moves the dense plug up and
down the frame, as z runs in fig10's kymograph beside it. y is taken in the frame that moves with
the mean flow (y - the integral of the mean v_y from /series, folded into the periodic box): the
flow crosses the box several times between two snapshots, so in the fixed frame the particles
would jump at random along y. Particles are coloured by their speed |v| on one scale for all
frames. Beside the section: the solid fraction phi(z) of the whole snapshot (dashed: its mean over
the frames) and z_COM(t) over the frames with the frame's time marked.

The frames are the run's last stretch of snapshots recorded at least MIN_FRAMES_PER_PERIOD times a
period of the measured frequency that covers MIN_PERIODS periods (output.snapshots). Where fig3's
runs do not oscillate, or the run has no such stretch, the figure is a placeholder that says why
and the GIF one frame saying the same, so that the rule's outputs are always made. Snapshots asked
for past the run's actual end (time.settle may stop it early) are not written: the placeholder or
the still's title and the caption say which times are missing and when the run ended. The GIF
carries the figure's provenance record (JSON) in its comment extension."""


import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from chutewave_workflow import cwflow  # noqa: E402
from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.figs import common  # noqa: E402
from chutewave_workflow.figs.common import placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_runs, run_of_path  # noqa: E402
from chutewave_workflow.figs.fig3_zcom import fig3_choice  # noqa: E402
from chutewave_workflow.figs.fig10_kymograph import kymograph_choice  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402
from chutewave_workflow.figs.run_end import asked_snapshots, missing_record, missing_sentence, run_end  # noqa: E402

MIN_FRAMES_PER_PERIOD = 6  # fewer frames a period and the wave's phases are no longer seen
MIN_PERIODS = 2  # the issue's: the wave over at least two periods
FRAMES_PER_PERIOD_WANTED = 12  # denser snapshots are thinned to about this many a period ...
MAX_FRAMES = 90  # ... and the last MAX_FRAMES kept (>= 3.7 periods then), so the GIF stays small
FRAME_MS = 120  # display time of a frame in the GIF
GIF_DPI = 80
STRIP_FRAMES = 8  # the still shows at most this many frames of the first period


def slab_width(box, d) -> float:
    """Thickness of the cross-section (m): fig4's, a few layers (a deeper slab hides the structure
    behind overlapping particles), at most half the box."""
    return min(float(box[0]) / 2, 4 * float(d))


def cross_section(position, box, d) -> np.ndarray:
    """Mask of the particles whose centre lies in the slab |x - Lx/2| < w/2 (x folded into the
    periodic box)."""
    lx = float(box[0])
    return np.abs(np.mod(np.asarray(position)[:, 0], lx) - lx / 2) < slab_width(box, d) / 2


def animation_frames(times, period: float):
    """(indices of the frames in `times`, why there are none): the last stretch of consecutive
    snapshots at most period / MIN_FRAMES_PER_PERIOD apart that spans MIN_PERIODS periods, thinned
    to about FRAMES_PER_PERIOD_WANTED a period and cut to its last MAX_FRAMES."""
    times = np.asarray(times, dtype=float)
    order = np.argsort(times, kind="stable")
    t = times[order]
    gap = period / MIN_FRAMES_PER_PERIOD
    # stretches of consecutive snapshots: cut where two are further apart than `gap`
    cuts = np.flatnonzero(np.diff(t) > gap * (1 + 1e-9)) + 1
    stretches = np.split(np.arange(len(t)), cuts) if len(t) else []
    need = MIN_PERIODS * period * (1 - 1e-9)
    good = [s for s in stretches if len(s) > 1 and t[s[-1]] - t[s[0]] >= need]
    if not good:
        best = max((t[s[-1]] - t[s[0]] for s in stretches if len(s) > 1), default=0.0)
        return [], (f"its snapshots ({len(t)}) have no stretch at most {gap * 1e3:.3g} ms apart ({MIN_FRAMES_PER_PERIOD} a "
                    f"period of {period * 1e3:.3g} ms) that covers {MIN_PERIODS} periods (the longest covers "
                    f"{best / period:.2g}): add output.snapshots every {gap * 1e3:.2g} ms or less over "
                    f"{MIN_PERIODS * period:.3g} s or more")
    s = good[-1]
    step = max(1, int(math.floor((period / FRAMES_PER_PERIOD_WANTED) / float(np.median(np.diff(t[s]))))))
    s = s[::-1][::step][::-1]  # thinned from the end, so the last snapshot stays
    return [int(order[i]) for i in s[-MAX_FRAMES:]], ""


def comoving_shift(t_series, vy_series, times) -> np.ndarray:
    """How far the mean flow has moved along y (m) at each of `times` since the first of them: the
    integral of the mean v_y of /series (trapezoidal, interpolated at the times)."""
    t_series, vy_series = np.asarray(t_series, float), np.asarray(vy_series, float)
    y = np.concatenate([[0.0], np.cumsum(0.5 * (vy_series[1:] + vy_series[:-1]) * np.diff(t_series))])
    at = np.interp(np.asarray(times, float), t_series, y)
    return at - at[0]


def solid_fraction(position, radius, box, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """phi(z) of a snapshot: the volume of the particles whose centre lies in each of `bins` slabs
    of z over the slab's volume (as /profiles bins them); bin centres and phi."""
    lx, ly, lz = (float(v) for v in box)
    edges = np.linspace(0.0, lz, bins + 1)
    vol, _ = np.histogram(np.asarray(position)[:, 2], bins=edges, weights=4.0 / 3.0 * np.pi * np.asarray(radius) ** 3)
    return 0.5 * (edges[1:] + edges[:-1]), vol / (lx * ly * (lz / bins))


def _write_gif(images, gif, prov) -> None:
    """The frames as a looping GIF, the provenance record in its comment, written atomically."""
    text = json.dumps(prov, sort_keys=True, separators=(",", ":"), ensure_ascii=True).encode("ascii")
    with cwflow.atomic_path(gif) as tmp:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:], duration=FRAME_MS, loop=0,
                       comment=text, optimize=False)


def read_gif(path) -> dict:
    """frames, duration of a frame (ms) and the provenance record of an animation written here."""
    from PIL import Image

    with Image.open(path) as im:
        if im.format != "GIF":
            raise ValueError(f"{path}: not a GIF ({im.format})")
        comment = im.info.get("comment", b"")
        return {"frames": im.n_frames, "duration_ms": im.info.get("duration"), "size": im.size,
                "provenance": json.loads(comment) if comment else None}


def _image(fig):
    """The figure as a palette image (a GIF frame)."""
    from PIL import Image

    fig.canvas.draw()
    w, h = fig.canvas.get_width_height()
    rgb = Image.frombuffer("RGBA", (w, h), bytes(fig.canvas.buffer_rgba()), "raw", "RGBA", 0, 1).convert("RGB")
    return rgb.quantize(colors=255, method=Image.Quantize.MEDIANCUT)


def _placeholder(text, png, pdf, gif, prov) -> None:
    fig, ax = plt.subplots(figsize=(7, 2.5), dpi=GIF_DPI)
    placeholder(ax, text)
    prov["animation"] = {"frames": 1, "placeholder": text}
    _write_gif([_image(fig)], gif, prov)
    save_figure(fig, png, pdf, prov)


def _section(ax, pos_y, z, radius, speed, norm, d, box):
    """The particles of the section drawn to size at (y, z) in units of d, coloured by speed."""
    diam = 2 * np.asarray(radius) / d
    coll = EllipseCollection(diam, diam, np.zeros_like(diam), units="xy", offsets=np.column_stack([pos_y / d, z / d]),
                             offset_transform=ax.transData, cmap="viridis", norm=norm)
    coll.set_array(np.asarray(speed))
    ax.add_collection(coll)
    ax.set_xlim(0, float(box[1]) / d)
    ax.set_ylim(0, float(box[2]) / d)
    ax.set_aspect("equal")
    return coll


def fig12_animation(choice, png, pdf, gif, prov) -> dict:
    """The animation of `choice` (walls, run.h5, metrics.json: fig10's run) as GIF and its still as
    PNG and PDF, or placeholders that say why; returns what was drawn (frames, times, slab)."""
    runs = [run_of_path(choice[1])] if choice and run_of_path(choice[1]) else []
    if choice is None:
        note_runs(prov, [])
        _placeholder("this study has no run of fig3's wall configurations: no wave to animate", png, pdf, gif, prov)
        return {"frames": 1}
    walls, h5, mfile = choice
    with open(mfile) as f:
        m = json.load(f)
    a = cwflow.h5_root_attrs(h5)
    what = f"{walls} φ̄ {float(a['phi_actual']):.3f}"
    why = None
    if m["regime"] not in tables.OSCILLATING:
        why = f"no run of fig3's wall configurations oscillates in this study ({what}, the run fig3 shows first, is {m['regime']}): no wave to animate"
    elif not m.get("frequency_hz"):
        why = f"{what} is {m['regime']} but has no measured frequency: no period to animate over"
    missing = None
    if why is None:
        snaps = common.read_snapshots(h5)
        # the frames come from the snapshots; those asked for past the run's end were not written
        missing = missing_record("snapshots", asked_snapshots(h5) or [], run_end(h5))
        if missing:
            prov["missing"] = [missing]
        period = 1.0 / float(m["frequency_hz"])
        idx, reason = animation_frames([s["t"] for s in snaps], period)
        if not idx:
            why = f"{what} ({m['regime']}, {float(m['frequency_hz']):.3g} Hz): {reason}"
            if missing:
                why += f". {missing_sentence(missing)}"
    if why is not None:
        note_runs(prov, [])
        _placeholder(why, png, pdf, gif, prov)
        return {"frames": 1, "why": why}
    note_runs(prov, runs)
    frames = [snaps[i] for i in idx]
    box, d = [float(v) for v in a["box"]], float(a["d"])
    lx, ly, lz = box
    s = common.read_series(h5, names=("t", "com", "vel"))
    times = np.array([fr["t"] for fr in frames])
    shift = comoving_shift(s["t"], s["vel"][:, 1], times)
    masks = [cross_section(fr["position"], box, d) for fr in frames]
    speeds = [np.linalg.norm(fr["velocity"][mk], axis=1) for fr, mk in zip(frames, masks)]
    allv = np.concatenate(speeds) if any(len(v) for v in speeds) else np.zeros(1)
    lo, hi = np.percentile(allv, [2, 98])
    norm = plt.Normalize(lo, hi if hi > lo else lo + 1e-9)
    bins = max(1, int(round(lz / d)))
    profiles = [solid_fraction(fr["position"], fr["radius"], box, bins) for fr in frames]
    zb = profiles[0][0] / d
    phi_mean = np.mean([p[1] for p in profiles], axis=0)
    keep = (s["t"] >= times[0]) & (s["t"] <= times[-1])
    t_c, z_c = s["t"][keep], s["com"][keep, 2] / d
    f_hz = float(m["frequency_hz"])
    spacing = float(np.median(np.diff(times)))
    slab = slab_width(box, d)
    head = (f"{walls} (lo {a['wall_lo']}, hi {a['wall_hi']}), $\\bar\\phi$ = {float(a['phi_actual']):.3f}, "
            f"{m['regime']}, f = {f_hz:.3g} Hz")

    def y_of(fr, mk, k):  # y in the frame moving with the mean flow, folded into the box
        return np.mod(fr["position"][mk, 1] - shift[k], ly)

    # the animation: section | phi(z) | z_COM(t), the frame's time marked
    fig = plt.figure(figsize=(7.6, 4.4), dpi=GIF_DPI)
    gs = fig.add_gridspec(1, 4, width_ratios=[ly / lz * 4.4, 1.3, 2.6, 0.15], wspace=0.4, left=0.07, right=0.87,
                          bottom=0.12, top=0.86)
    ax_s, ax_p, ax_c, ax_cb = (fig.add_subplot(gs[0, k]) for k in range(4))
    ax_s.set_xlabel("y / d (moving with the flow)", fontsize=7)
    ax_s.set_ylabel("z / d (lo wall at 0)")
    ax_p.plot(phi_mean, zb, "--", color="0.5", lw=0.8, label="mean")
    (phi_line,) = ax_p.plot(profiles[0][1], zb, color="k", lw=1.0, label="frame")
    ax_p.set_ylim(0, lz / d)
    ax_p.set_xlim(0, max(0.7, float(max(p[1].max() for p in profiles)) * 1.05))
    ax_p.set_xlabel(r"$\phi(z)$")
    ax_p.legend(fontsize=6, loc="upper right")
    ax_c.plot(t_c, z_c, color="k", lw=0.8)
    cursor = ax_c.axvline(times[0], color="tab:red", lw=1.2)
    ax_c.set_xlabel("t (s)")
    ax_c.set_ylabel(r"$z_{COM}$ / d")
    ax_c.tick_params(labelsize=7)
    coll = None
    com_line = None
    title = fig.suptitle("", fontsize=8)
    images = []
    for k, (fr, mk) in enumerate(zip(frames, masks)):
        if coll is not None:
            coll.remove()
            com_line.remove()
        coll = _section(ax_s, y_of(fr, mk, k), fr["position"][mk, 2], fr["radius"][mk], speeds[k], norm, d, box)
        com_line = ax_s.axhline(np.interp(fr["t"], s["t"], s["com"][:, 2]) / d, color="tab:red", lw=0.8)
        if k == 0:
            fig.colorbar(coll, cax=ax_cb, label="speed |v| (m/s)")
        phi_line.set_xdata(profiles[k][1])
        cursor.set_xdata([fr["t"], fr["t"]])
        phase = ((fr["t"] - times[0]) * f_hz) % 1.0
        title.set_text(f"{head}\nt = {fr['t']:.4f} s (phase {phase:.2f}), frame {k + 1} of {len(frames)}, "
                       f"{FRAME_MS * 1e-3 / spacing:.0f}× slower than real time; slab |x − Lx/2| < {slab / 2 / d:.2g} d")
        images.append(_image(fig))
    plt.close(fig)
    drawn = {"frames": len(frames), "t_first": float(times[0]), "t_last": float(times[-1]),
             "periods": float((times[-1] - times[0]) * f_hz), "spacing_s": spacing, "slab_m": slab,
             "frame_ms": FRAME_MS}
    prov["animation"] = drawn
    _write_gif(images, gif, prov)

    # the still: the frames of the first period side by side, and z_COM(t) with their times
    first = [k for k in range(len(frames)) if times[k] < times[0] + 1.0 / f_hz - 1e-12]
    strip = first[::math.ceil(len(first) / STRIP_FRAMES)]  # evenly spaced in time
    # the strip's panels are as wide as the section is (y) for its height (z, 3 in)
    fig = plt.figure(figsize=(len(strip) * (ly / lz * 3.0 + 0.15) + 3.8, 3.8))
    gs = fig.add_gridspec(1, len(strip) + 3, width_ratios=[ly / lz * 3.0] * len(strip) + [0.45, 2.4, 0.12], wspace=0.2,
                          left=0.05, right=0.9, bottom=0.13, top=0.86)
    for j, k in enumerate(strip):
        ax = fig.add_subplot(gs[0, j])
        fr, mk = frames[k], masks[k]
        c = _section(ax, y_of(fr, mk, k), fr["position"][mk, 2], fr["radius"][mk], speeds[k], norm, d, box)
        ax.axhline(np.interp(fr["t"], s["t"], s["com"][:, 2]) / d, color="tab:red", lw=0.8)
        ax.set_title(f"+{(fr['t'] - times[0]) * 1e3:.0f} ms", fontsize=7)
        ax.tick_params(labelsize=6)
        if j:
            ax.set_yticklabels([])
        else:
            ax.set_ylabel("z / d")
    ax = fig.add_subplot(gs[0, len(strip) + 1])  # after a spacer column, for its z_COM label
    ax.plot(t_c, z_c, color="k", lw=0.8)
    ax.plot(times[strip], np.interp(times[strip], s["t"], s["com"][:, 2]) / d, "o", color="tab:red", ms=3)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$z_{COM}$ / d")
    ax.tick_params(labelsize=7)
    fig.colorbar(c, cax=fig.add_subplot(gs[0, len(strip) + 2]), label="speed |v| (m/s)")
    fig.suptitle(f"{head}: one period from t = {times[0]:.4f} s of the animation's {len(frames)} frames over "
                 f"{drawn['periods']:.2g} periods; slab |x − Lx/2| < {slab / 2 / d:.2g} d, y moving with the flow, "
                 f"red: z_COM" + (f"\n{missing_sentence(missing)}" if missing else ""), fontsize=7)
    save_figure(fig, png, pdf, prov)
    return drawn


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    runs = [(w, phi, seed, h5, mf) for (w, phi, seed), h5, mf in zip(sm.params.runs, sm.input.h5, sm.input.metrics)]
    chosen = fig3_choice(runs, sm.params.walls, sm.params.target)
    fig12_animation(kymograph_choice(chosen) if chosen else None, png, pdf, sm.output.gif, prov)
