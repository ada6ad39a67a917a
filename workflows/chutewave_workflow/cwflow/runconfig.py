"""Run configs: a run's settings (the study's run: with every matching overrides entry merged in)
and its config.yaml (docs/design.md §2: those settings plus the grid's walls, phi and seed); the checks of
overrides and of any mapping of run settings (a branch's run: too)."""

import copy

from .errors import StudyError
from .grid import check_match, excluded
from .paths import parse_walls_label


def merge(base: dict, over: dict) -> dict:
    """base with over's leaves written in (mappings merge key by key, anything else replaces)."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


# Run settings that have no default, so config["run"] lacks them unless the study sets them:
# an override or a branch may still add them.
OPTIONAL_RUN_KEYS = {"time": {"settle": {"window": None, "max": None, "precision": None}}}


def check_run_keys(where: str, over, known) -> None:
    """Every key of an override's run section must be a run setting (config["run"] holds them
    all once the schema's defaults are filled, OPTIONAL_RUN_KEYS the others); particles.phi,
    seed and walls come from the grid."""
    if where.endswith(".run") and isinstance(known, dict):
        known = merge(OPTIONAL_RUN_KEYS, known)
    for k, v in over.items():
        if not isinstance(known, dict) or k not in known:
            valid = ", ".join(sorted(known)) if isinstance(known, dict) else "none (a value, not a section)"
            raise StudyError(f"{where}.{k}: not a run setting (valid here: {valid})")
        if isinstance(v, dict):
            check_run_keys(f"{where}.{k}", v, known[k])
        elif isinstance(known[k], dict):
            raise StudyError(f"{where}.{k}: must be a mapping of {', '.join(sorted(known[k]))}, not {v!r}")


def check_overrides(config: dict) -> None:
    """overrides: entries match runs as grid.exclude does, and change only run settings."""
    grid = config["grid"]
    for i, x in enumerate(config.get("overrides", [])):
        where = f"overrides[{i}]"
        check_match(where, x, grid)
        if not x.get("run"):
            raise StudyError(f"{where}: needs a non-empty run: mapping (the settings it changes)")
        check_run_keys(f"{where}.run", x["run"], config["run"])


def run_settings(config: dict, walls: str, phi, seed) -> dict:
    """The run settings of one run: config["run"] with every matching overrides entry merged
    in, in file order (walls matches the pair code of the run's walls label)."""
    pair = parse_walls_label(walls)[0]
    run = copy.deepcopy(config["run"])
    for x in config.get("overrides", []):
        match = {k: v for k, v in x.items() if k in ("walls", "phi", "seed")}
        if excluded(match, pair, phi, seed):
            run = merge(run, x["run"])
    return run


def run_config(run: dict, lo, hi, phi: float, seed: int) -> dict:
    """The config.yaml of one run (docs/design.md §2): its run settings (run_settings) plus the grid
    values: the walls.lo / walls.hi of its design, phi and seed."""
    particles = dict(run.get("particles", {}))
    particles["phi"] = round(float(phi), 2)
    out = {"seed": int(seed), "walls": {"lo": copy.deepcopy(lo), "hi": copy.deepcopy(hi)}}
    for key in ("box",):
        if key in run:
            out[key] = run[key]
    out["particles"] = particles
    for key in ("contact", "bumpy", "gravity", "time", "output"):
        if key in run:
            out[key] = run[key]
    return out


def with_analysis(cfg: dict, analysis: dict) -> dict:
    """A run config with time.settle carries the study's analysis: thresholds, which its settle
    test classifies windows with (the same that chute-analyze reads); one without has none, so
    its config.yaml stays as it was before settle existed."""
    out = dict(cfg)
    out.pop("analysis", None)
    if out.get("time", {}).get("settle"):
        out["analysis"] = copy.deepcopy(analysis)
    return out
