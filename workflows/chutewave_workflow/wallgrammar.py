"""The engine's wall grammar, read from what `chute walls --json` prints (the table is
engine/config/wall_grammar.cpp). The study is checked when the Snakefile is parsed, also on a
clean clone where no engine is built yet, so the output is committed as
workflows/schemas/wall_grammar.json; tests/workflow/test_wall_grammar.py fails when that file
differs from the engine's output, or when study.schema.yaml disagrees with it. No wall key,
value, default or range is written here: each is read from the file."""

import json
from pathlib import Path

GRAMMAR_FILE = Path(__file__).resolve().parents[1] / "schemas" / "wall_grammar.json"
GRAMMAR = json.loads(GRAMMAR_FILE.read_text())

RULES = {r["key"]: r for r in GRAMMAR["keys"]}  # the keys of a wall mapping, in label order
INHERITED = {r["key"]: r for r in GRAMMAR["inherited"]}  # run-config keys walls default to
NAMED = {n["name"]: n for n in GRAMMAR["named"]}
CLASSES = GRAMMAR["classes"]

KEYS = tuple(RULES)
REQUIRED = tuple(k for k, r in RULES.items() if r.get("required"))
BUMPY_ONLY = tuple(k for k, r in RULES.items() if r.get("geometry") == "bumpy")
# Keys that only some lattices take, and which.
LATTICE_ONLY = {k: tuple(r["lattices"]) for k, r in RULES.items() if "lattices" in r}
NUMBERS = tuple(k for k, r in RULES.items() if r["type"] == "number")
LENGTHS = tuple(k for k, r in RULES.items() if r.get("unit") == "m")


def words(key: str) -> tuple:
    """The valid values of a word key (geometry, lattice, rows, fit)."""
    return tuple(RULES[key]["values"])


def default(key: str):
    """A key's own default (a word or number), or None where it takes another key's value
    (RULES[key]["default_from"]) or is required."""
    return RULES[key].get("default")


def in_range(rule: dict, v) -> bool:
    r = rule.get("range", {})
    return (("minimum" not in r or v >= r["minimum"]) and ("exclusive_minimum" not in r or v > r["exclusive_minimum"])
            and ("maximum" not in r or v <= r["maximum"]) and ("exclusive_maximum" not in r or v < r["exclusive_maximum"]))


def value_error(key: str, v) -> str | None:
    """What is wrong with v as the value of a wall key, or None when it is valid."""
    rule = RULES[key]
    if rule["type"] == "word":
        return None if v in rule["values"] else f"{key} {v!r} is not one of {', '.join(rule['values'])}"
    if rule["type"] == "integer":
        ok = not isinstance(v, bool) and isinstance(v, int) and in_range(rule, v)
        return None if ok else f"{key} {v!r} is not an integer, {rule['range_text']}"
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return f"{key} {v!r} is not a number"
    return None if in_range(rule, v) else f"{key} {v} is out of range; valid: {rule['range_text']}"


def takes(key: str, geometry: str, lattice: str) -> bool:
    """Whether a wall of this geometry and lattice takes the key."""
    rule = RULES[key]
    if rule.get("geometry", geometry) != geometry:
        return False
    return geometry != "bumpy" or lattice in rule.get("lattices", (lattice,))


def named_mapping(name: str, inherited) -> dict | None:
    """The mapping a named wall stands for, its values from other keys read with
    inherited(dotted key); None for a name the engine does not know."""
    n = NAMED.get(name)
    if n is None:
        return None
    return {k: inherited(v["from"]) if isinstance(v, dict) else v for k, v in n["mapping"].items()}


def wall_class(params: dict) -> str:
    """FR, FS, BR or BS: the class whose geometry and roughness (friction > 0) the wall has."""
    rough = params["friction"] > 0
    return next(c["code"] for c in CLASSES if c["geometry"] == params["geometry"] and c["rough"] == rough)
