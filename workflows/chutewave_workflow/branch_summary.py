"""What the continuation branches say about the band's edges (issue 21, item 4; with their
confidence, issue 35): tables/branch_summary.csv, one row per branch (walls, from, seed), beside
the paper's band and the cold-release band. A link's criteria are read from its row of
tables/branches.csv (tables.criterion: its regime, the best estimate, and the criteria `open`).

- phi_min, as an interval (phi_min_lo, phi_min_hi]: the branch is walked in the order followed,
  from its source (the grid run it starts from) through its links, and falls at its first link
  decided `accelerated` (its accelerated criterion decided met): phi_min_lo is that link's phi.
  phi_min_hi is the lowest state before it decided held (its accelerated criterion decided not
  met: the walls carry the weight). A link whose accelerated criterion is undecided neither holds
  nor falls: the walk goes on past it and the note names it. A branch that ends (its last link) or
  stops (an unresolved link, links not run) before any link falls gives phi_min ≤ phi_min_hi only.
- the seeds' agreement: the branches that share walls and `from` (one per seed) are compared at
  each phi where two or more of them have a wave point (below) by a z-test of their amplitudes,
  z = (A1 - A2) / sqrt(se1^2 + se2^2); seeds_z_max is the largest |z| (at seeds_z_max_phi),
  seeds_disagree the phis where |z| > 1.96. Pooling is allowed unless some phi disagrees.
- phi_cr: A^2 = b (phi_cr - phi) fitted by weighted least squares (hopf.weighted_fit, sigma(A^2) =
  2 A sigma(A)) over the upper branch of the wave points of the seeds pooled (or of the branch
  alone, where its seeds disagree or it has no sibling), chi^2/dof beside it. A wave point is a
  link on the wave branch (before the fall or a stop) that is decided held and whose wave
  criterion is met or undecided (oscillatory or decaying, decided or not, or steady with `wave`
  open), with an amplitude and its standard error. Undecided waves count because A^2 -> 0 at
  phi_cr: the small waves near the edge, which an amplitude cut leaves undecided, are the points
  that pin it, and their amplitude's interval says what they weigh. A link decided without a wave
  (steady, wave not met) lies above phi_cr, at the noise floor A^2 > 0 the line does not describe;
  a link in free fall or undecided about it is no developed state.
- cold_phi_lo, cold_phi_hi: the cold-release band of the same walls, the lowest and highest grid
  phi at which any seed sustains an oscillation (tables/regimes.csv), as claim bs-wider counts it.
- paper_phi_lo, paper_phi_hi: the paper's 0.47 < phi < 0.53, where both symmetric pairs wave."""


import itertools
import math

from chutewave_workflow import hopf
from chutewave_workflow.tables import criterion
from chutewave_workflow.tables import optional_float as _f

WAVING = "oscillatory"  # a sustained wave (cold_band, the figures' filled marks)
FREE_FALL = "accelerated"
PAPER_BAND = (0.47, 0.53)  # paper, section 3: both FR-FR and BS-BS oscillate for 0.47 < phi < 0.53
STOPS = ("unresolved", "not run")  # a link with no final state: the branch cannot go on past it
Z_AGREE = 1.96  # two seeds' amplitudes at one phi disagree beyond this |z|

COLUMNS = ["walls", "from", "seed", "n_links", "source_regime", "phi_last", "end", "phi_min_lo", "phi_min_hi",
           "phi_min_note", "group_seeds", "seeds_compared", "seeds_z_max", "seeds_z_max_phi", "seeds_disagree",
           "seeds_agree", "pooled", "fit_seeds", "phi_cr", "phi_cr_se", "fit_n", "fit_points", "chi2_dof", "phi_cr_note",
           "cold_phi_lo", "cold_phi_hi", "paper_phi_lo", "paper_phi_hi"]

PHI_COLUMNS = ("phi_min_lo", "phi_min_hi", "seeds_z_max_phi", "cold_phi_lo", "cold_phi_hi")


def _p(x) -> str:
    return f"{float(x):.2f}"


def cold_band(runs: list[dict], walls: str):
    """(lowest, highest) grid phi at which a cold-released seed of `walls` sustains an oscillation, or None."""
    phis = [float(r["phi"]) for r in runs if r["walls"] == walls and r["regime"] == WAVING]
    return (min(phis), max(phis)) if phis else None


