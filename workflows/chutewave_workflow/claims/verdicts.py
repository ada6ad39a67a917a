"""What every claim shares, whichever protocol decides it: the verdict states and a claim's record
(claim), whether a run may decide a verdict (settled, its regime decided), the paper's statements,
the paper's regime order, and the verdicts from intervals: the frequency trend's weighted slope
and the two pairs' frequency difference, each decided only where every way the open items could
fall gives the same verdict. See chutewave_workflow.claims for the verdicts' rules."""

import itertools
import math

from chutewave_workflow import hopf
from chutewave_workflow.tables import criterion, decided_cell, open_criteria
from chutewave_workflow.tables import optional_float as _f


# Paper §3: decreasing phi goes from jammed through steady and oscillatory to accelerated.
ORDER_RANK = {"accelerated": 0, "oscillatory": 1, "decaying": 1, "steady": 2, "jammed": 3}
DECIDED = ("supported", "partly supported", "contradicted")


def settled_state(row: dict) -> str:
    """A run's `settled` column: "true", "false", or "" for a run made without a settle rule
    (tables older than time.settle have no column: the same)."""
    v = str(row.get("settled", "") or "").strip().lower()
    return v if v in ("true", "false") else ""


def blocking(row: dict) -> str | None:
    """Why a row may not decide a verdict, or None: "undecided (open: wave)" where its regime is
    not decided (issue 35), "unsettled" for a row made before issue 35 that ended unsettled. A row
    with a decided regime decides, even where it ended unsettled because its amplitude or frequency
    was not yet precise: the intervals of those carry that."""
    d = decided_cell(row)
    if d == "false":
        return f"undecided (open: {' '.join(open_criteria(row)) or 'not named'})"
    if not d and settled_state(row) == "false":
        return "unsettled"
    return None


def run_name(r: dict) -> str:
    if "link" in r:
        return f"{r['walls']} link {r['link']} at {float(r['phi']):.2f} (from {float(r['from']):.2f}, seed {r['seed']})"
    return f"{r['walls']} {float(r['phi']):.2f} seed {r['seed']}"


def settled_text(c: dict) -> str:
    """The claims table's runs column, e.g. '3 of 5 settled, 2 unsettled' or '4, no settle rule',
    with the runs whose regime is undecided (issue 35) after it: '...; 1 undecided'."""
    n, s, u = c["n_runs"], c["n_settled"], c["n_unsettled"]
    if n == 0:
        return "none"
    und = f"; {c['n_undecided']} undecided" if c.get("n_undecided") else ""
    if s == 0 and u == 0:
        return f"{n}, no settle rule{und}"
    rest = n - s - u
    return (f"{s} of {n} settled" + (f", {u} unsettled" if u else "") + (f", {rest} without a settle rule" if rest else "")
            + und)


def seed_share(k: int, n: int) -> str:
    """How many seeds of a cell support a finding there, e.g. '1 of 5 seeds'."""
    return f"{k} of {n} seed{'s' if n != 1 else ''}"


def basis_evidence(basis) -> dict:
    """A claim's default evidence table: the runs (or links) it rests on, each with its regime and
    whether it may decide (issue 35)."""
    rows = [[run_name(r), r.get("regime", ""), blocking(r) or "decides"] for r in basis]
    return {"columns": ["run", "regime", "decides?"], "rows": rows}


def claim(cid, paper, finding, verdict, protocol="cold release", basis=(), judge_settled=True, deciding="",
          evidence=None, **data):
    """One claim; `basis` the rows (runs or links) its verdict rests on. With judge_settled, a
    decided verdict that rests on a run that may not decide (blocking: unsettled, or its regime
    undecided) becomes undecided (regime-order judges its runs itself, cell by cell or state by
    state, and the claims decided from intervals judge their points by them). `deciding` is the
    number that decides it with its interval, in a few words (the report's claims table);
    `evidence` a small table {columns, rows} beside the finding (default: the basis)."""
    basis = list(basis)
    states = [settled_state(r) for r in basis]
    unsettled = [r for r, s in zip(basis, states) if s == "false"]
    open_ = [(r, blocking(r)) for r in basis if blocking(r)]
    if judge_settled and open_ and verdict in DECIDED:
        what = "links" if protocol == "branch" else "runs"
        if all(why == "unsettled" for _, why in open_):
            names = ", ".join(run_name(r) for r, _ in open_)
            finding += (f" Undecided: {len(open_)} of the {len(basis)} {what} it rests on did not settle ({names}); "
                        f"with them as they ended it would be {verdict}. Deciding it needs them settled (a longer "
                        "time.settle.max).")
        else:
            names = ", ".join(f"{run_name(r)}: {why}" for r, why in open_)
            finding += (f" Undecided: {len(open_)} of the {len(basis)} {what} it rests on decide nothing ({names}); "
                        f"with their best estimates it would be {verdict}. Deciding it needs their open criteria "
                        "decided (longer runs, a longer time.settle.max: narrower intervals).")
        data["verdict_as_ended"] = verdict
        verdict = "undecided"
        deciding = f"{deciding}; {len(open_)} undecided" if deciding else f"{len(open_)} of {len(basis)} {what} undecided"
    c = {"id": cid, "paper": paper, "finding": finding, "verdict": verdict, "protocol": protocol,
         "n_runs": len(basis), "n_settled": states.count("true"), "n_unsettled": len(unsettled),
         "n_undecided": sum(decided_cell(r) == "false" for r in basis), "deciding": deciding,
         "evidence": evidence if evidence is not None else basis_evidence(basis), "data": data}
    c["runs_text"] = settled_text(c)
    c["anchor"] = f"claim-{cid}-{'branch' if protocol == 'branch' else 'cold'}"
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


