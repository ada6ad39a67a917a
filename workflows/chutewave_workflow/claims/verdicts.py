"""What every claim shares, whichever protocol decides it: the verdict states and a claim's record
(claim), the settled state of a run, the paper's statements, the paper's regime order and the
frequency trend's verdict. See chutewave_workflow.claims for the verdicts' rules."""




# Paper §3: decreasing phi goes from jammed through steady and oscillatory to accelerated.
ORDER_RANK = {"accelerated": 0, "oscillatory": 1, "decaying": 1, "steady": 2, "jammed": 3}
DECIDED = ("supported", "partly supported", "contradicted")


def settled_state(row: dict) -> str:
    """A run's `settled` column: "true", "false", or "" for a run made without a settle rule
    (tables older than time.settle have no column: the same)."""
    v = str(row.get("settled", "") or "").strip().lower()
    return v if v in ("true", "false") else ""


def run_name(r: dict) -> str:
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


def claim(cid, paper, finding, verdict, protocol="cold release", basis=(), judge_settled=True, **data):
    """One claim; `basis` the rows (runs or links) its verdict rests on. With judge_settled, a
    decided verdict that rests on an unsettled run becomes undecided (regime-order judges its
    runs' settling itself, cell by cell or state by state)."""
    basis = list(basis)
    states = [settled_state(r) for r in basis]
    unsettled = [r for r, s in zip(basis, states) if s == "false"]
    if judge_settled and unsettled and verdict in DECIDED:
        names = ", ".join(run_name(r) for r in unsettled)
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
