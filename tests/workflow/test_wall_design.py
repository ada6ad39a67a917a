"""Parametric walls in the workflow (issue 17): wall_kinds mappings, wall parameters as grid axes,
their run labels and run configs, the records (regimes.csv, wall_design.csv), fig7 and the
report's wall-design section (only where a study varies a wall's design, its findings in the
table's rows); all on synthetic metrics with known numbers."""

from __future__ import annotations

import copy
import csv
import json
import math
import re
import subprocess

import pytest
import yaml
from conftest import REPO, write_metrics, write_provenance

from chutewave_workflow import aggregate
from chutewave_workflow import cwflow
from chutewave_workflow.figs import provenance
from chutewave_workflow.figs.fig2_regime_map import fig2_regime_map
from chutewave_workflow.figs.fig7_wall_ratio import fig7_wall_ratio
from chutewave_workflow import report
from chutewave_workflow import walldesign

SCHEMA = str(REPO / "workflows" / "schemas" / "study.schema.yaml")
SNAKEMAKE = "/usr/bin/snakemake"


def validated(cfg: dict) -> dict:
    from snakemake.utils import validate

    cfg = copy.deepcopy(cfg)
    validate(cfg, SCHEMA)
    return cfg


def study(**grid) -> dict:
    """A validated study: FR-BS at phi 0.35, seeds 1 and 2, plus the given grid keys."""
    g = {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1, 2]}
    g.update(grid)
    return validated({"study": "w", "grid": g})


# ---- wall_kinds: names or mappings ----------------------------------------------------------


def test_schema_accepts_a_mapping_wall_kind_and_rejects_bad_ones_naming_the_key():
    from snakemake.exceptions import WorkflowError

    cfg = validated({"study": "s", "grid": {"walls": ["FR-BR"], "phi": [0.35], "seeds": [1]},
                     "wall_kinds": {"FR": "flat-rough", "BR": {"geometry": "bumpy", "friction": 0.5, "lattice": "square"}}})
    assert cfg["wall_kinds"]["BR"] == {"geometry": "bumpy", "friction": 0.5, "lattice": "square"}
    for bad, where in (({"geometry": "bumpy"}, "friction"), ({"geometry": "round", "friction": 0}, "round"),
                       ({"geometry": "flat", "friction": -0.1}, "-0.1"), ({"geometry": "flat", "friction": 0, "colour": 1}, "colour")):
        with pytest.raises(WorkflowError) as e:
            validated({"study": "s", "grid": {"walls": ["FR-XX"], "phi": [0.35], "seeds": [1]},
                       "wall_kinds": {"FR": "flat-rough", "XX": bad}})
        assert where in str(e.value), (bad, str(e.value)[-500:])


def test_mapping_wall_kinds_are_checked_beyond_the_schema():
    base = {"study": "s", "grid": {"walls": ["FR-XX"], "phi": [0.35], "seeds": [1]}}
    cfg = validated({**base, "wall_kinds": {"FR": "flat-rough", "XX": {"geometry": "flat", "friction": 0.2, "spacing": 0.003}}})
    with pytest.raises(cwflow.StudyError, match=r"wall_kinds.XX: spacing applies to bumpy walls only"):
        cwflow.grid_runs(cfg)
    cfg = validated({**base, "wall_kinds": {"FR": "flat-rough", "XX": {"geometry": "bumpy", "friction": 0, "diameter": 0.003}}})
    # the spacing defaults to run.bumpy.spacing = 0.002 < 0.003: the spheres would overlap (the engine's exit 2)
    with pytest.raises(cwflow.StudyError, match=r"walls FR-XX, hi wall \(XX\): spacing 0.002 m < diameter 0.003 m"):
        cwflow.grid_runs(cfg)


def test_named_walls_have_their_documented_equivalents():
    cfg = study()
    cfg["run"]["contact"]["mu"] = 0.4
    cfg["run"]["bumpy"] = {"diameter": 0.0018, "spacing": 0.0021}
    assert cwflow.named_wall(cfg, "flat-rough") == {"geometry": "flat", "friction": 0.4}
    assert cwflow.named_wall(cfg, "bumpy-smooth") == {"geometry": "bumpy", "friction": 0.0, "diameter": 0.0018,
                                                      "spacing": 0.0021, "lattice": "hex"}
    assert cwflow.wall_class({"geometry": "flat", "friction": 0.4}) == "FR"
    assert cwflow.wall_class({"geometry": "flat", "friction": 0}) == "FS"
    assert cwflow.wall_class({"geometry": "bumpy", "friction": 0}) == "BS"
    assert cwflow.wall_class({"geometry": "bumpy", "friction": 0.1}) == "BR"
    p = cwflow.wall_params(cfg, {"geometry": "bumpy", "friction": 0, "spacing": 0.003})
    assert cwflow.wall_text(p, 0.002) == "bumpy a=1.5d d_w=0.9d μ=0 hex"
    assert cwflow.wall_text(cwflow.wall_params(cfg, "flat-rough"), 0.002, "flat-rough") == "flat-rough (flat μ=0.4)"


# ---- wall axes ------------------------------------------------------------------------------