PAPER_BS_WIDER = ("With both walls bumpy-smooth (BS-BS) the oscillatory regime extends over a broader range of solid "
                  "fractions than with both walls flat-rough.")
PAPER_FREQ_DECREASES = "The scaled frequency f·sqrt(d/g) decreases as the solid fraction increases, for both FR-FR and BS-BS walls."
PAPER_FR_FASTER = ("Where both symmetric configurations oscillate (paper: 0.47 < phi < 0.53), flat-rough walls oscillate at "
                   "a higher frequency than bumpy-smooth walls.")


def runs_of(runs, labels, regimes=None) -> list[dict]:
    """The runs of the walls labels (in `regimes` only, where given): what a claim's verdict rests on."""
    return [r for r in (runs or ()) if r["walls"] in labels and (regimes is None or r["regime"] in regimes)]


def slope(xs, ys):
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def slope_verdict(slopes: dict) -> str:
    """frequency-decreases from the per-wall-pair slopes of f sqrt(d/g) against phi: supported when
    both symmetric pairs fall, contradicted when every one rises."""
    if not slopes:
        return "not testable"
    if all(s < 0 for s in slopes.values()):
        return "supported" if len(slopes) == 2 else "partly supported"
    if all(s > 0 for s in slopes.values()):
        return "contradicted"
    return "partly supported"


# ---- verdicts from intervals (issue 35) -----------------------------------------------------------------

def frequency_points(rows) -> tuple[list, list]:
    """The frequency points of rows (runs or links; the caller chooses which): (decided, open),
    each a list of (phi, f sqrt(d/g), its standard error, row). A decided point is a decided wave:
    its accelerated criterion not met and its wave criterion met (oscillatory or decaying; whether
    it decays may be open) with a frequency and its standard error. An open point could be one: a
    frequency with its error, but the wave or the accelerated criterion undecided (not decided
    wave-less or falling)."""
    decided, open_ = [], []
    for r in rows:
        acc, wave = criterion(r, "accelerated"), criterion(r, "wave")
        f, se = _f(r.get("scaled_frequency")), _f(r.get("scaled_frequency_se"))
        if f is None or se is None or se <= 0 or acc not in ("not met", "undecided") or wave not in ("met", "undecided"):
            continue
        (decided if acc == "not met" and wave == "met" else open_).append((float(r["phi"]), f, se, r))
    return decided, open_


def trend(points) -> dict | None:
    """The weighted least-squares slope of f sqrt(d/g) against phi over points (phi, f, se, ...)
    with its 95 % interval (hopf.weighted_line); `state` "falls" (the interval wholly below 0),
    "rises" (above) or "open" (it holds 0). None for fewer than two solid fractions."""
    if len({p[0] for p in points}) < 2:
        return None
    res = hopf.weighted_line([p[0] for p in points], [p[1] for p in points], [p[2] for p in points])
    if res is None:
        return None
    b, half = res["b"], res["k95"] * res["b_se"]
    state = "falls" if b + half < 0 else "rises" if b - half > 0 else "open"
    return {"slope": b, "lo": b - half, "hi": b + half, "se": res["b_se"], "chi2_dof": res["chi2_dof"],
            "scaled": res["scaled"], "n": len(points), "phis": sorted({p[0] for p in points}), "state": state}


def interval_text(x, lo, hi, fmt="{:.3g}") -> str:
    return f"{fmt.format(x)} [{fmt.format(lo)}, {fmt.format(hi)}]"


def every_way(states: dict, rule, open_state="open", ways=("yes", "no")) -> set:
    """The verdicts `rule` gives over every way the open items of `states` ({item: state}) could
    fall (each open one as each of `ways`): one verdict means the open items cannot change it."""
    keys = [k for k, v in states.items() if v == open_state]
    if len(keys) > 12:
        return {"undecided"}
    out = set()
    for combo in itertools.product(ways, repeat=len(keys)):
        out.add(rule({**states, **dict(zip(keys, combo))}))
    return out


