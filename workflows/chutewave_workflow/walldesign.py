"""The wall-design analysis (issue 17, the paper's closing question: which wall agitates the flow
as much as the wall opposite it?): tables/wall_design.csv holds, per wall design (walls label)
and solid fraction, the near-wall granular temperatures T_lo and T_hi at the end of the runs
(metrics.json temperature_lo_final / temperature_hi_final) over seeds and their ratio T_hi/T_lo;
question() says whether a study asks that question at all (it varies a wall's design), findings()
writes the report's finding at each solid fraction and report_rows() puts each in the report's
table, on the rows of its solid fraction.

The ratio's statistics are taken in log10, since it spans orders of magnitude (the paper: about
200 m²/s² next to the bumpy wall against almost nothing next to the flat one): for each seed
r = T_hi/T_lo; `ratio` is the geometric mean 10^mean(log10 r); `ratio_low`, `ratio_high` are
10^(mean ∓ s.e.) with s.e. the standard error of log10 r over seeds (sample standard deviation
/ sqrt(n)). A design reaches T_hi/T_lo = 1 within its uncertainty when ratio_low <= 1 <= ratio_high;
with a single seed it has no uncertainty (reaches_1 left empty). A seed whose T_lo or T_hi is not
positive gives no ratio (n_ratio counts the seeds that do)."""


import math

import numpy as np

from chutewave_workflow import cwflow
from chutewave_workflow import wallgrammar
from chutewave_workflow.tables import WALL_PARAM_COLUMNS, optional_float, regime_counts_text
PARAM_COLUMNS = [f"{side}_{c}" for side in cwflow.SIDES for c in WALL_PARAM_COLUMNS.values()]
# The parameter columns that hold numbers, and lengths (m), as the engine's wall grammar types them.
NUMERIC = {c for k, c in WALL_PARAM_COLUMNS.items() if k in wallgrammar.NUMBERS}
LENGTHS = {c for k, c in WALL_PARAM_COLUMNS.items() if k in wallgrammar.LENGTHS}
NAMES = {"geometry": "geometry", "friction": "friction μ", "diameter_m": "sphere diameter d_w", "spacing_m": "spacing a",
         "lattice": "lattice"}
COLUMNS = ["walls", "phi", "pair", "wall_class", "wall_lo", "wall_hi", *PARAM_COLUMNS, "n_seeds", "regime_counts",
           "T_lo_mean", "T_lo_std", "T_hi_mean", "T_hi_std", "n_ratio", "ratio", "ratio_low", "ratio_high",
           "log10_ratio_mean", "log10_ratio_sem", "reaches_1"]


def _f(x):
    """A table value as a float, None where empty or not finite."""
    x = optional_float(x)
    return x if x is not None and math.isfinite(x) else None


def _mean_std(xs):
    if not xs:
        return None, None
    m = sum(xs) / len(xs)
    return m, (math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else None)


