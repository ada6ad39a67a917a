# Names shared by the rules: the study's grid, run paths, binaries and their sources.
import os
import re

from chutewave_workflow import branches as branch_chain
from chutewave_workflow import build_sources
from chutewave_workflow import outcome as outcomes
from snakemake.exceptions import IncompleteCheckpointException
from snakemake.io import checkpoint_target

# The study checked once (cwflow.Study); the rules read its runs, designs and run configs.
try:
    CHECKED_STUDY = cwflow.Study(config)
except cwflow.StudyError as e:
    raise WorkflowError(f"study config: {e}")

STUDY = config["study"]
R = f"results/{STUDY}"
RUNS = CHECKED_STUDY.runs
# A dry run (snakemake -n) shows the design before the job list: walls x phi, the seeds of each cell.
# Snakemake 7.21 tells the Snakefile nothing of -n, so its command line is read.
if {"-n", "--dry-run", "--dryrun"} & set(sys.argv) or any(a.startswith("-") and not a.startswith("--") and "n" in a[1:] and a[1:].isalpha() for a in sys.argv[1:]):
    print(cwflow.plan_table(CHECKED_STUDY), file=sys.stderr)
# Wall designs of the grid (walls label -> lo/hi wall, parameters, readable labels), in grid order.
DESIGNS = CHECKED_STUDY.designs
RUN = R + "/runs/{walls}/phi{phi}/seed{seed}"
CHUTE = "build/bin/chute"
ANALYZE = "build/bin/chute-analyze"
CONFIGFILES = cwflow.study_configfiles(workflow)
# Continuation branches (workflows/rules/branches.smk) and their tables: tables/branches.csv (per
# link) and tables/branch_summary.csv (per branch: phi_min, phi_cr); none without branches.
try:
    CHAINS = branch_chain.chains(CHECKED_STUDY)
except cwflow.StudyError as e:
    raise WorkflowError(f"study config: {e}")
BRANCH_TABLES = [R + "/tables/branches.csv", R + "/tables/branch_summary.csv"] if CHAINS else []
# What each binary computes on its reference set (issue 29, workflows/scripts/fingerprint.py): the
# simulations depend on FINGERPRINT["chute"], the analysis jobs on FINGERPRINT["analyze"], never
# on the binaries. Shared by every study, and outside build/, so that a fresh build keeps them.
FINGERPRINT_TOOL = os.path.join(workflow.basedir, "workflows", "scripts", "fingerprint.py")
# beside the Snakefile, as the scripts are, so that a study run from another directory finds them
FINGERPRINT_SETS = {t: os.path.join(workflow.basedir, "workflows", "fingerprint", t) for t in ("chute", "analyze")}
FINGERPRINT = {"chute": "results/fingerprints/chute.json", "analyze": "results/fingerprints/chute-analyze.json"}
FINGERPRINT_CHECK = {t: f"build/fingerprint/{t}.check.json" for t in FINGERPRINT}


wildcard_constraints:
    walls=cwflow.WALLS_LABEL_PATTERN,
    phi=r"[0-9]+\.[0-9]{2}",
    seed="[0-9]+",


def run_files(name, runs=None):
    """One path per run of the grid (or of the given runs)."""
    return [f"{R}/runs/{w}/phi{p}/seed{s}/{name}" for w, p, s in (RUNS if runs is None else runs)]


# Each binary's sources (chutewave_workflow/build_sources.py): chute's are the whole engine but the
# files only chute-analyze compiles (chute links the classifier: its settle test judges windows
# with it); chute-analyze's are engine/analysis and engine/common.
CHUTE_SOURCES = build_sources.chute_sources()
ANALYZE_SOURCES = build_sources.analyze_sources()

FIG = R + "/figures"
FIGURE_NAMES = ["fig2_regime_map", "fig3_zcom", "fig4_snapshots", "fig5_scaled_frequency", "fig6_wall_temperature",
                "fig7_wall_ratio", "fig8_hopf", "fig9_engagement",
                "fig10_kymograph", "fig11_bifurcation", "fig12_animation"]
FIGURES = [f"{FIG}/{n}.{ext}" for n in FIGURE_NAMES for ext in ("png", "pdf")]
# animations beside their figure's still (fig12): the report embeds them, the archive holds them
ANIMATIONS = [f"{FIG}/fig12_animation.gif"]
TABLES = [f"{R}/tables/regimes.csv", f"{R}/tables/frequencies.csv", f"{R}/tables/wall_design.csv", f"{R}/tables/readings.csv"]
REPORT = f"reports/{STUDY}/index.html"
ARCHIVE = [f"reports/{STUDY}/ro-crate-metadata.json", f"reports/{STUDY}/SHA256SUMS", f"reports/{STUDY}.tar.gz"]


