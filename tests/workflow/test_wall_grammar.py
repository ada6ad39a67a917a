"""One wall grammar (issue 30): the workflow reads the engine's (workflows/schemas/wall_grammar.json,
what `chute walls --json` prints), and the study schema agrees with it: key names, word values,
ranges and the defaults of the run settings walls inherit. The committed file is compared with
the engine's output by ctest (chute_walls.grammar_is_the_committed_file) and here when the
engine is built."""

import json
import subprocess

import pytest
import yaml

from chutewave_workflow import cwflow
from chutewave_workflow import wallgrammar
from conftest import REPO

SCHEMA = yaml.safe_load((REPO / "workflows" / "schemas" / "study.schema.yaml").read_text())
CHUTE = REPO / "build" / "bin" / "chute"
RANGE_WORDS = {"minimum": "minimum", "exclusive_minimum": "exclusiveMinimum", "maximum": "maximum",
               "exclusive_maximum": "exclusiveMaximum"}


def schema_range(prop: dict) -> dict:
    """A schema property's bounds in the grammar's words."""
    return {g: prop[s] for g, s in RANGE_WORDS.items() if s in prop}


def wall_mapping_schema() -> dict:
    (mapping,) = [s for s in SCHEMA["properties"]["wall_kinds"]["additionalProperties"]["oneOf"] if s["type"] == "object"]
    return mapping


def test_the_schemas_wall_mapping_is_the_engines_grammar():
    mapping = wall_mapping_schema()
    assert list(mapping["properties"]) == list(wallgrammar.KEYS), "keys (and their order) differ"
    assert mapping["required"] == list(wallgrammar.REQUIRED)
    for key, rule in wallgrammar.RULES.items():
        prop = mapping["properties"][key]
        if rule["type"] == "word":
            assert prop["enum"] == rule["values"], key
        else:
            assert prop["type"] == rule["type"], key
            assert schema_range(prop) == rule["range"], f"wall_kinds mapping {key}: schema {prop}, engine {rule['range']}"


def test_the_schemas_wall_axes_are_the_engines_grammar():
    patterns = SCHEMA["definitions"]["subgrid"]["patternProperties"]
    axes = {p.split("\\.")[1].rstrip("$"): v["items"] for p, v in patterns.items() if "\\." in p}
    assert set(axes) <= set(wallgrammar.KEYS)
    for key, items in axes.items():
        rule = wallgrammar.RULES[key]
        if rule["type"] == "word":
            assert items["enum"] == rule["values"], key
        else:
            assert items["type"] == rule["type"] and schema_range(items) == rule["range"], key


def test_the_run_settings_walls_inherit_have_the_engines_range_and_default():
    run = SCHEMA["properties"]["run"]["properties"]
    for dotted, rule in wallgrammar.INHERITED.items():
        if "." not in dotted:
            continue  # the run's seed comes from the grid
        section, key = dotted.split(".")
        prop = run[section]["properties"][key]
        assert schema_range(prop) == rule["range"], f"run.{dotted}: schema {schema_range(prop)}, engine {rule['range']}"
        assert prop["default"] == rule["default"], f"run.{dotted}"
    # the drift issue 30 found: the schema refused 0.5 < p < 1, which the engine runs
    assert run["particles"]["properties"]["polydispersity"]["exclusiveMaximum"] == 1


def test_a_range_that_disagrees_fails_the_check():
    mapping = json.loads(json.dumps(wall_mapping_schema()))
    mapping["properties"]["target_coverage"]["maximum"] = 0.9
    assert schema_range(mapping["properties"]["target_coverage"]) != wallgrammar.RULES["target_coverage"]["range"]


def test_grammar_values_as_the_workflow_uses_them():
    assert wallgrammar.KEYS == ("geometry", "friction", "diameter", "spacing", "lattice", "rows", "fit",
                                "polydispersity", "target_coverage", "seed")
    assert wallgrammar.words("lattice") == ("hex", "square", "random")
    assert wallgrammar.default("target_coverage") == 0.82
    assert wallgrammar.LATTICE_ONLY["spacing"] == ("hex", "square")
    assert wallgrammar.value_error("polydispersity", 1.0) == "polydispersity 1.0 is out of range; valid: 0 <= polydispersity < 1 (diameters in [d_w(1-p), d_w(1+p)], all positive)"
    assert wallgrammar.value_error("target_coverage", 0.85) is None
    assert wallgrammar.value_error("seed", -1) is not None and wallgrammar.value_error("seed", 3) is None
    assert wallgrammar.wall_class({"geometry": "bumpy", "friction": 0.2}) == "BR"
    run = {"contact": {"mu": 0.4}, "bumpy": {"diameter": 0.003, "spacing": 0.004}}
    cfg = {"run": run}
    assert cwflow.named_wall(cfg, "flat-rough") == {"geometry": "flat", "friction": 0.4}
    assert cwflow.named_wall(cfg, "bumpy-smooth") == {"geometry": "bumpy", "friction": 0.0, "diameter": 0.003,
                                                      "spacing": 0.004, "lattice": "hex"}
    cfg["run"]["particles"] = {"polydispersity": 0.2}
    assert cwflow.wall_params(cfg, {"geometry": "bumpy", "friction": 0, "lattice": "random"}) == {
        "geometry": "bumpy", "friction": 0.0, "diameter": 0.003, "lattice": "random", "polydispersity": 0.2,
        "target_coverage": 0.82}


needs_chute = pytest.mark.skipif(not CHUTE.exists(), reason="needs build/bin/chute (ctest checks the same)")


@needs_chute
def test_the_committed_grammar_is_what_the_engine_prints():
    out = subprocess.run([str(CHUTE), "walls", "--json"], capture_output=True, text=True, check=True).stdout
    assert out == wallgrammar.GRAMMAR_FILE.read_text(), \
        "regenerate: build/bin/chute walls --json > workflows/schemas/wall_grammar.json"


@needs_chute
@pytest.mark.parametrize("study", ["params/quick.yaml", "params/wall-design.yaml", "params/bumpy-readings.yaml"])
def test_the_workflows_wall_parameters_are_the_engines(study, tmp_path):
    """Every wall of the study's designs, resolved by the workflow and by `chute walls --json`
    against the run's config, has the same parameters (the workflow's record leaves out rows, fit
    and seed where not given) and class."""
    cfg = cwflow.load_study(REPO / study)
    checked = 0
    for label, design in cwflow.wall_designs(cfg).items():
        w, p, s = next(r for r in cwflow.grid_runs(cfg) if r[0] == label)
        run = tmp_path / f"{label}.yaml"
        run.write_text(yaml.safe_dump(cwflow.make_run_config(cfg, w, p, s)))
        for side in cwflow.SIDES:
            spec = design[side]["spec"]
            res = subprocess.run([str(CHUTE), "walls", "--json", json.dumps(spec), "--config", str(run)],
                                 capture_output=True, text=True)
            assert res.returncode == 0, res.stderr
            engine = json.loads(res.stdout)
            ours = design[side]["params"]
            assert {k: engine["params"][k] for k in ours} == ours, f"{study} {label} {side}"
            assert engine["class"] == cwflow.wall_class(ours)
            checked += 1
    assert checked >= 4


@needs_chute
def test_a_bad_wall_exits_2_naming_the_key():
    res = subprocess.run([str(CHUTE), "walls", "--json", '{"geometry": "bumpy", "friction": 0, "lattice": "kagome"}'],
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert 'wall.lattice: unknown lattice the string "kagome"; valid: hex, square, random (' in res.stderr