def test_wall_axes_expand_as_a_cartesian_product_with_canonical_labels():
    # listed spacing first: the label still puts friction first (WALL_KEYS order), lo before hi
    cfg = study(**{"wall_hi.spacing": [0.003, 0.002], "wall_hi.friction": [0, 0.5], "wall_lo.friction": [0.25]})
    runs = cwflow.grid_runs(cfg)
    assert len(runs) == 4 * 2
    labels = list(dict.fromkeys(w for w, _, _ in runs))
    assert labels == ["FR-BS_lo.friction0.25_hi.friction0_hi.spacing0.003", "FR-BS_lo.friction0.25_hi.friction0_hi.spacing0.002",
                      "FR-BS_lo.friction0.25_hi.friction0.5_hi.spacing0.003", "FR-BS_lo.friction0.25_hi.friction0.5_hi.spacing0.002"]
    for label in labels:
        assert re.fullmatch(cwflow.WALLS_LABEL_PATTERN, label)
        assert "/" not in label and " " not in label
    assert cwflow.parse_walls_label(labels[2]) == ("FR-BS", [("lo", "friction", "0.25"), ("hi", "friction", "0.5"),
                                                             ("hi", "spacing", "0.003")])
    assert cwflow.walls_label("FR-BS", {("hi", "diameter"): 2.5e-05, ("hi", "lattice"): "square"}) == "FR-BS_hi.diameter2.5e-05_hi.latticesquare"
    assert re.fullmatch(cwflow.WALLS_LABEL_PATTERN, "FR-BS_hi.diameter2.5e-05_hi.latticesquare")
    assert not re.fullmatch(cwflow.WALLS_LABEL_PATTERN, "FR-BS_hi.colour3")


def test_run_config_turns_an_overridden_named_wall_into_its_mapping():
    cfg = study(**{"wall_hi.spacing": [0.003], "wall_hi.friction": [0.5], "wall_lo.friction": [0]})
    rc = cwflow.make_run_config(cfg, "FR-BS_lo.friction0_hi.friction0.5_hi.spacing0.003", 0.35, 2)
    assert rc["walls"] == {"lo": {"geometry": "flat", "friction": 0},
                           "hi": {"geometry": "bumpy", "friction": 0.5, "diameter": 0.002, "spacing": 0.003, "lattice": "hex"}}
    assert rc["seed"] == 2 and rc["particles"]["phi"] == 0.35
    d = cwflow.wall_design(cfg, "FR-BS_lo.friction0_hi.friction0.5_hi.spacing0.003")
    assert d["class"] == "FS-BR" and d["lo"]["text"] == "flat μ=0" and d["hi"]["text"] == "bumpy a=1.5d d_w=1d μ=0.5 hex"
    assert d["short"] == "FR-BS lo: μ=0 hi: μ=0.5, a=1.5d"
    # a geometry axis that makes the bumpy-smooth wall flat drops the bumpy-only keys
    cfg = study(**{"wall_hi.geometry": ["flat", "bumpy"]})
    rc = cwflow.make_run_config(cfg, "FR-BS_hi.geometryflat", 0.35, 1)
    assert rc["walls"]["hi"] == {"geometry": "flat", "friction": 0.0}
    # a wall without an axis stays as the study names it, so its runs keep their configs
    assert rc["walls"]["lo"] == "flat-rough"
    # a mapping wall kind takes the axis values over its own
    cfg = validated({"study": "s", "grid": {"walls": ["FR-BR"], "phi": [0.35], "seeds": [1], "wall_hi.lattice": ["square"]},
                     "wall_kinds": {"FR": "flat-rough", "BR": {"geometry": "bumpy", "friction": 0.5, "spacing": 0.0025}}})
    assert cwflow.make_run_config(cfg, "FR-BR_hi.latticesquare", 0.35, 1)["walls"]["hi"] == {
        "geometry": "bumpy", "friction": 0.5, "spacing": 0.0025, "lattice": "square"}
    with pytest.raises(cwflow.StudyError, match="FR-BR_hi.latticehex.*is not a wall design"):
        cwflow.make_run_config(cfg, "FR-BR_hi.latticehex", 0.35, 1)


@pytest.mark.parametrize("grid, message", [
    ({"wall_hi.colour": [1]}, "grid.wall_hi.colour: wall key 'colour' is not one of geometry, friction"),
    ({"wall_mid.friction": [0.1]}, "grid.wall_mid.friction: wall side 'mid' is not lo or hi"),
    ({"wall_hi.friction": 0.5}, "grid.wall_hi.friction: must be a non-empty list"),
    ({"wall_hi.spacing": [0.0025, 0.00250000001]}, "grid.wall_hi.spacing: values .* collide as %g"),
    ({"wall_hi.lattice": ["hex", "kagome"]}, "grid.wall_hi.lattice: lattice 'kagome' is not one of hex, square"),
    ({"wall_lo.spacing": [0.003]}, r"walls FR-BS_lo.spacing0.003, lo wall \(FR\): grid.wall_lo.spacing applies to bumpy walls only"),
    ({"wall_hi.diameter": [0.003]},
     r"hi wall \(BS\): spacing 0.002 m < diameter 0.003 m .*grid.exclude: \{'wall_hi.diameter': 0.003\}"),
    ({"wall_hi.spacing": [0.002], "exclude": [{"wall_hi.diameter": 0.003}]}, "grid.exclude: 'wall_hi.diameter' is not a wall axis of the grid"),
    ({"wall_hi.spacing": [0.002], "exclude": [{"wall_hi.spacing": 0.004}]}, r"grid.exclude: wall_hi.spacing 0.004 is not in grid.wall_hi.spacing \[0.002\]"),
])
def test_bad_wall_axes_are_refused_naming_the_key(grid, message):
    cfg = study()
    cfg["grid"].update(grid)  # past the schema: the workflow's own check must name what is wrong
    with pytest.raises(cwflow.StudyError, match=message):
        cwflow.grid_runs(cfg)


