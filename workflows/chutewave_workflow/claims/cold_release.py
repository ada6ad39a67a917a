"""The claims on the grid's runs, each released from a random packing (the paper's protocol,
"cold release"): regime-order cell by cell, bs-wider, symmetric-sustained, asymmetric-decays,
frequency-decreases, fr-faster, bumpy-hotter and hopf. See chutewave_workflow.claims."""

from chutewave_workflow import aggregate
from chutewave_workflow import hopf
from chutewave_workflow import shares
from chutewave_workflow.tables import MIXED, Walls
from chutewave_workflow.tables import OSCILLATING as OSC
from chutewave_workflow.tables import optional_float as _f
from chutewave_workflow.claims.verdicts import (ORDER_RANK, PAPER_BS_WIDER, PAPER_FREQ_DECREASES, PAPER_FR_FASTER,
                                                PAPER_REGIME_ORDER, blocking, claim, every_way, faster_claim, has_intervals,
                                                order_verdict, runs_of, seed_share, slope, slope_verdict, trend_claim)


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
        k = sum(blocking(r) is None for r in in_class)  # settled (or no rule), and decided since issue 35
        _, lo, hi = shares.wilson(k, len(rs))
        eng = shares.cell_stats([r["regime"] for r in rs])
        out.append({"phi": phi, "regime": regime, "n": len(rs), "k": k, "k_class": len(in_class), "low": lo, "high": hi,
                    "decided": lo > 0.5, "n_engaged": eng["n_engaged"], "engaged_low": eng["engaged_low"],
                    "engaged_high": eng["engaged_high"], "runs": rs,
                    "undecided": sum(blocking(r) not in (None, "unsettled") for r in in_class)})
    return out


def _cell_text(c) -> str:
    undecided = c.get("undecided", 0)
    unsettled = c["k_class"] - c["k"] - undecided
    why = ", ".join(x for x in (f"{unsettled} unsettled" if unsettled else "", f"{undecided} undecided" if undecided else "") if x)
    t = (f"{c['phi']:.2f}: {c['regime']} in {seed_share(c['k_class'], c['n'])}"
         + (f" ({why})" if why else "") + f", 95 % interval [{c['low']:.2f}, {c['high']:.2f}]")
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
        return claim("regime-order", paper, f"{fr} is not in this study's grid.", "not testable")
    seq = [(c["phi"], c["regime"]) for c in cells]
    text = ", ".join(f"{p:.2f}: {r}" for p, r in seq)
    observed = order_verdict([seq])
    if observed == "not testable":
        return claim("regime-order", paper, f"Only one regime class over the grid ({text}).", "not testable",
                      basis=basis, judge_settled=False, sequence=seq, deciding="one regime class")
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
    deciding = (f"{len(cells) - len(open_cells)} of {len(cells)} cells decided (Wilson 95 % lower bound > 0.5)"
                + (f", they give {decided}" if decided_seq else ""))
    evidence = {"columns": ["φ̄", "majority regime", "seeds in its class", "deciding seeds", "95 % interval", "decided"],
                "rows": [[f"{c['phi']:.2f}", c["regime"], f"{c['k_class']} of {c['n']}", str(c["k"]),
                          f"[{c['low']:.2f}, {c['high']:.2f}]", "yes" if c["decided"] else "no"] for c in cells],
                "caption": "A cell's majority is decided when the Wilson interval of its deciding seeds' share (settled, "
                           "their regime decided) lies wholly above 0.5."}
    return claim("regime-order", paper, found, verdict, basis=basis, judge_settled=False, sequence=seq,
                  undecided_cells=[c["phi"] for c in open_cells], decided_verdict=decided, deciding=deciding,
                  evidence=evidence)


