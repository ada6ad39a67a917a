"""The paper's claims, each evaluated from a study's tables (never typed in): for every claim the
paper's statement, what this study measured, and a verdict.

Verdicts (docs/design.md §5.7):
- "supported", "partly supported", "contradicted": what the data decide;
- "undecided": the data are there but do not decide the claim, and the finding says what would
  (more seeds in the cells it names, or the unsettled runs it names settled);
- "not testable": the data the claim is about are absent (the grid lacks the wall configurations
  or the regimes the claim is about).

Settled runs. A run made with a settle rule (time.settle) records `settled` ("true" or "false");
a run made without one has "" (or no column) and is judged at its fixed t_end, as a settled run
is. A verdict that rests on an unsettled run (settled "false") is undecided. Every claim says how
many runs it rests on (`n_runs`), how many of them settled (`n_settled`) and how many did not
(`n_unsettled`); the rest ran without a settle rule.

regime-order, by cold release, is decided cell by cell. A cell (walls label x phi) is a set of
seeds, each a Bernoulli trial (shares.py); its majority regime counts by its class in the paper's
order (ORDER_RANK: oscillatory and decaying are one class). The cell's majority is decided when
the 95 % Wilson interval (shares.wilson) of k/n lies wholly above 0.5, where n is the cell's
classified seeds and k those of them in the majority's class that settled (or ran without a
settle rule): an unsettled seed counts against the decision. Unanimous seeds decide from 4 up
(n / (n + 1.96²) > 0.5); one seed never does ([0.21, 1]). The verdict of the decided cells alone
is the claim's verdict when the majorities of all cells give the same one; otherwise the claim is
undecided, naming the cells that are not decided with their seed counts and intervals.

regime-order on the branches (protocol "branch") reads each branch's states in the order followed
(its source, the grid run it starts from, then its links, up to a link with no final state): the
class of consecutive states must not fall as phi rises. A branch state is one realisation
followed from its neighbour, no coin flip between seeds; a state counts toward a decided verdict
when it settled or ran without a settle rule. The verdict of those states alone is the claim's
verdict when all states give the same one; otherwise it is undecided, naming the unsettled links.

Every claim says which protocol its verdict uses (`protocol`): "cold release" for the grid runs,
each released from a random packing (the paper's protocol), or "branch" for the links of the
study's continuation branches (branches.py), each started from the developed state of its
neighbour in phi. regime-order, bs-wider, frequency-decreases and fr-faster are evaluated on both
where the study has branches; on a branch a link waves when its wave is sustained (`oscillatory`)
and it lies on the wave branch, before the branch falls into free fall or stops
(branch_summary.edge).

The claims are about wall classes (FR-FR, BS-BS, FR-BS: the engine's classes of the two walls, the
wall_class column of regimes.csv), not about the codes a study gives its walls: each claim reads
the walls label that `Walls` picks for its class."""


from chutewave_workflow import aggregate
from chutewave_workflow import branch_summary
from chutewave_workflow import hopf
from chutewave_workflow import shares
from chutewave_workflow.tables import BUMPY, FLAT, MIXED, Walls  # noqa: F401 - Walls: readings.py and the tests build it here too
from chutewave_workflow.tables import OSCILLATING as OSC
from chutewave_workflow.tables import optional_float as _f
# Paper §3: decreasing phi goes from jammed through steady and oscillatory to accelerated.
ORDER_RANK = {"accelerated": 0, "oscillatory": 1, "decaying": 1, "steady": 2, "jammed": 3}
DECIDED = ("supported", "partly supported", "contradicted")


def settled_state(row: dict) -> str:
    """A run's `settled` column: "true", "false", or "" for a run made without a settle rule
    (tables older than time.settle have no column: the same)."""
    v = str(row.get("settled", "") or "").strip().lower()
    return v if v in ("true", "false") else ""


def _run_name(r: dict) -> str:
    if "link" in r:
        return f"{r['walls']} link {r['link']} at {float(r['phi']):.2f} (from {float(r['from']):.2f}, seed {r['seed']})"
    return f"{r['walls']} {float(r['phi']):.2f} seed {r['seed']}"


def settled_text(c: dict) -> str:
    """The claims table's runs column, e.g. '3 of 5 settled, 2 unsettled' or '4, no settle rule'."""
    n, s, u = c["n_runs"], c["n_settled"], c["n_unsettled"]
    if n == 0:
        return "none"
    if s == 0 and u == 0:
        return f"{n}, no settle rule"
    rest = n - s - u
    return f"{s} of {n} settled" + (f", {u} unsettled" if u else "") + (f", {rest} without a settle rule" if rest else "")


