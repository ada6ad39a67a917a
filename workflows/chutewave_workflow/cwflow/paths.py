"""Names and paths of runs: the run directory, its solid-fraction and walls-label parts, and the
grammar of a walls label (the pair code and one segment per wall axis)."""

import re

from chutewave_workflow import wallgrammar

from .errors import StudyError

SIDES = ("lo", "hi")
WALL_KEYS = wallgrammar.KEYS  # the label's order too
# A run's walls label: the pair code of grid.walls, then one segment per wall axis of the grid,
# _<side>.<key><value> with numbers as %g, sides lo before hi and keys in WALL_KEYS order
# (whatever order the grid lists them in), e.g. FR-BS_hi.friction0.5_hi.spacing0.003.
WALLS_LABEL_PATTERN = (r"[A-Z]+-[A-Z]+(?:_(?:lo|hi)\.(?:" + "|".join(WALL_KEYS) + r")[A-Za-z0-9.+-]+)*")
_SEGMENT = re.compile(r"_(lo|hi)\.(" + "|".join(WALL_KEYS) + r")([A-Za-z0-9.+-]+)")


def phi_dir(phi: float) -> str:
    """Directory name of a solid fraction: docs/design.md §5 uses two decimals."""
    return f"phi{float(phi):.2f}"


def run_dir(study: str, walls: str, phi: float, seed: int) -> str:
    return f"results/{study}/runs/{walls}/{phi_dir(phi)}/seed{int(seed)}"


def runs_walls_pattern(runs) -> str:
    """A regex for the `walls` wildcard of a grid run's path runs/{walls}/phi{phi}/seed{seed} that
    matches the run directories of `runs` ((walls label, phi with 2 decimals, seed)) only: each
    walls label, looking ahead to its own phi and seed. Empty for no runs."""
    return "|".join(f"{re.escape(w)}(?=/phi{re.escape(phi)}/seed{int(seed)}/)" for w, phi, seed in sorted(set(runs)))


def run_label(walls: str, phi, seed) -> str:
    return f"walls={walls} phi={float(phi):.2f} seed={int(seed)}"


def axis_name(side: str, key: str) -> str:
    return f"wall_{side}.{key}"


def fmt_value(v) -> str:
    """A wall parameter as it appears in a label and in grid.exclude matching: numbers %g."""
    return v if isinstance(v, str) else f"{float(v):g}"


def walls_label(pair: str, axes: dict) -> str:
    """The run-directory label of a wall design: pair code + one segment per axis value.
    `axes` maps (side, key) to a value."""
    return pair + "".join(f"_{side}.{key}{fmt_value(axes[(side, key)])}"
                          for side in SIDES for key in WALL_KEYS if (side, key) in axes)


def parse_walls_label(label: str) -> tuple[str, list[tuple[str, str, str]]]:
    """(pair, [(side, key, value as written)]) of a walls label; StudyError if it is not one."""
    if not re.fullmatch(WALLS_LABEL_PATTERN, label):
        raise StudyError(f"walls label {label!r} is not of the form LO-HI[_<lo|hi>.<key><value>...]")
    pair = re.match(r"[A-Z]+-[A-Z]+", label).group(0)
    return pair, [m.groups() for m in _SEGMENT.finditer(label, len(pair))]
