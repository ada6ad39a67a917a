"""What each continuation branch says about the band's edges (issue 21, item 4): tables/branch_summary.csv,
one row per branch (walls, from, seed), beside the paper's band and the cold-release band.

- phi_min: the lowest solid fraction at which the branch still waves before it falls into free fall.
  "Waves" means a sustained wave, regime `oscillatory`: a `decaying` oscillation is one whose
  amplitude has died away by the end of the run, so the state it leaves to the next link no longer
  waves. The branch is walked in the order it was followed, starting from its source (the grid run
  it starts from, which is its first state); it falls into free fall at its first `accelerated`
  link (phi_fall). phi_min is then bracketed by (phi_fall, phi_min]. A branch that ends before it
  falls (its last link, or an unresolved link whose successors did not run) gives phi_min as an
  upper bound only, and says so in phi_min_note. So does a link that never settled (settled =
  false in tables/branches.csv: its last two windows still disagreed at time.settle.max): its
  regime is no verdict on the state, and the walk ends before it.
- phi_cr: hopf.fit (A^2 = b (phi_cr - phi) over the upper branch, with the standard error of
  phi_cr) applied to the branch's settled links (and links without a settle rule) before it
  falls into free fall or loses its state, selected as hopf.py selects cold-release runs
  (oscillatory or decaying, amplitude > 0); an unsettled link stays out of the fit, but does not
  end it. Too few points give
  "not determined" with the reason in phi_cr_note.
- cold_phi_lo, cold_phi_hi: the cold-release band of the same walls, the lowest and highest grid
  phi at which any seed sustains an oscillation (tables/regimes.csv), as claim bs-wider counts it.
- paper_phi_lo, paper_phi_hi: the paper's 0.47 < phi < 0.53, where both symmetric pairs wave."""


import math

from chutewave_workflow import hopf
from chutewave_workflow.tables import OSCILLATING
from chutewave_workflow.tables import optional_float as _f

WAVING = "oscillatory"  # a sustained wave (see above)
FREE_FALL = "accelerated"
PAPER_BAND = (0.47, 0.53)  # paper, section 3: both FR-FR and BS-BS oscillate for 0.47 < phi < 0.53
STOPS = ("unresolved", "not run")  # a link with no final state: the branch cannot go on past it
UNSETTLED = "false"  # tables' settled column of a link whose windows never agreed before settle.max

COLUMNS = ["walls", "from", "seed", "n_links", "source_regime", "phi_last", "end", "phi_min", "phi_fall", "phi_min_note",
           "phi_cr", "phi_cr_se", "hopf_n", "hopf_r2", "phi_cr_note", "cold_phi_lo", "cold_phi_hi",
           "paper_phi_lo", "paper_phi_hi"]

PHI_COLUMNS = ("phi_min", "phi_fall", "cold_phi_lo", "cold_phi_hi")


def _p(x) -> str:
    return f"{float(x):.2f}"


def cold_band(runs: list[dict], walls: str):
    """(lowest, highest) grid phi at which a cold-released seed of `walls` sustains an oscillation, or None."""
    phis = [float(r["phi"]) for r in runs if r["walls"] == walls and r["regime"] == WAVING]
    return (min(phis), max(phis)) if phis else None


def edge(source_regime: str | None, links: list[dict]) -> dict:
    """phi_min, phi_fall, how the branch ends and the links on the wave branch (before it falls or
    stops), from the branch's links in the order followed (dicts with phi and regime) and the
    regime of its source (None when unknown). `from` is the source's phi (links[0]['from'])."""
    src_phi = float(links[0]["from"]) if links else None
    waving = [src_phi] if source_regime == WAVING else []
    on_branch, phi_fall, end, stop = [], None, None, None
    for link in links:
        reg, phi = link["regime"], float(link["phi"])
        if reg == FREE_FALL:
            phi_fall, end = phi, "free fall"
            break
        if reg in STOPS:
            stop, end = link, reg
            break
        # its last two windows never agreed (time.settle): its regime is no verdict on the state
        if link.get("settled") == UNSETTLED:
            stop, end = link, "unsettled"
            break
        on_branch.append(link)
        if reg == WAVING:
            waving.append(phi)
    if end is None:
        end = f"last link {links[-1]['regime']}" if links else "no link"
    phi_min = min(waving) if waving else None
    last = links[-1]["phi"] if links else None
    what = None
    if stop is not None:
        what = (f"unsettled at t = {float(stop['t_end_s']):.1f} s, last judged {stop['regime']}"
                if end == "unsettled" and _f(stop.get("t_end_s")) is not None else
                f"unsettled, last judged {stop['regime']}" if end == "unsettled" else stop["regime"])
    if phi_min is None:
        note = ("no state of the branch sustains a wave" +
                (f" before it falls into free fall at {_p(phi_fall)}" if phi_fall is not None else
                 f" before it stops at {_p(stop['phi'])} ({what})" if stop is not None else ""))
    elif phi_fall is not None:
        note = f"falls into free fall at {_p(phi_fall)}: phi_min lies in ({_p(phi_fall)}, {_p(phi_min)}]"
    elif stop is not None:
        note = (f"upper bound: the branch stops at {_p(stop['phi'])} ({what}) before it falls into free fall")
    else:
        note = (f"upper bound: the branch ends at {_p(last)} ({links[-1]['regime'] if links else 'no link'}) "
                "without falling into free fall")
    if phi_min is not None and not any(l["regime"] == WAVING for l in on_branch):
        note += "; only the source waves, no link"
    # The fall is the first accelerated link; where a later link waves again, that link was no
    # free fall: say so, with the acceleration the test judged (accel_g, where the table has it).
    if phi_fall is not None:
        fall = next(l for l in links if l["regime"] == FREE_FALL)
        again = [l for l in links[links.index(fall) + 1:] if l["regime"] == WAVING]
        if again:
            a = _f(fall.get("accel_g"))
            note += (f"; but the branch waves again below it, at {', '.join(_p(l['phi']) for l in again)}: "
                     f"the link at {_p(phi_fall)} accelerated" + (f" at {a:.2f} g" if a is not None else "") +
                     " over its analysis window without falling freely, so phi_min is an upper bound")
    # The Hopf fit's states: every settled link (or one without a settle rule) of the branch before
    # it falls freely (a settled accelerated link) or loses its state (unresolved, not run). An
    # unsettled link ends the walk for phi_min but is one state of the branch among others: it
    # stays out of the fit, and the settled states followed through it count.
    fit_links = []
    for link in links:
        if link.get("settled") == UNSETTLED:
            continue
        if link["regime"] == FREE_FALL or link["regime"] in STOPS:
            break
        fit_links.append(link)
    return {"phi_min": phi_min, "phi_fall": phi_fall, "end": end, "note": note, "on_branch": on_branch,
            "fit_links": fit_links,
            "phi_last": last}