def seed_share(k: int, n: int) -> str:
    """How many seeds of a cell support a finding there, e.g. '1 of 5 seeds'."""
    return f"{k} of {n} seed{'s' if n != 1 else ''}"


def _claim(cid, paper, finding, verdict, protocol="cold release", basis=(), judge_settled=True, **data):
    """One claim; `basis` the rows (runs or links) its verdict rests on. With judge_settled, a
    decided verdict that rests on an unsettled run becomes undecided (regime-order judges its
    runs' settling itself, cell by cell or state by state)."""
    basis = list(basis)
    states = [settled_state(r) for r in basis]
    unsettled = [r for r, s in zip(basis, states) if s == "false"]
    if judge_settled and unsettled and verdict in DECIDED:
        names = ", ".join(_run_name(r) for r in unsettled)
        finding += (f" Undecided: {len(unsettled)} of the {len(basis)} {'links' if protocol == 'branch' else 'runs'} "
                    f"it rests on did not settle ({names}); with them as they ended it would be {verdict}. "
                    "Deciding it needs them settled (a longer time.settle.max).")
        data["verdict_as_ended"] = verdict
        verdict = "undecided"
    c = {"id": cid, "paper": paper, "finding": finding, "verdict": verdict, "protocol": protocol,
         "n_runs": len(basis), "n_settled": states.count("true"), "n_unsettled": len(unsettled), "data": data}
    c["runs_text"] = settled_text(c)
    return c


PAPER_REGIME_ORDER = ("Flat-rough walls (FR-FR): with decreasing solid fraction the flow goes from no flow (jammed) "
                      "through steady, fully developed flow and a wave-like oscillatory regime to accelerated free fall.")


def order_verdict(sequences: list[list[tuple[float, str]]]) -> str:
    """The paper's order over sequences of states (phi, regime), each in its own order (by phi for
    the cold-release cells, in the order followed for a branch): contradicted when the class of
    two consecutive states falls as phi rises; otherwise supported when the states, pooled, span
    accelerated to jammed or three classes, partly supported for two, not testable for fewer."""
    seen = {ORDER_RANK[r] for seq in sequences for _, r in seq}
    if len(seen) < 2:
        return "not testable"
    for seq in sequences:
        for (p0, r0), (p1, r1) in zip(seq, seq[1:]):
            if (p1 - p0) * (ORDER_RANK[r1] - ORDER_RANK[r0]) < 0:
                return "contradicted"
    return "supported" if {0, 3} <= seen or len(seen) >= 3 else "partly supported"


def _cells(runs, walls) -> list[dict]:
    """Per grid phi of `walls`: the majority regime of its classified seeds and whether it is
    decided (module docstring)."""
    groups: dict[float, list] = {}
    for r in runs:
        if r["walls"] == walls and r["regime"] in ORDER_RANK:
            groups.setdefault(float(r["phi"]), []).append(r)
    out = []
    for phi in sorted(groups):
        rs = groups[phi]
        regime = aggregate.majority([r["regime"] for r in rs])
        in_class = [r for r in rs if ORDER_RANK[r["regime"]] == ORDER_RANK[regime]]
        k = sum(settled_state(r) != "false" for r in in_class)
        _, lo, hi = shares.wilson(k, len(rs))
        eng = shares.cell_stats([r["regime"] for r in rs])
        out.append({"phi": phi, "regime": regime, "n": len(rs), "k": k, "k_class": len(in_class), "low": lo, "high": hi,
                    "decided": lo > 0.5, "n_engaged": eng["n_engaged"], "engaged_low": eng["engaged_low"],
                    "engaged_high": eng["engaged_high"], "runs": rs})
    return out


def _cell_text(c) -> str:
    unsettled = c["k_class"] - c["k"]
    t = (f"{c['phi']:.2f}: {c['regime']} in {seed_share(c['k_class'], c['n'])}"
         + (f" ({unsettled} unsettled)" if unsettled else "") + f", 95 % interval [{c['low']:.2f}, {c['high']:.2f}]")
    if ORDER_RANK[c["regime"]] in (0, 3):  # not engaged: the share fig9 draws says the same from the other side
        t += f" (walls engaged in {c['n_engaged']} of {c['n']}, [{c['engaged_low']:.2f}, {c['engaged_high']:.2f}])"
    return t


