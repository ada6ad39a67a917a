"""reports/<study>/index.html: a self-contained report (figures embedded as base64, no external
resource) built with jinja2, because Snakemake 7.21's --report needs the internet."""


import base64
import json
import os

import jinja2

from chutewave_workflow import aggregate
from chutewave_workflow import claims
from chutewave_workflow import cwflow
from chutewave_workflow import fingerprint as engine_fingerprint
from chutewave_workflow.figs import drawn, provenance, run_end, settled
from chutewave_workflow import readings
from chutewave_workflow import walldesign

CAPTIONS = {
    "fig2_regime_map": "Flow regime map: wall configuration × solid fraction (paper fig. 2b); a cell is split by its seeds' "
                       "regimes where they disagree, majority left, each part with its number of seeds.",
    "fig3_zcom": "Centre of mass z_COM(t) − L_z/2 in units of d for each wall configuration (paper fig. 3); grey: transient before the analysis window.",
    "fig4_snapshots": "Snapshots in the z–y plane at the paper's times scaled to this study's t_end, coloured by v_z (paper fig. 4).",
    "fig5_scaled_frequency": "Scaled oscillation frequency f·sqrt(d/g) against solid fraction (paper fig. 5).",
    "fig6_wall_temperature": "Granular temperature next to each wall against time (paper fig. 6).",
    "fig7_wall_ratio": "Near-wall temperature ratio T_hi/T_lo of each wall design against each wall parameter the designs vary "
                       "(log axis, bars one standard error over seeds; dashed: T_hi = T_lo).",
    "fig9_engagement": "Share of seeds whose flow the walls hold (any regime but accelerated and jammed) against solid "
                       "fraction per wall configuration, with its 95 % Wilson interval; k/n: seeds engaged of seeds classified.",
    "fig10_kymograph": "The wave in space and time: solid fraction φ(z, t) and streamwise velocity v_y(z, t) across the gap "
                       "(z from the lo wall, in d) of the oscillating run fig3 shows, z_COM(t) drawn over both; from the "
                       "instantaneous profiles of output.profile_window where the run has them.",
    "fig11_bifurcation": "Bifurcation diagram: amplitude/d (top) and f·sqrt(d/g) (bottom) against solid fraction per wall "
                         "pair. Circles: cold-release runs in their regime's colour, filled where the wave is sustained "
                         "(oscillatory). Lines: continuation branches, from the grid run each starts at through its links, "
                         "arrows in the order followed; squares filled where a link sustains a wave, hollow where it does not "
                         "(at its own amplitude); thin bars: each point's 95 % interval (amplitude and frequency, per run, link "
                         "and seed); black X: link unresolved, grey bar: link not run; triangle: φ̄_cr ± 1 s.e. (the "
                         "weighted Hopf fit over the branches' wave links, the seeds of a start pooled where they agree); "
                         "grey band: the paper's 0.47 < φ̄ < 0.53.",
    "fig12_animation": "The wave as it moves: a cross-section of the snapshots of the oscillating run fig10 shows, over at "
                       "least two periods of its wave, as an animation (below) and here one period as a strip of frames. "
                       "The section is a slab across x (|x − L_x/2| < w/2, w = min(L_x/2, 4 d) as in fig4), drawn to size in "
                       "the (y, z) plane with the gap z vertical: the cross-stream wave moves the dense plug up and down "
                       "between the dilute wall layers, z running as in fig10's kymograph; y moves with the mean flow, which "
                       "crosses the box several times between two snapshots. Particles coloured by their speed |v|, one "
                       "scale for all frames; red: z_COM. Beside each frame of the animation, φ(z) of the whole snapshot "
                       "(dashed: its mean over the frames) and z_COM(t) with the frame's time.",
    "fig8_hopf": "Ref. [7]'s Hopf bifurcation: squared z_COM amplitude of the oscillating FR-FR and BS-BS runs against solid "
                 "fraction, the line A² = b (φ̄_cr − φ̄) fitted over the band's upper branch, φ̄_cr with one standard error.",
}


def _animation_entry(gif: str) -> dict:
    """An animation beside its figure's still (fig12): embedded as a data URI (the report stays one
    self-contained file) and linked as figures/<name>.gif, where the archive puts it."""
    from chutewave_workflow.figs.fig12_animation import read_gif

    with open(gif, "rb") as f:
        data = base64.b64encode(f.read()).decode()
    meta = read_gif(gif)
    return {"data": data, "file": cwflow.file_record(gif), "href": f"figures/{os.path.basename(gif)}",
            "frames": meta["frames"], "duration_ms": meta["duration_ms"], "kib": os.path.getsize(gif) / 1024}


