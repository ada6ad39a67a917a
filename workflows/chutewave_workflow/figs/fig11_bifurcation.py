"""fig11, the bifurcation diagram (issue 21, item 4): amplitude/d and f sqrt(d/g) against solid
fraction per wall pair, the cold-release runs of the grid as points and each continuation branch
as a line with arrows in the direction it was followed (tables/branches.csv), beside the paper's
band 0.47 < phi < 0.53 and the branch's phi_cr (tables/branch_summary.csv); runs and links that
ended unsettled (settled == "false", issue 28) ringed as in fig2; every point with its 95 %
interval as a bar where the tables have one (issue 35: amplitude and frequency per run and link)."""


import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from chutewave_workflow import branch_summary  # noqa: E402
from chutewave_workflow import tables  # noqa: E402
from chutewave_workflow.tables import optional_float as _f  # noqa: E402
from chutewave_workflow.figs.common import REGIME_COLOURS, placeholder  # noqa: E402
from chutewave_workflow.figs.drawn import note_links, note_runs  # noqa: E402
from chutewave_workflow.figs.provenance import save_figure  # noqa: E402
from chutewave_workflow.figs.settled import legend_handle, note_settle, ring, status  # noqa: E402

# one colour per branch, apart from the regime colours of the cold-release points
BRANCH_COLOURS = ["#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#393b79", "#637939", "#843c39"]
STOP_MARKS = {"unresolved": ("X", "#000000"), "not run": ("|", "#888888")}


def _arrows(ax, pts, colour):
    """A line through pts in the order followed, an arrow head on every segment."""
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                    arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.2, "shrinkA": 3, "shrinkB": 3,
                                "mutation_scale": 10})


INTERVAL_GID = "interval"  # the error bars' artists carry it, so that a test can find them


def _bar(ax, x, y, row, key, colour, scale=1.0):
    """The 95 % interval of the estimate `key` of a table row (its <key>_lo, <key>_hi columns,
    issue 35) as a vertical bar through (x, y); nothing where the row has no interval."""
    lo, hi = _f(row.get(f"{key}_lo")), _f(row.get(f"{key}_hi"))
    if lo is None or hi is None:
        return
    lo, hi = lo * scale, hi * scale
    bars = ax.errorbar([x], [y], yerr=[[max(0.0, y - lo)], [max(0.0, hi - y)]], fmt="none", ecolor=colour,
                       elinewidth=0.8, capsize=2, alpha=0.8, zorder=1.5)
    for artist in bars.lines[2]:
        artist.set_gid(INTERVAL_GID)


def _walls_shown(runs, links):
    """Every walls label with a branch, and the pairs of classes FR-FR and BS-BS (tables.Walls) where
    the grid has them (so that a pair without a branch shows as such)."""
    out = []
    walls = tables.Walls(runs)
    for w in [*[l["walls"] for l in links], *[w for w in (walls.flat, walls.bumpy) if w]]:
        if w not in out:
            out.append(w)
    return out