def regime_order(runs, walls: Walls):
    """regime-order by cold release, from the rows of regimes.csv (module docstring)."""
    paper = PAPER_REGIME_ORDER
    fr = walls.symmetric()[0]
    cells = _cells(runs, fr)
    basis = [r for c in cells for r in c["runs"]]
    if not cells:
        return _claim("regime-order", paper, f"{fr} is not in this study's grid.", "not testable")
    seq = [(c["phi"], c["regime"]) for c in cells]
    text = ", ".join(f"{p:.2f}: {r}" for p, r in seq)
    observed = order_verdict([seq])
    if observed == "not testable":
        return _claim("regime-order", paper, f"Only one regime class over the grid ({text}).", "not testable",
                      basis=basis, judge_settled=False, sequence=seq)
    found = f"{fr} majority regime by phi: {text}. " + (
        "The regimes do not follow the paper's order with increasing phi." if observed == "contradicted" else
        "The regimes follow the paper's order with increasing phi.")
    open_cells = [c for c in cells if not c["decided"]]
    decided_seq = [(c["phi"], c["regime"]) for c in cells if c["decided"]]
    decided = order_verdict([decided_seq])
    verdict = observed
    if decided != observed:
        verdict = "undecided"
        alone = ("no cell is decided" if not decided_seq else
                 f"the decided cells alone ({', '.join(f'{p:.2f}' for p, _ in decided_seq)}) give {decided}")
        found += (f" Undecided: {len(open_cells)} of the {len(cells)} cells have no decided majority (its class's share "
                  f"of the cell's seeds, settled ones only, with a 95 % Wilson interval wholly above 0.5): "
                  f"{'; '.join(_cell_text(c) for c in open_cells)}; {alone}. Deciding it needs more seeds in those "
                  "cells (at least 4, settled and agreeing) or the branch verdict.")
    return _claim("regime-order", paper, found, verdict, basis=basis, judge_settled=False, sequence=seq,
                  undecided_cells=[c["phi"] for c in open_cells], decided_verdict=decided)


PAPER_BS_WIDER = ("With both walls bumpy-smooth (BS-BS) the oscillatory regime extends over a broader range of solid "
                  "fractions than with both walls flat-rough.")
PAPER_FREQ_DECREASES = "The scaled frequency f·sqrt(d/g) decreases as the solid fraction increases, for both FR-FR and BS-BS walls."
PAPER_FR_FASTER = ("Where both symmetric configurations oscillate (paper: 0.47 < phi < 0.53), flat-rough walls oscillate at "
                   "a higher frequency than bumpy-smooth walls.")


def _runs_of(runs, labels, regimes=None) -> list[dict]:
    """The runs of the walls labels (in `regimes` only, where given): what a claim's verdict rests on."""
    return [r for r in (runs or ()) if r["walls"] in labels and (regimes is None or r["regime"] in regimes)]


def bumpy_wider(freq, walls: Walls, runs=None):
    """bs-wider for the bumpy pair of `walls` (class BS-BS, or the symmetric pair of a reading of
    params/bumpy-readings.yaml such as BD-BD) against the flat-rough pair. `runs` (regimes.csv)
    say which runs it rests on and whether they settled."""
    paper = PAPER_BS_WIDER
    fr, bb = walls.symmetric()
    basis = _runs_of(runs, (fr, bb))
    if not {fr, bb} <= {r["walls"] for r in freq}:
        return _claim("bs-wider", paper, f"{fr} and {bb} are not both in this study's grid.", "not testable")
    # A solid fraction belongs to the band when any seed sustains an oscillation there: the onset
    # of wall contact is stochastic (docs/reductions.md), so a seed still in free fall at t_end
    # says the walls have not engaged yet, not that the regime is another.
    support = {w: sorted((float(r["phi"]), aggregate.parse_regime_counts(r["regime_counts"]).get("oscillatory", 0),
                          int(r["n_runs"])) for r in freq if r["walls"] == w
                         and "oscillatory" in aggregate.parse_regime_counts(r["regime_counts"]))
               for w in (fr, bb)}
    osc = {w: [p for p, _, _ in support[w]] for w in support}
    n_fr, n_bs = len(osc[fr]), len(osc[bb])
    where = {w: ", ".join(f"{p:.2f} ({seed_share(k, n)})" for p, k, n in support[w]) or "none" for w in support}
    found = (f"Grid solid fractions at which a seed sustains an oscillation: {fr} {n_fr} "
             f"({where[fr]}), {bb} {n_bs} ({where[bb]}).")
    if n_fr == 0 and n_bs == 0:
        verdict = "not testable"
    else:
        verdict = "supported" if n_bs > n_fr else "contradicted"
    return _claim("bs-wider", paper, found, verdict, basis=basis, fr=osc[fr], bs=osc[bb])


