"""The study's tables: tables/regimes.csv (one row per run, with the parameters of its two
walls), tables/frequencies.csv (one row per wall configuration x phi, statistics over seeds of
the runs that oscillate) and tables/wall_design.csv (walldesign.py: near-wall temperatures and
their ratio per wall design x phi). The tables hold results only (no wall times or hosts), so
that the same runs give byte-identical tables on any machine or scheduler; how long a run took
is in its provenance.json."""


import json
import math

from chutewave_workflow import cwflow
from chutewave_workflow import shares
from chutewave_workflow import walldesign
from chutewave_workflow.tables import OSCILLATING, OUTCOMES, REGIMES, SETTLE_COLUMNS, WALL_PARAM_COLUMNS, majority, parse_regime_counts, read_csv, regime_counts_text, settle_cells, to_csv  # noqa: F401 - re-exported
from chutewave_workflow.tables import estimate_cells, estimate_columns

# Each wall's parameters: the design's (cwflow.wall_params: defaults filled, spacing before the
# engine stretches it to the box) and, from chute-analyze's wall_<side>_params, the spacings the
# engine used along x and y, the fraction of the wall plane its spheres cover and the depth of
# the hollows between them.
ENGINE_WALL_COLUMNS = {"ax": "ax_m", "ay": "ay_m", "coverage": "coverage", "hollow_depth": "hollow_depth_m"}
WALL_COLUMNS = ["pair", "wall_class", "wall_lo", "wall_hi"] + [
    f"{side}_{c}" for side in cwflow.SIDES for c in [*WALL_PARAM_COLUMNS.values(), *ENGINE_WALL_COLUMNS.values()]]
# An unresolved run (tables.UNRESOLVED): when and where the engine's numerical guard stopped it
# (its unresolved.json); empty for every other run.
UNRESOLVED_COLUMNS = ["t_stop_s", "failure", "overlap_d", "place"]
RUN_COLUMNS = ["walls", "phi", "seed", "n_particles", "phi_actual", "regime", "frequency_hz", "scaled_frequency",
               "amplitude_m", "mean_vy_final", "temperature_lo_final", "temperature_hi_final", *WALL_COLUMNS,
               *UNRESOLVED_COLUMNS, *SETTLE_COLUMNS]
FREQ_COLUMNS = ["walls", "phi", "n_runs", "regime", "regime_counts", "n_oscillating", "scaled_frequency_mean",
                "scaled_frequency_std", "scaled_frequency_min", "scaled_frequency_max", "frequency_hz_mean"]
# Per cell (walls label x phi): the seeds in each regime and the share that engages the walls, with
# its 95 % Wilson interval (shares.py); regimes.csv repeats them on every run of the cell.
RUN_COLUMNS += shares.COLUMNS
FREQ_COLUMNS += shares.COLUMNS[1:]
# The regime with its confidence and each quantity with its 95 % interval (issue 35,
# tables.estimate_cells), appended after every column above.
RUN_COLUMNS += estimate_columns(RUN_COLUMNS, "regimes")


def _same(a, b) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-15)


def wall_columns(walls: str, design: dict | None, metrics: dict, where: str) -> dict:
    """The wall columns of one run: from its design (the study's grid) and the engine's
    wall_<side>_params in metrics.json, which must agree with the design where both say."""
    out = {}
    if design:
        out.update(pair=design["pair"], wall_class=design["class"], wall_lo=design["lo"]["text"], wall_hi=design["hi"]["text"])
    else:
        out["pair"] = walls.split("_", 1)[0]
    classes = []
    for side in cwflow.SIDES:
        asked = (design or {}).get(side, {}).get("params") or {}
        engine = metrics.get(f"wall_{side}_params")
        if isinstance(engine, str):  # as the run.h5 attribute: a JSON object in a string
            engine = json.loads(engine)
        engine = engine or {}
        for key in cwflow.WALL_KEYS:
            if key in asked and key in engine and not _same(asked[key], engine[key]):
                raise ValueError(f"{where}: wall_{side}_params.{key} = {engine[key]!r} from the engine, but the study's "
                                 f"design {walls} asks for {asked[key]!r}")
        params = asked or {k: engine[k] for k in cwflow.WALL_KEYS if k in engine}
        for key, col in WALL_PARAM_COLUMNS.items():
            out[f"{side}_{col}"] = params.get(key)
        for key, col in ENGINE_WALL_COLUMNS.items():
            out[f"{side}_{col}"] = engine.get(key)
        if not asked and "geometry" in params and "friction" in params:
            out[f"wall_{side}"] = cwflow.wall_text(params, float(metrics.get("d") or 0.002))
            classes.append(cwflow.wall_class(params))
    if not design and len(classes) == 2:
        out["wall_class"] = "-".join(classes)
    return out


