"""Shared helpers of the chutewave workflow: run paths, per-run configs, hashes, atomic writes,
provenance records. Imported by the Snakefile's rules and by the scripts; no defaults live here
(they are in workflows/schemas/study.schema.yaml)."""


import copy
import datetime as _dt
import hashlib
import itertools
import json
import os
import platform
import re
import socket
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import wallgrammar

RUN_FORMAT = "chutewave-run/1"


class StudyError(ValueError):
    """A study config that the schema accepts but that cannot be expanded into runs."""


# ---- names and paths ------------------------------------------------------------------------


def phi_dir(phi: float) -> str:
    """Directory name of a solid fraction: design §5 uses two decimals."""
    return f"phi{float(phi):.2f}"


def run_dir(study: str, walls: str, phi: float, seed: int) -> str:
    return f"results/{study}/runs/{walls}/{phi_dir(phi)}/seed{int(seed)}"


def run_label(walls: str, phi, seed) -> str:
    return f"walls={walls} phi={float(phi):.2f} seed={int(seed)}"


# ---- walls: named kinds, mappings, grid axes --------------------------------------------------
#
# A wall (walls.lo / walls.hi of a run, a value of wall_kinds) is an engine name or a mapping of
# the engine's wall keys; their names, values, defaults and ranges are the engine's wall grammar
# (wallgrammar.py reads it).

SIDES = ("lo", "hi")
WALL_KEYS = wallgrammar.KEYS  # the label's order too
BUMPY_ONLY = wallgrammar.BUMPY_ONLY
GRID_KEYS = ("walls", "phi", "seeds", "exclude")
# A run's walls label: the pair code of grid.walls, then one segment per wall axis of the grid,
# _<side>.<key><value> with numbers as %g, sides lo before hi and keys in WALL_KEYS order
# (whatever order the grid lists them in), e.g. FR-BS_hi.friction0.5_hi.spacing0.003.
WALLS_LABEL_PATTERN = (r"[A-Z]+-[A-Z]+(?:_(?:lo|hi)\.(?:" + "|".join(WALL_KEYS) + r")[A-Za-z0-9.+-]+)*")
_SEGMENT = re.compile(r"_(lo|hi)\.(" + "|".join(WALL_KEYS) + r")([A-Za-z0-9.+-]+)")


def axis_name(side: str, key: str) -> str:
    return f"wall_{side}.{key}"


def fmt_value(v) -> str:
    """A wall parameter as it appears in a label and in grid.exclude matching: numbers %g."""
    return v if isinstance(v, str) else f"{float(v):g}"


def wall_axes(grid: dict) -> list[tuple[str, str, list]]:
    """The grid's wall axes as (side, key, values), in label order. Keys that are not of the
    form wall_<side>.<key> are left to check_axes."""
    found = {}
    for name, values in grid.items():
        m = re.fullmatch(r"wall_(lo|hi)\.(" + "|".join(WALL_KEYS) + ")", name)
        if m:
            found[(m.group(1), m.group(2))] = list(values)
    return [(side, key, found[(side, key)]) for side in SIDES for key in WALL_KEYS if (side, key) in found]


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


def grid_runs(config: dict) -> list[tuple[str, str, int]]:
    """Every run of the grid as (walls label, phi string with 2 decimals, seed), in grid order."""
    check_grid(config)
    return [(walls_label(w, a), p, s) for w, a, p, s in expand_grid(config["grid"])]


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


def _check_value(where: str, key: str, v) -> None:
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
            _check_value(f"{where}.{name}", key, v)
        names = [fmt_value(v) for v in values]
        if len(set(names)) != len(names):
            raise StudyError(f"{where}.{name}: values {values} collide as %g (run directory labels)")


def _check_match(where: str, entry: dict, grid, name: str = "grid") -> None:
    """The walls and phi an exclude or overrides entry matches must be in the (sub-)grid it
    applies to (`name` in messages); for a list of sub-grids, in one of them."""
    walls, phis = grid_values(grid, "walls"), grid_values(grid, "phi")
    of = f"{name}.%s" if isinstance(grid, dict) else "any sub-grid's %s"
    if "walls" in entry and entry["walls"] not in walls:
        raise StudyError(f"{where}: walls {entry['walls']!r} is not in {of % 'walls'} {walls}")
    if "phi" in entry and f"{float(entry['phi']):.2f}" not in {f"{float(p):.2f}" for p in phis}:
        raise StudyError(f"{where}: phi {entry['phi']} is not in {of % 'phi'} {phis}")