def bumpy_wider(freq, walls: Walls, runs=None):
    """bs-wider for the bumpy pair of `walls` (class BS-BS, or the symmetric pair of a reading of
    params/bumpy-readings.yaml such as BD-BD) against the flat-rough pair. `runs` (regimes.csv)
    say which runs it rests on and whether they settled."""
    paper = PAPER_BS_WIDER
    fr, bb = walls.symmetric()
    basis = runs_of(runs, (fr, bb))
    if not {fr, bb} <= {r["walls"] for r in freq}:
        return claim("bs-wider", paper, f"{fr} and {bb} are not both in this study's grid.", "not testable")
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
    return claim("bs-wider", paper, found, verdict, basis=basis, fr=osc[fr], bs=osc[bb],
                  deciding=f"sustained waves at {n_bs} grid φ̄ ({bb}) against {n_fr} ({fr})")


def symmetric_sustained(runs, walls: Walls | None = None):
    paper = "With symmetric walls (FR-FR or BS-BS) the oscillations persist to the end of the simulation."
    fr, bb = (walls or Walls(runs)).symmetric()
    rs = [r for r in runs if r["walls"] in (fr, bb) and r["regime"] in OSC]
    n_sus = sum(r["regime"] == "oscillatory" for r in rs)
    n_dec = len(rs) - n_sus
    found = f"Of the {fr} and {bb} runs that oscillate, {n_sus} sustain the oscillation to the end and {n_dec} decay."
    if not rs:
        return claim("symmetric-sustained", paper, f"No {fr} or {bb} run oscillates.", "not testable")
    verdict = "supported" if n_dec == 0 else ("contradicted" if n_sus == 0 else "partly supported")
    return claim("symmetric-sustained", paper, found, verdict, basis=rs, sustained=n_sus, decaying=n_dec,
                  deciding=f"{n_sus} of {len(rs)} waves sustained")


def asymmetric_decays(runs, bumpy: str | None = None, walls: Walls | None = None):
    paper = "With one wall flat-rough and the other bumpy-smooth (FR-BS) the waves are not sustained: the oscillations die away."
    fb = (walls or Walls(runs, bumpy)).mixed or MIXED
    rs = [r for r in runs if r["walls"] == fb and r["regime"] in OSC]
    n_dec = sum(r["regime"] == "decaying" for r in rs)
    n_sus = len(rs) - n_dec
    if not any(r["walls"] == fb for r in runs):
        return claim("asymmetric-decays", paper, f"{fb} is not in this study's grid.", "not testable")
    if not rs:
        n = sum(r["walls"] == fb for r in runs)
        return claim("asymmetric-decays", paper, f"No {fb} run oscillates at all ({n} run{'s' if n != 1 else ''}: "
                      f"{aggregate.regime_counts_text([r['regime'] for r in runs if r['walls'] == fb])}).", "not testable")
    found = f"Of the {fb} runs that oscillate, {n_dec} decay and {n_sus} sustain the oscillation to the end."
    verdict = "supported" if n_sus == 0 else ("contradicted" if n_dec == 0 else "partly supported")
    return claim("asymmetric-decays", paper, found, verdict, basis=rs, decaying=n_dec, sustained=n_sus,
                  deciding=f"{n_dec} of {len(rs)} waves decay")