def test_an_axis_cannot_override_a_named_kind_without_an_equivalent():
    cfg = validated({"study": "s", "grid": {"walls": ["FR-XR"], "phi": [0.35], "seeds": [1], "wall_hi.friction": [0.2]},
                     "wall_kinds": {"FR": "flat-rough", "XR": "bumpy-rough"}})
    with pytest.raises(cwflow.StudyError, match="overrides wall kind 'bumpy-rough', which has no parametric equivalent"):
        cwflow.grid_runs(cfg)
    cfg["grid"].pop("wall_hi.friction")
    assert cwflow.make_run_config(cfg, "FR-XR", 0.35, 1)["walls"]["hi"] == "bumpy-rough"  # left to the engine


def test_exclude_matches_wall_axis_values_so_overlapping_spheres_can_be_left_out():
    grid = {"wall_hi.spacing": [0.002, 0.0025, 0.003], "wall_hi.diameter": [0.002, 0.003]}
    with pytest.raises(cwflow.StudyError, match="spacing 0.002 m < diameter 0.003 m"):
        cwflow.grid_runs(study(**grid))
    cfg = study(**grid, exclude=[{"wall_hi.spacing": 0.002, "wall_hi.diameter": 0.003},
                                 {"wall_hi.spacing": 0.0025, "wall_hi.diameter": 0.003},
                                 {"wall_hi.spacing": 0.003, "wall_hi.diameter": 0.002, "seed": 2}])
    runs = cwflow.grid_runs(cfg)
    assert ("FR-BS_hi.diameter0.003_hi.spacing0.002", "0.35", 1) not in runs
    assert ("FR-BS_hi.diameter0.003_hi.spacing0.003", "0.35", 2) in runs
    assert ("FR-BS_hi.diameter0.002_hi.spacing0.003", "0.35", 2) not in runs
    assert ("FR-BS_hi.diameter0.002_hi.spacing0.003", "0.35", 1) in runs
    assert len(runs) == 4 * 2 - 1


def test_exclude_of_one_seed_does_not_hide_an_invalid_design():
    cfg = study(**{"wall_hi.spacing": [0.0025], "wall_hi.diameter": [0.003]},
                exclude=[{"wall_hi.spacing": 0.0025, "seed": 2}])
    with pytest.raises(cwflow.StudyError, match="spacing 0.0025 m < diameter 0.003 m"):
        cwflow.grid_runs(cfg)


def test_schema_types_wall_axis_values():
    from snakemake.exceptions import WorkflowError

    for key, values, where in (("wall_hi.friction", [-1], "-1"), ("wall_hi.geometry", ["round"], "round"),
                               ("wall_lo.spacing", [0], "0"), ("wall_hi.spacing", [], "[]")):
        with pytest.raises(WorkflowError) as e:
            validated({"study": "s", "grid": {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1], key: values}})
        assert where in str(e.value)


def test_wall_design_study_is_the_grid_the_issue_asks_for():
    cfg = validated(yaml.safe_load((REPO / "params" / "wall-design.yaml").read_text()))
    d = cfg["run"]["particles"]["diameter"]
    g = cfg["grid"]
    assert g["walls"] == ["FR-BS"] and len(g["seeds"]) >= 2 and len(g["phi"]) == 1
    assert sorted(round(x / d, 6) for x in g["wall_hi.spacing"]) == [1.0, 1.25, 1.5, 2.0]
    assert sorted(round(x / d, 6) for x in g["wall_hi.diameter"]) == [0.5, 1.0, 1.5]
    assert sorted(g["wall_hi.friction"]) == [0, 0.5]
    # The temperatures are averaged over the developed flow only: the window starts after a skip.
    assert 0 < cfg["analysis"]["skip"] < cfg["run"]["time"]["t_end"]
    designs = cwflow.wall_designs(cfg)
    # 4 spacings x 3 diameters x 2 frictions, less the designs whose spheres would overlap
    expect = [(a, dw, mu) for a in (1.0, 1.25, 1.5, 2.0) for dw in (0.5, 1.0, 1.5) for mu in (0, 0.5) if a >= dw]
    got = sorted((round(x["hi"]["params"]["spacing"] / d, 6), round(x["hi"]["params"]["diameter"] / d, 6),
                  x["hi"]["params"]["friction"]) for x in designs.values())
    assert got == sorted(expect) and len(designs) == 20
    assert len(cwflow.grid_runs(cfg)) == 40
    for x in designs.values():
        assert x["lo"]["spec"] == "flat-rough" and x["hi"]["params"]["lattice"] == "hex"


# ---- records --------------------------------------------------------------------------------


def _design_study(root, cfg, temps, engine=True):
    """metrics and provenance for every run of cfg; temps maps (label, seed) to (T_lo, T_hi)."""
    runs, mf, pf = [], [], []
    designs = cwflow.wall_designs(cfg)
    for label, phi, seed in cwflow.grid_runs(cfg):
        d = root / label / f"phi{phi}" / f"seed{seed}"
        t_lo, t_hi = temps[(label, seed)]
        m = write_metrics(d / "metrics.json", label, float(phi), seed, "steady", t_lo=t_lo, t_hi=t_hi)
        if engine:  # what chute-analyze adds (issue 17): the walls' parameters and what the engine made of them
            for side in ("lo", "hi"):
                p = dict(designs[label][side]["params"])
                if p["geometry"] == "bumpy":
                    p.update(nx=6, ny=7, ax=p["spacing"] * 1.01, ay=p["spacing"] * 0.99, coverage=0.8, hollow_depth=1e-4)
                m[f"wall_{side}_params"] = p
            m["d"] = 0.002
            (d / "metrics.json").write_text(json.dumps(m))
        write_provenance(d / "provenance.json")
        runs.append((label, phi, seed))
        mf.append(str(d / "metrics.json"))
        pf.append(str(d / "provenance.json"))
    return runs, mf, pf, {k: cwflow.design_record(v) for k, v in designs.items()}