def _open_text(link) -> str:
    return f"{_p(link['phi'])} ({link['regime']}, accelerated open)"


def edge(source, links: list[dict]) -> dict:
    """phi_min's interval, how the branch ends and the links on the wave branch (before its fall or
    a stop), from the branch's links in the order followed (rows of branches.csv) and its source
    (its row of regimes.csv, a regime, or None when unknown). `from` is links[0]['from']."""
    if isinstance(source, str):
        source = {"regime": source}
    src_phi = float(links[0]["from"]) if links else None
    held = [src_phi] if source and criterion(source, "accelerated") == "not met" else []
    on_branch, fall, stop, undecided = [], None, None, []
    for link in links:
        if link["regime"] in STOPS:
            stop = link
            break
        state = criterion(link, "accelerated")
        if state == "met":
            fall = link
            break
        on_branch.append(link)
        if state == "not met":
            held.append(float(link["phi"]))
        else:
            undecided.append(link)
    end = ("free fall" if fall else stop["regime"] if stop else f"last link {links[-1]['regime']}" if links else "no link")
    hi = min(held) if held else None
    lo = float(fall["phi"]) if fall else None
    if hi is None:
        note = "no state of the branch is decided held" + (
            f" before it falls (decided accelerated) at {_p(lo)}" if fall else
            f" before it stops at {_p(stop['phi'])} ({stop['regime']})" if stop else "")
    elif fall:
        note = f"falls (decided accelerated) at {_p(lo)}: phi_min lies in ({_p(lo)}, {_p(hi)}]"
    elif stop:
        note = f"phi_min ≤ {_p(hi)}: the branch stops at {_p(stop['phi'])} ({stop['regime']}) before a link falls"
    else:
        note = (f"phi_min ≤ {_p(hi)}: no link falls (decided accelerated); the branch ends at "
                f"{_p(links[-1]['phi'])} ({links[-1]['regime']})")
    if hi is not None and hi == src_phi and not any(criterion(l, "accelerated") == "not met" for l in on_branch):
        note += "; only the source is held, no link"
    below = [l for l in undecided if hi is None or float(l["phi"]) < hi]
    if below:
        note += f"; undecided whether held: {', '.join(_open_text(l) for l in below)}"
    # a link held again below the fall: the fall's state was taken on, and the walls took hold again
    if fall:
        again = [l for l in links[links.index(fall) + 1:] if criterion(l, "accelerated") == "not met"]
        if again:
            a = _f(fall.get("accel_g"))
            note += (f"; but the branch is held again below it, at {', '.join(_p(l['phi']) for l in again)}: the link at "
                     f"{_p(lo)} accelerated" + (f" at {a:.2f} g" if a is not None else "") + " over its span")
    return {"phi_min_lo": lo, "phi_min_hi": hi, "end": end, "note": note, "on_branch": on_branch,
            "phi_last": links[-1]["phi"] if links else None}


def wave_point(link: dict):
    """(phi, A, sigma_A) of a link that is a wave point of the phi_cr fit (module docstring), else None."""
    if criterion(link, "accelerated") != "not met" or criterion(link, "wave") not in ("met", "undecided"):
        return None
    a, s = _f(link.get("amplitude_d")), _f(link.get("amplitude_d_se"))
    if a is None or s is None or a <= 0 or s <= 0:
        return None
    return float(link["phi"]), a, s


def agreement(points_by_seed: dict) -> dict:
    """The z-test of the seeds' amplitudes at each phi where two or more seeds have a wave point:
    points_by_seed {seed: [(phi, A, se), ...]}."""
    by_phi: dict[float, list] = {}
    for seed, pts in points_by_seed.items():
        for phi, a, s in pts:
            by_phi.setdefault(round(phi, 6), []).append((seed, a, s))
    zs = {}
    for phi, xs in sorted(by_phi.items()):
        if len(xs) >= 2:
            zs[phi] = max(abs(a1 - a2) / math.hypot(s1, s2) for (_, a1, s1), (_, a2, s2) in itertools.combinations(xs, 2))
    worst = max(zs, key=lambda p: zs[p]) if zs else None
    bad = [p for p, z in zs.items() if z > Z_AGREE]
    return {"compared": len(zs), "z_max": zs[worst] if zs else None, "z_max_phi": worst, "disagree": bad,
            "agree": "" if not zs else ("false" if bad else "true"), "z": zs}