def critical(on_branch: list[dict], d: float) -> dict:
    """hopf.fit over the branch's links on the wave branch (rows with phi, regime, amplitude_d,
    scaled_frequency), with the reason when it gives no phi_cr."""
    rows = [{"phi": l["phi"], "amplitude_m": float(l["amplitude_d"]) * d, "scaled_frequency": l.get("scaled_frequency")}
            for l in on_branch if l["regime"] in OSCILLATING and _f(l.get("amplitude_d")) is not None and float(l["amplitude_d"]) > 0]
    phis = sorted({float(r["phi"]) for r in rows})
    none = {"phi_cr": None, "phi_cr_se": None, "hopf_n": len(rows), "hopf_r2": None}
    if len(phis) < 3:
        return {**none, "note": f"not determined: {len(phis)} solid fraction(s) with an oscillating link "
                                f"({', '.join(_p(p) for p in phis) or 'none'}), the fit needs 3"}
    branch = hopf.upper_branch([(float(r["phi"]), r["amplitude_m"]) for r in rows])
    upper = sorted({p for p, _ in branch})
    if len(upper) < 3:
        return {**none, "note": f"not determined: the amplitude peaks at phi {_p(upper[0])}, leaving "
                                f"{len(upper)} solid fraction(s) on the upper branch ({', '.join(_p(p) for p in upper)}), the fit needs 3"}
    res = hopf.fit(rows)
    if res is None:
        return {**none, "note": "not determined: A² does not change with phi on the upper branch"}
    out = {"phi_cr": res["phi_cr"], "phi_cr_se": res["phi_cr_se"] if math.isfinite(res["phi_cr_se"]) else None,
           "hopf_n": res["n"], "hopf_r2": res["r2"]}
    if res["slope"] >= 0:
        return {**out, "note": f"A² grows with phi over {_p(upper[0])}..{_p(upper[-1])} (slope {res['slope']:.3g} m²): "
                               "no Hopf onset above the branch, phi_cr is not an edge"}
    return {**out, "note": f"fit over {_p(upper[0])}..{_p(upper[-1])} ({res['n']} links), R² = {res['r2']:.2f}"}


def summary_rows(branch_rows: list[dict], runs: list[dict], d: float) -> list[dict]:
    """One row per branch: branch_rows as tables/branches.csv holds them, runs as tables/regimes.csv."""
    regime_of = {(r["walls"], _p(r["phi"]), int(r["seed"])): r["regime"] for r in runs}
    groups: dict[tuple, list] = {}
    for r in branch_rows:
        groups.setdefault((r["walls"], _p(r["from"]), int(r["seed"])), []).append(r)
    out = []
    for (walls, src, seed), links in groups.items():
        links = sorted(links, key=lambda l: int(l["link"]))
        source_regime = regime_of.get((walls, src, seed))
        e = edge(source_regime, links)
        c = critical(e["fit_links"], d)
        band = cold_band(runs, walls)
        out.append({"walls": walls, "from": src, "seed": seed, "n_links": len(links), "source_regime": source_regime,
                    "phi_last": e["phi_last"], "end": e["end"], "phi_min": e["phi_min"], "phi_fall": e["phi_fall"],
                    "phi_min_note": e["note"], "phi_cr": c["phi_cr"], "phi_cr_se": c["phi_cr_se"], "hopf_n": c["hopf_n"],
                    "hopf_r2": c["hopf_r2"], "phi_cr_note": c["note"],
                    "cold_phi_lo": band[0] if band else None, "cold_phi_hi": band[1] if band else None,
                    "paper_phi_lo": PAPER_BAND[0], "paper_phi_hi": PAPER_BAND[1]})
    return out


def write(branches_csv: str, regimes_csv: str, out: str, d: float) -> list[dict]:
    from chutewave_workflow import cwflow
    from chutewave_workflow import tables

    rows = summary_rows(tables.read_csv(branches_csv), tables.read_csv(regimes_csv), d)
    # grid and link solid fractions as the other tables write them, two decimals
    text = [{**r, **{k: _p(r[k]) for k in PHI_COLUMNS if r[k] is not None}} for r in rows]
    cwflow.write_text_atomic(out, tables.to_csv(text, COLUMNS))
    return rows
