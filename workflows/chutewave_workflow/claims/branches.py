"""The same claims on the continuation branches (protocol "branch"): regime-order, bs-wider,
frequency-decreases and fr-faster, each reading the branches of the symmetric pairs Walls(runs)
picks (their walls labels are grid runs'). See chutewave_workflow.claims."""

from chutewave_workflow import branch_summary
from chutewave_workflow.tables import Walls
from chutewave_workflow.tables import optional_float as _f
from chutewave_workflow.claims.verdicts import (ORDER_RANK, PAPER_BS_WIDER, PAPER_FREQ_DECREASES, PAPER_FR_FASTER,
                                                PAPER_REGIME_ORDER, blocking, claim, faster_claim, has_intervals,
                                                order_verdict, run_name, slope, slope_verdict, trend_claim)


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
        if (source_regime or {}).get("regime") == "oscillatory":
            out.append({"phi": src, "seed": seed, "grid_run": True})
        e = branch_summary.edge(source_regime, links)
        out += [{**l, "grid_run": False} for l in e["on_branch"] if l["regime"] == "oscillatory"]
    return out


def _source_regimes(runs) -> dict:
    """Each grid run's row by (walls, phi, seed): a branch's source (branch_summary.edge reads its
    accelerated criterion, .get('regime') its regime)."""
    return {(r["walls"], f"{float(r['phi']):.2f}", int(r["seed"])): r for r in runs}


def _on_branch(branch_rows, walls, runs) -> list[dict]:
    """The links of every branch of `walls` on its wave branch (before its fall or a stop)."""
    src = _source_regimes(runs)
    return [l for (p, seed), links in _branches_of(branch_rows, walls).items()
            for l in branch_summary.edge(src.get((walls, p, seed)), links)["on_branch"]]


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
        return claim("regime-order", PAPER_REGIME_ORDER, missing, "not testable", protocol="branch")
    branches = _branch_states(branch_rows, fr, runs)
    basis = [row for states in branches.values() for _, _, row in states]
    every = [[(p, r) for p, r, _ in states] for states in branches.values()]
    settled = [[(p, r) for p, r, row in states if blocking(row) is None] for states in branches.values()]
    observed, decided = order_verdict(every), order_verdict(settled)
    text = "; ".join(f"from {p} seed {seed}: " + (", ".join(
        f"{q:.2f} {r}" + (f" ({blocking(row)})" if blocking(row) else "") for q, r, row in states) or "no state")
        for (p, seed), states in sorted(branches.items()))
    found = f"{fr} branch states in the order followed (source first): {text}. "
    if observed == "not testable":
        return claim("regime-order", PAPER_REGIME_ORDER, found + "Only one regime class along the branches.", "not testable",
                      protocol="branch", basis=basis, judge_settled=False, deciding="one regime class")
    found += ("They do not follow the paper's order." if observed == "contradicted" else "They follow the paper's order.")
    verdict = observed
    open_ = [row for row in basis if blocking(row)]
    if decided != observed:
        verdict = "undecided"
        if all(blocking(r) == "unsettled" for r in open_):
            found += (f" Undecided: {len(open_)} of the {len(basis)} states did not settle "
                      f"({', '.join(run_name(r) for r in open_)}); the settled states alone give {decided}. "
                      "Deciding it needs them settled (a longer time.settle.max).")
        else:
            found += (f" Undecided: {len(open_)} of the {len(basis)} states decide nothing "
                      f"({', '.join(f'{run_name(r)}: {blocking(r)}' for r in open_)}); the decided states alone give "
                      f"{decided}. Deciding it needs their open criteria decided (longer links: narrower intervals).")
    n_states = sum(len(v) for v in branches.values())
    evidence = {"columns": ["branch", "φ̄", "regime", "decides?"],
                "rows": [[f"from {p} seed {seed}", f"{q:.2f}", r, blocking(row) or "decides"]
                         for (p, seed), states in sorted(branches.items()) for q, r, row in states],
                "caption": "Each branch's states in the order followed, its source first."}
    return claim("regime-order", PAPER_REGIME_ORDER, found, verdict, protocol="branch", basis=basis, judge_settled=False,
                  decided_verdict=decided, evidence=evidence,
                  deciding=f"{n_states - len(open_)} of {n_states} states decide; they give {decided}")


def bumpy_wider_branches(branch_rows, runs):
    fr, bb = Walls(runs).symmetric()
    missing = _missing(branch_rows, (fr, bb))
    if missing:
        return claim("bs-wider", PAPER_BS_WIDER, missing, "not testable", protocol="branch")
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
    deciding = "; ".join(f"{w} span {spans[w]:.2f}" if spans[w] is not None else f"{w} no wave" for w in (bb, fr))
    return claim("bs-wider", PAPER_BS_WIDER, found, verdict, protocol="branch", basis=basis, spans=spans, deciding=deciding)