def frequency_decreases(freq, walls: Walls, runs=None):
    """frequency-decreases by cold release: from the runs' intervals where regimes.csv has them
    (issue 35; verdicts.trend_claim, one point per seed), else the least-squares slope over the
    cells' mean frequencies, decided by its sign."""
    paper = PAPER_FREQ_DECREASES
    pairs = walls.symmetric()
    if runs and has_intervals(runs):
        by_pair = {w: [r for r in runs if r["walls"] == w] for w in pairs if any(r["walls"] == w for r in runs)}
        verdict, found, deciding, evidence, slopes, pts = trend_claim(by_pair, "cold release", "runs", "fig11")
        missing = [w for w in pairs if w not in by_pair]
        if missing:
            found = f"{' and '.join(missing)}: not in this study's grid. " + found
        basis = [p[3] for dec, opn in pts.values() for p in dec + opn]
        return claim("frequency-decreases", paper, found, verdict, basis=basis, judge_settled=False, slopes=slopes,
                      deciding=deciding, evidence=evidence)
    parts, slopes = [], {}
    for w in walls.symmetric():
        cells = sorted((float(r["phi"]), float(r["scaled_frequency_mean"]), int(r["n_oscillating"]), int(r["n_runs"]))
                       for r in freq if r["walls"] == w and _f(r["scaled_frequency_mean"]) is not None)
        pts = [(p, f) for p, f, _, _ in cells]
        seeds = ", ".join(f"{p:.2f} {seed_share(k, n)}" for p, _, k, n in cells)
        if len(pts) < 2:
            parts.append(f"{w}: oscillation at {len(pts)} solid fraction(s){f' ({seeds})' if seeds else ''}, too few for a trend")
            continue
        slopes[w] = slope(*zip(*pts))
        parts.append(f"{w}: least-squares slope d(f·sqrt(d/g))/dphi = {slopes[w]:.3g} over phi = "
                     f"{pts[0][0]:.2f}..{pts[-1][0]:.2f} ({len(pts)} points, each the mean over its oscillating seeds: {seeds})")
    found = "; ".join(parts) + "."
    verdict = slope_verdict(slopes)
    basis = runs_of(runs, tuple(slopes), OSC)  # the oscillating runs of the pairs with a trend
    return claim("frequency-decreases", paper, found, verdict, basis=basis, slopes=slopes,
                  deciding="; ".join(f"{w} slope {b:.3g} (no interval)" for w, b in slopes.items()) or "no trend")


def flat_rough_faster(freq, walls: Walls, runs=None):
    """fr-faster by cold release: from the runs' intervals where regimes.csv has them (issue 35;
    verdicts.faster_claim), else the cells' mean frequencies compared."""
    paper = PAPER_FR_FASTER
    ff, bb = walls.symmetric()
    if runs and has_intervals(runs):
        verdict, found, deciding, evidence, common = faster_claim([r for r in runs if r["walls"] == ff],
                                                                  [r for r in runs if r["walls"] == bb], ff, bb, "runs")
        if verdict is None:
            return claim("fr-faster", paper, found, "not testable", deciding="no common φ̄")
        at = {f"{p:.2f}" for p in common}
        basis = [r for r in runs_of(runs, (ff, bb), OSC) if f"{float(r['phi']):.2f}" in at]
        return claim("fr-faster", paper, found, verdict, basis=basis, judge_settled=False, common=common,
                      deciding=deciding, evidence=evidence)
    fr = {r["phi"]: float(r["scaled_frequency_mean"]) for r in freq if r["walls"] == ff and _f(r["scaled_frequency_mean"]) is not None}
    bs = {r["phi"]: float(r["scaled_frequency_mean"]) for r in freq if r["walls"] == bb and _f(r["scaled_frequency_mean"]) is not None}
    n = {(r["walls"], r["phi"]): seed_share(int(r["n_oscillating"]), int(r["n_runs"])) for r in freq}
    common = sorted(set(fr) & set(bs), key=float)
    if not common:
        return claim("fr-faster", paper, f"No solid fraction at which both {ff} and {bb} oscillate.", "not testable")
    higher = [p for p in common if fr[p] > bs[p]]
    found = "; ".join(f"phi {p}: {ff} {fr[p]:.3g} ({n[(ff, p)]}), {bb} {bs[p]:.3g} ({n[(bb, p)]})"
                      for p in common) + "."
    verdict = "supported" if len(higher) == len(common) else ("contradicted" if not higher else "partly supported")
    at = {f"{float(p):.2f}" for p in common}
    basis = [r for r in runs_of(runs, (ff, bb), OSC) if f"{float(r['phi']):.2f}" in at]
    return claim("fr-faster", paper, found, verdict, basis=basis, common=common,
                  deciding=f"{ff} higher at {len(higher)} of {len(common)} common φ̄ (no interval)")


