"""Figures fig2-fig6 of design §5 and fig7, the wall design's temperature ratio (matplotlib, PNG and PDF). Each file carries its provenance in
its own metadata: PNG tEXt chunks and PDF info entries `Provenance` (JSON: git commit, the
configs and inputs with their sha256, the engine that made the runs) and `Command` (the one
command that rebuilds it)."""


import json
import os
import re
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

import aggregate  # noqa: E402
import cwflow  # noqa: E402
import hopf  # noqa: E402
import walldesign  # noqa: E402

REGIME_COLOURS = {
    "accelerated": "#d62728",
    "oscillatory": "#1f77b4",
    "steady": "#2ca02c",
    "jammed": "#7f7f7f",
    "decaying": "#ff7f0e",
}
REGIME_LABELS = {
    "accelerated": "accelerated",
    "oscillatory": "sustained oscillation",
    "steady": "steady, fully developed",
    "jammed": "no flow (jammed)",
    "decaying": "decaying oscillation",
}


# ---- provenance in the files ----------------------------------------------------------------


def figure_provenance(name: str, study: str, inputs, configs, command: str, extra: dict | None = None) -> dict:
    rec = {
        "figure": name,
        "study": study,
        "git": cwflow.git_info(),
        "inputs": [cwflow.file_record(p) for p in inputs],
        "configs": [cwflow.file_record(p) for p in configs],
        "command": command,
        "created": cwflow.now_iso(),
        "environment": cwflow.environment(),
        "matplotlib": matplotlib.__version__,
    }
    engines = {}
    for p in inputs:
        prov = os.path.join(os.path.dirname(p), "provenance.json")
        if p.endswith("run.h5") and os.path.exists(prov):
            with open(prov) as f:
                e = json.load(f)["engine"]
            engines[e.get("git_commit") or "unknown"] = {k: e.get(k) for k in ("engine_version", "git_commit", "compiler", "flags")}
    if engines:
        rec["engines"] = list(engines.values())
    if extra:
        rec.update(extra)
    return rec


