"""What a figure shows of the grid: the grid value nearest its target, and fig4's times."""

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