def symmetric_sustained(runs, walls: Walls | None = None):
    paper = "With symmetric walls (FR-FR or BS-BS) the oscillations persist to the end of the simulation."
    fr, bb = (walls or Walls(runs)).symmetric()
    rs = [r for r in runs if r["walls"] in (fr, bb) and r["regime"] in OSC]
    n_sus = sum(r["regime"] == "oscillatory" for r in rs)
    n_dec = len(rs) - n_sus
    found = f"Of the {fr} and {bb} runs that oscillate, {n_sus} sustain the oscillation to the end and {n_dec} decay."
    if not rs:
        return _claim("symmetric-sustained", paper, f"No {fr} or {bb} run oscillates.", "not testable")
    verdict = "supported" if n_dec == 0 else ("contradicted" if n_sus == 0 else "partly supported")
    return _claim("symmetric-sustained", paper, found, verdict, basis=rs, sustained=n_sus, decaying=n_dec)


def asymmetric_decays(runs, bumpy: str | None = None, walls: Walls | None = None):
    paper = "With one wall flat-rough and the other bumpy-smooth (FR-BS) the waves are not sustained: the oscillations die away."
    fb = (walls or Walls(runs, bumpy)).mixed or MIXED
    rs = [r for r in runs if r["walls"] == fb and r["regime"] in OSC]
    n_dec = sum(r["regime"] == "decaying" for r in rs)
    n_sus = len(rs) - n_dec
    if not any(r["walls"] == fb for r in runs):
        return _claim("asymmetric-decays", paper, f"{fb} is not in this study's grid.", "not testable")
    if not rs:
        n = sum(r["walls"] == fb for r in runs)
        return _claim("asymmetric-decays", paper, f"No {fb} run oscillates at all ({n} run{'s' if n != 1 else ''}: "
                      f"{aggregate.regime_counts_text([r['regime'] for r in runs if r['walls'] == fb])}).", "not testable")
    found = f"Of the {fb} runs that oscillate, {n_dec} decay and {n_sus} sustain the oscillation to the end."
    verdict = "supported" if n_sus == 0 else ("contradicted" if n_dec == 0 else "partly supported")
    return _claim("asymmetric-decays", paper, found, verdict, basis=rs, decaying=n_dec, sustained=n_sus)


def _slope(xs, ys):
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def frequency_decreases(freq, walls: Walls, runs=None):
    paper = PAPER_FREQ_DECREASES
    parts, slopes = [], {}
    for w in walls.symmetric():
        cells = sorted((float(r["phi"]), float(r["scaled_frequency_mean"]), int(r["n_oscillating"]), int(r["n_runs"]))
                       for r in freq if r["walls"] == w and _f(r["scaled_frequency_mean"]) is not None)
        pts = [(p, f) for p, f, _, _ in cells]
        seeds = ", ".join(f"{p:.2f} {seed_share(k, n)}" for p, _, k, n in cells)
        if len(pts) < 2:
            parts.append(f"{w}: oscillation at {len(pts)} solid fraction(s){f' ({seeds})' if seeds else ''}, too few for a trend")
            continue
        slopes[w] = _slope(*zip(*pts))
        parts.append(f"{w}: least-squares slope d(f·sqrt(d/g))/dphi = {slopes[w]:.3g} over phi = "
                     f"{pts[0][0]:.2f}..{pts[-1][0]:.2f} ({len(pts)} points, each the mean over its oscillating seeds: {seeds})")
    found = "; ".join(parts) + "."
    verdict = _slope_verdict(slopes)
    basis = _runs_of(runs, tuple(slopes), OSC)  # the oscillating runs of the pairs with a trend
    return _claim("frequency-decreases", paper, found, verdict, basis=basis, slopes=slopes)