def critical(points: list) -> dict:
    """hopf.weighted_fit over wave points (phi, A, sigma_A, seed), with the note that says how."""
    res = hopf.weighted_fit(points)
    out = {"phi_cr": res["phi_cr"], "phi_cr_se": res["phi_cr_se"], "fit_n": res["n"], "chi2_dof": res["chi2_dof"],
           "fit_points": " ".join(f"{_p(p)}/{s}" for p, _, _, s in res["points"])}
    if res["phi_cr"] is None:
        return {**out, "note": f"not determined: {res['why']}"}
    span = f"{_p(res['phis'][0])}..{_p(res['phis'][-1])}"
    chi = f"chi²/dof {hopf.chi2_text(res['chi2_dof'])}" if res["chi2_dof"] is not None else "no degree of freedom left"
    if res["slope"] >= 0:
        return {**out, "note": f"A² grows with phi over {span} (slope {res['slope']:.3g} d²): no Hopf onset above the "
                               "branch, phi_cr is not an edge"}
    scaled = " (errors scaled by it)" if res.get("scaled") else ""
    return {**out, "note": f"weighted fit of A² over {span} ({res['n']} points), {chi}{scaled}"}


def summary_rows(branch_rows: list[dict], runs: list[dict], d: float | None = None) -> list[dict]:
    """One row per branch: branch_rows as tables/branches.csv holds them, runs as tables/regimes.csv.
    (d: unused since the amplitudes are in d; kept for the callers.)"""
    row_of = {(r["walls"], _p(r["phi"]), int(r["seed"])): r for r in runs}
    groups: dict[tuple, dict] = {}
    for r in branch_rows:
        groups.setdefault((r["walls"], _p(r["from"])), {}).setdefault(int(r["seed"]), []).append(r)
    out = []
    for (walls, src), by_seed in groups.items():
        edges, points = {}, {}
        for seed, links in by_seed.items():
            links.sort(key=lambda l: int(l["link"]))
            edges[seed] = edge(row_of.get((walls, src, seed)), links)
            points[seed] = [p for p in map(wave_point, edges[seed]["on_branch"]) if p]
        agree = agreement(points)
        pooled = len(by_seed) > 1 and agree["agree"] != "false"
        fits = {}
        if pooled:
            shared = critical([(*p, s) for s in sorted(points) for p in points[s]])
            fits = {s: (shared, sorted(by_seed)) for s in by_seed}
        else:
            fits = {s: (critical([(*p, s) for p in points[s]]), [s]) for s in by_seed}
        band = cold_band(runs, walls)
        for seed, links in by_seed.items():
            e, (c, fit_seeds) = edges[seed], fits[seed]
            note = c["note"]
            if len(by_seed) > 1 and agree["agree"] == "false":
                note = (f"fitted alone: the seeds disagree at {', '.join(_p(p) for p in agree['disagree'])} "
                        f"(largest |z| = {agree['z_max']:.2f}); " + note)
            elif pooled:
                note = (f"seeds {' '.join(map(str, fit_seeds))} pooled" +
                        ("" if agree["compared"] else " (no solid fraction at which two of them have a wave point: not compared)")
                        + "; " + note)
            source = row_of.get((walls, src, seed))
            out.append({"walls": walls, "from": src, "seed": seed, "n_links": len(links),
                        "source_regime": source["regime"] if source else None, "phi_last": e["phi_last"], "end": e["end"],
                        "phi_min_lo": e["phi_min_lo"], "phi_min_hi": e["phi_min_hi"], "phi_min_note": e["note"],
                        "group_seeds": " ".join(map(str, sorted(by_seed))), "seeds_compared": agree["compared"],
                        "seeds_z_max": agree["z_max"], "seeds_z_max_phi": agree["z_max_phi"],
                        "seeds_disagree": " ".join(_p(p) for p in agree["disagree"]), "seeds_agree": agree["agree"],
                        "pooled": "true" if pooled else "false", "fit_seeds": " ".join(map(str, fit_seeds)),
                        "phi_cr": c["phi_cr"], "phi_cr_se": c["phi_cr_se"], "fit_n": c["fit_n"],
                        "fit_points": c["fit_points"], "chi2_dof": c["chi2_dof"], "phi_cr_note": note,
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
