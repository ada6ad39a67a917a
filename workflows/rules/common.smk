# Names shared by the rules: the study's grid, run paths, binaries and their sources.
import os

try:
    cwflow.check_grid(config)
except cwflow.StudyError as e:
    raise WorkflowError(f"study config: {e}")

STUDY = config["study"]
R = f"results/{STUDY}"
RUNS = cwflow.grid_runs(config)
# A dry run (snakemake -n) shows the design before the job list: walls x phi, the seeds of each cell.
# Snakemake 7.21 tells the Snakefile nothing of -n, so its command line is read.
if {"-n", "--dry-run", "--dryrun"} & set(sys.argv) or any(a.startswith("-") and not a.startswith("--") and "n" in a[1:] and a[1:].isalpha() for a in sys.argv[1:]):
    print(cwflow.plan_table(config), file=sys.stderr)
# Wall designs of the grid (walls label -> lo/hi wall, parameters, readable labels), in grid order.
DESIGNS = cwflow.wall_designs(config)
RUN = R + "/runs/{walls}/phi{phi}/seed{seed}"
CHUTE = "build/bin/chute"
ANALYZE = "build/bin/chute-analyze"
CONFIGFILES = cwflow.study_configfiles(workflow)


wildcard_constraints:
    walls=cwflow.WALLS_LABEL_PATTERN,
    phi=r"[0-9]+\.[0-9]{2}",
    seed="[0-9]+",


def run_files(name, runs=None):
    """One path per run of the grid (or of the given runs)."""
    return [f"{R}/runs/{w}/phi{p}/seed{s}/{name}" for w, p, s in (RUNS if runs is None else runs)]


def _sources(top, exclude=()):
    """Source files under top (C++ and CMake), skipping excluded directories and editor files."""
    out = []
    for d, subdirs, files in os.walk(top):
        subdirs[:] = sorted(s for s in subdirs if os.path.join(d, s) not in exclude and not s.startswith("."))
        out += [os.path.join(d, f) for f in sorted(files) if f.endswith((".cpp", ".hpp", ".h", ".cc", ".txt", ".cmake"))]
    return out


# chute: the whole engine but the analysis library; chute-analyze: analysis and common only,
# so that an analysis change rebuilds chute-analyze and never chute (design §4).
CMAKE_TOP = ["CMakeLists.txt", "engine/CMakeLists.txt"]
CHUTE_SOURCES = CMAKE_TOP + _sources("engine", exclude={"engine/analysis"})
ANALYZE_SOURCES = CMAKE_TOP + _sources("engine/analysis") + _sources("engine/common")
CHUTE_SOURCES = sorted(set(CHUTE_SOURCES))
ANALYZE_SOURCES = sorted(set(ANALYZE_SOURCES))

FIG = R + "/figures"
FIGURE_NAMES = ["fig2_regime_map", "fig3_zcom", "fig4_snapshots", "fig5_scaled_frequency", "fig6_wall_temperature",
                "fig7_wall_ratio", "fig8_hopf", "fig9_engagement"]
FIGURES = [f"{FIG}/{n}.{ext}" for n in FIGURE_NAMES for ext in ("png", "pdf")]
TABLES = [f"{R}/tables/regimes.csv", f"{R}/tables/frequencies.csv", f"{R}/tables/wall_design.csv"]
REPORT = f"reports/{STUDY}/index.html"
ARCHIVE = [f"reports/{STUDY}/ro-crate-metadata.json", f"reports/{STUDY}/SHA256SUMS", f"reports/{STUDY}.tar.gz"]


def grid_phis():
    return sorted({p for _, p, _ in RUNS}, key=float)


def runs_of(walls=None, phi=None):
    return [r for r in RUNS if (walls is None or r[0] == walls) and (phi is None or r[1] == phi)]


def pick_phi(target):
    """The grid phi nearest a figure's target, as its directory string."""
    return cwflow.nearest(grid_phis(), target)


def design_of(walls):
    """A figure's wall choice as a walls label of the grid: the label itself, or for a bare pair
    code (figures.fig4_walls: FR-BS) the first design of that pair; None if the grid has neither."""
    if walls in DESIGNS:
        return walls
    return next((label for label, d in DESIGNS.items() if d["pair"] == walls), None)


def pick_run(walls, target):
    """The run a one-run figure shows for a wall configuration: the phi nearest the target
    among that configuration's runs (grid.exclude may leave some out), its first seed."""
    runs = runs_of(walls)
    if not runs:
        return None
    phi = cwflow.nearest({p for _, p, _ in runs}, target)
    return runs_of(walls, phi)[0]


def one_run_files(name, walls_list, target):
    return [f"{R}/runs/{w}/phi{p}/seed{s}/{name}" for w, p, s in filter(None, (pick_run(w, target) for w in walls_list))]