SPACINGS = {0.002: (1.0, 4.0), 0.003: (2.0, 4.0), 0.004: (4.0, 4.0)}  # T_lo of seeds 1 and 2 per hi spacing


def _spacing_study(tmp_path, t_hi=(10.0, 10.0)):
    cfg = study(**{"wall_hi.spacing": list(SPACINGS)})
    temps = {(f"FR-BS_hi.spacing{a:g}", s): (SPACINGS[a][s - 1], t_hi[s - 1]) for a in SPACINGS for s in (1, 2)}
    runs, mf, pf, designs = _design_study(tmp_path / "runs", cfg, temps)
    t = tmp_path / "tables"
    aggregate.aggregate(runs, mf, pf, t / "regimes.csv", t / "frequencies.csv", t / "wall_design.csv", designs=designs)
    return cfg, t


def test_regimes_table_keeps_its_columns_and_gains_each_wall(tmp_path):
    cfg, t = _spacing_study(tmp_path)
    rows = list(csv.DictReader(open(t / "regimes.csv")))
    old = ["walls", "phi", "seed", "n_particles", "phi_actual", "regime", "frequency_hz", "scaled_frequency",
           "amplitude_m", "mean_vy_final", "temperature_lo_final", "temperature_hi_final"]
    assert list(rows[0])[:len(old)] == old
    r = rows[2]
    assert r["walls"] == "FR-BS_hi.spacing0.003" and r["pair"] == "FR-BS" and r["wall_class"] == "FR-BS"
    assert r["wall_lo"] == "flat-rough (flat μ=0.5)" and r["wall_hi"] == "bumpy a=1.5d d_w=1d μ=0 hex"
    assert (r["lo_geometry"], r["lo_friction"], r["lo_spacing_m"]) == ("flat", "0.5", "")
    assert (r["hi_geometry"], r["hi_friction"], r["hi_diameter_m"], r["hi_spacing_m"], r["hi_lattice"]) == ("bumpy", "0.0", "0.002", "0.003", "hex")
    assert float(r["hi_ax_m"]) == pytest.approx(0.00303) and r["hi_coverage"] == "0.8" and r["lo_ax_m"] == ""


def test_aggregate_refuses_engine_wall_parameters_that_differ_from_the_design(tmp_path):
    cfg = study(**{"wall_hi.friction": [0.5]})
    runs, mf, pf, designs = _design_study(tmp_path, cfg, {("FR-BS_hi.friction0.5", s): (1.0, 2.0) for s in (1, 2)})
    m = json.loads(open(mf[1]).read())
    m["wall_hi_params"]["friction"] = 0.0
    open(mf[1], "w").write(json.dumps(m))
    with pytest.raises(ValueError, match=r"wall_hi_params.friction = 0.0 from the engine, but the study's design FR-BS_hi.friction0.5 asks for 0.5"):
        aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv", designs=designs)


def test_wall_design_table_holds_temperatures_and_their_ratio_over_seeds(tmp_path):
    _, t = _spacing_study(tmp_path)
    rows = {r["walls"]: r for r in csv.DictReader(open(t / "wall_design.csv"))}
    assert list(next(iter(rows.values()))) == walldesign.COLUMNS
    r = rows["FR-BS_hi.spacing0.002"]
    # seeds: T_lo 1 and 4, T_hi 10 and 10 -> ratios 10 and 2.5, geometric mean 5; the standard error
    # of log10 r over two seeds is half their difference, so the band is exactly 2.5 .. 10
    assert int(r["n_seeds"]) == 2 and int(r["n_ratio"]) == 2
    assert float(r["T_lo_mean"]) == 2.5 and float(r["T_lo_std"]) == pytest.approx(math.sqrt(4.5))
    assert float(r["T_hi_mean"]) == 10.0 and float(r["T_hi_std"]) == 0.0
    assert float(r["ratio"]) == pytest.approx(5.0)
    assert float(r["ratio_low"]) == pytest.approx(2.5) and float(r["ratio_high"]) == pytest.approx(10.0)
    assert float(r["log10_ratio_sem"]) == pytest.approx(math.log10(4) / 2) and r["reaches_1"] == "no"
    assert r["hi_spacing_m"] == "0.002" and r["wall_hi"] == "bumpy a=1d d_w=1d μ=0 hex" and r["regime_counts"] == "steady:2"
    # T_lo 4, 4 and T_hi 10, 10: no spread, so no band, and nothing to say about reaching 1
    r = rows["FR-BS_hi.spacing0.004"]
    assert float(r["ratio"]) == pytest.approx(2.5) and float(r["log10_ratio_sem"]) == 0.0 and r["reaches_1"] == "no"