def _slope_verdict(slopes: dict) -> str:
    """frequency-decreases from the per-wall-pair slopes of f sqrt(d/g) against phi: supported when
    both symmetric pairs fall, contradicted when every one rises."""
    if not slopes:
        return "not testable"
    if all(s < 0 for s in slopes.values()):
        return "supported" if len(slopes) == 2 else "partly supported"
    if all(s > 0 for s in slopes.values()):
        return "contradicted"
    return "partly supported"


def flat_rough_faster(freq, walls: Walls, runs=None):
    paper = PAPER_FR_FASTER
    ff, bb = walls.symmetric()
    fr = {r["phi"]: float(r["scaled_frequency_mean"]) for r in freq if r["walls"] == ff and _f(r["scaled_frequency_mean"]) is not None}
    bs = {r["phi"]: float(r["scaled_frequency_mean"]) for r in freq if r["walls"] == bb and _f(r["scaled_frequency_mean"]) is not None}
    n = {(r["walls"], r["phi"]): seed_share(int(r["n_oscillating"]), int(r["n_runs"])) for r in freq}
    common = sorted(set(fr) & set(bs), key=float)
    if not common:
        return _claim("fr-faster", paper, f"No solid fraction at which both {ff} and {bb} oscillate.", "not testable")
    higher = [p for p in common if fr[p] > bs[p]]
    found = "; ".join(f"phi {p}: {ff} {fr[p]:.3g} ({n[(ff, p)]}), {bb} {bs[p]:.3g} ({n[(bb, p)]})"
                      for p in common) + "."
    verdict = "supported" if len(higher) == len(common) else ("contradicted" if not higher else "partly supported")
    at = {f"{float(p):.2f}" for p in common}
    basis = [r for r in _runs_of(runs, (ff, bb), OSC) if f"{float(r['phi']):.2f}" in at]
    return _claim("fr-faster", paper, found, verdict, basis=basis, common=common)


def bumpy_hotter(runs, phi_target=0.35, bumpy: str | None = None, walls: Walls | None = None):
    paper = ("With one flat-rough and one bumpy-smooth wall (phi = 0.35), the bumpy-smooth wall agitates the flow more: "
             "at the end the granular temperature near it settles at about 200 m²/s² while near the flat-rough wall it nearly vanishes.")
    fb = (walls or Walls(runs, bumpy)).mixed or MIXED
    name = "bumpy-smooth" if bumpy in (None, "BS") else f"bumpy ({bumpy})"
    rs = [r for r in runs if r["walls"] == fb]
    if not rs:
        return _claim("bs-hotter", paper, f"{fb} is not in this study's grid.", "not testable")
    phi = min({r["phi"] for r in rs}, key=lambda p: abs(float(p) - phi_target))
    at = [r for r in rs if r["phi"] == phi]
    pairs = [(int(r["seed"]), _f(r["temperature_lo_final"]), _f(r["temperature_hi_final"]), r["regime"]) for r in at]
    pairs = [(s, lo, hi, reg) for s, lo, hi, reg in pairs if lo is not None and hi is not None]
    if not pairs:
        return _claim("bs-hotter", paper, f"{fb} at phi {phi}: no near-wall temperatures recorded.", "not testable")
    # FR-BS: lo is the flat-rough wall, hi the bumpy one.
    found = f"{fb} at phi {phi}, final near-wall temperature (m²/s²): " + "; ".join(
        f"seed {s}: flat-rough {lo:.3g}, {name} {hi:.3g} ({reg})" for s, lo, hi, reg in pairs) + "."
    # The paper's statement is about the flow once it has settled; a run still in free fall says nothing about it.
    settled = [(s, lo, hi) for s, lo, hi, reg in pairs if reg != "accelerated"]
    if not settled:
        return _claim("bs-hotter", paper, found + " Every run is still accelerating at the end.", "not testable",
                      phi=phi, pairs=[p[:3] for p in pairs])
    hotter = [s for s, lo, hi in settled if hi > lo]
    verdict = "supported" if len(hotter) == len(settled) else ("contradicted" if not hotter else "partly supported")
    return _claim("bs-hotter", paper, found, verdict, basis=[r for r in at if r["regime"] != "accelerated"], phi=phi,
                  pairs=settled)


