# Per-run config and simulation: one job per walls x phi x seed.


# The run's config.yaml (design §2): the study's run settings plus walls, phi and seed. The
# config travels as a parameter, so a change to the run settings reruns exactly the runs it
# reaches, and adding a phi or a seed leaves the existing runs alone.
rule run_config:
    output:
        RUN + "/config.yaml",
    log:
        RUN + "/run_config.log",
    params:
        run=lambda w: json.dumps(cwflow.make_run_config(config, w.walls, float(w.phi), int(w.seed)), sort_keys=True),
    run:
        import yaml

        cwflow.write_text_atomic(output[0], yaml.safe_dump(json.loads(params.run), sort_keys=False))
        with open(log[0], "w") as f:
            print(f"wrote {output[0]} for {cwflow.run_label(wildcards.walls, wildcards.phi, wildcards.seed)}", file=f)


# One DEM run. chute writes run.h5 atomically (and run.xdmf beside it); a checkpoint newer
# than the config and the binary means an interrupted attempt of this very run, which is
# resumed (retries cover preempted jobs); an older one is stale and removed.
rule simulate:
    input:
        config=RUN + "/config.yaml",
        chute=CHUTE,
    output:
        h5=RUN + "/run.h5",
    log:
        RUN + "/simulate.log",
    benchmark:
        RUN + "/benchmark.tsv"
    threads: config["threads"]
    retries: 2
    shell:
        r"""
        ckpt={output.h5}.checkpoint.h5
        resume=""
        if [ -f "$ckpt" ]; then
          if [ "$ckpt" -nt {input.config} ] && [ "$ckpt" -nt {input.chute} ]; then resume="--resume"; else rm -f "$ckpt"; fi
        fi
        rc=0
        {input.chute} run {input.config} --out {output.h5} --threads {threads} $resume > {log} 2>&1 || rc=$?
        if [ $rc -ne 0 ]; then
          echo "simulate FAILED for run walls={wildcards.walls} phi={wildcards.phi} seed={wildcards.seed}: chute exit code $rc (2 bad input, 3 stopped by a signal, 4 numerical failure); log {log}:" >&2
          tail -n 8 {log} >&2
          exit $rc
        fi
        """


# What made the run: engine version, commit, compiler and flags, config and its hash, host,
# threads, times and the sha256 of every input and output.
rule provenance:
    input:
        h5=RUN + "/run.h5",
        config=RUN + "/config.yaml",
        chute=CHUTE,
    output:
        RUN + "/provenance.json",
    log:
        RUN + "/provenance.log",
    script:
        "../scripts/run_provenance.py"