def test_wall_design_single_seed_and_missing_temperatures():
    rows = [{"walls": "A-B", "phi": "0.35", "regime": "steady", "temperature_lo_final": 2.0, "temperature_hi_final": 4.0},
            {"walls": "C-D", "phi": "0.35", "regime": "steady", "temperature_lo_final": 0.0, "temperature_hi_final": 4.0},
            {"walls": "C-D", "phi": "0.35", "regime": "steady", "temperature_lo_final": None, "temperature_hi_final": 4.0}]
    a, c = walldesign.design_rows(rows)
    assert a["ratio"] == pytest.approx(2.0) and a["ratio_low"] is None and a["reaches_1"] == "" and a["n_ratio"] == 1
    assert c["ratio"] is None and c["n_ratio"] == 0 and c["n_seeds"] == 2 and c["T_lo_mean"] == 0.0


# ---- the report's sentence ------------------------------------------------------------------


def test_finding_names_the_design_whose_ratio_reaches_one(tmp_path):
    # hi spacing 0.003 at seeds T_lo 2, 4 and T_hi 2.5, 2.5: ratios 1.25, 0.625, band 0.625 .. 1.25
    cfg = study(**{"wall_hi.spacing": [0.002, 0.003]})
    temps = {("FR-BS_hi.spacing0.002", 1): (1.0, 10.0), ("FR-BS_hi.spacing0.002", 2): (1.0, 12.0),
             ("FR-BS_hi.spacing0.003", 1): (2.0, 2.5), ("FR-BS_hi.spacing0.003", 2): (4.0, 2.5)}
    runs, mf, pf, designs = _design_study(tmp_path, cfg, temps)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv", tmp_path / "w.csv", designs=designs)
    (s,) = walldesign.findings(aggregate.read_csv(tmp_path / "w.csv"), 0.002)
    assert s.startswith("At φ̄ = 0.35 (2 wall designs), one of them reaches T_hi/T_lo = 1 within one standard error")
    assert ("the closest to 1 is FR-BS_hi.spacing0.003 (lo flat-rough (flat μ=0.5); hi bumpy a=1.5d d_w=1d μ=0 hex): "
            f"T_hi/T_lo = {math.sqrt(1.25 * 0.625):.3g} (0.625 to 1.25 over 2 seeds, one standard error)") in s


def test_finding_says_no_design_reaches_one_and_where_the_trend_points(tmp_path):
    # ratios 5 (2.5..10), 3.54 (2.5..5), 2.5: every design leaves the hi wall hotter, less so with larger spacing
    cfg, t = _spacing_study(tmp_path)
    (s,) = walldesign.findings(aggregate.read_csv(t / "wall_design.csv"), 0.002)
    assert "no design reaches T_hi/T_lo = 1 within its uncertainty" in s
    assert "The closest is FR-BS_hi.spacing0.004 (lo flat-rough (flat μ=0.5); hi bumpy a=2d d_w=1d μ=0 hex): T_hi/T_lo = 2.5" in s
    assert "Every design leaves the hi wall hotter than the lo wall." in s
    slope = (math.log10(2.5) - math.log10(5.0)) / 1.0  # per d, least squares through the three geometric means
    fit = [math.log10(5.0), math.log10(math.sqrt(12.5)), math.log10(2.5)]
    xs = [1.0, 1.5, 2.0]
    ls = sum((x - 1.5) * (y - sum(fit) / 3) for x, y in zip(xs, fit)) / sum((x - 1.5) ** 2 for x in xs)
    assert ls == pytest.approx(slope)
    assert f"with hi spacing a log10 T_hi/T_lo falls by {abs(ls):.3g} per d" in s
    assert s.endswith("The trend points toward 1 with larger hi spacing a.")


def test_finding_when_the_ratio_crosses_one_between_designs(tmp_path):
    cfg = study(**{"wall_hi.friction": [0, 0.5]})
    temps = {("FR-BS_hi.friction0", 1): (1.0, 10.0), ("FR-BS_hi.friction0", 2): (1.0, 11.0),
             ("FR-BS_hi.friction0.5", 1): (10.0, 2.0), ("FR-BS_hi.friction0.5", 2): (10.0, 2.2)}
    runs, mf, pf, designs = _design_study(tmp_path, cfg, temps)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv", tmp_path / "w.csv", designs=designs)
    (s,) = walldesign.findings(aggregate.read_csv(tmp_path / "w.csv"), 0.002)
    assert "no design reaches T_hi/T_lo = 1" in s
    assert "T_hi/T_lo crosses 1 inside the grid (above 1 for 1 designs, below for 1): between FR-BS_hi.friction0" in s
    assert "toward 1 with" not in s  # across 1 there is no single direction


def test_finding_leaves_out_designs_with_the_same_wall_on_both_sides(tmp_path):
    cfg = validated({"study": "s", "grid": {"walls": ["FR-FR", "BS-BS", "FR-BS"], "phi": [0.35], "seeds": [1, 2]}})
    temps = {("FR-FR", 1): (1.0, 1.0), ("FR-FR", 2): (1.0, 1.1), ("BS-BS", 1): (5.0, 5.0), ("BS-BS", 2): (5.0, 4.0),
             ("FR-BS", 1): (1.0, 200.0), ("FR-BS", 2): (2.0, 200.0)}
    runs, mf, pf, designs = _design_study(tmp_path, cfg, temps)
    aggregate.aggregate(runs, mf, pf, tmp_path / "r.csv", tmp_path / "f.csv", tmp_path / "w.csv", designs=designs)
    rows = aggregate.read_csv(tmp_path / "w.csv")
    assert [walldesign.symmetric(r) for r in rows] == [True, True, False]
    (s,) = walldesign.findings(rows, 0.002)
    assert s.startswith("At φ̄ = 0.35 (1 wall design, leaving out FR-FR, BS-BS: the same wall on both sides, T_hi/T_lo = 1 by symmetry), "
                        "no design reaches T_hi/T_lo = 1 within its uncertainty")
    assert "The closest is FR-BS (lo flat-rough (flat μ=0.5); hi bumpy-smooth (bumpy a=1d d_w=1d μ=0 hex)): T_hi/T_lo = 141" in s
    # FR-FR, BS-BS, FR-BS differ in both walls' geometry and friction, and BS walls (only) have spacing 1 d
    assert walldesign.varied(rows) == ["lo_geometry", "lo_friction", "hi_geometry", "hi_friction"]
    (s,) = walldesign.findings(rows[:2], 0.002)
    assert "every design has the same wall on both sides (FR-FR, BS-BS)" in s