def check_grid(config: dict) -> None:
    kinds = config["wall_kinds"]
    for code, kind in kinds.items():
        if isinstance(kind, dict):
            _check_mapping(f"wall_kinds.{code}", kind)
    if isinstance(config["grid"], list) and not config["grid"]:
        raise StudyError("grid: an empty list of sub-grids plans no run")
    for where, grid in sub_grids(config["grid"]):
        _check_sub_grid(where, grid, kinds)
    check_overrides(config)
    seen = set()
    for w, a, _, _ in expand_grid(config["grid"]):
        if (w, tuple(sorted(a.items()))) not in seen:
            seen.add((w, tuple(sorted(a.items()))))
            _design(config, w, a)  # every wall of every design resolves and is valid


def _check_sub_grid(where: str, grid: dict, kinds: dict) -> None:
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
        _check_match(f"{where}.exclude", x, grid, where)
        for name, value in x.items():
            if name in ("walls", "phi", "seed"):
                continue
            m = re.fullmatch(r"wall_(lo|hi)\.(\w+)", name)
            if not m or (m.group(1), m.group(2)) not in axes:
                raise StudyError(f"{where}.exclude: {name!r} is not a wall axis of {'the grid' if where == 'grid' else where} "
                                 f"(axes: {', '.join(axis_name(s, k) for s, k in axes) or 'none'})")
            if fmt_value(value) not in {fmt_value(v) for v in axes[(m.group(1), m.group(2))]}:
                raise StudyError(f"{where}.exclude: {name} {value!r} is not in {where}.{name} {axes[(m.group(1), m.group(2))]}")


def _check_mapping(where: str, spec: dict) -> None:
    for key in wallgrammar.REQUIRED:
        if key not in spec:
            raise StudyError(f"{where}: {key} is required in a wall mapping")
    for key, v in spec.items():
        if key not in WALL_KEYS:
            raise StudyError(f"{where}: {key!r} is not a wall key (valid: {', '.join(WALL_KEYS)})")
        _check_value(where, key, v)
    extra = [k for k in BUMPY_ONLY if k in spec]
    if spec["geometry"] == "flat" and extra:
        raise StudyError(f"{where}: {', '.join(extra)} applies to bumpy walls only (geometry is flat)")
    _check_lattice_keys(where, spec)


def _check_lattice_keys(where: str, spec: dict) -> None:
    """rows for hex; fit and spacing for hex and square; polydispersity, target_coverage, seed for random."""
    if spec.get("geometry") != "bumpy":
        return
    lattice = spec.get("lattice", wallgrammar.default("lattice"))
    for key, lattices in wallgrammar.LATTICE_ONLY.items():
        if key in spec and lattice not in lattices:
            raise StudyError(f"{where}: {key} does not apply to a {lattice} lattice (it is for {', '.join(lattices)})")


def _run_setting(config: dict, section: str, key: str):
    try:
        return config["run"][section][key]
    except KeyError:
        raise StudyError(f"run.{section}.{key} is not set: validate the study config against "
                         "workflows/schemas/study.schema.yaml, which holds the defaults") from None


def _inherited(config: dict, dotted: str):
    """The run setting a wall key defaults to (wallgrammar: default_from), e.g. bumpy.diameter."""
    section, key = dotted.split(".")
    return _run_setting(config, section, key)


def named_wall(config: dict, name: str) -> dict | None:
    """The mapping a named wall kind stands for (the engine's named walls), or None for a name
    without one."""
    return wallgrammar.named_mapping(name, lambda dotted: _inherited(config, dotted))


