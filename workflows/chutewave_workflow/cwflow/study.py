"""A study config checked once: its wall kinds, grid, overrides and every wall design. A Study then
serves its runs, wall designs, run settings and run configs without checking again, so that a
workflow reading many runs' configs checks the study once."""

from .errors import StudyError
from .grid import check_sub_grid, expand_grid, sub_grids
from .paths import parse_walls_label, walls_label
from .runconfig import check_overrides, run_config, run_settings, with_analysis
from .walls import check_mapping, design


class Study:
    """A study config (schema defaults filled) with everything derived from it that the rules read.
    Construction checks it and raises StudyError naming the key; afterwards nothing is checked
    again. Treat the config as read-only once given."""

    def __init__(self, config: dict):
        self.config = config
        kinds = config["wall_kinds"]
        for code, kind in kinds.items():
            if isinstance(kind, dict):
                check_mapping(f"wall_kinds.{code}", kind)
        if isinstance(config["grid"], list) and not config["grid"]:
            raise StudyError("grid: an empty list of sub-grids plans no run")
        for where, grid in sub_grids(config["grid"]):
            check_sub_grid(where, grid, kinds)
        check_overrides(config)
        points = expand_grid(config["grid"])
        # every wall of every design resolves and is valid: the designs are built here, once
        self.designs: dict = {}
        for w, a, _, _ in points:
            label = walls_label(w, a)
            if label not in self.designs:
                self.designs[label] = design(config, w, a)
        # every run of the grid as (walls label, phi string with 2 decimals, seed), in grid order
        self.runs: list[tuple[str, str, int]] = [(walls_label(w, a), p, s) for w, a, p, s in points]

    @property
    def name(self) -> str:
        return self.config["study"]

    def design(self, walls: str) -> dict:
        """The design of one walls label of the grid (a bare pair of known codes also works)."""
        if walls in self.designs:
            return self.designs[walls]
        pair, segments = parse_walls_label(walls)
        if not segments and all(c in self.config["wall_kinds"] for c in pair.split("-")):
            return design(self.config, pair, {})
        raise StudyError(f"walls {walls!r} is not a wall design of this study's grid (designs: {', '.join(self.designs)})")

    def walls_kinds(self, walls: str) -> tuple:
        """walls.lo and walls.hi of a run's config for one walls label."""
        d = self.design(walls)
        return d["lo"]["spec"], d["hi"]["spec"]

    def run_settings(self, walls: str, phi, seed) -> dict:
        """The run settings of one run: the study's run: with its matching overrides."""
        return run_settings(self.config, walls, phi, seed)

    def long_runs(self) -> list[tuple[str, str, int]]:
        """The grid runs that simulate longer than the study's run: (an override's t_end or
        settle.max above the study's), in grid order: with 2 jobs at a time, one that starts last
        runs alone at the study's end."""
        def length(run: dict) -> float:
            time = run.get("time", {})
            return max(float(time.get("t_end", 0.0)), float(time.get("settle", {}).get("max", 0.0)))

        base = length(self.config["run"])
        return [r for r in self.runs if length(self.run_settings(*r)) > base]

    def run_config(self, walls: str, phi: float, seed: int) -> dict:
        """The config.yaml of one run (docs/design.md §2)."""
        lo, hi = self.walls_kinds(walls)
        return with_analysis(run_config(self.run_settings(walls, phi, seed), lo, hi, phi, seed),
                             self.config.get("analysis", {}))


def as_study(study) -> Study:
    """A Study as it is, a config checked into one (for callers that hold a config only)."""
    return study if isinstance(study, Study) else Study(study)


# One-shot forms for a caller that holds a config (tests, tools): each checks the study once.
def check_grid(config: dict) -> None:
    """StudyError naming the key where the study cannot be expanded into runs."""
    Study(config)


def grid_runs(study) -> list[tuple[str, str, int]]:
    return as_study(study).runs


def wall_designs(study) -> dict:
    """Every wall design of the grid, label -> design (walls.design), in grid order."""
    return as_study(study).designs


def wall_design(study, walls: str) -> dict:
    return as_study(study).design(walls)


def make_run_config(study, walls: str, phi: float, seed: int) -> dict:
    return as_study(study).run_config(walls, phi, seed)