def fingerprint_file(tool):
    """The fingerprint file of a binary ("chute" or "analyze"), once its check has run. The check
    is a checkpoint whose output is its record, not the fingerprint. While the check is pending,
    a job asking for the fingerprint waits for the record, marked ancient (and as a checkpoint
    target, as Snakemake marks its own placeholders, so the input-set trigger skips it; without
    both marks Snakemake 7.21 would
    otherwise plan the job, and all after it, because the check runs (and a job planned behind a
    checkpoint keeps its placeholder inputs and can run with them). Once the check has run, the
    job is evaluated again against the fingerprint file, which no rule outputs and which keeps
    its time stamp while the numbers stay the same: a rebuilt binary that computes the same
    numbers reruns nothing, one that computes other numbers reruns every job that asks."""
    try:
        (checkpoints.fingerprint_chute if tool == "chute" else checkpoints.fingerprint_analyze).get()
    except IncompleteCheckpointException:
        # checkpoint_target: as Snakemake's own placeholder, exempt from the input-set trigger
        return ancient(checkpoint_target(FINGERPRINT_CHECK[tool]))
    path = FINGERPRINT[tool]
    if not os.path.exists(path):
        raise WorkflowError(f"{path} is missing although {FINGERPRINT_CHECK[tool]} says the fingerprint was "
                            f"checked; delete {FINGERPRINT_CHECK[tool]} to compute it again")
    return path


# ---- outcomes (issue 21, item 6) -----------------------------------------------------------
# A simulation ends as `completed` (run.h5) or `unresolved` (the engine's numerical guard
# stopped it; no run.h5). simulate and branch_simulate are checkpoints whose output,
# outcome.json, says which; the rules that read run.h5 or metrics.json ask for them through
# these functions, so that an unresolved run gives unresolved.json in their place.
OUTCOME_TOOL = os.path.join(workflow.basedir, "workflows", "scripts", "outcome.py")
BRANCH_DIR_PATTERN = re.compile(re.escape(R) + r"/branches/([^/]+)/from([0-9.]+)/seed([0-9]+)/phi([0-9.]+)$")


def run_path(w):
    """The run directory of a job's wildcards: a grid run, or a branch link (it has src)."""
    if "src" in w.keys():
        return f"{R}/branches/{w.walls}/from{w.src}/seed{w.seed}/phi{w.phi}"
    return f"{R}/runs/{w.walls}/phi{w.phi}/seed{w.seed}"


def run_outcome(rundir):
    """completed or unresolved, once the simulation of this run directory has run (the checkpoint
    makes Snakemake run it first)."""
    m = BRANCH_DIR_PATTERN.match(rundir)
    if m:
        job = checkpoints.branch_simulate.get(walls=m.group(1), src=m.group(2), seed=m.group(3), phi=m.group(4))
    else:
        walls, phi, seed = rundir[len(R) + len("/runs/"):].split("/")
        job = checkpoints.simulate.get(walls=walls, phi=phi[len("phi"):], seed=seed[len("seed"):])
    path = job.output.outcome
    try:
        return outcomes.read(path)["outcome"]
    except (OSError, ValueError) as e:
        raise WorkflowError(f"{path}: {e}; delete it to run that simulation again")


def completed_file(rundir, name, allow_unresolved=False):
    """rundir/name of a completed run; [] for an unresolved one where allowed, else an error
    naming the run (an unresolved run has no run.h5, spectrum or metrics)."""
    state = run_outcome(rundir)
    if state == "completed":
        path = f"{rundir}/{name}"
        if name == "run.h5" and not os.path.exists(path):
            raise WorkflowError(f"{path} is missing although {rundir}/outcome.json says the run completed; "
                                f"delete {rundir}/outcome.json to run that simulation again")
        return path
    if allow_unresolved:
        return []
    raise WorkflowError(f"{rundir} is {state} (see its outcome.json): it has no {name}")


def result_file(rundir):
    """The record the tables read for a run: metrics.json, unresolved.json, or for a branch link
    that could not start (its source unresolved) its outcome.json."""
    return {"completed": f"{rundir}/metrics.json", "unresolved": f"{rundir}/unresolved.json"}.get(
        run_outcome(rundir), f"{rundir}/outcome.json")


def grid_dirs(runs=None):
    return [f"{R}/runs/{w}/phi{p}/seed{s}" for w, p, s in (RUNS if runs is None else runs)]


def completed_runs(runs):
    """The runs among `runs` that completed (the others are unresolved)."""
    return [r for r, d in zip(runs, grid_dirs(runs)) if run_outcome(d) == "completed"]


def completed_runs_on_disk(runs):
    """completed_runs for a rule's params, which Snakemake evaluates again once the checkpoints its
    input waits for are done: reads outcome.json where it exists, and never waits."""
    out = []
    for r, d in zip(runs, grid_dirs(runs)):
        try:
            if outcomes.read(f"{d}/outcome.json")["outcome"] == "completed":
                out.append(r)
        except (OSError, ValueError):
            pass
    return out
