"""provenance.json of one run: what made run.h5 (design §5, Provenance)."""


import os

import cwflow


def run_provenance(h5: str, config: str, chute: str, out: str, walls: str, phi: str, seed: str, benchmark: str | None = None) -> dict:
    attrs = cwflow.h5_root_attrs(h5)
    if attrs.get("format") != cwflow.RUN_FORMAT:
        raise ValueError(f"{h5}: root attribute format is {attrs.get('format')!r}, expected {cwflow.RUN_FORMAT!r}")
    engine = cwflow.binary_version(chute)
    xdmf = os.path.splitext(h5)[0] + ".xdmf"
    outputs = [cwflow.file_record(h5)] + ([cwflow.file_record(xdmf)] if os.path.exists(xdmf) else [])
    rec = {
        "run": {"walls": walls, "phi": float(phi), "seed": int(seed), "dir": os.path.dirname(h5)},
        "engine": {
            "binary": cwflow.file_record(chute),
            "version_text": engine.get("text", ""),
            "engine_version": attrs.get("engine_version"),
            "git_commit": attrs.get("git_commit"),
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
        "inputs": [cwflow.file_record(config), cwflow.file_record(chute)],
        "outputs": outputs,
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


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    w = sm.wildcards
    run_provenance(sm.input.h5, sm.input.config, sm.input.chute, sm.output[0], w.walls, w.phi, w.seed,
                   benchmark=os.path.join(os.path.dirname(sm.input.h5), "benchmark.tsv"))