# ---- figures and report ---------------------------------------------------------------------


def _prov(name, inputs):
    return provenance.figure_provenance(name, "unit", inputs, [], f"snakemake --force {name}.png", extra={"dpi": 60})


def test_fig7_and_a_regime_map_of_wall_designs_carry_their_provenance(tmp_path):
    cfg, t = _spacing_study(tmp_path)
    out = tmp_path / "fig"
    fig7_wall_ratio(str(t / "wall_design.csv"), 0.002, out / "fig7.png", out / "fig7.pdf", _prov("fig7", [str(t / "wall_design.csv")]))
    designs = cwflow.wall_designs(cfg)
    fig2_regime_map(str(t / "frequencies.csv"), list(designs), ["0.35"], out / "fig2.png", out / "fig2.pdf",
                            _prov("fig2", [str(t / "frequencies.csv")]), labels=[d["short"] for d in designs.values()])
    for k in (2, 7):
        for meta in (provenance.read_png_text(out / f"fig{k}.png"), provenance.read_pdf_info(out / f"fig{k}.pdf")):
            prov = json.loads(meta["Provenance"])
            assert prov["figure"] == f"fig{k}" and prov["inputs"][0]["sha256"] == cwflow.sha256_file(prov["inputs"][0]["path"])
    assert walldesign.varied(aggregate.read_csv(t / "wall_design.csv")) == ["hi_spacing_m"]
    # a table without any ratio (or without varied parameters) still gives a figure
    empty = tmp_path / "empty.csv"
    empty.write_text(",".join(walldesign.COLUMNS) + "\n")
    fig7_wall_ratio(str(empty), 0.002, out / "e.png", out / "e.pdf", _prov("fig7", [str(empty)]))
    assert (out / "e.png").stat().st_size > 1000


def _report(root, cfg, tables, figure_files=()):
    """The report of cfg's runs (written by _design_study) and their tables: (context, html)."""
    cfg = {**cfg, "study": "unit"}
    (root / "study.yaml").write_text(yaml.safe_dump(cfg))
    (root / "analysis.yaml").write_text("analysis: {}\n")
    runs = cwflow.grid_runs(cfg)
    prov = [str(root / "runs" / w / f"phi{p}" / f"seed{s}" / "provenance.json") for w, p, s in runs]
    met = [p.replace("provenance.json", "metrics.json") for p in prov]
    ctx = report.build_report(str(REPO / "reports/index.html.j2"), root / "index.html", study_cfg=cfg, configfiles=[],
                              study_yaml="study.yaml", analysis_yaml="analysis.yaml", regimes_csv=str(tables / "regimes.csv"),
                              frequencies_csv=str(tables / "frequencies.csv"), figure_files=[str(f) for f in figure_files],
                              provenance_files=prov, chute="/bin/true", analyze="/bin/true", metrics_files=met,
                              wall_design_csv=str(tables / "wall_design.csv"))
    return ctx, (root / "index.html").read_text().replace("&#39;", "'")


def _section(html):
    """The report's wall-design section: from its anchor to the next section's heading."""
    start = html.index('id="wall-design"')
    return html[html.rindex("<", 0, start):html.index('<h2 id="runs">')]


def _study_with_temperatures(root, cfg, temps):
    runs, mf, pf, designs = _design_study(root / "runs", cfg, temps)
    t = root / "tables"
    aggregate.aggregate(runs, mf, pf, t / "regimes.csv", t / "frequencies.csv", t / "wall_design.csv", designs=designs)
    return t


def test_wall_design_question_is_asked_only_where_a_wall_design_varies(tmp_path):
    def rows(cfg, temps, name):
        return aggregate.read_csv(_study_with_temperatures(tmp_path / name, cfg, temps) / "wall_design.csv")

    paper = validated({"study": "s", "grid": {"walls": ["FR-FR", "BS-BS", "FR-BS"], "phi": [0.35], "seeds": [1]}})
    q = walldesign.question(rows(paper, {(w, 1): (1.0, 2.0) for w in ("FR-FR", "BS-BS", "FR-BS")}, "paper"))
    assert q == {"asked": False, "why": "This study varies no wall's design: its wall configurations (FR-FR, BS-BS, FR-BS) carry "
                 "no wall axis (grid wall_lo.<key>, wall_hi.<key>) and FR-BS is the only one with different walls on its two "
                 "sides, so there are no designs to compare; their near-wall temperatures are in tables/wall_design.csv."}
    sym = validated({"study": "s", "grid": {"walls": ["FR-FR", "BS-BS"], "phi": [0.35], "seeds": [1]}})
    q = walldesign.question(rows(sym, {(w, 1): (1.0, 1.0) for w in ("FR-FR", "BS-BS")}, "sym"))
    assert not q["asked"] and "every one has the same wall on both sides" in q["why"]
    # a wall axis: the hi wall's friction, one value only, still a design of the study's own
    axis = study(**{"wall_hi.friction": [0.5]})
    assert walldesign.question(rows(axis, {("FR-BS_hi.friction0.5", s): (1.0, 2.0) for s in (1, 2)}, "axis"))["asked"]
    # no axis, but two designs with different walls that differ in the hi wall's spacing (wall_kinds codes)
    kinds = validated({"study": "s", "grid": {"walls": ["FR-BA", "FR-BB"], "phi": [0.35], "seeds": [1]},
                       "wall_kinds": {"FR": "flat-rough", "BA": {"geometry": "bumpy", "friction": 0, "spacing": 0.002},
                                      "BB": {"geometry": "bumpy", "friction": 0, "spacing": 0.003}}})
    assert walldesign.question(rows(kinds, {("FR-BA", 1): (1.0, 2.0), ("FR-BB", 1): (1.0, 3.0)}, "kinds"))["asked"]