def save_figure(fig, png: str, pdf: str, prov: dict) -> None:
    """Writes PNG and PDF atomically with the provenance record in each file's metadata."""
    text = json.dumps(prov, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    commit = prov["git"]["commit"]
    title = f"chutewave {prov['study']} {prov['figure']}"
    with cwflow.atomic_path(png) as tmp:
        fig.savefig(tmp, format="png", dpi=prov.get("dpi", 150),
                    metadata={"Title": title, "Software": f"matplotlib {matplotlib.__version__}",
                              "Source": f"git {commit}", "Provenance": text, "Command": prov["command"]})
    with cwflow.atomic_path(pdf) as tmp, warnings.catch_warnings():
        # Provenance and Command are custom info keys: valid PDF, but matplotlib warns about them.
        warnings.simplefilter("ignore")
        fig.savefig(tmp, format="pdf",
                    metadata={"Title": title, "Subject": prov["figure"], "Keywords": f"git {commit}",
                              "Creator": "chutewave workflow", "Provenance": text, "Command": prov["command"]})
    plt.close(fig)


def read_png_text(path) -> dict:
    """tEXt chunks of a PNG (the provenance written by save_figure)."""
    import struct
    import zlib

    out = {}
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos = 8
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"tEXt":
            key, _, value = body.partition(b"\0")
            out[key.decode("latin-1")] = value.decode("latin-1")
        elif kind == b"zTXt":
            key, _, rest = body.partition(b"\0")
            out[key.decode("latin-1")] = zlib.decompress(rest[1:]).decode("latin-1")
        elif kind == b"iTXt":
            key, _, rest = body.partition(b"\0")
            flag, _method = rest[0], rest[1]
            _lang, _, rest = rest[2:].partition(b"\0")
            _tkey, _, txt = rest.partition(b"\0")
            out[key.decode("latin-1")] = (zlib.decompress(txt) if flag else txt).decode("utf-8")
        pos += 12 + length
    return out


_ESC = {b"n": b"\n", b"r": b"\r", b"t": b"\t", b"b": b"\b", b"f": b"\f", b"(": b"(", b")": b")", b"\\": b"\\"}


def read_pdf_info(path) -> dict:
    """Literal-string entries of a PDF's info dictionary (as matplotlib writes them: uncompressed)."""
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(rb"/Info\s+(\d+)\s+0\s+R", data)
    if not m:
        raise ValueError(f"{path}: no /Info dictionary")
    obj = re.search(rb"\n" + m.group(1) + rb"\s+0\s+obj\s*<<", data)
    if not obj:
        raise ValueError(f"{path}: info object {m.group(1).decode()} not found")
    pos, out = obj.end(), {}
    while True:
        km = re.compile(rb"\s*/(\w+)\s*").match(data, pos)
        if not km:
            break
        key, pos = km.group(1).decode(), km.end()
        if data[pos:pos + 1] != b"(":
            vm = re.compile(rb"[^/>]*").match(data, pos)  # a name, date or other non-string value
            out[key], pos = vm.group(0).decode("latin-1").strip(), vm.end()
            continue
        pos += 1
        depth, buf = 1, bytearray()
        while True:
            c = data[pos:pos + 1]
            if c == b"\\":
                nxt = data[pos + 1:pos + 2]
                if nxt in _ESC:
                    buf += _ESC[nxt]
                    pos += 2
                elif nxt.isdigit():
                    om = re.compile(rb"[0-7]{1,3}").match(data, pos + 1)
                    buf.append(int(om.group(0), 8))
                    pos = om.end()
                else:
                    pos += 2
                continue
            if c == b"(":
                depth += 1
            elif c == b")":
                depth -= 1
                if depth == 0:
                    pos += 1
                    break
            buf += c
            pos += 1
        out[key] = buf.decode("latin-1")
    return out


# ---- data -----------------------------------------------------------------------------------


def read_series(h5: str, names=("t", "com", "vel", "temperature_lo", "temperature_hi")) -> dict:
    import h5py

    with h5py.File(h5, "r") as f:
        out = {n: np.asarray(f["series"][n]) for n in names if n in f["series"]}
        out["attrs"] = cwflow.h5_root_attrs(h5)
    return out


def read_snapshots(h5: str) -> list[dict]:
    import h5py

    snaps = []
    with h5py.File(h5, "r") as f:
        if "snapshots" not in f:
            return snaps
        for key in sorted(f["snapshots"], key=lambda k: int(k) if k.isdigit() else k):
            g = f["snapshots"][key]
            snaps.append({"t": float(g.attrs["t"]), "position": np.asarray(g["position"]),
                          "velocity": np.asarray(g["velocity"]), "radius": np.asarray(g["radius"])})
    return snaps


def analysis_start(metrics: dict):
    """Start of the analysis window from metrics.json, if recorded."""
    w = metrics.get("window")
    if isinstance(w, dict):
        for key in ("t_start", "start", "t0", "begin"):
            if key in w:
                return float(w[key])
    if isinstance(w, (list, tuple)) and len(w) == 2:
        return float(w[0])
    for key in ("window_start", "t_start", "skip"):
        if key in metrics:
            return float(metrics[key])
    return None


def _placeholder(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])


# ---- the figures ----------------------------------------------------------------------------


def fig2_regime_map(frequencies_csv: str, walls_order, phis, png, pdf, prov, labels=None):
    """Regime map: wall configuration (any wall design of the grid, one row each, labelled by
    `labels` where given) x phi, one colour per regime (paper fig. 2b)."""
    rows = aggregate.read_csv(frequencies_csv)
    cell = {(r["walls"], r["phi"]): r for r in rows}
    labels = list(labels) if labels else list(walls_order)
    width = max(6.0, 1.6 + 0.6 * len(phis) + 0.07 * max((len(t) for t in labels), default=0))
    fig, ax = plt.subplots(figsize=(width, 2.2 + 0.4 * max(len(walls_order), 1.5)))
    for j, walls in enumerate(walls_order):
        for i, phi in enumerate(phis):
            r = cell.get((walls, phi))
            if r is None:
                continue
            # Where seeds disagree the cell is split, the majority regime first, each part as wide
            # as its share of the runs: a stochastic onset shows as a split, not as one colour.
            counts = aggregate.parse_regime_counts(r["regime_counts"])
            parts = [(r["regime"], counts.get(r["regime"], 0))] + sorted(
                ((k, n) for k, n in counts.items() if k != r["regime"]), key=lambda kn: (-kn[1], kn[0]))
            total, x0 = max(sum(counts.values()), 1), i - 0.45
            for regime, n in parts:
                if n:
                    ax.add_patch(plt.Rectangle((x0, j - 0.4), 0.9 * n / total, 0.8, color=REGIME_COLOURS[regime]))
                    x0 += 0.9 * n / total
            if len(counts) > 1:
                ax.text(i, j, "+".join(str(n) for _, n in parts if n), ha="center", va="center", fontsize=7, color="white")
    ax.set_xlim(-0.6, len(phis) - 0.4)
    ax.set_ylim(-0.6, len(walls_order) - 0.4)
    ax.set_xticks(range(len(phis)), phis, rotation=60 if len(phis) > 10 else 0)
    ax.set_yticks(range(len(walls_order)), labels, fontsize=8 if len(walls_order) > 6 else None)
    ax.set_xlabel(r"solid fraction $\bar\phi$")
    ax.set_title("flow regime over seeds; where seeds disagree the cell is split by runs (majority left, a+b: runs of each)", fontsize=9)
    handles = [Patch(color=REGIME_COLOURS[k], label=REGIME_LABELS[k]) for k in REGIME_COLOURS]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, min(0.14, 0.75 / fig.get_figheight()), 1, 1))  # the legend needs about 0.75 in
    save_figure(fig, png, pdf, prov)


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
    fig, axes = plt.subplots(len(runs), 2, figsize=(10, 1.2 + 1.6 * len(runs)), squeeze=False,
                             gridspec_kw={"width_ratios": [3, 2]})
    for (ax, zoom), (walls, h5, metrics_file) in zip(axes, runs):
        s = read_series(h5)
        a = s["attrs"]
        d, lz = float(a["d"]), float(a["box"][2])
        t, z = s["t"], (s["com"][:, 2] - lz / 2) / d
        ax.plot(t, z, lw=0.6, color="k")
        with open(metrics_file) as f:
            m = json.load(f)
        t0 = analysis_start(m)
        if t0 is not None:
            ax.axvspan(float(t[0]), t0, color="0.9", lw=0, label="transient (not analysed)")
        oscillating = m.get("frequency_hz") is not None and m["regime"] in aggregate.OSCILLATING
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


