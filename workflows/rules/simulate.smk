# Per-run config and simulation: one job per walls x phi x seed.


# The run's config.yaml (docs/design.md §2): the study's run settings plus walls, phi and seed. The
# config travels as a parameter, so a change to the run settings reruns exactly the runs it
# reaches, and adding a phi or a seed leaves the existing runs alone.
rule run_config:
    output:
        RUN + "/config.yaml",
    log:
        RUN + "/run_config.log",
    params:
        run=lambda w: json.dumps(CHECKED_STUDY.run_config(w.walls, float(w.phi), int(w.seed)), sort_keys=True),
    run:
        import yaml

        cwflow.write_text_atomic(output[0], yaml.safe_dump(json.loads(params.run), sort_keys=False))
        with open(log[0], "w") as f:
            print(f"wrote {output[0]} for {cwflow.run_label(wildcards.walls, wildcards.phi, wildcards.seed)}", file=f)


# One DEM run's command, shared by the grid's simulate and the branches' branch_simulate. chute
# writes run.h5 atomically (and run.xdmf beside it); a checkpoint newer than the config and the
# engine fingerprint (whose file changes only with the numbers, issue 29) means an interrupted
# attempt of this very run under the same engine, which is resumed (retries cover preempted
# jobs), also after a rebuild that computes the same numbers; an older one is stale and removed. Exit code 4 (the numerical guard) is the
# outcome `unresolved`, a result: outcome.json records it and the job succeeds (issue 21, item 6);
# any other failing exit code fails the job. run.h5 is not a declared output, because an
# unresolved run has none: the rules that read it ask for it through run_outcome().
SIMULATE_SHELL = r"""
        h5={params.h5}
        rm -f "$h5" "${{h5%.h5}}.xdmf"  # a previous attempt's result is stale once this job runs
        ckpt=$h5.checkpoint.h5
        resume=""
        if [ -f "$ckpt" ]; then
          if [ "$ckpt" -nt {input.config} ] && [ "$ckpt" -nt {input.fingerprint} ]; then resume="--resume"; else rm -f "$ckpt"; fi
        fi
        rc=0
        {params.chute} run {input.config} --out "$h5" --threads {threads} $resume > {log} 2>&1 || rc=$?
        if [ $rc -ne 0 ] && [ $rc -ne 4 ]; then
          echo "simulate FAILED for run walls={wildcards.walls} phi={wildcards.phi} seed={wildcards.seed}: chute exit code $rc (2 bad input, 3 stopped by a signal); log {log}:" >&2
          tail -n 8 {log} >&2
          exit $rc
        fi
        if [ $rc -eq 4 ]; then
          echo "run walls={wildcards.walls} phi={wildcards.phi} seed={wildcards.seed} is unresolved (chute exit code 4, the numerical guard): $(grep -m1 'numerical failure' {log})" >&2
        fi
        /usr/bin/python3 {params.tool} record --rc $rc --log {log} --out {output.outcome} --h5 "$h5" \
          --walls {wildcards.walls} --phi {wildcards.phi} --seed {wildcards.seed} {params.source}
        """


# One DEM run of the grid: outcome.json says completed (run.h5 beside it) or unresolved.
checkpoint simulate:
    input:
        config=RUN + "/config.yaml",
        fingerprint=lambda w: fingerprint_file("chute"),
    output:
        outcome=RUN + "/outcome.json",
    log:
        RUN + "/simulate.log",
    benchmark:
        RUN + "/benchmark.tsv"
    params:
        h5=RUN + "/run.h5",
        tool=OUTCOME_TOOL,
        chute=CHUTE,
        source="",
    threads: config["threads"]
    retries: 2
    shell:
        SIMULATE_SHELL


# The runs at the head of the study's longest paths, chosen before the other grid runs (priority
# 10, as the links): the branches' sources (each branch's `from` state, a grid run), which head
# the chains of links, and the grid runs an override makes longer than the study's run (a run that
# starts last runs alone at the end: in the default study FR-BS 0.35's 60 s decay, 208 s of one
# core, started 46 min in and was the last 3 min). The same job as simulate: Snakemake's priority
# belongs to a rule, so these runs have this one, which ruleorder prefers for exactly their run
# directories (a walls pattern that looks ahead to each run's phi and seed). A copy and not
# `use rule`, which would not keep it a checkpoint. In the default study the seed-2 FR-FR source
# waited 14 min behind cold releases without it, and its chain then set the study's wall time.
FIRST_RUNS = cwflow.runs_walls_pattern(branch_chain.source_runs(CHECKED_STUDY) + CHECKED_STUDY.long_runs())
if FIRST_RUNS:

    checkpoint simulate_first:
        input:
            config=RUN + "/config.yaml",
            fingerprint=lambda w: fingerprint_file("chute"),
        output:
            outcome=RUN + "/outcome.json",
        log:
            RUN + "/simulate.log",
        benchmark:
            RUN + "/benchmark.tsv"
        wildcard_constraints:
            walls=FIRST_RUNS,
        params:
            h5=RUN + "/run.h5",
            tool=OUTCOME_TOOL,
            chute=CHUTE,
            source="",
        threads: config["threads"]
        priority: 10
        retries: 2
        shell:
            SIMULATE_SHELL

    ruleorder: simulate_first > simulate


# An unresolved run's record, read by the tables in place of metrics.json: regime `unresolved`,
# the time, overlap and place of the engine's diagnostic (workflows/scripts/outcome.py).
rule unresolved:
    input:
        outcome=RUN + "/outcome.json",
        config=RUN + "/config.yaml",
    output:
        RUN + "/unresolved.json",
    log:
        RUN + "/unresolved.log",
    script:
        "../scripts/outcome.py"


# What made the run: engine fingerprint, version, commit, compiler and flags, config and its hash, host,
# threads, times and the sha256 of every input and output (of an unresolved run: of the attempt,
# with its outcome).
rule provenance:
    input:
        outcome=RUN + "/outcome.json",
        h5=lambda w: completed_file(run_path(w), "run.h5", allow_unresolved=True),
        config=RUN + "/config.yaml",
        fingerprint=lambda w: fingerprint_file("chute"),
    output:
        RUN + "/provenance.json",
    log:
        RUN + "/provenance.log",
    params:
        chute=CHUTE,
    script:
        "../scripts/run_provenance.py"
