"""The bumpy-wall readings (issue 22): tables/readings.csv holds, for each bumpy wall code X of a
study (BS in the default study; BS, BY, BC, BQ, BD in params/bumpy-readings.yaml), what its runs
show beside FR-FR: where X-X holds its flow and where it waves, FR-X's regimes and near-wall
temperatures at the solid fraction nearest 0.35, and the verdicts of the four claims about the
bumpy wall (bs-wider, fr-faster, bs-hotter, asymmetric-decays) evaluated with X in the place of
BS by the claims' own rules (chutewave_workflow.claims).

A wall code is a reading when the grid has X-X or FR-X (the walls labels of regimes.csv) and X is
not FR; its description comes from the study's wall_kinds. "Holds its flow" means a seed ends
steady, oscillatory or decaying (the walls carry the weight and the material moves); jammed
runs are listed apart (held, but not flowing)."""


from chutewave_workflow import claims
from chutewave_workflow import cwflow
from chutewave_workflow import walldesign
from chutewave_workflow.tables import ENGAGED as HELD
from chutewave_workflow.tables import OSCILLATING, read_csv, to_csv

CLAIM_IDS = ("bs-wider", "fr-faster", "bs-hotter", "asymmetric-decays")
COLUMNS = ["reading", "wall", "sym_walls", "sym_runs", "sym_held", "sym_waves", "sym_jammed", "asym_walls", "asym_phi",
           "asym_regimes", "asym_T_FR", "asym_T_bumpy", "asym_T_ratio", "sym_branches", *(f"verdict_{c.replace('-', '_')}" for c in CLAIM_IDS)]


def describe(kind) -> str:
    """A wall_kinds entry as text: a preset's name, or a mapping's keys in the order written."""
    if isinstance(kind, dict):
        return ", ".join(f"{k} {v}" for k, v in kind.items())
    return str(kind)


def evaluated_wall(runs: list[dict], code: str = "BS") -> str:
    """The wall that the claims naming `code` were evaluated on, as the runs built it: its label and
    the lattice fitted to the box (issue 22, item 4: a claim names its reading). '' without such a run."""
    for r in runs:
        if r["walls"] in (f"{code}-{code}", f"FR-{code}") and r.get("wall_hi"):
            text = f"{code} = {r['wall_hi']}"
            try:
                ax, ay, cov = (float(r[k]) for k in ("hi_ax_m", "hi_ay_m", "hi_coverage"))
            except (KeyError, TypeError, ValueError):
                return text
            return f"{text}; {r.get('hi_lattice', '')} lattice as fitted to the box, spacings a_x × a_y {ax * 1e3:.2f} × {ay * 1e3:.2f} mm, coverage {100 * cov:.1f} %"
    return ""


def codes(runs: list[dict]) -> list[str]:
    """The bumpy wall codes of the grid, in the order their walls labels first appear."""
    out = []
    for r in runs:
        lo, _, hi = r["walls"].partition("-")
        for x in ((lo,) if lo == hi else (hi,) if lo == "FR" else ()):
            if x != "FR" and x not in out:
                out.append(x)
    return out


def _where(runs, walls, regimes) -> str:
    """Solid fractions at which a seed of `walls` ends in one of `regimes`, each with its count,
    e.g. '0.56 (1 of 2 seeds), 0.58 (2 of 2 seeds)'; 'none' where no seed does."""
    cells: dict[float, list[str]] = {}
    for r in runs:
        if r["walls"] == walls:
            cells.setdefault(round(float(r["phi"]), 4), []).append(r["regime"])
    hits = [(p, sum(x in regimes for x in rs), len(rs)) for p, rs in sorted(cells.items())]
    return ", ".join(f"{p:.2f} ({claims.seed_share(k, n)})" for p, k, n in hits if k) or "none"


def _temperatures(runs, walls, phi_target):
    """FR-X at the phi nearest phi_target, from walldesign's per-cell statistics (lo is the
    flat-rough wall): phi, regime counts, mean T at each wall over seeds, and T_bumpy / T_FR as the
    geometric mean over seeds (walldesign's `ratio`)."""
    cells = [c for c in walldesign.design_rows(runs) if c["walls"] == walls]
    if not cells:
        return None
    c = min(cells, key=lambda c: abs(float(c["phi"]) - phi_target))
    return {"phi": c["phi"], "regimes": c["regime_counts"], "T_FR": c["T_lo_mean"], "T_bumpy": c["T_hi_mean"],
            "ratio": c["ratio"]}


def _branches(branch_rows, walls) -> str:
    """X-X's continuation links (tables/branches.csv) as 'from 0.60 seed 1: 0.56 accelerated,
    0.52 accelerated'; '' where the study follows no X-X branch."""
    chains: dict[tuple, list] = {}
    for r in branch_rows or []:
        if r["walls"] == walls:
            chains.setdefault((f"{float(r['from']):.2f}", int(r["seed"])), []).append(r)
    return "; ".join(f"from {src} seed {seed}: " + ", ".join(f"{float(l['phi']):.2f} {l['regime']}"
                                                              for l in sorted(ls, key=lambda l: int(l["link"])))
                     for (src, seed), ls in sorted(chains.items()))


def reading_claims(runs, freq, x: str) -> list[dict]:
    """The four bumpy-wall claims with X in the place of BS, by the same rules as the report's."""
    walls = claims.Walls(runs, bumpy=x)
    return [claims.bumpy_wider(freq, walls, runs), claims.flat_rough_faster(freq, walls, runs),
            claims.bumpy_hotter(runs, walls=walls), claims.asymmetric_decays(runs, walls=walls)]


def reading_rows(runs: list[dict], freq: list[dict], wall_kinds: dict, phi_asym: float = 0.35,
                 branch_rows: list[dict] | None = None) -> list[dict]:
    """One row per bumpy reading (COLUMNS), from the rows of regimes.csv and frequencies.csv (and
    branches.csv where the study has branches)."""
    out = []
    for x in codes(runs):
        sym, asym = f"{x}-{x}", f"FR-{x}"
        t = _temperatures(runs, asym, phi_asym)
        verdicts = {c["id"]: c["verdict"] for c in reading_claims(runs, freq, x)}
        out.append({
            "reading": x, "wall": describe(wall_kinds.get(x, x)), "sym_walls": sym,
            "sym_runs": sum(r["walls"] == sym for r in runs),
            "sym_held": _where(runs, sym, HELD), "sym_waves": _where(runs, sym, OSCILLATING),
            "sym_jammed": _where(runs, sym, ("jammed",)),
            "asym_walls": asym, "asym_phi": t["phi"] if t else "", "asym_regimes": t["regimes"] if t else "",
            "asym_T_FR": t["T_FR"] if t else "", "asym_T_bumpy": t["T_bumpy"] if t else "",
            "asym_T_ratio": t["ratio"] if t and t["ratio"] is not None else "",
            "sym_branches": _branches(branch_rows, sym),
            **{f"verdict_{c.replace('-', '_')}": verdicts[c] for c in CLAIM_IDS}})
    return out


def write_readings(regimes_csv, frequencies_csv, out_csv, wall_kinds: dict, phi_asym: float = 0.35,
                   branches_csv=None) -> list[dict]:
    rows = reading_rows(read_csv(regimes_csv), read_csv(frequencies_csv), wall_kinds, phi_asym,
                        read_csv(branches_csv) if branches_csv else None)
    cwflow.write_text_atomic(out_csv, to_csv(rows, COLUMNS))
    return rows
