"""The paper's claims, each evaluated from a study's tables (never typed in): for every claim the
paper's statement, what this study measured, and a verdict.

Verdicts: "supported", "partly supported", "contradicted", "not testable" (the grid lacks the
wall configurations or regimes the claim is about).

Every claim says which protocol its verdict uses (`protocol`): "cold release" for the grid runs,
each released from a random packing (the paper's protocol), or "branch" for the links of the
study's continuation branches (branches.py), each started from the developed state of its
neighbour in phi. bs-wider, frequency-decreases and fr-faster are evaluated on both where the
study has branches; on a branch a link waves when its wave is sustained (`oscillatory`) and it
lies on the wave branch, before the branch falls into free fall or stops (branch_summary.edge).

The claims are about wall classes (FR-FR, BS-BS, FR-BS: the engine's classes of the two walls, the
wall_class column of regimes.csv), not about the codes a study gives its walls: each claim reads
the walls label that `Walls` picks for its class."""


import aggregate
import branch_summary
import hopf
from tables import BUMPY, FLAT, MIXED, Walls  # noqa: F401 - Walls: readings.py and the tests build it here too
from tables import OSCILLATING as OSC
from tables import optional_float as _f
# Paper §3: decreasing phi goes from jammed through steady and oscillatory to accelerated.
ORDER_RANK = {"accelerated": 0, "oscillatory": 1, "decaying": 1, "steady": 2, "jammed": 3}


def _majority_by_phi(freq, walls):
    # a cell whose majority is unresolved (the numerical guard stopped its runs) has no regime to order
    return sorted(((float(r["phi"]), r["regime"]) for r in freq if r["walls"] == walls and r["regime"] in ORDER_RANK),
                  key=lambda t: t[0])


def seed_share(k: int, n: int) -> str:
    """How many seeds of a cell support a finding there, e.g. '1 of 5 seeds'."""
    return f"{k} of {n} seed{'s' if n != 1 else ''}"


def _claim(cid, paper, finding, verdict, protocol="cold release", **data):
    return {"id": cid, "paper": paper, "finding": finding, "verdict": verdict, "protocol": protocol, "data": data}


def regime_order(freq, walls: Walls):
    paper = ("Flat-rough walls (FR-FR): with decreasing solid fraction the flow goes from no flow (jammed) "
             "through steady, fully developed flow and a wave-like oscillatory regime to accelerated free fall.")
    fr = walls.symmetric()[0]
    seq = _majority_by_phi(freq, fr)
    if not seq:
        return _claim("regime-order", paper, f"{fr} is not in this study's grid.", "not testable")
    text = ", ".join(f"{p:.2f}: {r}" for p, r in seq)
    ranks = [ORDER_RANK[r] for _, r in seq]
    if len(set(ranks)) < 2:
        return _claim("regime-order", paper, f"Only one regime class over the grid ({text}).", "not testable", sequence=seq)
    monotone = all(a <= b for a, b in zip(ranks, ranks[1:]))
    found = f"{fr} majority regime by phi: {text}. " + (
        "The regimes follow the paper's order with increasing phi." if monotone else
        "The regimes do not follow the paper's order with increasing phi.")
    seen = {r for _, r in seq}
    verdict = "contradicted" if not monotone else ("supported" if {"accelerated", "jammed"} <= seen or len(set(ranks)) >= 3 else "partly supported")
    return _claim("regime-order", paper, found, verdict, sequence=seq)


PAPER_BS_WIDER = ("With both walls bumpy-smooth (BS-BS) the oscillatory regime extends over a broader range of solid "
                  "fractions than with both walls flat-rough.")
PAPER_FREQ_DECREASES = "The scaled frequency f·sqrt(d/g) decreases as the solid fraction increases, for both FR-FR and BS-BS walls."
PAPER_FR_FASTER = ("Where both symmetric configurations oscillate (paper: 0.47 < phi < 0.53), flat-rough walls oscillate at "
                   "a higher frequency than bumpy-smooth walls.")


def bumpy_wider(freq, walls: Walls):
    """bs-wider for the bumpy pair of `walls` (class BS-BS, or the symmetric pair of a reading of
    params/bumpy-readings.yaml such as BD-BD) against the flat-rough pair."""
    paper = PAPER_BS_WIDER
    fr, bb = walls.symmetric()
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
    return _claim("bs-wider", paper, found, verdict, fr=osc[fr], bs=osc[bb])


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
    return _claim("symmetric-sustained", paper, found, verdict, sustained=n_sus, decaying=n_dec)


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
    return _claim("asymmetric-decays", paper, found, verdict, decaying=n_dec, sustained=n_sus)


def _slope(xs, ys):
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def frequency_decreases(freq, walls: Walls):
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
    return _claim("frequency-decreases", paper, found, verdict, slopes=slopes)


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


def flat_rough_faster(freq, walls: Walls):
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
    return _claim("fr-faster", paper, found, verdict, common=common)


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
    return _claim("bs-hotter", paper, found, verdict, phi=phi, pairs=settled)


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
    return _claim("hopf", paper, "; ".join(parts) + ".", verdict, fits=fits)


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


def bumpy_wider_branches(branch_rows, runs):
    fr, bb = Walls(runs).symmetric()
    missing = _missing(branch_rows, (fr, bb))
    if missing:
        return _claim("bs-wider", PAPER_BS_WIDER, missing, "not testable", protocol="branch")
    src = _source_regimes(runs)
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
    return _claim("bs-wider", PAPER_BS_WIDER, found, verdict, protocol="branch", spans=spans)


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
    return _claim("frequency-decreases", PAPER_FREQ_DECREASES, found, verdict, protocol="branch", slopes=slopes)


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
    return _claim("fr-faster", PAPER_FR_FASTER, found, verdict, protocol="branch", common=common)


def evaluate(runs: list[dict], freq: list[dict], branch_rows: list[dict] | None = None) -> list[dict]:
    """All claims, from the rows of tables/regimes.csv and tables/frequencies.csv, and where the
    study has branches (branch_rows: tables/branches.csv) bs-wider, frequency-decreases and
    fr-faster evaluated on them too, each after its cold-release verdict."""
    walls = Walls(runs)
    out = [regime_order(freq, walls), bumpy_wider(freq, walls), symmetric_sustained(runs, walls),
           asymmetric_decays(runs, walls=walls), frequency_decreases(freq, walls), flat_rough_faster(freq, walls),
           bumpy_hotter(runs, walls=walls), hopf_onset(runs, freq, walls)]
    if branch_rows is None:
        return out
    on_branches = {"bs-wider": bumpy_wider_branches(branch_rows, runs),
                   "frequency-decreases": frequency_decreases_branches(branch_rows, runs),
                   "fr-faster": flat_rough_faster_branches(branch_rows, runs)}
    return [x for c in out for x in ([c, on_branches[c["id"]]] if c["id"] in on_branches else [c])]