def test_report_of_the_default_study_has_no_wall_design_question_but_one_line(in_tmp):
    # params/quick.yaml's own grid: FR-FR and BS-BS at 13 and 12 solid fractions, FR-BS at 6
    cfg = validated(yaml.safe_load((REPO / "params" / "quick.yaml").read_text()))
    labels = {w for w, _, _ in cwflow.grid_runs(cfg)}
    assert labels == {"FR-FR", "BS-BS", "FR-BS"}
    temps = {("FR-FR", s): (1.0, 1.1) for s in (1, 2)} | {("BS-BS", s): (5.0, 4.0) for s in (1, 2)} | \
            {("FR-BS", s): (1.0, 200.0) for s in (1, 2)}
    ctx, html = _report(in_tmp, cfg, _study_with_temperatures(in_tmp, cfg, temps))
    # one row per walls label x phi: seed 2 of FR-FR at 0.56 and of BS-BS at 0.60 joins its cell
    assert len(aggregate.read_csv(in_tmp / "tables" / "wall_design.csv")) == 13 + 12 + 6
    assert ctx["wall_design_question"]["asked"] is False and ctx["wall_design"] == [] and ctx["wall_findings"] == []
    section = _section(html)
    assert section.strip() == (
        '<p id="wall-design"><strong>Wall designs.</strong> This study varies no wall\'s design: its wall configurations '
        "(FR-FR, BS-BS, FR-BS) carry no wall axis (grid wall_lo.&lt;key&gt;, wall_hi.&lt;key&gt;) and FR-BS is the only "
        "one with different walls on its two sides, so there are no designs to compare; their near-wall temperatures are "
        "in tables/wall_design.csv.</p>")
    assert html.count('id="wall-design"') == 1 and "<h2 id=\"wall-design\">" not in html
    assert "every design has the same wall on both sides" not in html and "At φ̄ =" not in html


def test_report_of_a_wall_design_study_puts_each_finding_in_its_table_rows(in_tmp):
    # params/wall-design.yaml's own grid: 20 hi-wall designs at phi 0.35, two seeds. T_lo 1 and 1.2
    # for seeds 1 and 2, T_hi = k for both with k = 1000 a + 200 d_w + 0.2 mu_w (a, d_w in m): the
    # ratio's geometric mean is k / sqrt(1.2), its s.e. log10(1.2) / 2, so no design reaches 1 and
    # the closest is a = 0.002, d_w = 0.001, mu_w = 0 (k = 2.2)
    cfg = validated(yaml.safe_load((REPO / "params" / "wall-design.yaml").read_text()))
    designs = cwflow.wall_designs(cfg)
    assert len(designs) == 20

    def k(label):
        hi = designs[label]["hi"]["params"]
        return 1000 * hi["spacing"] + 200 * hi["diameter"] + 0.2 * hi["friction"]

    temps = {(w, s): ((1.0, 1.2)[s - 1], k(w)) for w in designs for s in (1, 2)}
    closest = min(designs, key=k)
    hi = designs[closest]["hi"]["params"]
    assert (hi["spacing"], hi["diameter"], hi["friction"]) == (0.002, 0.001, 0)
    t = _study_with_temperatures(in_tmp, cfg, temps)
    fig = in_tmp / "figures"
    fig7_wall_ratio(str(t / "wall_design.csv"), 0.002, fig / "fig7_wall_ratio.png", fig / "fig7_wall_ratio.pdf",
                    _prov("fig7_wall_ratio", [str(t / "wall_design.csv")]))
    ctx, html = _report(in_tmp, cfg, t, [fig / "fig7_wall_ratio.png"])
    assert ctx["wall_design_question"]["asked"] is True
    (finding,) = ctx["wall_findings"]
    assert finding.startswith("At φ̄ = 0.35 (20 wall designs), no design reaches T_hi/T_lo = 1 within its uncertainty. "
                              f"The closest is {closest} ")
    assert f"T_hi/T_lo = {2.2 / math.sqrt(1.2):.3g} ({2.2 / 1.2:.3g} to {2.2:.3g} over 2 seeds, one standard error)" in finding
    section = _section(html)
    assert section.startswith('<h2 id="wall-design">Wall designs: which wall agitates the flow as much as the wall opposite?</h2>')
    # the finding is a cell of the table, spanning the 20 rows of its solid fraction, and no paragraph
    rows = re.findall(r"<tr[ >].*?</tr>", section, re.S)
    assert len(rows) == 1 + 20 and rows[0].endswith("<th>finding at this φ̄</th></tr>")
    assert f'<td class="finding" rowspan="20">{finding}</td></tr>' in rows[1]
    assert all('class="finding"' not in r for r in rows[2:])
    assert "<strong>At φ̄" not in section and section.count("<p>") == 1 and finding not in section.split("<table>")[0]
    # every design's row, its T_hi/T_lo, and the closest one marked
    for w in designs:
        (row,) = [r for r in rows[1:] if f"<td><code>{w}</code></td>" in r]
        assert f'<td class="num">{k(w) / math.sqrt(1.2):.3g}</td>' in row and row.startswith(
            '<tr class="closest">' if w == closest else "<tr>")
    assert "Near-wall temperature ratio T_hi/T_lo" in html  # fig7's caption
    assert cwflow.sha256_file(t / "wall_design.csv") in html


