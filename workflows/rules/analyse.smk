# Frequency extraction, regime classification (chute-analyze) and the study's tables.


# The analysis section of the study config, the only part chute-analyze reads: a threshold
# change reruns spectrum and classify and nothing upstream.
rule analysis_config:
    output:
        R + "/analysis.yaml",
    log:
        R + "/logs/analysis_config.log",
    params:
        analysis=json.dumps(config["analysis"], sort_keys=True),
    run:
        import yaml

        cwflow.write_text_atomic(output[0], yaml.safe_dump({"analysis": json.loads(params.analysis)}, sort_keys=False))
        with open(log[0], "w") as f:
            print(f"wrote {output[0]}", file=f)


# The resolved study config (defaults filled), kept for the report and the archive.
rule study_config:
    output:
        R + "/study.yaml",
    log:
        R + "/logs/study_config.log",
    params:
        study=json.dumps(config, sort_keys=True),
    run:
        import yaml

        cwflow.write_text_atomic(output[0], yaml.safe_dump(json.loads(params.study), sort_keys=False))
        with open(log[0], "w") as f:
            print(f"wrote {output[0]} from {', '.join(CONFIGFILES)}", file=f)


# Spectrum of z_COM(t) over the analysis window: dominant frequency, amplitude, prominence.
# The analysis jobs depend on chute-analyze's fingerprint and call the binary by path (issue 29).
rule spectrum:
    input:
        h5=lambda w: completed_file(run_path(w), "run.h5"),
        outcome=RUN + "/outcome.json",
        analysis=R + "/analysis.yaml",
        fingerprint=lambda w: fingerprint_file("analyze"),
    output:
        RUN + "/spectrum.h5",
    log:
        RUN + "/spectrum.log",
    params:
        tool=ANALYZE,
    shell:
        "{params.tool} spectrum {input.h5} --out {output} --config {input.analysis} > {log} 2>&1"


# Regime of the run (accelerated, jammed, oscillatory, decaying, steady) and its metrics.
rule classify:
    input:
        h5=lambda w: completed_file(run_path(w), "run.h5"),
        spectrum=RUN + "/spectrum.h5",
        analysis=R + "/analysis.yaml",
        fingerprint=lambda w: fingerprint_file("analyze"),
    output:
        RUN + "/metrics.json",
    log:
        RUN + "/classify.log",
    params:
        tool=ANALYZE,
    shell:
        "{params.tool} classify {input.h5} {input.spectrum} --out {output} --config {input.analysis} > {log} 2>&1"


# tables/regimes.csv (one row per run, with its walls' parameters; an unresolved run's row comes
# from its unresolved.json), tables/frequencies.csv (per walls x phi over seeds) and
# tables/wall_design.csv (near-wall temperatures and their ratio per wall design x phi over seeds).
rule aggregate:
    input:
        code=codedeps.code_closure("aggregate.py"),
        metrics=lambda w: [result_file(d) for d in grid_dirs()],
        provenance=run_files("provenance.json"),
    output:
        regimes=R + "/tables/regimes.csv",
        frequencies=R + "/tables/frequencies.csv",
        wall_design=R + "/tables/wall_design.csv",
    log:
        R + "/logs/aggregate.log",
    params:
        runs=[list(r) for r in RUNS],
        designs={w: cwflow.design_record(d) for w, d in DESIGNS.items()},
    script:
        "../scripts/aggregate.py"


# tables/readings.csv: per bumpy wall code of the grid (BS, or each reading of
# params/bumpy-readings.yaml), where its symmetric pair holds and waves (cold release, and its
# branches where the study follows any), FR-X's temperatures at the phi nearest
# figures.fig6_phi, and the four bumpy-wall claims' verdicts (workflows/scripts/readings.py).
rule readings:
    input:
        code=codedeps.code_closure("readings.py"),
        regimes=R + "/tables/regimes.csv",
        frequencies=R + "/tables/frequencies.csv",
        branches=BRANCH_TABLES[:1],
    output:
        R + "/tables/readings.csv",
    log:
        R + "/logs/readings.log",
    params:
        wall_kinds=config["wall_kinds"],
        phi_asym=config["figures"]["fig6_phi"],
    script:
        "../scripts/readings.py"