def wall_params(config: dict, spec) -> dict:
    """Every parameter a wall acts with, for records and labels: the numbers with their defaults
    filled, the lattice; rows, fit and seed only where given (records of walls without them
    stay as they were)."""
    if isinstance(spec, str):
        m = named_wall(config, spec)
        if m is None:
            raise StudyError(f"wall kind {spec!r}: no parametric equivalent known to the workflow "
                             f"(known: {', '.join(wallgrammar.NAMED)}; or give a mapping)")
        spec = m
    out = {"geometry": spec["geometry"], "friction": float(spec["friction"])}
    if spec["geometry"] == "bumpy":
        lattice = spec.get("lattice", wallgrammar.default("lattice"))
        # diameter and lattice first, the rest in grammar order: the order records have had
        for key in sorted(wallgrammar.BUMPY_ONLY, key=lambda k: k not in ("diameter", "lattice")):
            rule = wallgrammar.RULES[key]
            if not wallgrammar.takes(key, "bumpy", lattice):
                continue
            if key == "lattice":
                out[key] = lattice
            elif key in wallgrammar.NUMBERS:
                given = spec.get(key)
                out[key] = float(given if given is not None else
                                 rule["default"] if "default" in rule else _inherited(config, rule["default_from"]))
            elif key in spec:
                out[key] = int(spec[key]) if rule["type"] == "integer" else spec[key]
    return out


def wall_class(params: dict) -> str:
    """FR, FS, BS or BR: geometry flat/bumpy, friction > 0 rough, = 0 smooth (the engine's wall
    classes, as chute-analyze's metrics.json `walls`)."""
    return wallgrammar.wall_class(params)


def _g(x: float) -> str:
    return f"{x:.4g}"


def wall_text(params: dict, d: float, name: str | None = None) -> str:
    """A wall in words, lengths relative to the nominal particle diameter d, e.g.
    'bumpy a=1.5d d_w=1d μ=0 hex'; a named wall unchanged by the grid keeps its name first."""
    if params["geometry"] == "flat":
        text = f"flat μ={_g(params['friction'])}"
    else:
        if params["lattice"] == "random":
            text = (f"bumpy random d_w={_g(params['diameter'] / d)}d p={_g(params['polydispersity'])} "
                    f"coverage={_g(params['target_coverage'])} μ={_g(params['friction'])}")
        else:
            text = (f"bumpy a={_g(params['spacing'] / d)}d d_w={_g(params['diameter'] / d)}d "
                    f"μ={_g(params['friction'])} {params['lattice']}"
                    + (" rows y" if params.get("rows") == "y" else "")
                    + (f" {params['fit']}" if params.get("fit", "stretch") != "stretch" else ""))
    return f"{name} ({text})" if name else text


def axis_text(key: str, value, d: float) -> str:
    if key == "friction":
        return f"μ={_g(float(value))}"
    if key in ("diameter", "spacing"):
        return f"{'d_w' if key == 'diameter' else 'a'}={_g(float(value) / d)}d"
    return str(value)


