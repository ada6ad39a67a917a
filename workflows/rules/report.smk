# The report (jinja2, self-contained HTML) and its archive (RO-Crate 1.1 + tar.gz).
PROVENANCE = run_files("provenance.json")
# metrics.json of each run, unresolved.json for an unresolved one (a function: it waits for the runs)
METRICS = lambda w: [result_file(d) for d in grid_dirs()]
RUN_CONFIGS = run_files("config.yaml")


# reports/<study>/index.html: regime map, figures, per-run table, the paper's claims evaluated
# from the data, the wall designs' temperature ratio, provenance of everything.
rule report:
    input:
        code=codedeps.code_closure("report.py"),
        template="reports/index.html.j2",
        study=R + "/study.yaml",
        analysis=R + "/analysis.yaml",
        regimes=R + "/tables/regimes.csv",
        frequencies=R + "/tables/frequencies.csv",
        wall_design=R + "/tables/wall_design.csv",
        readings=R + "/tables/readings.csv",
        # the continuation branches (empty without branches): per link and per branch
        branches=BRANCH_TABLES[:1],
        branch_summary=BRANCH_TABLES[1:],
        figures=FIGURES,
        animations=ANIMATIONS,
        provenance=PROVENANCE,
        metrics=METRICS,
        # the binaries through their fingerprint checks (checkpoints): after a rebuild the report
        # waits for them and for whatever they rerun, then records the binaries (issue 29)
        checks=list(FINGERPRINT_CHECK.values()),
        fingerprint=lambda w: fingerprint_file("chute"),
    output:
        REPORT,
    log:
        R + "/logs/report.log",
    params:
        chute=CHUTE,
        analyze=ANALYZE,
        config=config,
        configfiles=CONFIGFILES,
    script:
        "../scripts/report.py"


# reports/<study>/ as an RO-Crate (figures, tables, configs, provenance records, SHA256SUMS)
# and the same directory as reports/<study>.tar.gz.
rule archive:
    input:
        report=REPORT,
        study=R + "/study.yaml",
        analysis=R + "/analysis.yaml",
        tables=TABLES + BRANCH_TABLES,
        figures=FIGURES + ANIMATIONS,
        provenance=PROVENANCE,
        metrics=METRICS,
        run_configs=RUN_CONFIGS,
        checks=list(FINGERPRINT_CHECK.values()),
    output:
        crate=f"reports/{STUDY}/ro-crate-metadata.json",
        sums=f"reports/{STUDY}/SHA256SUMS",
        tar=f"reports/{STUDY}.tar.gz",
    log:
        R + "/logs/archive.log",
    params:
        config=config,
        configfiles=CONFIGFILES,
        runs=[list(r) for r in RUNS],
        chute=CHUTE,
        analyze=ANALYZE,
    script:
        "../scripts/archive.py"