def hopf_onset(runs, freq, walls: Walls | None = None):
    paper = ("Ref. [7] (via the paper): the oscillatory band ends at a Hopf bifurcation, so near its upper edge the "
             "amplitude grows as sqrt(phi_cr - phi), vanishing at a critical solid fraction phi_cr.")
    parts, verdicts, fits = [], [], {}
    pairs = (walls or Walls(runs)).symmetric()
    for w in pairs:
        osc = [r for r in runs if r["walls"] == w and r["regime"] in OSC]
        if not osc:
            continue
        res = hopf.fit(osc)
        if res is None:
            parts.append(f"{w}: oscillation at {len({r['phi'] for r in osc})} solid fraction(s), fewer than three on "
                         "the band's upper branch, no fit")
            continue
        last = max(float(r["phi"]) for r in osc)
        above = sorted(float(r["phi"]) for r in freq if r["walls"] == w and float(r["phi"]) > last)
        first_after = above[0] if above else None
        v = hopf.claim_verdict(res, last, first_after)
        verdicts.append(v)
        fits[w] = {k: res[k] for k in ("phi_cr", "phi_cr_se", "slope", "r2", "n", "f_onset")}
        f_on = f", scaled frequency at onset {res['f_onset']:.3g}" if res["f_onset"] is not None else ""
        edge = f"first non-oscillating phi above it {first_after:.2f}" if first_after is not None else "the grid ends in the band"
        parts.append(f"{w}: A² against phi over phi = {res['points'][0][0]:.2f}..{res['points'][-1][0]:.2f} ({res['n']} runs): "
                     f"phi_cr = {res['phi_cr']:.3f} ± {res['phi_cr_se']:.3f} (fit's standard error), R² = {res['r2']:.2f}, "
                     f"slope {res['slope']:.3g} m²{f_on}; last oscillating phi {last:.2f}, {edge} ({v})")
    if not verdicts:
        found = "; ".join(parts) + "." if parts else f"No {pairs[0]} or {pairs[1]} run oscillates."
        return _claim("hopf", paper, found, "not testable", fits=fits)
    verdict = (verdicts[0] if len(set(verdicts)) == 1 else "partly supported")
    return _claim("hopf", paper, "; ".join(parts) + ".", verdict, basis=_runs_of(runs, tuple(fits), OSC), fits=fits)


# ---- the same claims on the continuation branches ---------------------------------------------
# Each reads the branches of the symmetric pairs Walls(runs) picks (their walls labels are grid runs').


def _branches_of(branch_rows, walls) -> dict:
    """The links of each branch (from, seed) of one walls label, in the order followed."""
    out: dict[tuple, list] = {}
    for r in branch_rows:
        if r["walls"] == walls:
            out.setdefault((f"{float(r['from']):.2f}", int(r["seed"])), []).append(r)
    return {k: sorted(v, key=lambda l: int(l["link"])) for k, v in out.items()}


def _branch_list(branch_rows) -> str:
    keys = sorted({(r["walls"], f"{float(r['from']):.2f}", int(r["seed"])) for r in branch_rows})
    return ", ".join(f"{w} from {p} seed {s}" for w, p, s in keys) or "none"


def _missing(branch_rows, pairs) -> str | None:
    """None when every pair has a branch, else the finding that says which pair has none."""
    have = {r["walls"] for r in branch_rows}
    absent = [w for w in pairs if w not in have]
    if not absent:
        return None
    return f"No {' or '.join(absent)} branch in this study (its branches: {_branch_list(branch_rows)})."


def _waving_links(branch_rows, walls, source_regimes) -> list[dict]:
    """The oscillatory links of every branch of `walls` that lie on the wave branch (before it falls
    into free fall or stops), with each branch's source when it waves (as a row with phi and
    seed; no frequency of its own here, it is a cold-release run)."""
    out = []
    for (src, seed), links in _branches_of(branch_rows, walls).items():
        source_regime = source_regimes.get((walls, src, seed))
        if source_regime == "oscillatory":
            out.append({"phi": src, "seed": seed, "grid_run": True})
        e = branch_summary.edge(source_regime, links)
        out += [{**l, "grid_run": False} for l in e["on_branch"] if l["regime"] == "oscillatory"]
    return out


def _source_regimes(runs) -> dict:
    return {(r["walls"], f"{float(r['phi']):.2f}", int(r["seed"])): r["regime"] for r in runs}


def _walked(branch_rows, labels, runs) -> list[dict]:
    """The links of the branches of `labels` that decide their wave branch: those on it (before it
    falls into free fall or stops) and the link that ends it; what the branch claims rest on."""
    src, out = _source_regimes(runs), []
    for w in labels:
        for (p, seed), links in _branches_of(branch_rows, w).items():
            n = len(branch_summary.edge(src.get((w, p, seed)), links)["on_branch"])
            out += links[:n + 1]
    return out