def trend_verdict(trends: dict) -> set:
    """frequency-decreases from the per-pair trends (None: too few points): every verdict the open
    slopes allow (slope_verdict with each open slope falling or rising)."""
    have = {w: t["state"] for w, t in trends.items() if t is not None}
    if not have:
        return {"not testable"}
    return every_way(have, lambda st: slope_verdict({w: -1.0 if v == "falls" else 1.0 for w, v in st.items()}),
                     ways=("falls", "rises"))


def pooled_mean(points) -> tuple[float, float]:
    """The inverse-variance mean of points (phi, f, se, ...) and its standard error."""
    w = [1.0 / p[2] ** 2 for p in points]
    m = sum(wi * p[1] for wi, p in zip(w, points)) / sum(w)
    return m, math.sqrt(1.0 / sum(w))


def faster_verdict(states: dict) -> str:
    """fr-faster from {phi: "higher" | "lower"} (the flat-rough pair's frequency against the bumpy's)."""
    higher = [p for p, v in states.items() if v == "higher"]
    return "supported" if len(higher) == len(states) else ("contradicted" if not higher else "partly supported")


def faster(fr_points, bs_points) -> dict:
    """fr-faster from intervals: at each phi where both pairs have points, the difference of their
    inverse-variance means (flat-rough minus bumpy) with its 95 % interval, "higher", "lower" or
    "open"; the verdicts the open ones allow."""
    by = [{}, {}]
    for k, pts in enumerate((fr_points, bs_points)):
        for p in pts:
            by[k].setdefault(round(p[0], 6), []).append(p)
    common = sorted(set(by[0]) & set(by[1]))
    diffs = {}
    for phi in common:
        (m1, s1), (m2, s2) = pooled_mean(by[0][phi]), pooled_mean(by[1][phi])
        d, se = m1 - m2, math.hypot(s1, s2)
        half = hopf.Z95 * se
        diffs[phi] = {"fr": m1, "bs": m2, "diff": d, "lo": d - half, "hi": d + half, "n_fr": len(by[0][phi]),
                      "n_bs": len(by[1][phi]), "state": "higher" if d - half > 0 else "lower" if d + half < 0 else "open"}
    verdicts = every_way({p: x["state"] for p, x in diffs.items()}, faster_verdict, ways=("higher", "lower")) if diffs else set()
    return {"common": common, "diffs": diffs, "verdicts": verdicts}


def has_intervals(rows) -> bool:
    """Whether any row carries a frequency's standard error (a table made since issue 35)."""
    return any(_f(r.get("scaled_frequency_se")) is not None for r in rows)


def _point_name(p) -> str:
    return run_name(p[3])


def _points_evidence(points_by_pair: dict, caption: str) -> dict:
    rows = []
    for w, (dec, opn) in points_by_pair.items():
        for p, counted in [(p, "decided wave") for p in dec] + [(p, f"open: {blocking(p[3]) or 'undecided'}") for p in opn]:
            rows.append([_point_name(p), p[3].get("regime", ""), interval_text(p[1], p[1] - hopf.Z95 * p[2], p[1] + hopf.Z95 * p[2]),
                         f"{p[2]:.2g}", counted])
    return {"columns": ["run", "regime", "f·sqrt(d/g) [95 %]", "s.e.", "counted as"], "rows": rows, "caption": caption}


def _trend_text(w, t, what) -> str:
    if t is None:
        return ""
    chi = f", χ²/dof {hopf.chi2_text(t['chi2_dof'])}" if t["chi2_dof"] is not None else ""
    return (f"weighted slope d(f·sqrt(d/g))/dφ̄ = {interval_text(t['slope'], t['lo'], t['hi'])} (95 %) over {t['n']} {what} at "
            f"φ̄ = {t['phis'][0]:.2f}..{t['phis'][-1]:.2f}{chi}: {t['state']}")


