# Continuation branches (issue 21, item 2; workflows/chutewave_workflow/branches.py): each link is an
# ordinary run whose initial state is the final state of its source (the grid run it starts
# from, or the link before it), thinned to the link's phi. Same analysis and provenance as a
# grid run, in results/<study>/branches/<walls>/from<from>/seed<seed>/phi<phi>/.
# The branches themselves (CHAINS) and their tables (BRANCH_TABLES) are named in common.smk, so that
# every rule file may read them.
LINK = R + "/branches/{walls}/from{src}/seed{seed}/phi{phi}"
CHAIN = R + "/branches/{walls}/from{src}/seed{seed}"


wildcard_constraints:
    src=r"[0-9]+\.[0-9]{2}",


def link_of(w):
    return branch_chain.find_link(CHECKED_STUDY, w.walls, w.src, w.seed, w.phi)


def link_source_h5(w):
    """The source's run.h5; none when the source is unresolved or not run (the link then records
    `not-run` instead of simulating)."""
    return completed_file(link_of(w)["source_dir"], "run.h5", allow_unresolved=True)


# The link's config.yaml: the run settings of a grid run at its walls, phi and seed (overrides
# apply), starting from particles.initial {file: the source's run.h5, phi: the link's}. Written
# as run_config writes a grid run's, by a run: block and not a script, so that editing a script
# never reruns the links through their configs (Snakemake reruns a script's jobs whose outputs are
# older than the script).
use rule run_config as branch_config with:
    output:
        LINK + "/config.yaml",
    log:
        LINK + "/run_config.log",
    params:
        run=lambda w: json.dumps(branch_chain.make_link_config(CHECKED_STUDY, link_of(w)), sort_keys=True),


# One link's simulation, as simulate (SIMULATE_SHELL); its source's outcome and run.h5 are inputs,
# so that a source that runs again reruns every link after it. A link whose source is unresolved
# or not run has no state to start from: its outcome is `not-run`, and so on down the branch.
checkpoint branch_simulate:
    input:
        config=LINK + "/config.yaml",
        fingerprint=lambda w: fingerprint_file("chute"),
        source_outcome=lambda w: link_of(w)["source_dir"] + "/outcome.json",
        source=link_source_h5,
    output:
        outcome=LINK + "/outcome.json",
    log:
        LINK + "/simulate.log",
    benchmark:
        LINK + "/benchmark.tsv"
    params:
        h5=LINK + "/run.h5",
        tool=OUTCOME_TOOL,
        chute=CHUTE,
        source=lambda w, input: f"--source {input.source}",
    threads: config["threads"]
    # A branch is a chain of simulations, the study's longest path: a link whose source is done
    # goes before grid runs, which fill the other cores (in the default study a link waited
    # 20 min behind grid runs without it).
    priority: 10
    retries: 2
    shell:
        r"""
        if [ -z "{input.source}" ]; then
          /usr/bin/python3 {params.tool} not-run --out {output.outcome} --walls {wildcards.walls} --phi {wildcards.phi} \
            --seed {wildcards.seed} --source-outcome {input.source_outcome}
          exit 0
        fi
        """ + SIMULATE_SHELL


use rule spectrum as branch_spectrum with:
    input:
        h5=lambda w: completed_file(run_path(w), "run.h5"),
        outcome=LINK + "/outcome.json",
        analysis=R + "/analysis.yaml",
        fingerprint=lambda w: fingerprint_file("analyze"),
    output:
        LINK + "/spectrum.h5",
    log:
        LINK + "/spectrum.log",


use rule classify as branch_classify with:
    input:
        h5=lambda w: completed_file(run_path(w), "run.h5"),
        spectrum=LINK + "/spectrum.h5",
        analysis=R + "/analysis.yaml",
        fingerprint=lambda w: fingerprint_file("analyze"),
    output:
        LINK + "/metrics.json",
    log:
        LINK + "/classify.log",


use rule unresolved as branch_unresolved with:
    input:
        outcome=LINK + "/outcome.json",
        config=LINK + "/config.yaml",
    output:
        LINK + "/unresolved.json",
    log:
        LINK + "/unresolved.log",


use rule provenance as branch_provenance with:
    input:
        outcome=LINK + "/outcome.json",
        h5=lambda w: completed_file(run_path(w), "run.h5", allow_unresolved=True),
        config=LINK + "/config.yaml",
        fingerprint=lambda w: fingerprint_file("chute"),
    output:
        LINK + "/provenance.json",
    log:
        LINK + "/provenance.log",


def chain_links(walls, src, seed):
    return next(c for c in CHAINS if (c[0]["walls"], c[0]["src"], str(c[0]["seed"])) == (walls, src, str(seed)))


# plan.json of one branch: its links. It has no checkpoint among its inputs, so a link added or
# changed reruns it (params), and through it the chain (whose input waits for the simulations).
rule branch_plan:
    output:
        CHAIN + "/plan.json",
    log:
        CHAIN + "/plan.log",
    params:
        links=lambda w: json.dumps(chain_links(w.walls, w.src, w.seed), sort_keys=True),
    script:
        "../scripts/branch_jobs.py"


# chain.json of one branch: each link's record (metrics.json, unresolved.json, or outcome.json of
# a link that could not start). One job per branch, so that the branches are followed side by side.
rule branch_chain:
    input:
        plan=CHAIN + "/plan.json",
        outcomes=lambda w: [l["dir"] + "/outcome.json" for l in chain_links(w.walls, w.src, w.seed)],
        provenance=lambda w: [l["dir"] + "/provenance.json" for l in chain_links(w.walls, w.src, w.seed)],
        results=lambda w: [result_file(l["dir"]) for l in chain_links(w.walls, w.src, w.seed)],
    output:
        CHAIN + "/chain.json",
    log:
        CHAIN + "/chain.log",
    params:
        links=lambda w: chain_links(w.walls, w.src, w.seed),
    script:
        "../scripts/branch_jobs.py"


# tables/branches.csv: one row per link of every branch (workflows/chutewave_workflow/branches.py).
rule branches_table:
    input:
        chains=[f"{R}/branches/{c[0]['walls']}/from{c[0]['src']}/seed{c[0]['seed']}/chain.json" for c in CHAINS],
    output:
        R + "/tables/branches.csv",
    log:
        R + "/logs/branches_table.log",
    params:
        d=config["run"]["particles"]["diameter"],
    script:
        "../scripts/branch_jobs.py"


# tables/branch_summary.csv: per branch phi_min as an interval (the first link decided accelerated, the
# lowest state decided held] and phi_cr (the weighted Hopf fit over the wave links of the branches with
# its walls and from, pooled where their seeds agree), beside the cold-release band and the paper's
# 0.47 < phi < 0.53 (workflows/scripts/branch_summary.py).
rule branch_summary:
    input:
        branches=R + "/tables/branches.csv",
        regimes=R + "/tables/regimes.csv",
        code=codedeps.code_closure("branch_summary.py"),
    output:
        R + "/tables/branch_summary.csv",
    log:
        R + "/logs/branch_summary.log",
    params:
        d=config["run"]["particles"]["diameter"],
    script:
        "../scripts/branch_summary.py"
