"""Wall designs: what each wall of a walls label is (an engine name or a mapping of the engine's
wall keys, with the grid's wall axes written in), its parameters with their defaults filled, its
class (FR, FS, BR, BS) and its text; and the checks of a wall mapping. The keys, values, defaults
and ranges are the engine's wall grammar (wallgrammar.py reads it); nothing of it is written here."""

import copy
import json

from chutewave_workflow import wallgrammar

from .errors import StudyError
from .grid import check_value
from .paths import SIDES, WALL_KEYS, axis_name, walls_label

BUMPY_ONLY = wallgrammar.BUMPY_ONLY


def check_mapping(where: str, spec: dict) -> None:
    for key in wallgrammar.REQUIRED:
        if key not in spec:
            raise StudyError(f"{where}: {key} is required in a wall mapping")
    for key, v in spec.items():
        if key not in WALL_KEYS:
            raise StudyError(f"{where}: {key!r} is not a wall key (valid: {', '.join(WALL_KEYS)})")
        check_value(where, key, v)
    extra = [k for k in BUMPY_ONLY if k in spec]
    if spec["geometry"] == "flat" and extra:
        raise StudyError(f"{where}: {', '.join(extra)} applies to bumpy walls only (geometry is flat)")
    check_lattice_keys(where, spec)


def check_lattice_keys(where: str, spec: dict) -> None:
    """rows for hex; fit and spacing for hex and square; polydispersity, target_coverage, seed for random."""
    if spec.get("geometry") != "bumpy":
        return
    lattice = spec.get("lattice", wallgrammar.default("lattice"))
    for key, lattices in wallgrammar.LATTICE_ONLY.items():
        if key in spec and lattice not in lattices:
            raise StudyError(f"{where}: {key} does not apply to a {lattice} lattice (it is for {', '.join(lattices)})")


def run_setting(config: dict, section: str, key: str):
    try:
        return config["run"][section][key]
    except KeyError:
        raise StudyError(f"run.{section}.{key} is not set: validate the study config against "
                         "workflows/schemas/study.schema.yaml, which holds the defaults") from None


def inherited(config: dict, dotted: str):
    """The run setting a wall key defaults to (wallgrammar: default_from), e.g. bumpy.diameter."""
    section, key = dotted.split(".")
    return run_setting(config, section, key)


def named_wall(config: dict, name: str) -> dict | None:
    """The mapping a named wall kind stands for (the engine's named walls), or None for a name
    without one."""
    return wallgrammar.named_mapping(name, lambda dotted: inherited(config, dotted))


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
                                 rule["default"] if "default" in rule else inherited(config, rule["default_from"]))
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


def design(config: dict, pair: str, axes: dict) -> dict:
    """One wall design: the run config's walls.lo / walls.hi and everything the records need.
    A named wall becomes its equivalent mapping when an axis overrides one of its keys."""
    label = walls_label(pair, axes)
    d = run_setting(config, "particles", "diameter")
    out = {"label": label, "pair": pair, "axes": {axis_name(s, k): v for (s, k), v in axes.items()}}
    codes = dict(zip(SIDES, pair.split("-")))
    for side in SIDES:
        kind = config["wall_kinds"][codes[side]]
        over = {k: v for (s, k), v in axes.items() if s == side}
        where = f"walls {label}, {side} wall ({codes[side]})"
        if not over:
            spec = copy.deepcopy(kind)
            if isinstance(spec, dict):
                check_lattice_keys(where, spec)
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
            check_lattice_keys(where, spec)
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



def design_record(design: dict) -> dict:
    """A design as plain JSON values (rule params, tables)."""
    return json.loads(json.dumps(design))