def trend_claim(rows_by_pair: dict, protocol: str, what: str, figure: str):
    """frequency-decreases from intervals (issue 35): per pair, the weighted slope of f sqrt(d/g)
    against phi over its decided waves (frequency_points) with its 95 % interval; the verdict is
    slope_verdict's where every way the open slopes, and the undecided waves counted or not, give
    the same one, else undecided, naming what would decide it. rows_by_pair {walls: rows};
    `what` names the points ("links", "runs"); `figure` the figure that draws them."""
    pts = {w: frequency_points(rows) for w, rows in rows_by_pair.items()}
    base = {w: trend(dec) for w, (dec, _) in pts.items()}
    more = {w: trend(dec + opn) for w, (dec, opn) in pts.items()}
    any_open = any(opn for _, opn in pts.values())
    verdicts = trend_verdict(base) | (trend_verdict(more) if any_open else set())
    parts = []
    for w, (dec, opn) in pts.items():
        t = base[w]
        text = f"{w}: " + (_trend_text(w, t, f"decided waves ({what})") if t else
                           f"decided waves at {len({p[0] for p in dec})} solid fraction(s), too few for a trend")
        if opn:
            names = ", ".join(f"{_point_name(p)}: {blocking(p[3])}" for p in opn)
            text += (f"; with the {len(opn)} undecided wave(s) counted ({names}): " +
                     (_trend_text(w, more[w], what) if more[w] else "still too few for a trend"))
        parts.append(text)
    found = "; ".join(parts) + "."
    deciding = "; ".join(f"{w} slope {interval_text(t['slope'], t['lo'], t['hi'])}" for w, t in base.items() if t) \
        or "no pair has decided waves at two solid fractions"
    if len(verdicts) == 1:
        verdict = verdicts.pop()
    else:
        verdict = "undecided"
        why = [f"the {w} slope's interval holds 0" for w, t in base.items() if t and t["state"] == "open"]
        if any_open and trend_verdict(base) != trend_verdict(more):
            why.append(f"the undecided waves change it ({' or '.join(sorted(trend_verdict(base) | trend_verdict(more)))})")
        found += (f" Undecided: {'; '.join(why)} (the verdicts it allows: {', '.join(sorted(verdicts))}). Deciding it needs "
                  f"narrower frequency intervals (longer {what}) or more {what} that wave over a wider φ̄ span"
                  + (", and the undecided waves decided" if any_open else "") + ".")
    evidence = _points_evidence(pts, f"Each point with its 95 % interval; {figure} draws them with their error bars.")
    return verdict, found, deciding, evidence, {w: t["slope"] if t else None for w, t in base.items()}, pts


def faster_claim(fr_rows, bs_rows, fr: str, bb: str, what: str):
    """fr-faster from intervals (issue 35): at each phi where both symmetric pairs have decided
    waves, the difference of their inverse-variance mean f sqrt(d/g) with its 95 % interval
    (verdicts.faster), decided where every way the open differences, and the undecided waves
    counted or not, give one verdict. Returns (verdict or None where no phi is common, finding,
    deciding, evidence, common)."""
    (fd, fo), (bd, bo) = frequency_points(fr_rows), frequency_points(bs_rows)
    base, more = faster(fd, bd), faster(fd + fo, bd + bo)
    if not base["common"] and not more["common"]:
        return None, f"No solid fraction at which both {fr} and {bb} have a decided wave ({what}).", "", None, []
    verdicts = base["verdicts"] | (more["verdicts"] if fo or bo else set())
    if not base["common"]:
        verdicts |= {"not testable"}

    def line(phi, x):
        return (f"φ̄ {phi:.2f}: {fr} {x['fr']:.3g} ({x['n_fr']}) − {bb} {x['bs']:.3g} ({x['n_bs']}) = "
                f"{interval_text(x['diff'], x['lo'], x['hi'])}: {x['state']}")
    found = (f"Mean f·sqrt(d/g) of the decided waves ({what}, inverse-variance weighted; how many in brackets) and their "
             "difference with its 95 % interval: " + ("; ".join(line(p, x) for p, x in base["diffs"].items()) or "none") + ".")
    if fo or bo:
        found += (f" With the {len(fo) + len(bo)} undecided wave(s) counted: "
                  + ("; ".join(line(p, x) for p, x in more["diffs"].items()) or "none") + ".")
    # the deciding number: the difference whose interval lies nearest 0 (the least decided one)
    near = min(base["diffs"].items(), key=lambda px: min(abs(px[1]["lo"]), abs(px[1]["hi"])) *
               (1 if px[1]["state"] != "open" else -1), default=None)
    deciding = (f"{fr}−{bb} at {near[0]:.2f}: {interval_text(near[1]['diff'], near[1]['lo'], near[1]['hi'])}"
                + (f" (nearest 0 of {len(base['diffs'])} φ̄)" if len(base["diffs"]) > 1 else "") if near else "")
    if len(verdicts) == 1:
        verdict = verdicts.pop()
    else:
        verdict = "undecided"
        open_phis = [f"{p:.2f}" for p, x in base["diffs"].items() if x["state"] == "open"]
        found += (" Undecided: " + (f"the difference's interval holds 0 at φ̄ {', '.join(open_phis)}" if open_phis else
                                    "the undecided waves change it") +
                  f" (the verdicts it allows: {', '.join(sorted(verdicts))}). Deciding it needs narrower frequency "
                  f"intervals there (longer {what}) or more seeds" + (", and the undecided waves decided" if fo or bo else "") + ".")
    evidence = _points_evidence({fr: (fd, fo), bb: (bd, bo)}, "Each point with its 95 % interval.")
    return verdict, found, deciding, evidence, base["common"]