def fig11_bifurcation(regimes_csv, branches_csv, summary_csv, d, png, pdf, prov):
    """Per wall pair (columns): amplitude/d (top) and f sqrt(d/g) (bottom) against phi. Cold-release
    runs: circles in their regime's colour, filled where the wave is sustained (oscillatory).
    Branches: one colour each, a line from the grid run it starts from through its links, arrows in
    the order followed; squares filled where a link waves (oscillatory), hollow where it does not
    (drawn at its own amplitude); unresolved links as a black X and links not run as a grey bar at
    the bottom of the amplitude panel. The frequency panel draws oscillating states only
    (oscillatory, or decaying hollow). phi_cr of a branch (hopf.fit) as a triangle with one
    standard error at A = 0; grey band: the paper's 0.47 < phi < 0.53. A run or link that ended
    unsettled (settled == "false") is ringed (figs.settled) wherever it is drawn."""
    runs = tables.read_csv(regimes_csv)
    links = tables.read_csv(branches_csv) if branches_csv else []
    summary = {(s["walls"], s["from"], s["seed"]): s for s in (tables.read_csv(summary_csv) if summary_csv else [])}
    walls_list = _walls_shown(runs, links)
    drawn_runs = [(r["walls"], r["phi"], r["seed"]) for r in runs if r["walls"] in walls_list and r["regime"] != "unresolved"]
    note_runs(prov, drawn_runs)
    note_links(prov, [(l["walls"], l["from"], l["seed"], l["phi"]) for l in links])
    note_settle(prov, [(r["walls"], r["phi"], r["seed"], status(r)) for r in runs
                       if r["walls"] in walls_list and r["regime"] != "unresolved"],
                [(l["walls"], l["from"], l["seed"], l["phi"], status(l)) for l in links
                 if l["walls"] in walls_list and l["regime"] not in branch_summary.STOPS])
    ncol = max(1, len(walls_list))
    fig, axes = plt.subplots(2, ncol, figsize=(4.2 * ncol, 7.0), squeeze=False, sharex="col")
    if not walls_list:
        for ax in axes[:, 0]:
            placeholder(ax, "no FR-FR or BS-BS run and no branch in this study: no diagram to draw")
        save_figure(fig, png, pdf, prov)
        return
    for col, walls in enumerate(walls_list):
        ax_a, ax_f = axes[0, col], axes[1, col]
        for ax in (ax_a, ax_f):
            ax.axvspan(*branch_summary.PAPER_BAND, color="0.85", zorder=0)
        cold = [r for r in runs if r["walls"] == walls and r["regime"] != "unresolved"]
        for r in cold:
            colour = REGIME_COLOURS.get(r["regime"], "k")
            filled = r["regime"] == branch_summary.WAVING
            amp = _f(r["amplitude_m"])
            loose = status(r) == "false"
            if amp is not None:
                ax_a.plot(float(r["phi"]), amp / d, "o", ms=5, mec=colour, mfc=colour if filled else "none", alpha=0.8, zorder=2)
                _bar(ax_a, float(r["phi"]), amp / d, r, "amplitude_d", colour)
                if loose:
                    ring(ax_a, float(r["phi"]), amp / d, ms=11)
            if r["regime"] in tables.OSCILLATING and _f(r["scaled_frequency"]) is not None:
                ax_f.plot(float(r["phi"]), float(r["scaled_frequency"]), "o", ms=5, mec=colour,
                          mfc=colour if filled else "none", alpha=0.8, zorder=2)
                _bar(ax_f, float(r["phi"]), float(r["scaled_frequency"]), r, "scaled_frequency", colour)
                if loose:
                    ring(ax_f, float(r["phi"]), float(r["scaled_frequency"]), ms=11)
        source = {(r["phi"], int(r["seed"])): r for r in runs if r["walls"] == walls}
        chains: dict[tuple, list] = {}
        for l in links:
            if l["walls"] == walls:
                chains.setdefault((l["from"], int(l["seed"])), []).append(l)
        drawn_fits = set()
        for k, ((src, seed), chain) in enumerate(sorted(chains.items())):
            chain.sort(key=lambda l: int(l["link"]))
            colour = BRANCH_COLOURS[k % len(BRANCH_COLOURS)]
            start = source.get((f"{float(src):.2f}", seed))
            # the branch's first state is the grid run it starts from (drawn above as a cold-release point)
            states = []
            if start and start["regime"] != "unresolved":
                amp = _f(start["amplitude_m"])
                states.append({"phi": src, "regime": start["regime"], "amplitude_d": None if amp is None else amp / d,
                               "scaled_frequency": start["scaled_frequency"], "grid_run": True})
            states += [l for l in chain if l["regime"] not in branch_summary.STOPS]
            for ax, key, keep in ((ax_a, "amplitude_d", lambda s: True),
                                  (ax_f, "scaled_frequency", lambda s: s["regime"] in tables.OSCILLATING)):
                pts = [s for s in states if keep(s) and _f(s[key]) is not None]
                _arrows(ax, [(float(s["phi"]), float(s[key])) for s in pts], colour)
                for s in pts:
                    if not s.get("grid_run"):  # drawn as a cold-release point
                        ax.plot(float(s["phi"]), float(s[key]), "s", ms=5, mec=colour,
                                mfc=colour if s["regime"] == branch_summary.WAVING else "none", zorder=3)
                        _bar(ax, float(s["phi"]), float(s[key]), s, key, colour)
                        if status(s) == "false":
                            ring(ax, float(s["phi"]), float(s[key]), ms=11)
            for l in chain:
                if l["regime"] in STOP_MARKS:
                    m, c = STOP_MARKS[l["regime"]]
                    ax_a.plot(float(l["phi"]), 0.03, m, ms=8, color=c, mew=2, transform=ax_a.get_xaxis_transform(), zorder=4)
            s = summary.get((walls, f"{float(src):.2f}", str(seed)))
            # phi_cr of the fit this branch belongs to: its seeds pooled (drawn once, in the colour of
            # the group's first branch), or the branch alone where the seeds disagree
            fit = (walls, f"{float(src):.2f}", s.get("fit_seeds", str(seed))) if s else None
            if s and _f(s["phi_cr"]) is not None and fit not in drawn_fits:
                drawn_fits.add(fit)
                ax_a.errorbar([float(s["phi_cr"])], [0.0], xerr=[_f(s["phi_cr_se"]) or 0.0], marker="v", color=colour,
                              capsize=3, zorder=4)
            ax_a.plot([], [], "-", color=colour, label=f"branch from {float(src):.2f}, seed {seed}")
        if not chains:
            ax_a.set_title(f"{walls}: no branch in this study; cold release only", fontsize=8)
        else:
            ax_a.set_title(walls, fontsize=9)
        ax_a.set_ylabel("amplitude / d")
        ax_f.set_ylabel(r"$f\sqrt{d/g}$")
        ax_f.set_xlabel(r"solid fraction $\bar\phi$")
        if not ax_f.lines:  # nothing oscillates: say so rather than leave the panel blank
            ax_f.text(0.5, 0.5, "no oscillating state", ha="center", va="center", transform=ax_f.transAxes, fontsize=8)
        top = ax_a.get_ylim()[1]  # autoscaled with its margins; room above the highest point
        ax_a.set_ylim(0, top * 1.08 if top > 0 else 1.0)
    handles = [Line2D([], [], ls="", marker="o", mec=REGIME_COLOURS["oscillatory"], mfc=REGIME_COLOURS["oscillatory"],
                      label="cold release, sustained wave"),
               Line2D([], [], ls="", marker="o", mec="0.3", mfc="none", label="cold release, other regime (colour)"),
               Line2D([], [], ls="", marker="s", mec="0.3", mfc="0.3", label="branch link, sustained wave"),
               Line2D([], [], ls="", marker="s", mec="0.3", mfc="none", label="branch link, no sustained wave"),
               Line2D([], [], ls="", marker="X", color="k", label="link unresolved"),
               Line2D([], [], ls="", marker="|", color="#888888", mew=2, label="link not run"),
               Line2D([], [], ls="", marker="v", color="0.3", label="φ̄_cr ± 1 s.e. (seeds pooled where they agree)"),
               Line2D([], [], ls="-", marker="", color="0.3", lw=0.8, label="bar: 95 % interval of the point"),
               plt.Rectangle((0, 0), 1, 1, color="0.85", label="paper: 0.47 < φ̄ < 0.53")]
    if prov["settle"]["unsettled_runs"] or prov["settle"]["unsettled_links"]:
        handles.append(legend_handle())
    # the key below the panels, where it hides no point; each panel names its own branches
    per_row = 4 if ncol > 1 else 2
    fig.legend(handles=handles, fontsize=6, loc="lower center", ncol=per_row, frameon=False)
    for ax in axes[0]:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, loc="best")
    fig.tight_layout(rect=(0, 0.035 * len(handles) / per_row, 1, 1))
    save_figure(fig, png, pdf, prov)


def _one(x):
    """A named input that is a file or a list of at most one (empty in a study without branches)."""
    if x is None or isinstance(x, str):
        return x
    return str(x[0]) if len(x) else None


# The rule's inputs and params as the arguments above (figures.py calls it).
def from_snakemake(sm, png, pdf, prov):
    fig11_bifurcation(sm.input.regimes, _one(getattr(sm.input, "branches", None)), _one(getattr(sm.input, "summary", None)),
                      float(sm.params.d), png, pdf, prov)