def test_report_rows_order_the_designs_by_phi_with_one_finding_each(tmp_path):
    # two solid fractions, the designs listed by walls first in the table: the report groups them by phi
    cfg = study(**{"wall_hi.spacing": [0.002, 0.003]}, phi=[0.50, 0.35])
    temps = {("FR-BS_hi.spacing0.002", s): (1.0, 10.0) for s in (1, 2)} | {("FR-BS_hi.spacing0.003", s): (2.0, 2.5) for s in (1, 2)}
    rows = aggregate.read_csv(_study_with_temperatures(tmp_path, cfg, temps) / "wall_design.csv")
    out = walldesign.report_rows(rows, 0.002)
    assert [(r["phi"], r["walls"], r["finding_rows"], r["closest"]) for r in out] == [
        ("0.35", "FR-BS_hi.spacing0.002", 2, False), ("0.35", "FR-BS_hi.spacing0.003", 0, True),
        ("0.50", "FR-BS_hi.spacing0.002", 2, False), ("0.50", "FR-BS_hi.spacing0.003", 0, True)]
    assert [r["finding"] for r in out if r["finding"]] == walldesign.findings(rows, 0.002)
    assert out[0]["finding"].startswith("At φ̄ = 0.35 ") and out[2]["finding"].startswith("At φ̄ = 0.50 ")


# ---- Snakemake itself -----------------------------------------------------------------------


def _workdir(tmp_path):
    """A working directory that looks like a fresh clone to Snakemake's planning (sources linked)."""
    for name in ("CMakeLists.txt", "engine", "reports"):
        (tmp_path / name).symlink_to(REPO / name)
    return tmp_path


def test_snakemake_writes_a_wall_axis_run_config_through_the_walls_wildcard(tmp_path):
    cfg = yaml.safe_load((REPO / "params" / "smoke.yaml").read_text())
    cfg["study"] = "axes"
    cfg["grid"] = {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1], "wall_hi.spacing": [0.002, 0.003]}
    cfg.pop("branches", None)  # smoke's branch starts from an FR-FR run this grid does not have
    (tmp_path / "axes.yaml").write_text(yaml.safe_dump(cfg))
    target = "results/axes/runs/FR-BS_hi.spacing0.003/phi0.35/seed1/config.yaml"
    res = subprocess.run([SNAKEMAKE, "--cores", "1", "--configfile", "axes.yaml", "--snakefile", str(REPO / "Snakefile"), target],
                         cwd=_workdir(tmp_path), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    rc = yaml.safe_load((tmp_path / target).read_text())
    assert rc["walls"] == {"lo": "flat-rough", "hi": {"diameter": 0.002, "friction": 0.0, "geometry": "bumpy", "lattice": "hex", "spacing": 0.003}}


def test_snakemake_plans_the_wall_design_study(tmp_path):
    res = subprocess.run([SNAKEMAKE, "-n", "--cores", "2", "--configfile", str(REPO / "params/wall-design.yaml"),
                          "--snakefile", str(REPO / "Snakefile")], cwd=_workdir(tmp_path), capture_output=True, text=True, timeout=300)
    text = res.stdout + res.stderr
    assert res.returncode == 0, text[-3000:]
    # simulate is a checkpoint whose output is the run's outcome.json (completed or unresolved)
    planned = set(re.findall(r"^checkpoint simulate:\n(?:    .*\n)*?    output: (\S+?)(?:,|\n)", text, re.M))
    cfg = validated(yaml.safe_load((REPO / "params/wall-design.yaml").read_text()))
    assert planned == {f"results/wall-design/runs/{w}/phi{p}/seed{s}/outcome.json" for w, p, s in cwflow.grid_runs(cfg)}
    assert len(planned) == 40
    assert "fig7_wall_ratio" in text and "results/wall-design/tables/wall_design.csv" in text


@pytest.mark.parametrize("grid, message", [
    ({"wall_hi.colour": [1]}, "grid.wall_hi.colour: wall key 'colour' is not one of"),
    ({"wall_hi.diameter": [0.003]}, "spacing 0.002 m < diameter 0.003 m"),
])
def test_snakemake_refuses_a_bad_wall_axis_before_planning(tmp_path, grid, message):
    cfg = yaml.safe_load((REPO / "params" / "smoke.yaml").read_text())
    cfg["grid"] = {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1], **grid}
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(cfg))
    res = subprocess.run([SNAKEMAKE, "-n", "--configfile", "bad.yaml", "--snakefile", str(REPO / "Snakefile")],
                         cwd=_workdir(tmp_path), capture_output=True, text=True, timeout=300)
    assert res.returncode != 0 and message in res.stdout + res.stderr, res.stdout[-2000:] + res.stderr[-2000:]
    assert not (tmp_path / "results").exists()
