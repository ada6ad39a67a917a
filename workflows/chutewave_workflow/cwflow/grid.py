"""The grid grammar: a study's grid (or list of sub-grids) of walls, phi, seeds and wall axes, less
grid.exclude, expanded into grid points; and the checks of each (sub-)grid on its own. The checks
that need the wall kinds' designs or the overrides are the Study's (study.py)."""

import itertools
import re

from .errors import StudyError
from .paths import SIDES, WALL_KEYS, axis_name, fmt_value, walls_label
from chutewave_workflow import wallgrammar

GRID_KEYS = ("walls", "phi", "seeds", "exclude")


def wall_axes(grid: dict) -> list[tuple[str, str, list]]:
    """The grid's wall axes as (side, key, values), in label order. Keys that are not of the
    form wall_<side>.<key> are left to check_axes."""
    found = {}
    for name, values in grid.items():
        m = re.fullmatch(r"wall_(lo|hi)\.(" + "|".join(WALL_KEYS) + ")", name)
        if m:
            found[(m.group(1), m.group(2))] = list(values)
    return [(side, key, found[(side, key)]) for side in SIDES for key in WALL_KEYS if (side, key) in found]


def sub_grids(grid) -> list[tuple[str, dict]]:
    """The grid's sub-grids as (name in messages, mapping): a mapping grid is one, named 'grid';
    a list of sub-grids gives grid[0], grid[1], ..."""
    if isinstance(grid, dict):
        return [("grid", grid)]
    return [(f"grid[{i}]", g) for i, g in enumerate(grid)]


def _expand_one(grid: dict) -> list[tuple[str, dict, str, int]]:
    axes = wall_axes(grid)
    combos = [dict(zip([(s, k) for s, k, _ in axes], vals)) for vals in itertools.product(*[v for _, _, v in axes])]
    return [(w, a, f"{float(p):.2f}", int(s)) for w in grid["walls"] for a in combos for p in grid["phi"]
            for s in grid["seeds"] if not any(excluded(x, w, p, s, a) for x in grid.get("exclude", []))]


def expand_grid(grid) -> list[tuple[str, dict, str, int]]:
    """Every grid point as (pair, {(side, key): value}, phi string with 2 decimals, seed), less
    each (sub-)grid's exclude. One grid keeps its order (walls, wall axes, phi, seeds); a list of
    sub-grids gives their union, a point listed twice once, ordered by wall design (first
    appearance), phi and seed. Needs the grid only."""
    if isinstance(grid, dict):
        return _expand_one(grid)
    points, rank = {}, {}
    for _, g in sub_grids(grid):
        for w, a, p, s in _expand_one(g):
            label = walls_label(w, a)
            rank.setdefault(label, len(rank))
            points.setdefault((label, p, s), (w, a, p, s))
    return [points[k] for k in sorted(points, key=lambda k: (rank[k[0]], float(k[1]), k[2]))]


def grid_values(grid, key: str) -> list:
    """The values of walls, phi or seeds over every sub-grid, each once, in order of appearance."""
    out = []
    for _, g in sub_grids(grid):
        out += [v for v in g[key] if v not in out]
    return out


def excluded(rule: dict, walls: str, phi, seed, axes: dict | None = None) -> bool:
    """Whether one grid.exclude entry (walls, phi, seed, wall_<side>.<key>; each optional)
    matches this run. `walls` is the pair code of grid.walls; wall axis values compare as %g
    (as in the label), and an entry naming an axis value never matches a run without it."""
    axes = axes or {}
    for name, value in rule.items():
        m = re.fullmatch(r"wall_(lo|hi)\.(\w+)", name)
        if m and (m.group(1), m.group(2)) not in axes:
            return False
        if m and fmt_value(axes[(m.group(1), m.group(2))]) != fmt_value(value):
            return False
    return (rule.get("walls", walls) == walls and f"{float(rule.get('phi', phi)):.2f}" == f"{float(phi):.2f}"
            and int(rule.get("seed", seed)) == int(seed))


def check_value(where: str, key: str, v) -> None:
    """One wall key's value against the engine's grammar; StudyError naming `where` otherwise."""
    error = wallgrammar.value_error(key, v)
    if error:
        raise StudyError(f"{where}: {error}")