def _figure_entry(png: str, pdf: str, study_cfg: dict | None = None, all_runs=(), animation: str | None = None) -> dict:
    name = os.path.splitext(os.path.basename(png))[0]
    with open(png, "rb") as f:
        data = base64.b64encode(f.read()).decode()
    meta = provenance.read_png_text(png)
    prov = json.loads(meta["Provenance"])
    caption = CAPTIONS.get(name, name)
    if study_cfg is not None and prov.get("runs") is not None:  # which runs it draws (figs/drawn.py)
        caption += " Draws " + drawn.runs_text(prov["runs"], study_cfg, all_runs)
    if prov.get("links"):  # continuation-branch links: not grid runs, their own protocol
        caption += " " + drawn.links_text(prov["links"])
    if prov.get("settle"):  # which runs ended unsettled (fig2, fig11; issue 28)
        caption += " " + settled.settle_text(prov["settle"])
    for rec in prov.get("missing") or []:  # times the figure needed past its run's end
        caption += " " + run_end.missing_sentence(rec)
    return {"name": name, "caption": caption, "data": data, "png": cwflow.file_record(png),
            "pdf": cwflow.file_record(pdf), "provenance": prov, "command": meta.get("Command", ""),
            "animation": _animation_entry(animation) if animation else None}


def build_context(study_cfg: dict, configfiles, study_yaml, analysis_yaml, regimes_csv, frequencies_csv,
                  figure_files, provenance_files, chute, analyze, metrics_files=(), wall_design_csv=None,
                  branches_csv=None, branch_summary_csv=None, animation_files=(), readings_csv=None,
                  fingerprint_file=None) -> dict:
    runs = aggregate.read_csv(regimes_csv)
    # continuation branches (issue 21): per link and per branch; None where the study has none
    branch_rows = aggregate.read_csv(branches_csv) if branches_csv else None
    branch_summary = aggregate.read_csv(branch_summary_csv) if branch_summary_csv else []
    freq = aggregate.read_csv(frequencies_csv)
    design = aggregate.read_csv(wall_design_csv) if wall_design_csv else []
    # the wall-design question (issue 17) only where the study varies a wall's design (issue 34):
    # then each solid fraction's finding stands in the table beside its designs' rows
    design_question = walldesign.question(design) if wall_design_csv else None
    # bumpy-wall readings (issue 22): a section of their own where the grid has more than one
    reading_rows = aggregate.read_csv(readings_csv) if readings_csv else []
    d = float(study_cfg["run"]["particles"]["diameter"])
    provs = []
    for k, p in enumerate(provenance_files):
        with open(p) as f:
            provs.append(json.load(f))
        # the table rows come from metrics.json: its hash belongs to the run's record
        provs[-1]["metrics"] = cwflow.file_record(metrics_files[k]) if k < len(metrics_files) else None
    engines = {}
    for p in provs:
        e = p["engine"]
        engines.setdefault((e.get("engine_version"), e.get("git_commit"), e.get("compiler"), e.get("flags")), 0)
        engines[(e.get("engine_version"), e.get("git_commit"), e.get("compiler"), e.get("flags"))] += 1
    pngs = [f for f in figure_files if f.endswith(".png")]
    all_runs = [(r["walls"], r["phi"], int(r["seed"])) for r in runs]
    gifs = {os.path.splitext(os.path.basename(g))[0]: str(g) for g in animation_files}  # by the figure they belong to
    figs = [_figure_entry(png, png[:-4] + ".pdf", study_cfg, all_runs, gifs.get(os.path.splitext(os.path.basename(png))[0]))
            for png in pngs]
    by_run = {(p["run"]["walls"], f"{float(p['run']['phi']):.2f}", int(p["run"]["seed"])): p for p in provs}
    for r in runs:  # the wall time of each run comes from its provenance record, not the table
        r["wall_time_s"] = by_run.get((r["walls"], r["phi"], int(r["seed"])), {}).get("wall_time_s")
    wall_times = [float(r["wall_time_s"]) for r in runs if r["wall_time_s"] not in ("", None)]
    return {
        "study": study_cfg["study"],
        "description": study_cfg.get("description", ""),
        "grid": study_cfg["grid"],
        "n_subgrids": len(study_cfg["grid"]) if isinstance(study_cfg["grid"], list) else 0,
        "n_phi": len({r["phi"] for r in runs}),
        "n_seeds": len({r["seed"] for r in runs}),
        "plan": cwflow.plan_table(study_cfg),
        "run": study_cfg["run"],
        "threads": study_cfg["threads"],
        "runs": runs,
        "freq": freq,
        "claims": claims.evaluate(runs, freq, branch_rows),
        "claims_wall": readings.evaluated_wall(runs),
        "branch_links": branch_rows or [],
        "branch_summary": branch_summary,
        "n_designs": len({r["walls"] for r in runs}),
        "wall_design_question": design_question,
        "wall_design": walldesign.report_rows(design, d) if design_question and design_question["asked"] else [],
        "wall_findings": walldesign.findings(design, d) if design_question and design_question["asked"] else [],
        "readings": reading_rows if len(reading_rows) > 1 else [],
        "reading_claims": ([{"reading": r["reading"], "wall": r["wall"], "claims": readings.reading_claims(runs, freq, r["reading"])}
                            for r in reading_rows] if len(reading_rows) > 1 else []),
        "figures": figs,
        "tables": [cwflow.file_record(t) for t in (regimes_csv, frequencies_csv, wall_design_csv, branches_csv,
                                                   branch_summary_csv, readings_csv) if t],
        "configs": [cwflow.file_record(c) for c in [*configfiles, study_yaml, analysis_yaml]],
        "provenance": provs,
        "engines": [{"engine_version": k[0], "git_commit": k[1], "compiler": k[2], "flags": k[3], "runs": n} for k, n in engines.items()],
        "chute": {**cwflow.file_record(chute), "version": cwflow.binary_version(chute).get("text", "")},
        "analyze": {**cwflow.file_record(analyze), "version": cwflow.binary_version(analyze).get("text", "")},
        "fingerprint": fingerprint_note(provs, fingerprint_file, cwflow.git_info().get("commit")) if fingerprint_file else None,
        "git": cwflow.git_info(),
        "env": cwflow.environment(),
        "created": cwflow.now_iso(),
        "total_wall_time_s": sum(wall_times),
        "analysis_yaml": open(analysis_yaml).read(),
    }


