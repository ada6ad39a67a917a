"""What a figure shows of the grid: the wall designs and runs each figure rule draws, the grid value
nearest a figure's target, and fig4's times. The functions read plain data: the runs as (walls
label, phi directory string, seed) tuples in grid order (Study.runs), the wall designs as
label -> design (Study.designs) and the study's `figures:` section; figure_choice gathers every
figure's choice of one Study into a FigureChoice, which workflows/rules/figures.smk reads."""

from dataclasses import dataclass

from .errors import StudyError


def nearest(values, target: float):
    """The grid value nearest the target (figures pick their run this way)."""
    values = list(values)
    if not values:
        raise StudyError("empty list")
    return min(values, key=lambda v: (abs(float(v) - float(target)), float(v)))


def scaled_times(times_paper, t_end: float, paper_t_end: float) -> list[float]:
    """docs/design.md §5: fig4's paper times scaled to the study's t_end."""
    return [float(t) * float(t_end) / float(paper_t_end) for t in times_paper]


def fig4_times(times_paper, t_end: float, paper_t_end: float) -> list[float]:
    """fig4's times: the paper's own when the run lasts past the last of them (a run as long
    as the paper's decay shows the same moments), else scaled to the run's t_end."""
    if float(t_end) >= max(float(t) for t in times_paper):
        return [float(t) for t in times_paper]
    return scaled_times(times_paper, t_end, paper_t_end)


def runs_of(runs, walls=None, phi=None) -> list[tuple]:
    """The runs of one walls label and/or one phi (its directory string), in grid order; None
    matches any."""
    return [r for r in runs if (walls is None or r[0] == walls) and (phi is None or r[1] == phi)]


def grid_phis(runs) -> list[str]:
    """Every phi of the runs, as its directory string, in ascending order."""
    return sorted({p for _, p, _ in runs}, key=float)


def design_of(designs, walls) -> str | None:
    """A figure's wall choice as a walls label of the grid: the label itself, or for a bare pair
    code (figures.fig4_walls: FR-BS) the first design of that pair; None if the grid has neither."""
    if walls in designs:
        return walls
    return next((label for label, d in designs.items() if d["pair"] == walls), None)


def wall_choice(designs, walls) -> str:
    """design_of, or the choice as written where the grid has neither (its figure then finds no run)."""
    return design_of(designs, walls) or walls


def pick_run(runs, walls, target) -> tuple | None:
    """The run a one-run figure shows for a wall configuration: the phi nearest the target
    among that configuration's runs (grid.exclude may leave some out), its first seed; None
    where the configuration has no run."""
    own = runs_of(runs, walls)
    if not own:
        return None
    phi = nearest({p for _, p, _ in own}, target)
    return runs_of(own, walls, phi)[0]


def seed_runs(runs, walls, target) -> list[tuple]:
    """Every seed of one wall configuration at the phi pick_run chooses; [] where it has no run."""
    run = pick_run(runs, walls, target)
    return runs_of(runs, walls, run[1]) if run else []


def fig5_walls(designs, choice) -> list[str]:
    """fig5's wall configurations: those of figures.fig5_walls the grid has (design_of), in its
    order; the list as written where the grid has none of them."""
    return [w for w in (design_of(designs, x) for x in choice) if w] or choice


def fig6_walls(designs, choice):
    """fig6's wall choice (figures.fig6_walls): one walls label (wall_choice), or a list of them,
    one panel each."""
    if isinstance(choice, str):
        return wall_choice(designs, choice)
    return [wall_choice(designs, w) for w in choice]


def fig6_runs(runs, walls, target) -> list[tuple]:
    """The runs fig6 draws: every seed of its wall configuration at the phi nearest the target
    (seed_runs), or of each of a list of them in the list's order."""
    if isinstance(walls, str):
        return seed_runs(runs, walls, target)
    return [r for w in walls for r in seed_runs(runs, w, target)]


@dataclass(frozen=True)
class FigureChoice:
    """Every figure rule's choice of wall designs and runs (figure_choice). fig10 and fig12 show
    fig3's oscillating run, so they read fig3_runs and fig3_walls too."""

    walls: list          # every wall design, in grid order (fig2, fig9)
    labels: list         # each design's short label, in the same order
    phis: list           # every phi of the grid (fig2)
    fig3_runs: list      # every run of each design: fig3 picks from their metrics.json
    fig3_walls: list     # the designs with a run
    fig4_walls: str
    fig4_runs: list      # fig4's run (pick_run at figures.fig4_phi), or none
    fig4_t_end: float    # that run's t_end, else the study's run.time.t_end
    fig4_times: list
    fig5_walls: list
    fig6_walls: object   # a walls label, or a list of them
    fig6_runs: list


def figure_choice(study) -> FigureChoice:
    """Every figure's choice for a Study (its runs, designs, run settings and `figures:` section)."""
    runs, designs, cfg = study.runs, study.designs, study.config["figures"]
    walls = list(designs)
    fig4_w = wall_choice(designs, cfg["fig4_walls"])
    fig4_run = pick_run(runs, fig4_w, cfg["fig4_phi"])
    t_end = (study.run_settings(*fig4_run) if fig4_run else study.config["run"])["time"]["t_end"]
    fig6_w = fig6_walls(designs, cfg["fig6_walls"])
    return FigureChoice(
        walls=walls,
        labels=[designs[w]["short"] for w in walls],
        phis=grid_phis(runs),
        fig3_runs=[r for w in walls for r in runs_of(runs, w)],
        fig3_walls=[w for w in walls if runs_of(runs, w)],
        fig4_walls=fig4_w,
        fig4_runs=[fig4_run] if fig4_run else [],
        fig4_t_end=t_end,
        fig4_times=fig4_times(cfg["fig4_times_paper"], t_end, cfg["paper_t_end"]),
        fig5_walls=fig5_walls(designs, cfg["fig5_walls"]),
        fig6_walls=fig6_w,
        fig6_runs=fig6_runs(runs, fig6_w, cfg["fig6_phi"]),
    )