def _design(config: dict, pair: str, axes: dict) -> dict:
    """One wall design: the run config's walls.lo / walls.hi and everything the records need.
    A named wall becomes its equivalent mapping when an axis overrides one of its keys."""
    label = walls_label(pair, axes)
    d = _run_setting(config, "particles", "diameter")
    out = {"label": label, "pair": pair, "axes": {axis_name(s, k): v for (s, k), v in axes.items()}}
    codes = dict(zip(SIDES, pair.split("-")))
    for side in SIDES:
        kind = config["wall_kinds"][codes[side]]
        over = {k: v for (s, k), v in axes.items() if s == side}
        where = f"walls {label}, {side} wall ({codes[side]})"
        if not over:
            spec = copy.deepcopy(kind)
            if isinstance(spec, dict):
                _check_lattice_keys(where, spec)
        else:
            base = named_wall(config, kind) if isinstance(kind, str) else dict(kind)
            if base is None:
                raise StudyError(f"{where}: grid.{axis_name(side, next(iter(over)))} overrides wall kind {kind!r}, "
                                 "which has no parametric equivalent (known: flat-rough, bumpy-smooth; or give wall_kinds a mapping)")
            if over.get("geometry") == "flat":
                base = {k: v for k, v in base.items() if k not in BUMPY_ONLY}
            spec = {**base, **over}
            lattice = spec.get("lattice", wallgrammar.default("lattice"))
            if "spacing" in spec and "spacing" not in over and not wallgrammar.takes("spacing", spec["geometry"], lattice):
                del spec["spacing"]  # a named wall's spacing, which a random layer does not take
            spec = {k: spec[k] for k in WALL_KEYS if k in spec}
            _check_lattice_keys(where, spec)
            extra = [k for k in BUMPY_ONLY if k in over and spec["geometry"] == "flat"]
            if extra:
                raise StudyError(f"{where}: grid.{axis_name(side, extra[0])} applies to bumpy walls only, "
                                 f"and this wall is flat")
        params = wall_params(config, spec) if isinstance(spec, dict) or named_wall(config, spec) else None
        if params and params["geometry"] == "bumpy" and "spacing" in params and params["spacing"] < params["diameter"]:
            fix = {axis_name(side, k): axes[(side, k)] for k in ("spacing", "diameter") if (side, k) in axes}
            raise StudyError(f"{where}: spacing {params['spacing']:g} m < diameter {params['diameter']:g} m "
                             "(wall spheres would overlap)" + (f"; leave it out with grid.exclude: {fix}" if fix else ""))
        out[side] = {"code": codes[side], "kind": kind, "spec": spec, "params": params,
                     "name": kind if isinstance(kind, str) and not over else None,
                     "text": wall_text(params, d, kind if isinstance(kind, str) and not over else None) if params else str(kind)}
    out["class"] = "-".join(wall_class(out[s]["params"]) if out[s]["params"] else "?" for s in SIDES)
    parts = {s: ", ".join(axis_text(k, v, d) for (ss, k), v in axes.items() if ss == s) for s in SIDES}
    out["short"] = pair + "".join(f" {s}: {parts[s]}" for s in SIDES if parts[s])
    return out


def wall_designs(config: dict) -> dict:
    """Every wall design of the grid, label -> design (see _design), in grid order."""
    check_grid(config)
    out = {}
    for w, a, _, _ in expand_grid(config["grid"]):
        label = walls_label(w, a)
        if label not in out:
            out[label] = _design(config, w, a)
    return out


def design_record(design: dict) -> dict:
    """A design as plain JSON values (rule params, tables)."""
    return json.loads(json.dumps(design))


def wall_design(config: dict, walls: str) -> dict:
    """The design of one walls label of the grid (a bare pair of known codes also works)."""
    designs = wall_designs(config)
    if walls in designs:
        return designs[walls]
    pair, segments = parse_walls_label(walls)
    if not segments and all(c in config["wall_kinds"] for c in pair.split("-")):
        return _design(config, pair, {})
    raise StudyError(f"walls {walls!r} is not a wall design of this study's grid (designs: {', '.join(designs)})")


def walls_kinds(config: dict, walls: str) -> tuple:
    d = wall_design(config, walls)
    return d["lo"]["spec"], d["hi"]["spec"]


def _merge(base: dict, over: dict) -> dict:
    """base with over's leaves written in (mappings merge key by key, anything else replaces)."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def _check_override_keys(where: str, over, known) -> None:
    """Every key of an override's run section must be a run setting (config["run"] holds them
    all once the schema's defaults are filled); particles.phi, seed and walls come from the grid."""
    for k, v in over.items():
        if not isinstance(known, dict) or k not in known:
            valid = ", ".join(sorted(known)) if isinstance(known, dict) else "none (a value, not a section)"
            raise StudyError(f"{where}.{k}: not a run setting (valid here: {valid})")
        if isinstance(v, dict):
            _check_override_keys(f"{where}.{k}", v, known[k])
        elif isinstance(known[k], dict):
            raise StudyError(f"{where}.{k}: must be a mapping of {', '.join(sorted(known[k]))}, not {v!r}")


def check_overrides(config: dict) -> None:
    """overrides: entries match runs as grid.exclude does, and change only run settings."""
    grid = config["grid"]
    for i, x in enumerate(config.get("overrides", [])):
        where = f"overrides[{i}]"
        _check_match(where, x, grid)
        if not x.get("run"):
            raise StudyError(f"{where}: needs a non-empty run: mapping (the settings it changes)")
        _check_override_keys(f"{where}.run", x["run"], config["run"])