def _branch_states(branch_rows, walls, runs) -> dict:
    """Per branch (from, seed) of `walls`: its states in the order followed, each (phi, regime,
    row): its source (the grid run, where regimes.csv has it) and its links, up to the first link
    with no final state (unresolved, not run), past which the branch did not go."""
    by_run = {(r["walls"], f"{float(r['phi']):.2f}", int(r["seed"])): r for r in runs}
    out = {}
    for (p, seed), links in _branches_of(branch_rows, walls).items():
        src = by_run.get((walls, p, seed))
        states = [(float(p), src["regime"], src)] if src is not None and src["regime"] in ORDER_RANK else []
        for l in links:
            if l["regime"] not in ORDER_RANK:
                break
            states.append((float(l["phi"]), l["regime"], l))
        out[(p, seed)] = states
    return out


def regime_order_branches(branch_rows, runs):
    """regime-order along the branches of the flat-rough pair (module docstring)."""
    fr = Walls(runs).symmetric()[0]
    missing = _missing(branch_rows, (fr,))
    if missing:
        return _claim("regime-order", PAPER_REGIME_ORDER, missing, "not testable", protocol="branch")
    branches = _branch_states(branch_rows, fr, runs)
    basis = [row for states in branches.values() for _, _, row in states]
    every = [[(p, r) for p, r, _ in states] for states in branches.values()]
    settled = [[(p, r) for p, r, row in states if settled_state(row) != "false"] for states in branches.values()]
    observed, decided = order_verdict(every), order_verdict(settled)
    text = "; ".join(f"from {p} seed {seed}: " + (", ".join(
        f"{q:.2f} {r}" + (" (unsettled)" if settled_state(row) == "false" else "") for q, r, row in states) or "no state")
        for (p, seed), states in sorted(branches.items()))
    found = f"{fr} branch states in the order followed (source first): {text}. "
    if observed == "not testable":
        return _claim("regime-order", PAPER_REGIME_ORDER, found + "Only one regime class along the branches.", "not testable",
                      protocol="branch", basis=basis, judge_settled=False)
    found += ("They do not follow the paper's order." if observed == "contradicted" else "They follow the paper's order.")
    verdict = observed
    if decided != observed:
        verdict = "undecided"
        open_ = [row for row in basis if settled_state(row) == "false"]
        found += (f" Undecided: {len(open_)} of the {len(basis)} states did not settle "
                  f"({', '.join(_run_name(r) for r in open_)}); the settled states alone give {decided}. "
                  "Deciding it needs them settled (a longer time.settle.max).")
    return _claim("regime-order", PAPER_REGIME_ORDER, found, verdict, protocol="branch", basis=basis, judge_settled=False,
                  decided_verdict=decided)


def bumpy_wider_branches(branch_rows, runs):
    fr, bb = Walls(runs).symmetric()
    missing = _missing(branch_rows, (fr, bb))
    if missing:
        return _claim("bs-wider", PAPER_BS_WIDER, missing, "not testable", protocol="branch")
    src = _source_regimes(runs)
    basis = _walked(branch_rows, (fr, bb), runs)
    spans, parts = {}, []
    for w in (fr, bb):
        phis = sorted({float(l["phi"]) for l in _waving_links(branch_rows, w, src)})
        summary = [branch_summary.edge(src.get((w, k[0], k[1])), ls) for k, ls in _branches_of(branch_rows, w).items()]
        bound = [e for e in summary if e["end"] != "free fall"]
        spans[w] = phis[-1] - phis[0] if phis else None
        if not phis:
            parts.append(f"{w}: no branch state sustains a wave")
            continue
        parts.append(f"{w}: waves from {phis[-1]:.2f} down to {phis[0]:.2f} (span {spans[w]:.2f}; {len(phis)} solid fractions: "
                     f"{', '.join(f'{p:.2f}' for p in phis)})" + (
                         f", the lower edge a bound ({len(bound)} of {len(summary)} branches end before free fall)" if bound else ""))
    found = "Solid fractions at which a branch state (link, or the grid run it starts from) sustains a wave: " + "; ".join(parts) + "."
    if spans[fr] is None and spans[bb] is None:
        verdict = "not testable"
    else:
        verdict = "supported" if (spans[bb] or 0) > (spans[fr] or 0) else "contradicted"
    return _claim("bs-wider", PAPER_BS_WIDER, found, verdict, protocol="branch", basis=basis, spans=spans)