def fig4_snapshots(h5, times, walls, png, pdf, prov):
    """Snapshots of one run at the (scaled) paper times: particles of a slab around x = Lx/2 in
    the z-y plane, drawn to size, coloured by v_z (paper fig. 4)."""
    if h5 is None:
        fig, ax = plt.subplots(figsize=(6, 2))
        _placeholder(ax, f"{walls} is not part of this study's grid: no snapshots")
        save_figure(fig, png, pdf, prov)
        return
    snaps = read_snapshots(h5)
    a = cwflow.h5_root_attrs(h5)
    lx, ly, lz = (float(v) for v in a["box"])
    d = float(a["d"])
    if not snaps:
        raise ValueError(f"{h5}: no /snapshots to draw")
    chosen = [min(snaps, key=lambda s: abs(s["t"] - t)) for t in times]
    fig, axes = plt.subplots(1, len(chosen), figsize=(1.9 * len(chosen) + 0.8, 3.6), sharey=True, squeeze=False)
    vmax = max(float(np.abs(s["velocity"][:, 2]).max()) for s in chosen) or 1.0
    slab = min(lx / 2, 4 * d)  # a few layers: deeper slabs hide the structure behind overlaps
    for ax, t_want, s in zip(axes[0], times, chosen):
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
    fig.colorbar(coll, ax=axes[0].tolist(), label=r"$v_z$ (m/s)", shrink=0.8)
    fig.suptitle(f"{walls}, lo {a['wall_lo']} / hi {a['wall_hi']}, $\\bar\\phi$ = {float(a['phi_actual']):.3f}, slab |x - Lx/2| < {slab * 500:.1f} mm", fontsize=9)
    save_figure(fig, png, pdf, prov)


def fig5_scaled_frequency(regimes_csv, frequencies_csv, walls_list, png, pdf, prov):
    """Scaled frequency f sqrt(d/g) against phi for the given wall configurations (paper fig. 5):
    each oscillating seed as a point, the mean over seeds with its standard deviation as a line."""
    runs = aggregate.read_csv(regimes_csv)
    freq = aggregate.read_csv(frequencies_csv)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    markers = ["o", "s", "^", "D", "v"]
    plotted = 0
    for k, walls in enumerate(walls_list):
        pts = [(float(r["phi"]), float(r["scaled_frequency"])) for r in runs
               if r["walls"] == walls and r["regime"] in aggregate.OSCILLATING and r["scaled_frequency"] != ""]
        if pts:
            ax.scatter(*zip(*pts), marker=markers[k % len(markers)], s=14, alpha=0.5, label=f"{walls} (seeds)")
        mean = sorted((float(r["phi"]), float(r["scaled_frequency_mean"]), float(r["scaled_frequency_std"] or 0))
                      for r in freq if r["walls"] == walls and r["scaled_frequency_mean"] != "")
        if mean:
            p, m, s = zip(*mean)
            ax.errorbar(p, m, yerr=s, marker=markers[k % len(markers)], capsize=3, label=f"{walls} (mean ± std)")
            plotted += 1
    if not plotted:
        _placeholder(ax, "no oscillating runs in " + ", ".join(walls_list))
    else:
        ax.set_xlabel(r"solid fraction $\bar\phi$")
        ax.set_ylabel(r"$f\sqrt{d/g}$")
        ax.legend(fontsize=8)
    ax.set_title("scaled frequency of the z_COM oscillation", fontsize=9)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