def design_rows(run_rows: list[dict]) -> list[dict]:
    """One row per walls label x phi (in the order the runs come) from tables/regimes.csv rows."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in run_rows:
        groups.setdefault((r["walls"], f"{float(r['phi']):.2f}"), []).append(r)
    out = []
    for (walls, phi), rs in groups.items():
        first = rs[0]
        t_lo = [x for x in (_f(r.get("temperature_lo_final")) for r in rs) if x is not None]
        t_hi = [x for x in (_f(r.get("temperature_hi_final")) for r in rs) if x is not None]
        logs = []
        for r in rs:
            lo, hi = _f(r.get("temperature_lo_final")), _f(r.get("temperature_hi_final"))
            if lo is not None and hi is not None and lo > 0 and hi > 0:
                logs.append(math.log10(hi / lo))
        lm, ls = _mean_std(logs)
        sem = ls / math.sqrt(len(logs)) if ls is not None else None
        row = {"walls": walls, "phi": phi, **{k: first.get(k) for k in ("pair", "wall_class", "wall_lo", "wall_hi", *PARAM_COLUMNS)},
               "n_seeds": len(rs), "regime_counts": regime_counts_text(r["regime"] for r in rs),
               "n_ratio": len(logs), "log10_ratio_mean": lm, "log10_ratio_sem": sem,
               "ratio": 10 ** lm if lm is not None else None,
               "ratio_low": 10 ** (lm - sem) if sem is not None else None,
               "ratio_high": 10 ** (lm + sem) if sem is not None else None,
               "reaches_1": "" if sem is None else ("yes" if abs(lm) <= sem else "no")}
        row["T_lo_mean"], row["T_lo_std"] = _mean_std(t_lo)
        row["T_hi_mean"], row["T_hi_std"] = _mean_std(t_hi)
        out.append(row)
    return out


def param_key(v) -> str:
    """A parameter value as a comparable string: numbers as %g (as in labels), words as they are."""
    if v in (None, ""):
        return ""
    return cwflow.fmt_value(float(v)) if _isnum(v) else str(v)


def _isnum(v) -> bool:
    try:
        float(v)
        return True
    except (TypeError, ValueError):
        return False


def varied(rows: list[dict]) -> list[str]:
    """The wall parameter columns that take more than one value over the rows (the design axes
    of the grid, or whatever differs between its wall pairs); a flat wall's empty sphere keys
    are no value."""
    return [c for c in PARAM_COLUMNS if len({param_key(r.get(c)) for r in rows} - {""}) > 1]


def param_name(col: str) -> str:
    side, rest = col.split("_", 1)
    return f"{side} {NAMES[rest]}"


def params_text(values: dict, d: float) -> str:
    """Several parameters, e.g. 'hi μ=0.5, a=1.5d' (each side named once; empty values left out)."""
    parts = {}
    for col, v in values.items():
        if v not in (None, ""):
            side, rest = col.split("_", 1)
            key = {c: k for k, c in WALL_PARAM_COLUMNS.items()}[rest]
            parts.setdefault(side, []).append(cwflow.axis_text(key, v, d))
    return "; ".join(f"{side} {', '.join(p)}" for side, p in parts.items())


def param_x(col: str, value, d: float):
    """A parameter as a plot or fit coordinate: lengths in units of d, friction as is."""
    rest = col.split("_", 1)[1]
    if rest not in NUMERIC or _f(value) is None:
        return None
    return _f(value) / d if rest in LENGTHS else _f(value)


def design_text(r: dict) -> str:
    return f"{r['walls']} (lo {r['wall_lo']}; hi {r['wall_hi']})" if r.get("wall_lo") else str(r["walls"])


def _range(r: dict) -> str:
    n = int(r["n_ratio"])
    if _f(r.get("ratio_low")) is None:
        return f"{n} seed{'s' if n != 1 else ''}, no uncertainty"
    return f"{_f(r['ratio_low']):.3g} to {_f(r['ratio_high']):.3g} over {n} seeds, one standard error"


def trends(rows: list[dict], d: float) -> list[dict]:
    """How log10 T_hi/T_lo changes with each varied parameter: for the numeric ones the slopes
    of one least-squares fit linear in all of them together (each slope with the others held),
    or one fit per parameter where the designs are too few for that; for geometry and lattice
    the mean of log10 T_hi/T_lo per value."""
    pts = [r for r in rows if _f(r.get("log10_ratio_mean")) is not None]
    cols = varied(pts)
    numeric = [c for c in cols if c.split("_", 1)[1] in NUMERIC]
    # the joint fit needs every design to have the parameter (a flat wall has no sphere spacing)
    joint = [c for c in numeric if all(param_x(c, r.get(c), d) is not None for r in pts)]
    if len(pts) <= len(joint) + 1:
        joint = []
    out = []
    if joint:
        x = np.array([[param_x(c, r[c], d) for c in joint] + [1.0] for r in pts])
        coef, *_ = np.linalg.lstsq(x, np.array([_f(r["log10_ratio_mean"]) for r in pts]), rcond=None)
        out += [{"param": c, "kind": "slope", "slope": float(b), "fit": "joint"} for c, b in zip(joint, coef[:-1])]
    for c in cols:
        have = [r for r in pts if param_key(r.get(c))]
        if c in joint:
            continue
        if c in numeric:
            xs = np.array([param_x(c, r[c], d) for r in have])
            ys = np.array([_f(r["log10_ratio_mean"]) for r in have])
            out.append({"param": c, "kind": "slope", "slope": float(np.polyfit(xs, ys, 1)[0]), "fit": "alone"})
            continue
        means = {}
        for r in have:
            means.setdefault(param_key(r[c]), []).append(_f(r["log10_ratio_mean"]))
        out.append({"param": c, "kind": "means", "means": {k: sum(v) / len(v) for k, v in means.items()}})
    return out


def _unit(col: str) -> str:
    return "d" if col.split("_", 1)[1] in LENGTHS else "unit of μ"


def symmetric(r: dict) -> bool:
    """Whether a design has the same wall on both sides (its T_hi/T_lo is 1 by symmetry)."""
    lo = [param_key(r.get(f"lo_{c}")) for c in WALL_PARAM_COLUMNS.values()]
    return bool(lo[0]) and lo == [param_key(r.get(f"hi_{c}")) for c in WALL_PARAM_COLUMNS.values()]


def _has_axis(label: str) -> bool:
    """Whether a walls label carries a wall axis (grid wall_lo.<key> / wall_hi.<key>), e.g.
    FR-BS_hi.spacing0.003, as against a plain pair code such as FR-BS."""
    try:
        return bool(cwflow.parse_walls_label(label)[1])
    except cwflow.StudyError:
        return False


def question(rows: list[dict]) -> dict:
    """Whether the study asks the wall-design question (which wall agitates the flow as much as
    the wall opposite it?), from its tables/wall_design.csv rows: it does when it varies a wall's
    design, that is when some design's walls label carries a wall axis (the grid's
    wall_lo.<key> / wall_hi.<key>), or when two designs with different walls on their two sides
    differ in a wall parameter (say FR-B1 and FR-B2 of a study's wall_kinds). A study of the
    paper's pairs alone (FR-FR, BS-BS and FR-BS) does not: it has one design with different walls
    and nothing to compare it with. {"asked": bool, "why": one sentence where it is not asked}."""
    labels = list(dict.fromkeys(r["walls"] for r in rows))
    if not labels:
        return {"asked": False, "why": "This study's wall_design table has no rows."}
    asym = [r for r in rows if not symmetric(r)]
    asym_labels = list(dict.fromkeys(r["walls"] for r in asym))
    if any(_has_axis(w) for w in labels) or varied(asym):
        return {"asked": True, "why": ""}
    if not asym_labels:
        sides = "every one has the same wall on both sides"
    elif len(asym_labels) == 1:
        sides = f"{asym_labels[0]} is the only one with different walls on its two sides"
    else:
        sides = f"those with different walls on their two sides ({', '.join(asym_labels)}) have the same walls"
    return {"asked": False,
            "why": f"This study varies no wall's design: its wall configurations ({', '.join(labels)}) carry no "
                   f"wall axis (grid wall_lo.<key>, wall_hi.<key>) and {sides}, so there are no designs to compare; "
                   "their near-wall temperatures are in tables/wall_design.csv."}


def findings(rows: list[dict], d: float) -> list[str]:
    """One sentence per solid fraction (in increasing order), computed from
    tables/wall_design.csv rows: the design whose T_hi/T_lo is closest to 1 with its
    uncertainty, or that none reaches 1 and which way the trend points. Designs with the same
    wall on both sides are left out: they answer the question by symmetry."""
    return [_finding(rows, phi, d)[0] for phi in _phis(rows)]


def _phis(rows: list[dict]) -> list[str]:
    return sorted({r["phi"] for r in rows}, key=float)


def report_rows(rows: list[dict], d: float) -> list[dict]:
    """The report's wall-design table: the rows ordered by solid fraction (designs in table
    order within one); the first row of each solid fraction carries its finding (`finding`,
    spanning `finding_rows` rows), and the design the finding names as closest to
    T_hi/T_lo = 1 is marked (`closest`)."""
    out = []
    for phi in _phis(rows):
        text, closest = _finding(rows, phi, d)
        at = [r for r in rows if r["phi"] == phi]
        for k, r in enumerate(at):
            out.append({**r, "finding": text if k == 0 else "", "finding_rows": len(at) if k == 0 else 0,
                        "closest": r["walls"] == closest})
    return out


def _finding(rows: list[dict], phi: str, d: float) -> tuple[str, str | None]:
    """The finding at one solid fraction and the walls label of the design it names as closest
    to T_hi/T_lo = 1 (None where it names none)."""
    sym = [r["walls"] for r in rows if r["phi"] == phi and symmetric(r)]
    at = [r for r in rows if r["phi"] == phi and not symmetric(r)]
    pts = [r for r in at if _f(r.get("log10_ratio_mean")) is not None]
    left = f", leaving out {', '.join(sym)}: the same wall on both sides, T_hi/T_lo = 1 by symmetry" if sym else ""
    if not at:
        return (f"At φ̄ = {phi} every design has the same wall on both sides ({', '.join(sym)}): "
                "there is no design whose wall could agitate the flow like a different wall opposite it."), None
    head = f"At φ̄ = {phi} ({len(at)} wall design{'s' if len(at) != 1 else ''}{left})"
    if not pts:
        return f"{head}: no design has a positive near-wall temperature on both walls, so T_hi/T_lo is undefined.", None
    best = min(pts, key=lambda r: (abs(_f(r["log10_ratio_mean"])), r["walls"]))
    reach = [r for r in pts if r.get("reaches_1") == "yes"]
    note = ""
    if best["regime_counts"] and all(k.split(":")[0] == "accelerated" for k in best["regime_counts"].split()):
        note = " Its runs are still accelerating at the end, so the flow next to the walls has not settled."
    if reach:
        best = min(reach, key=lambda r: (abs(_f(r["log10_ratio_mean"])), r["walls"]))
        others = f"{len(reach)} of them reach" if len(reach) > 1 else "one of them reaches"
        return (f"{head}, {others} T_hi/T_lo = 1 within one standard error over seeds; the closest to 1 is "
                f"{design_text(best)}: T_hi/T_lo = {_f(best['ratio']):.3g} ({_range(best)}).{note}"), best["walls"]
    single = sum(1 for r in pts if _f(r.get("ratio_low")) is None)
    text = (f"{head}, no design reaches T_hi/T_lo = 1 within its uncertainty"
            + (f" ({single} with a single seed have none)" if single else "")
            + f". The closest is {design_text(best)}: T_hi/T_lo = {_f(best['ratio']):.3g} ({_range(best)}).{note}")
    logs = [_f(r["log10_ratio_mean"]) for r in pts]
    above, below = sum(v > 0 for v in logs), sum(v < 0 for v in logs)
    if above and below:
        hi = min((r for r in pts if _f(r["log10_ratio_mean"]) > 0), key=lambda r: _f(r["log10_ratio_mean"]))
        lo = max((r for r in pts if _f(r["log10_ratio_mean"]) < 0), key=lambda r: _f(r["log10_ratio_mean"]))
        text += (f" T_hi/T_lo crosses 1 inside the grid (above 1 for {above} designs, below for {below}): "
                 f"between {hi['walls']} ({_f(hi['ratio']):.3g}) and {lo['walls']} ({_f(lo['ratio']):.3g}).")
        sign = 0
    else:
        sign = 1 if above else -1
        text += (f" {'Every design leaves' if len(pts) > 1 else 'It leaves'} the hi wall {'hotter' if sign > 0 else 'colder'}"
                 " than the lo wall.")
    toward, parts = [], []
    for t in trends(pts, d):
        name = param_name(t["param"])
        if t["kind"] == "slope":
            s = t["slope"]
            if s == 0 or not math.isfinite(s):
                continue
            parts.append(f"with {name} log10 T_hi/T_lo {'rises' if s > 0 else 'falls'} by {abs(s):.3g} per {_unit(t['param'])}"
                         + (" (the other parameters held)" if t["fit"] == "joint" else ""))
            if sign:
                toward.append(f"{'smaller' if s * sign > 0 else 'larger'} {name}")
        else:
            means = t["means"]
            parts.append(f"mean log10 T_hi/T_lo by {name}: " + ", ".join(f"{k} {v:.3g}" for k, v in sorted(means.items())))
            if sign:
                toward.append(f"{name} {min(means, key=lambda k: abs(means[k]))}")
    if parts:
        text += " Over the grid, " + "; ".join(parts) + "."
    if toward:
        text += " The trend points toward 1 with " + ", ".join(toward) + "."
    return text, best["walls"]