def _branch_frequency_points(branch_rows, walls, runs) -> dict:
    """phi -> scaled frequencies of the oscillatory links on the wave branch (sources left out:
    their frequency belongs to the cold-release protocol)."""
    pts: dict[float, list] = {}
    for l in _waving_links(branch_rows, walls, _source_regimes(runs)):
        if not l["grid_run"] and _f(l.get("scaled_frequency")) is not None:
            pts.setdefault(float(l["phi"]), []).append(float(l["scaled_frequency"]))
    return pts


def frequency_decreases_branches(branch_rows, runs):
    parts, slopes = [], {}
    for w in Walls(runs).symmetric():
        if not any(r["walls"] == w for r in branch_rows):
            parts.append(f"{w}: no branch in this study")
            continue
        pts = _branch_frequency_points(branch_rows, w, runs)
        if len(pts) < 2:
            parts.append(f"{w}: waving links at {len(pts)} solid fraction(s), too few for a trend")
            continue
        xs = [p for p, fs in sorted(pts.items()) for _ in fs]
        ys = [f for _, fs in sorted(pts.items()) for f in fs]
        slopes[w] = _slope(xs, ys)
        parts.append(f"{w}: least-squares slope d(f·sqrt(d/g))/dphi = {slopes[w]:.3g} over the {len(ys)} waving links at "
                     f"phi = {min(pts):.2f}..{max(pts):.2f}")
    found = "; ".join(parts) + "."
    verdict = _slope_verdict(slopes)
    return _claim("frequency-decreases", PAPER_FREQ_DECREASES, found, verdict, protocol="branch",
                  basis=_walked(branch_rows, tuple(slopes), runs), slopes=slopes)


def flat_rough_faster_branches(branch_rows, runs):
    fr, bb = Walls(runs).symmetric()
    missing = _missing(branch_rows, (fr, bb))
    if missing:
        return _claim("fr-faster", PAPER_FR_FASTER, missing, "not testable", protocol="branch")
    mean = {w: {p: (sum(fs) / len(fs), len(fs)) for p, fs in _branch_frequency_points(branch_rows, w, runs).items()}
            for w in (fr, bb)}
    common = sorted(set(mean[fr]) & set(mean[bb]))
    if not common:
        return _claim("fr-faster", PAPER_FR_FASTER, f"No solid fraction at which both an {fr} and a {bb} branch link waves.",
                      "not testable", protocol="branch")
    higher = [p for p in common if mean[fr][p][0] > mean[bb][p][0]]
    found = "; ".join(f"phi {p:.2f}: {fr} {mean[fr][p][0]:.3g} ({mean[fr][p][1]} link(s)), "
                      f"{bb} {mean[bb][p][0]:.3g} ({mean[bb][p][1]} link(s))" for p in common) + "."
    verdict = "supported" if len(higher) == len(common) else ("contradicted" if not higher else "partly supported")
    return _claim("fr-faster", PAPER_FR_FASTER, found, verdict, protocol="branch", basis=_walked(branch_rows, (fr, bb), runs),
                  common=common)


def evaluate(runs: list[dict], freq: list[dict], branch_rows: list[dict] | None = None) -> list[dict]:
    """All claims, from the rows of tables/regimes.csv and tables/frequencies.csv, and where the
    study has branches (branch_rows: tables/branches.csv) regime-order, bs-wider,
    frequency-decreases and fr-faster evaluated on them too, each after its cold-release verdict."""
    walls = Walls(runs)
    out = [regime_order(runs, walls), bumpy_wider(freq, walls, runs), symmetric_sustained(runs, walls),
           asymmetric_decays(runs, walls=walls), frequency_decreases(freq, walls, runs), flat_rough_faster(freq, walls, runs),
           bumpy_hotter(runs, walls=walls), hopf_onset(runs, freq, walls)]
    if branch_rows is None:
        return out
    on_branches = {"regime-order": regime_order_branches(branch_rows, runs),
                   "bs-wider": bumpy_wider_branches(branch_rows, runs),
                   "frequency-decreases": frequency_decreases_branches(branch_rows, runs),
                   "fr-faster": flat_rough_faster_branches(branch_rows, runs)}
    return [x for c in out for x in ([c, on_branches[c["id"]]] if c["id"] in on_branches else [c])]