def bumpy_hotter(runs, phi_target=0.35, bumpy: str | None = None, walls: Walls | None = None):
    paper = ("With one flat-rough and one bumpy-smooth wall (phi = 0.35), the bumpy-smooth wall agitates the flow more: "
             "at the end the granular temperature near it settles at about 200 m²/s² while near the flat-rough wall it nearly vanishes.")
    fb = (walls or Walls(runs, bumpy)).mixed or MIXED
    name = "bumpy-smooth" if bumpy in (None, "BS") else f"bumpy ({bumpy})"
    rs = [r for r in runs if r["walls"] == fb]
    if not rs:
        return claim("bs-hotter", paper, f"{fb} is not in this study's grid.", "not testable")
    phi = min({r["phi"] for r in rs}, key=lambda p: abs(float(p) - phi_target))
    at = [r for r in rs if r["phi"] == phi]
    pairs = [(int(r["seed"]), _f(r["temperature_lo_final"]), _f(r["temperature_hi_final"]), r["regime"]) for r in at]
    pairs = [(s, lo, hi, reg) for s, lo, hi, reg in pairs if lo is not None and hi is not None]
    if not pairs:
        return claim("bs-hotter", paper, f"{fb} at phi {phi}: no near-wall temperatures recorded.", "not testable")
    # FR-BS: lo is the flat-rough wall, hi the bumpy one.
    found = f"{fb} at phi {phi}, final near-wall temperature (m²/s²): " + "; ".join(
        f"seed {s}: flat-rough {lo:.3g}, {name} {hi:.3g} ({reg})" for s, lo, hi, reg in pairs) + "."
    # The paper's statement is about the flow once it has settled; a run still in free fall says nothing about it.
    settled = [(s, lo, hi) for s, lo, hi, reg in pairs if reg != "accelerated"]
    if not settled:
        return claim("bs-hotter", paper, found + " Every run is still accelerating at the end.", "not testable",
                      phi=phi, pairs=[p[:3] for p in pairs])
    held = [r for r in at if r["regime"] != "accelerated"]
    # issue 35: with the temperatures' intervals a seed is hotter at the bumpy wall where the two
    # intervals are apart, colder where they are apart the other way, open where they overlap
    iv = {int(r["seed"]): tuple(_f(r.get(k)) for k in ("temperature_lo_lo", "temperature_lo_hi", "temperature_hi_lo",
                                                        "temperature_hi_hi")) for r in held}
    states = {}
    for s, lo, hi in settled:
        b = iv.get(s, (None,) * 4)
        if None in b:
            states[s] = "hotter" if hi > lo else "colder"
        else:
            states[s] = "hotter" if b[2] > b[1] else "colder" if b[3] < b[0] else "open"

    def rule(st):
        hot = [k for k, v in st.items() if v == "hotter"]
        return "supported" if len(hot) == len(st) else ("contradicted" if not hot else "partly supported")
    verdicts = every_way(states, rule, ways=("hotter", "colder"))
    verdict = verdicts.pop() if len(verdicts) == 1 else "undecided"
    ratios = [f"{hi / lo:.3g}" if lo > 0 else "∞" for _, lo, hi in settled]
    if verdict == "undecided":
        found += (" Undecided: the near-wall temperatures' 95 % intervals overlap for seed(s) "
                  f"{', '.join(str(k) for k, v in states.items() if v == 'open')}; deciding it needs longer runs "
                  "(narrower intervals).")
    return claim("bs-hotter", paper, found, verdict, basis=held, phi=phi, pairs=settled,
                  deciding=f"T_{name.split()[0]}/T_flat-rough = {', '.join(ratios)} at φ̄ {phi}")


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
        return claim("hopf", paper, found, "not testable", fits=fits)
    verdict = (verdicts[0] if len(set(verdicts)) == 1 else "partly supported")
    return claim("hopf", paper, "; ".join(parts) + ".", verdict, basis=runs_of(runs, tuple(fits), OSC), fits=fits,
                  deciding="; ".join(f"{w} φ̄_cr = {f['phi_cr']:.3f} ± {f['phi_cr_se']:.3f}, R² {f['r2']:.2f}"
                                     for w, f in fits.items()))