def run_settings(config: dict, walls: str, phi, seed) -> dict:
    """The run settings of one run: config["run"] with every matching overrides entry merged
    in, in file order (walls matches the pair code of the run's walls label)."""
    pair = parse_walls_label(walls)[0]
    run = copy.deepcopy(config["run"])
    for x in config.get("overrides", []):
        match = {k: v for k, v in x.items() if k in ("walls", "phi", "seed")}
        if excluded(match, pair, phi, seed):
            run = _merge(run, x["run"])
    return run


def make_run_config(config: dict, walls: str, phi: float, seed: int) -> dict:
    """The config.yaml of one run (design §2): the study's run settings (with its overrides)
    plus grid values."""
    check_grid(config)
    run = run_settings(config, walls, phi, seed)
    lo, hi = walls_kinds(config, walls)
    particles = dict(run.get("particles", {}))
    particles["phi"] = round(float(phi), 2)
    out = {"seed": int(seed), "walls": {"lo": lo, "hi": hi}}
    for key in ("box",):
        if key in run:
            out[key] = run[key]
    out["particles"] = particles
    for key in ("contact", "bumpy", "gravity", "time", "output"):
        if key in run:
            out[key] = run[key]
    return out


def nearest(values, target: float):
    """The grid value nearest the target (figures pick their run this way)."""
    values = list(values)
    if not values:
        raise StudyError("empty list")
    return min(values, key=lambda v: (abs(float(v) - float(target)), float(v)))


def scaled_times(times_paper, t_end: float, paper_t_end: float) -> list[float]:
    """Design §5: fig4's paper times scaled to the study's t_end."""
    return [float(t) * float(t_end) / float(paper_t_end) for t in times_paper]


def fig4_times(times_paper, t_end: float, paper_t_end: float) -> list[float]:
    """fig4's times: the paper's own when the run lasts past the last of them (a run as long
    as the paper's decay shows the same moments), else scaled to the run's t_end."""
    if float(t_end) >= max(float(t) for t in times_paper):
        return [float(t) for t in times_paper]
    return scaled_times(times_paper, t_end, paper_t_end)


# ---- files ----------------------------------------------------------------------------------