def _branch_frequency_points(branch_rows, walls, runs) -> dict:
    """phi -> scaled frequencies of the oscillatory links on the wave branch (sources left out:
    their frequency belongs to the cold-release protocol)."""
    pts: dict[float, list] = {}
    for l in _waving_links(branch_rows, walls, _source_regimes(runs)):
        if not l["grid_run"] and _f(l.get("scaled_frequency")) is not None:
            pts.setdefault(float(l["phi"]), []).append(float(l["scaled_frequency"]))
    return pts


def frequency_decreases_branches(branch_rows, runs):
    """frequency-decreases along the branches: from the links' intervals where branches.csv has
    them (issue 35; verdicts.trend_claim over the links on each pair's wave branch, the sources
    left out: their frequency belongs to the cold-release protocol), else the least-squares slope
    over the oscillatory links, decided by its sign."""
    if has_intervals(branch_rows):
        pairs = [w for w in Walls(runs).symmetric() if any(r["walls"] == w for r in branch_rows)]
        absent = [w for w in Walls(runs).symmetric() if w not in pairs]
        verdict, found, deciding, evidence, slopes, pts = trend_claim(
            {w: _on_branch(branch_rows, w, runs) for w in pairs}, "branch", "links", "fig11")
        if absent:
            found = f"{' and '.join(absent)}: no branch in this study. " + found
        basis = [p[3] for dec, opn in pts.values() for p in dec + opn]
        return claim("frequency-decreases", PAPER_FREQ_DECREASES, found, verdict, protocol="branch", basis=basis,
                      judge_settled=False, slopes=slopes, deciding=deciding, evidence=evidence)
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
        slopes[w] = slope(xs, ys)
        parts.append(f"{w}: least-squares slope d(f·sqrt(d/g))/dphi = {slopes[w]:.3g} over the {len(ys)} waving links at "
                     f"phi = {min(pts):.2f}..{max(pts):.2f}")
    found = "; ".join(parts) + "."
    verdict = slope_verdict(slopes)
    return claim("frequency-decreases", PAPER_FREQ_DECREASES, found, verdict, protocol="branch",
                  basis=_walked(branch_rows, tuple(slopes), runs), slopes=slopes,
                  deciding="; ".join(f"{w} slope {b:.3g} (no interval)" for w, b in slopes.items()) or "no trend")


def flat_rough_faster_branches(branch_rows, runs):
    fr, bb = Walls(runs).symmetric()
    missing = _missing(branch_rows, (fr, bb))
    if missing:
        return claim("fr-faster", PAPER_FR_FASTER, missing, "not testable", protocol="branch")
    if has_intervals(branch_rows):
        verdict, found, deciding, evidence, common = faster_claim(_on_branch(branch_rows, fr, runs),
                                                                  _on_branch(branch_rows, bb, runs), fr, bb, "links")
        if verdict is None:
            return claim("fr-faster", PAPER_FR_FASTER, found, "not testable", protocol="branch", deciding="no common φ̄")
        at = {f"{p:.2f}" for p in common}
        basis = [l for w in (fr, bb) for l in _on_branch(branch_rows, w, runs) if f"{float(l['phi']):.2f}" in at]
        return claim("fr-faster", PAPER_FR_FASTER, found, verdict, protocol="branch", basis=basis, judge_settled=False,
                      common=common, deciding=deciding, evidence=evidence)
    mean = {w: {p: (sum(fs) / len(fs), len(fs)) for p, fs in _branch_frequency_points(branch_rows, w, runs).items()}
            for w in (fr, bb)}
    common = sorted(set(mean[fr]) & set(mean[bb]))
    if not common:
        return claim("fr-faster", PAPER_FR_FASTER, f"No solid fraction at which both an {fr} and a {bb} branch link waves.",
                      "not testable", protocol="branch")
    higher = [p for p in common if mean[fr][p][0] > mean[bb][p][0]]
    found = "; ".join(f"phi {p:.2f}: {fr} {mean[fr][p][0]:.3g} ({mean[fr][p][1]} link(s)), "
                      f"{bb} {mean[bb][p][0]:.3g} ({mean[bb][p][1]} link(s))" for p in common) + "."
    verdict = "supported" if len(higher) == len(common) else ("contradicted" if not higher else "partly supported")
    return claim("fr-faster", PAPER_FR_FASTER, found, verdict, protocol="branch", basis=_walked(branch_rows, (fr, bb), runs),
                  common=common, deciding=f"{fr} higher at {len(higher)} of {len(common)} common φ̄ (no interval)")