def run_rows(runs, metrics_files, provenance_files, designs: dict | None = None) -> list[dict]:
    """One row per run; `designs` maps walls labels to cwflow.wall_designs records."""
    rows = []
    for (walls, phi, seed), mf, pf in zip(runs, metrics_files, provenance_files):
        with open(mf) as f:
            m = json.load(f)
        with open(pf) as f:
            p = json.load(f)
        if m.get("regime") not in OUTCOMES:
            raise ValueError(f"{mf}: regime {m.get('regime')!r} is not one of {OUTCOMES}")
        rows.append({
            "walls": walls, "phi": f"{float(phi):.2f}", "seed": int(seed),
            "n_particles": p.get("n_particles"), "phi_actual": p.get("phi_actual"), "regime": m["regime"],
            **settle_cells(m),
            "frequency_hz": m.get("frequency_hz"), "scaled_frequency": m.get("scaled_frequency"),
            "amplitude_m": m.get("amplitude_m"), "mean_vy_final": m.get("mean_vy_final"),
            "temperature_lo_final": m.get("temperature_lo_final"), "temperature_hi_final": m.get("temperature_hi_final"),
            **wall_columns(walls, (designs or {}).get(walls), m, mf),
            **{k: m.get(k) for k in UNRESOLVED_COLUMNS},
            **estimate_cells(m, "regimes"),
        })
    return rows


def frequency_rows(rows: list[dict]) -> list[dict]:
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((r["walls"], r["phi"]), []).append(r)
    out = []
    for (walls, phi), rs in groups.items():
        regimes = [r["regime"] for r in rs]
        osc = [r for r in rs if r["regime"] in OSCILLATING and r["scaled_frequency"] is not None]
        sf = [float(r["scaled_frequency"]) for r in osc]
        fh = [float(r["frequency_hz"]) for r in osc]
        mean = sum(sf) / len(sf) if sf else None
        # Sample standard deviation over seeds (n-1); a single oscillating seed has none.
        std = math.sqrt(sum((x - mean) ** 2 for x in sf) / (len(sf) - 1)) if len(sf) > 1 else None
        out.append({
            "walls": walls, "phi": phi, "n_runs": len(rs), "regime": majority(regimes),
            "regime_counts": regime_counts_text(regimes),
            "n_oscillating": len(osc), "scaled_frequency_mean": mean, "scaled_frequency_std": std,
            "scaled_frequency_min": min(sf) if sf else None, "scaled_frequency_max": max(sf) if sf else None,
            "frequency_hz_mean": sum(fh) / len(fh) if fh else None,
        })
    return out


def aggregate(runs, metrics_files, provenance_files, regimes_csv, frequencies_csv, wall_design_csv=None,
              designs: dict | None = None) -> tuple[list, list]:
    rows = run_rows(runs, metrics_files, provenance_files, designs)
    freq = frequency_rows(rows)
    cells = shares.by_cell(rows)
    for r in [*rows, *freq]:
        r.update(cells[shares.cell_of(r)])
    cwflow.write_text_atomic(regimes_csv, to_csv(rows, RUN_COLUMNS))
    cwflow.write_text_atomic(frequencies_csv, to_csv(freq, FREQ_COLUMNS))
    if wall_design_csv is not None:
        cwflow.write_text_atomic(wall_design_csv, to_csv(walldesign.design_rows(rows), walldesign.COLUMNS))
    return rows, freq