def sha256_file(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


@contextmanager
def atomic_path(path):
    """Yields a temporary name beside `path`; renames it to `path` only if the block completes,
    so a crash never leaves a file that looks complete (issue 5)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text_atomic(path, text: str) -> None:
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)


def write_json_atomic(path, obj) -> None:
    write_text_atomic(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")


def file_record(path) -> dict:
    p = Path(path)
    return {"path": str(path), "sha256": sha256_file(p), "bytes": p.stat().st_size}


# ---- provenance -----------------------------------------------------------------------------


def now_iso() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def iso_mtime(path) -> str:
    return _dt.datetime.fromtimestamp(os.path.getmtime(path), _dt.timezone.utc).isoformat(timespec="seconds")


def git_info(repo=".") -> dict:
    """Commit of the working tree and whether it differs from it (tracked files only)."""
    def git(*args):
        return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True, check=True).stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.CalledProcessError):
        return {"commit": "unknown", "dirty": None}
    return {"commit": commit, "dirty": dirty}


def snakemake_version() -> str:
    try:
        import snakemake

        return snakemake.__version__
    except Exception:  # noqa: BLE001 - the version is informative only
        return "unknown"


def environment() -> dict:
    return {
        "host": socket.gethostname(),
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "snakemake": snakemake_version(),
    }


def binary_version(binary) -> dict:
    """`chute --version` / `chute-analyze --version`, kept verbatim plus parsed `key: value` lines."""
    try:
        res = subprocess.run([str(binary), "--version"], capture_output=True, text=True, timeout=30)
        text = (res.stdout + res.stderr).strip()
    except OSError as e:
        return {"text": f"not runnable: {e}"}
    fields = {}
    for line in text.splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip() and " " not in key.strip():
            fields[key.strip()] = value.strip()
    return {"text": text, **fields}


def h5_root_attrs(path) -> dict:
    """Root attributes of a run file as plain Python values."""
    import h5py
    import numpy as np

    out = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            if isinstance(v, bytes):
                v = v.decode()
            elif isinstance(v, np.ndarray):
                v = [x.decode() if isinstance(x, bytes) else x.item() for x in v.ravel()]
            elif isinstance(v, np.generic):
                v = v.item()
            out[k] = v
    return out


def study_configfiles(workflow) -> list[str]:
    files = list(workflow.overwrite_configfiles or []) or list(workflow.configfiles)
    return [os.path.relpath(f) for f in files]


# ---- the plan: which seeds run in which cell --------------------------------------------------


def seeds_text(seeds) -> str:
    """Seeds as a short list, runs of three or more consecutive seeds as a range: 1,2 or 1-5."""
    seeds, parts, i = sorted(int(s) for s in seeds), [], 0
    while i < len(seeds):
        j = i
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        parts += [f"{seeds[i]}-{seeds[j]}"] if j - i >= 2 else [str(s) for s in seeds[i:j + 1]]
        i = j + 1
    return ",".join(parts)


def plan_table(config: dict) -> str:
    """The study's runs as a text table: one row per wall design, one column per phi, each cell
    the seeds that run there ('.' none); a cell marked * has runs whose settings overrides change."""
    runs = grid_runs(config)
    labels = list(dict.fromkeys(w for w, _, _ in runs))
    phis = sorted({p for _, p, _ in runs}, key=float)
    cells, marked = {}, set()
    for w, p, s in runs:
        cells.setdefault((w, p), []).append(s)
        if run_settings(config, w, p, s) != config["run"]:
            marked.add((w, p))
    text = {(w, p): (seeds_text(cells[(w, p)]) + ("*" if (w, p) in marked else "")) if (w, p) in cells else "."
            for w in labels for p in phis}
    head = ["walls \\ phi", *phis, "runs"]
    rows = [[w, *(text[(w, p)] for p in phis), str(sum(len(cells.get((w, p), [])) for p in phis))] for w in labels]
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]
    line = lambda r: "  ".join(c.ljust(widths[0]) if k == 0 else c.rjust(widths[k]) for k, c in enumerate(r)).rstrip()
    n_sub = len(sub_grids(config["grid"]))
    out = [f"study {config['study']}: {len(runs)} runs" + (f", the union of {n_sub} sub-grids" if isinstance(config["grid"], list) else "")
           + "; each cell lists the seeds that run there ('.' none)", line(head), *(line(r) for r in rows)]
    if marked:
        out.append("* overrides change the run settings of some runs of that cell")
    out += branch_plan_lines(config)
    return "\n".join(out) + "\n"


def branch_plan_lines(config: dict) -> list[str]:
    """One line per branches entry: its walls, source, seeds and links in the order followed."""
    entries = config.get("branches", [])
    if not entries:
        return []
    n = sum(len(b["seeds"]) * len(b["phi"]) for b in entries)
    out = [f"branches: {len(entries)} entries, {n} links; each link starts from the final state of the one before"]
    for b in entries:
        t_end = b.get("run", {}).get("time", {}).get("t_end")
        out.append(f"  {b['walls']} from {float(b['from']):.2f}, seeds {seeds_text(b['seeds'])}: "
                   + " > ".join(f"{float(p):.2f}" for p in b["phi"])
                   + (f" ({t_end:g} s a link)" if t_end is not None else ""))
    return out


def load_study(path) -> dict:
    """A study config validated against the schema (defaults filled) and checked as the Snakefile
    does; StudyError naming the file and key otherwise."""
    import yaml

    try:
        with open(path) as f:
            config = yaml.safe_load(f)
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study config ({e.strerror})") from None
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    try:
        validate(config, str(Path(__file__).resolve().parents[1] / "schemas" / "study.schema.yaml"))
    except WorkflowError as e:
        raise StudyError(f"{path}: {e}") from None
    check_grid(config)
    return config


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="cwflow.py", description="Workflow helpers of chutewave.")
    sub = ap.add_subparsers(dest="command", required=True)
    plan = sub.add_parser("plan", help="print the study's runs as a table walls x phi with the seeds of each cell")
    plan.add_argument("--configfile", default="params/quick.yaml", help="study config (default: %(default)s)")
    args = ap.parse_args(argv)
    try:
        print(plan_table(load_study(args.configfile)), end="")
    except StudyError as e:
        print(f"cwflow.py plan: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
