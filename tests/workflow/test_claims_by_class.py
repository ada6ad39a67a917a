"""The claims, fig8 and fig11 pick their walls by wall class (regimes.csv's wall_class: FR-FR,
BS-BS, FR-BS), not by the codes a study gives its walls (issue 30, item 5)."""

from __future__ import annotations

from chutewave_workflow import aggregate
from chutewave_workflow import claims
from chutewave_workflow import tables
from chutewave_workflow.figs import fig11_bifurcation


def run(walls, phi, regime, wall_class, seed=1, f=None):
    return {"walls": walls, "phi": f"{phi:.2f}", "seed": str(seed), "regime": regime, "wall_class": wall_class,
            "scaled_frequency": "" if f is None else str(f), "frequency_hz": "" if f is None else str(10 * f),
            "amplitude_m": "" if f is None else "0.0001", "temperature_lo_final": "", "temperature_hi_final": ""}


def _freq(runs):
    return [{k: ("" if v is None else str(v)) for k, v in r.items()} for r in aggregate.frequency_rows(runs)]


# A flat-rough pair coded FX-FX: accelerated at 0.20, oscillatory at 0.35, steady at 0.50, jammed at 0.62,
# the paper's order; and a pair coded FR-FR whose walls are in fact bumpy-smooth (class BS-BS),
# jammed at 0.20 and accelerated at 0.62, the order reversed.
FX_STUDY = [run("FX-FX", 0.20, "accelerated", "FR-FR"), run("FX-FX", 0.35, "oscillatory", "FR-FR", f=0.3),
            run("FX-FX", 0.50, "steady", "FR-FR"), run("FX-FX", 0.62, "jammed", "FR-FR"),
            run("FR-FR", 0.20, "jammed", "BS-BS"), run("FR-FR", 0.35, "oscillatory", "BS-BS", f=0.2),
            run("FR-FR", 0.62, "accelerated", "BS-BS")]


def test_a_flat_rough_wall_named_fx_still_gets_its_regime_order_claim():
    # four agreeing seeds a cell: each cell's majority is decided (Wilson's lower bound 4/7.84 > 0.5)
    study = [{**r, "seed": str(s)} for r in FX_STUDY for s in (1, 2, 3, 4)]
    walls = tables.Walls(study)
    assert (walls.flat, walls.bumpy) == ("FX-FX", "FR-FR")
    c = claims.regime_order(study, walls)
    assert c["verdict"] == "supported", c
    assert c["finding"].startswith("FX-FX majority regime by phi: 0.20: accelerated, 0.35: oscillatory, 0.50: steady, "
                                   "0.62: jammed."), c["finding"]
    # by code the FR-FR rows (bumpy-smooth walls) would give the reversed order: contradicted
    by_code = claims.regime_order(study, tables.Walls([{**r, "wall_class": ""} for r in study]))
    assert by_code["verdict"] == "contradicted" and by_code["finding"].startswith("FR-FR majority"), by_code
    # one seed a cell decides no majority
    assert claims.regime_order(FX_STUDY, tables.Walls(FX_STUDY))["verdict"] == "undecided"


def test_every_claim_reads_the_pairs_of_their_class():
    c = {x["id"]: x for x in claims.evaluate(FX_STUDY, _freq(FX_STUDY))}
    # FX-FX waves at one phi, the bumpy-smooth pair (coded FR-FR) at one: not wider
    assert c["bs-wider"]["finding"] == ("Grid solid fractions at which a seed sustains an oscillation: FX-FX 1 "
                                        "(0.35 (1 of 1 seed)), FR-FR 1 (0.35 (1 of 1 seed)).")
    assert c["bs-wider"]["verdict"] == "contradicted"
    # both oscillate at 0.35, the flat-rough pair faster (0.3 > 0.2)
    assert c["fr-faster"]["verdict"] == "supported" and c["fr-faster"]["finding"].startswith("phi 0.35: FX-FX 0.3")
    assert c["symmetric-sustained"]["data"] == {"sustained": 2, "decaying": 0}
    assert c["asymmetric-decays"]["finding"] == "FR-BS is not in this study's grid."


def test_designs_with_wall_axes_are_not_the_plain_pair_of_their_class():
    runs = [run("FR-FR_hi.friction0.2", 0.35, "oscillatory", "FR-FR", f=0.5), run("FR-FR", 0.35, "steady", "FR-FR"),
            run("FX-FX", 0.35, "jammed", "FR-FR")]
    assert tables.Walls(runs).flat == "FR-FR"  # the first plain pair of that class in table order
    assert tables.Walls(runs[:1]).flat is None and tables.Walls(runs[:1]).symmetric() == ("FR-FR", "BS-BS")


def test_a_reading_code_takes_the_place_of_the_bumpy_smooth_class():
    runs = [run("FX-FX", 0.35, "oscillatory", "FR-FR", f=0.3), run("BY-BY", 0.35, "oscillatory", "BS-BS", f=0.2),
            run("BS-BS", 0.35, "jammed", "BS-BS"), run("FX-BY", 0.35, "decaying", "FR-BS", f=0.1),
            run("FX-BS", 0.35, "steady", "FR-BS")]
    walls = tables.Walls(runs, bumpy="BY")
    assert (walls.flat, walls.bumpy, walls.mixed) == ("FX-FX", "BY-BY", "FX-BY")
    assert (tables.Walls(runs).bumpy, tables.Walls(runs).mixed) == ("BY-BY", "FX-BY")  # first of each class
    assert claims.asymmetric_decays(runs, bumpy="BY")["data"] == {"decaying": 1, "sustained": 0}
    assert claims.asymmetric_decays(runs, bumpy="BQ")["finding"] == "FX-BQ is not in this study's grid."


def test_fig11_shows_the_symmetric_pairs_by_class():
    runs = [run("FX-FX", 0.35, "oscillatory", "FR-FR", f=0.3), run("FR-FR", 0.35, "steady", "BS-BS"),
            run("FR-BS", 0.35, "steady", "FR-BS")]
    assert fig11_bifurcation._walls_shown(runs, []) == ["FX-FX", "FR-FR"]
    assert fig11_bifurcation._walls_shown(runs[2:], [{"walls": "FR-BS"}]) == ["FR-BS"]