def fig6_wall_temperature(runs, walls, png, pdf, prov):
    """Granular temperature in the layers next to each wall against t (paper fig. 6)."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    if not runs:
        _placeholder(ax, f"{walls} is not part of this study's grid")
        save_figure(fig, png, pdf, prov)
        return
    positive = True
    for k, (h5, seed, metrics_file) in enumerate(runs):
        s = read_series(h5)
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


def fig7_wall_ratio(wall_design_csv, d, png, pdf, prov):
    """T_hi/T_lo (log axis; error bars one standard error over seeds, walldesign.py) of each wall
    design against each wall parameter the designs vary, one panel per parameter, with the line
    T_hi/T_lo = 1. A line joins the designs that differ in that parameter alone."""
    rows = [r for r in aggregate.read_csv(wall_design_csv) if r["ratio"] != ""]
    params = walldesign.varied(rows)
    if not rows:
        fig, ax = plt.subplots(figsize=(6, 2.5))
        _placeholder(ax, "no wall design with a positive near-wall temperature on both walls: T_hi/T_lo undefined")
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
            cats = sorted({walldesign._key(r[p]) for r in rows})
        def xof(r):
            if p is None:
                return cats.index(r["walls"])
            return walldesign.param_x(p, r[p], d) if cats is None else cats.index(walldesign._key(r[p]))
        groups = {}
        for r in rows:
            if p is not None and r[p] == "":
                continue
            others = tuple(walldesign._key(r[c]) for c in params if c != p)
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


def fig8_hopf(regimes_csv, png, pdf, prov):
    """Ref. [7]'s Hopf bifurcation (hopf.py): the squared z_COM amplitude A² of every oscillating
    FR-FR and BS-BS run against phi, with the line A² = b (phi_cr - phi) fitted over the band's
    upper branch and phi_cr with one standard error."""
    runs = aggregate.read_csv(regimes_csv)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    notes = []
    for k, w in enumerate(("FR-FR", "BS-BS")):
        osc = [r for r in runs if r["walls"] == w and r["regime"] in hopf.OSC and r["amplitude_m"] != ""]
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
        _placeholder(ax, "; ".join(notes) or "no oscillating FR-FR or BS-BS run")
    else:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel(r"$\bar\phi$")
        ax.set_ylabel(r"$A^2$ (mm²), z$_{COM}$ amplitude squared")
        ax.legend(fontsize=7)
        if notes:
            ax.set_title("; ".join(notes), fontsize=7)
    fig.tight_layout()
    save_figure(fig, png, pdf, prov)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    p = sm.params
    inputs = [str(x) for x in sm.input if not str(x).endswith((".yaml", ".yml"))]
    prov = figure_provenance(sm.rule, p.study, inputs, [str(x) for x in sm.input.configs] + list(p.configfiles),
                             p.command, extra={"dpi": p.dpi})
    png, pdf = sm.output.png, sm.output.pdf
    if sm.rule == "fig2_regime_map":
        fig2_regime_map(sm.input.frequencies, p.walls, p.phis, png, pdf, prov, labels=p.labels)
    elif sm.rule == "fig3_zcom":
        runs = [(w, phi, seed, h5, mf) for (w, phi, seed), h5, mf in zip(p.runs, sm.input.h5, sm.input.metrics)]
        fig3_zcom(fig3_choice(runs, p.walls, p.target), png, pdf, prov)
    elif sm.rule == "fig4_snapshots":
        fig4_snapshots(sm.input.h5[0] if sm.input.h5 else None, p.times, p.walls, png, pdf, prov)
    elif sm.rule == "fig5_scaled_frequency":
        fig5_scaled_frequency(sm.input.regimes, sm.input.frequencies, p.walls, png, pdf, prov)
    elif sm.rule == "fig6_wall_temperature":
        fig6_wall_temperature(list(zip(sm.input.h5, p.seeds, sm.input.metrics)), p.walls, png, pdf, prov)
    elif sm.rule == "fig7_wall_ratio":
        fig7_wall_ratio(sm.input.wall_design, p.d, png, pdf, prov)
    elif sm.rule == "fig8_hopf":
        fig8_hopf(sm.input.regimes, png, pdf, prov)
    else:
        raise ValueError(f"figures.py: unknown rule {sm.rule}")