def fingerprint_note(provs: list[dict], fingerprint_file: str, commit: str | None) -> dict:
    """The engine fingerprint and the commits other than this one (commit) that made runs with
    that very fingerprint (issue 29: a rebuild that computes the same numbers reruns nothing)."""
    sha = engine_fingerprint.read(fingerprint_file)["sha256"]
    same = [p for p in provs if p["engine"].get("fingerprint") == sha]
    earlier = [p["engine"].get("git_commit") for p in same if (p["engine"].get("git_commit") or "").removesuffix("-dirty") != commit]
    return {"sha256": sha, "earlier": sorted(set(filter(None, earlier))), "earlier_runs": len(earlier),
            "other_runs": len(provs) - len(same)}


def _one(x):
    """A named input of at most one file (empty in a study without branches)."""
    return x if isinstance(x, str) else (str(x[0]) if len(x) else None)


def interval_text(row: dict, key: str, fmt: str = "{:.3g}") -> str:
    """A table row's estimate as 'value [lo, hi]' (its 95 % interval, issue 35), the value alone
    where the row has no interval, '' without a value."""
    value = row.get(key)
    if value in (None, ""):
        return ""
    lo, hi = row.get(f"{key}_lo"), row.get(f"{key}_hi")
    text = fmt.format(float(value))
    if lo in (None, "") or hi in (None, ""):
        return text
    return f"{text} [{fmt.format(float(lo))}, {fmt.format(float(hi))}]"


def confidence_text(row: dict) -> str:
    """'yes', 'no (open: wave decaying)', or '' for a row made before issue 35 or without a regime."""
    d = row.get("decided") or ""
    if d == "true":
        return "yes"
    if d == "false":
        return f"no (open: {row.get('open') or '?'})"
    return ""


def render(template: str, ctx: dict) -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.dirname(os.path.abspath(template))),
                             autoescape=True, undefined=jinja2.StrictUndefined)
    env.filters["num"] = lambda x, fmt="{:.4g}": "" if x in (None, "") else fmt.format(float(x))
    env.filters["interval"] = interval_text
    env.filters["confidence"] = confidence_text
    return env.get_template(os.path.basename(template)).render(**ctx)


def build_report(template, out, **kwargs) -> dict:
    ctx = build_context(**kwargs)
    cwflow.write_text_atomic(out, render(template, ctx))
    return ctx
