"""provenance.json of one run: what made run.h5 (docs/design.md §5, Provenance)."""


import os

from chutewave_workflow import cwflow
from chutewave_workflow import fingerprint as engine_fingerprint
from chutewave_workflow import outcome


def run_provenance(h5: str | None, config: str, chute: str, out: str, walls: str, phi: str, seed: str,
                   benchmark: str | None = None, outcome_json: str | None = None,
                   fingerprint: str | None = None) -> dict:
    """The record of a completed run (h5: its run.h5) or of an unresolved one (h5 None: what made
    the attempt, its outcome.json as the output, the engine's values from the binary). fingerprint:
    the engine fingerprint file the run was made under (issue 29)."""
    rec_outcome = outcome.read(outcome_json) if outcome_json else None
    if h5 is None and (rec_outcome is None or rec_outcome["outcome"] == outcome.COMPLETED):
        raise ValueError(f"{out}: no run.h5 given and {outcome_json} does not say the run is unresolved or not run")
    attrs = cwflow.h5_root_attrs(h5) if h5 else {}
    if h5 and attrs.get("format") != cwflow.RUN_FORMAT:
        raise ValueError(f"{h5}: root attribute format is {attrs.get('format')!r}, expected {cwflow.RUN_FORMAT!r}")
    engine = cwflow.binary_version(chute)
    if h5:
        xdmf = os.path.splitext(h5)[0] + ".xdmf"
        outputs = [cwflow.file_record(h5)] + ([cwflow.file_record(xdmf)] if os.path.exists(xdmf) else [])
    else:
        outputs = [cwflow.file_record(outcome_json)]
    rec = {
        "run": {"walls": walls, "phi": float(phi), "seed": int(seed), "dir": os.path.dirname(config)},
        "engine": {
            "binary": cwflow.file_record(chute),
            "version_text": engine.get("text", ""),
            "engine_version": attrs.get("engine_version"),
            "git_commit": attrs.get("git_commit"),
            # what the engine computes (issue 29): runs of another commit with the same fingerprint stay
            "fingerprint": engine_fingerprint.read(fingerprint)["sha256"] if fingerprint else None,
            "fingerprint_file": cwflow.file_record(fingerprint) if fingerprint else None,
            "compiler": attrs.get("compiler", engine.get("compiler")),
            "flags": attrs.get("compiler_flags", engine.get("flags")),
        },
        "config": {
            "file": cwflow.file_record(config),
            "resolved_sha256": attrs.get("config_sha256"),
            "resolved_yaml": attrs.get("config_yaml"),
        },
        "n_particles": attrs.get("n_particles"),
        "phi_actual": attrs.get("phi_actual"),
        "dt": attrs.get("dt"),
        "host": attrs.get("host"),
        "threads": attrs.get("threads"),
        "created": attrs.get("created"),
        "started": attrs.get("started"),
        "finished": attrs.get("finished"),
        "wall_time_s": attrs.get("wall_time_s"),
        "inputs": [cwflow.file_record(config), cwflow.file_record(chute)] + (
            [rec_outcome["source"]] if rec_outcome and rec_outcome.get("source") else []),
        "outputs": outputs,
        "outcome": rec_outcome["outcome"] if rec_outcome else outcome.COMPLETED,
        "workflow": {**cwflow.git_info(), **cwflow.environment(), "recorded": cwflow.now_iso()},
    }
    if rec["wall_time_s"] is None and benchmark and os.path.exists(benchmark):
        # Snakemake's benchmark of the simulate job: first column is wall seconds.
        with open(benchmark) as f:
            rows = f.read().split("\n")
        rec["wall_time_s"] = float(rows[1].split("\t")[0])
        rec["wall_time_source"] = benchmark
    cwflow.write_json_atomic(out, rec)
    return rec
