import glob

# Builds the two binaries with CMake into build/. Each has as inputs the sources it compiles
# (chutewave_workflow/build_sources.py): chute's include the classifier it links for its settle
# test, so a classifier change rebuilds both, and a change only chute-analyze compiles rebuilds it
# alone. After each build its fingerprint is checked (issue 29): the jobs downstream depend on what
# the binary computes, so a rebuild that computes the same numbers reruns nothing.


# The DEM engine `chute`.
rule build_chute:
    input:
        CHUTE_SOURCES,
    output:
        CHUTE,
    log:
        "build/logs/build_chute.log",
    threads: workflow.cores
    shell:
        "bash workflows/scripts/cmake-build.sh chute {output} {threads} > {log} 2>&1"


# The analysis tool `chute-analyze` (links none of the simulation libraries).
rule build_chute_analyze:
    input:
        ANALYZE_SOURCES,
    output:
        ANALYZE,
    log:
        "build/logs/build_chute_analyze.log",
    threads: workflow.cores
    shell:
        "bash workflows/scripts/cmake-build.sh chute-analyze {output} {threads} > {log} 2>&1"


# chute's fingerprint: the SHA-256 of its numbers on the engine's reference set (seconds). It
# rewrites results/fingerprints/chute.json only when that changes (common.smk, fingerprint_file).
checkpoint fingerprint_chute:
    input:
        binary=CHUTE,
        set=sorted(glob.glob(os.path.join(FINGERPRINT_SETS["chute"], "*.yaml"))),
        tool=FINGERPRINT_TOOL,
        code=codedeps.code_closure("fingerprint.py"),
    output:
        FINGERPRINT_CHECK["chute"],
    log:
        "build/logs/fingerprint_chute.log",
    params:
        fingerprint=FINGERPRINT["chute"],
        set=FINGERPRINT_SETS["chute"],
    threads: 2  # some reference runs use 2 threads (fewer cores only make them slower)
    shell:
        "/usr/bin/python3 {input.tool} chute {input.binary} --set {params.set} --out {params.fingerprint} --check {output} > {log} 2>&1"


# chute-analyze's fingerprint: its spectra and metrics of reference series with known answers.
checkpoint fingerprint_analyze:
    input:
        binary=ANALYZE,
        set=os.path.join(FINGERPRINT_SETS["analyze"], "series.yaml"),
        tool=FINGERPRINT_TOOL,
        code=codedeps.code_closure("fingerprint.py"),
    output:
        FINGERPRINT_CHECK["analyze"],
    log:
        "build/logs/fingerprint_analyze.log",
    params:
        fingerprint=FINGERPRINT["analyze"],
        set=FINGERPRINT_SETS["analyze"],
    shell:
        "/usr/bin/python3 {input.tool} analyze {input.binary} --set {params.set} --out {params.fingerprint} --check {output} > {log} 2>&1"
