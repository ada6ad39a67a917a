# Builds the two binaries with CMake into build/. Each has only its own sources as inputs, so
# touching analysis code rebuilds chute-analyze alone and reruns no simulation.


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