def check_axes(grid: dict, where: str = "grid") -> None:
    """Keys of a (sub-)grid beyond walls, phi, seeds and exclude must be wall axes with valid values."""
    for name, values in grid.items():
        if name in GRID_KEYS:
            continue
        m = re.fullmatch(r"wall_([^.]*)\.(.*)", name)
        if not m:
            raise StudyError(f"{where}.{name}: not a grid key (valid: {', '.join(GRID_KEYS)}, "
                             f"wall_lo.<key>, wall_hi.<key> with key one of {', '.join(WALL_KEYS)})")
        side, key = m.groups()
        if side not in SIDES:
            raise StudyError(f"{where}.{name}: wall side {side!r} is not lo or hi")
        if key not in WALL_KEYS:
            raise StudyError(f"{where}.{name}: wall key {key!r} is not one of {', '.join(WALL_KEYS)}")
        if not isinstance(values, list) or not values:
            raise StudyError(f"{where}.{name}: must be a non-empty list of values, not {values!r}")
        for v in values:
            check_value(f"{where}.{name}", key, v)
        names = [fmt_value(v) for v in values]
        if len(set(names)) != len(names):
            raise StudyError(f"{where}.{name}: values {values} collide as %g (run directory labels)")


def check_match(where: str, entry: dict, grid, name: str = "grid") -> None:
    """The walls and phi an exclude or overrides entry matches must be in the (sub-)grid it
    applies to (`name` in messages); for a list of sub-grids, in one of them."""
    walls, phis = grid_values(grid, "walls"), grid_values(grid, "phi")
    of = f"{name}.%s" if isinstance(grid, dict) else "any sub-grid's %s"
    if "walls" in entry and entry["walls"] not in walls:
        raise StudyError(f"{where}: walls {entry['walls']!r} is not in {of % 'walls'} {walls}")
    if "phi" in entry and f"{float(entry['phi']):.2f}" not in {f"{float(p):.2f}" for p in phis}:
        raise StudyError(f"{where}: phi {entry['phi']} is not in {of % 'phi'} {phis}")


def check_sub_grid(where: str, grid: dict, kinds: dict) -> None:
    """One grid or sub-grid (`where` names it: grid, grid[1]) against the study's wall kinds."""
    for w in grid["walls"]:
        lo, _, hi = w.partition("-")
        for code in (lo, hi):
            if code not in kinds:
                raise StudyError(
                    f"{where}.walls: wall code {code!r} in {w!r} is not in wall_kinds "
                    f"(known: {', '.join(sorted(kinds))})"
                )
    names = [f"{float(p):.2f}" for p in grid["phi"]]
    if len(set(names)) != len(names):
        raise StudyError(f"{where}.phi: values {grid['phi']} collide at 2 decimals (run directories phi<x.xx>)")
    check_axes(grid, where)
    axes = {(s, k): v for s, k, v in wall_axes(grid)}
    for x in grid.get("exclude", []):
        check_match(f"{where}.exclude", x, grid, where)
        for name, value in x.items():
            if name in ("walls", "phi", "seed"):
                continue
            m = re.fullmatch(r"wall_(lo|hi)\.(\w+)", name)
            if not m or (m.group(1), m.group(2)) not in axes:
                raise StudyError(f"{where}.exclude: {name!r} is not a wall axis of {'the grid' if where == 'grid' else where} "
                                 f"(axes: {', '.join(axis_name(s, k) for s, k in axes) or 'none'})")
            if fmt_value(value) not in {fmt_value(v) for v in axes[(m.group(1), m.group(2))]}:
                raise StudyError(f"{where}.exclude: {name} {value!r} is not in {where}.{name} {axes[(m.group(1), m.group(2))]}")


def grid_points(grid) -> list[tuple[str, str, int]]:
    """Every run of a grid as (walls label, phi string with 2 decimals, seed), in grid order;
    unchecked (Study.runs is the checked one)."""
    return [(walls_label(w, a), p, s) for w, a, p, s in expand_grid(grid)]
