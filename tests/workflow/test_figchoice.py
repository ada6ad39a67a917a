"""What a figure shows of the grid (cwflow/figchoice.py): the grid value nearest a target, fig4's
times, and each figure's wall designs and runs."""

from __future__ import annotations

import pytest
from studies import validated

from chutewave_workflow import cwflow


def test_fig4_times_are_the_papers_once_the_run_lasts_past_them():
    assert cwflow.fig4_times([0, 20, 35, 45, 50, 60], 60.0, 400) == [0, 20, 35, 45, 50, 60]
    assert cwflow.fig4_times([0, 20, 60], 4.0, 400) == pytest.approx([0, 0.2, 0.6])


def test_scaled_snapshot_times_and_nearest_grid_value():
    assert cwflow.scaled_times([0, 20, 35, 60], 4.0, 400) == pytest.approx([0, 0.2, 0.35, 0.6])
    assert cwflow.nearest(["0.25", "0.33", "0.45"], 0.35) == "0.33"
    assert cwflow.phi_dir(0.2) == "phi0.20"


# FR-FR, BS-BS and FR-BS at phi 0.25, 0.35 and 0.45, seeds 1 and 2, less FR-BS at 0.35 and BS-BS
# seed 1 at 0.45 (grid.exclude); FR-BS at 0.45, seed 3, with two hi-wall spacings; FR-BS at 0.45
# runs 30 s, every other run the schema's 1 s.
EXCLUDING = [{"walls": ["FR-FR", "BS-BS", "FR-BS"], "phi": [0.25, 0.35, 0.45], "seeds": [1, 2],
              "exclude": [{"walls": "FR-BS", "phi": 0.35}, {"walls": "BS-BS", "phi": 0.45, "seed": 1}]},
             {"walls": ["FR-BS"], "phi": [0.45], "seeds": [3], "wall_hi.spacing": [0.003, 0.004]}]
LONG_FR_BS = [{"walls": "FR-BS", "phi": 0.45, "run": {"time": {"t_end": 30.0}}}]
# FR-BS with two hi-wall spacings only: no design is labelled FR-BS itself
AXES_ONLY = {"walls": ["FR-BS"], "phi": [0.35], "seeds": [1], "wall_hi.spacing": [0.003, 0.004]}


def _study(grid, figures=None, overrides=()):
    return cwflow.Study(validated({"study": "fc", "grid": grid, "overrides": list(overrides), "figures": figures or {}}))


def test_runs_of_and_grid_phis_read_plain_run_tuples():
    runs = [("FR-FR", "0.45", 1), ("FR-FR", "0.25", 2), ("BS-BS", "0.25", 1), ("FR-FR", "0.25", 1)]
    assert cwflow.runs_of(runs, "FR-FR") == [("FR-FR", "0.45", 1), ("FR-FR", "0.25", 2), ("FR-FR", "0.25", 1)]
    assert cwflow.runs_of(runs, phi="0.25") == runs[1:]
    assert cwflow.runs_of(runs, "BS-BS", "0.45") == [] and cwflow.runs_of(runs) == runs
    assert cwflow.grid_phis(runs) == ["0.25", "0.45"]


def test_a_bare_pair_code_chooses_the_first_design_of_that_pair():
    designs = _study(AXES_ONLY).designs
    assert list(designs) == ["FR-BS_hi.spacing0.003", "FR-BS_hi.spacing0.004"]
    assert cwflow.design_of(designs, "FR-BS") == "FR-BS_hi.spacing0.003"
    assert cwflow.design_of(designs, "FR-BS_hi.spacing0.004") == "FR-BS_hi.spacing0.004"
    assert cwflow.design_of(designs, "BS-BS") is None
    assert cwflow.wall_choice(designs, "BS-BS") == "BS-BS", "a choice the grid lacks is kept as written"
    assert cwflow.fig5_walls(designs, ["FR-FR", "FR-BS", "BS-BS"]) == ["FR-BS_hi.spacing0.003"]
    assert cwflow.fig5_walls(designs, ["FR-FR", "BS-BS"]) == ["FR-FR", "BS-BS"], "none in the grid: as written"
    assert cwflow.fig6_walls(designs, "FR-BS") == "FR-BS_hi.spacing0.003"
    assert cwflow.fig6_walls(designs, ["FR-BS_hi.spacing0.004", "FR-BS", "XX-YY"]) == [
        "FR-BS_hi.spacing0.004", "FR-BS_hi.spacing0.003", "XX-YY"]


def test_a_one_run_figure_takes_the_phi_nearest_among_its_own_runs():
    runs = _study(EXCLUDING).runs
    assert cwflow.grid_phis(runs) == ["0.25", "0.35", "0.45"]
    # FR-BS at 0.35 is excluded: of its 0.25 and 0.45, 0.45 is nearer 0.36; its first seed
    assert cwflow.pick_run(runs, "FR-BS", 0.36) == ("FR-BS", "0.45", 1)
    assert cwflow.pick_run(runs, "FR-BS", 0.30) == ("FR-BS", "0.25", 1)
    assert cwflow.pick_run(runs, "FR-FR", 0.36) == ("FR-FR", "0.35", 1)
    # BS-BS seed 1 is excluded at 0.45: seed 2 is the first there
    assert cwflow.pick_run(runs, "BS-BS", 0.5) == ("BS-BS", "0.45", 2)
    assert cwflow.seed_runs(runs, "FR-BS", 0.36) == [("FR-BS", "0.45", 1), ("FR-BS", "0.45", 2)]


def test_a_wall_configuration_without_runs_gives_no_run():
    runs = _study(EXCLUDING).runs
    assert cwflow.pick_run(runs, "QQ-QQ", 0.35) is None
    assert cwflow.pick_run([], "FR-FR", 0.35) is None
    assert cwflow.seed_runs(runs, "QQ-QQ", 0.35) == []
    assert cwflow.fig6_runs(runs, "QQ-QQ", 0.35) == []


def test_fig6_over_a_list_of_walls_takes_every_seed_of_each_in_the_lists_order():
    runs = _study(EXCLUDING).runs
    assert cwflow.fig6_runs(runs, ["BS-BS", "QQ-QQ", "FR-BS"], 0.44) == [
        ("BS-BS", "0.45", 2), ("FR-BS", "0.45", 1), ("FR-BS", "0.45", 2)]
    assert cwflow.fig6_runs(runs, "FR-FR", 0.2) == [("FR-FR", "0.25", 1), ("FR-FR", "0.25", 2)]
    # each configuration at its own nearest phi: the spacing designs run at 0.45 only
    assert cwflow.fig6_runs(runs, ["FR-FR", "FR-BS_hi.spacing0.004"], 0.2) == [
        ("FR-FR", "0.25", 1), ("FR-FR", "0.25", 2), ("FR-BS_hi.spacing0.004", "0.45", 3)]


def test_figure_choice_of_a_study_with_exclusions_and_an_override():
    st = _study(EXCLUDING, overrides=LONG_FR_BS, figures={
        "fig4_walls": "FR-BS", "fig4_phi": 0.36, "fig5_walls": ["XX-YY", "BS-BS", "FR-BS"],
        "fig6_walls": ["FR-BS", "QQ-QQ", "BS-BS"], "fig6_phi": 0.44})
    fc = cwflow.figure_choice(st)
    designs = ["FR-FR", "BS-BS", "FR-BS", "FR-BS_hi.spacing0.003", "FR-BS_hi.spacing0.004"]
    assert fc.walls == designs and fc.fig3_walls == designs
    assert fc.labels == [st.designs[w]["short"] for w in designs] and fc.phis == ["0.25", "0.35", "0.45"]
    assert fc.fig3_runs == st.runs and len(fc.fig3_runs) == 6 + 5 + 4 + 2
    # fig4: FR-BS at 0.45 (0.35 excluded), which the override runs for 30 s: the paper's times x 30/400
    assert fc.fig4_walls == "FR-BS" and fc.fig4_runs == [("FR-BS", "0.45", 1)] and fc.fig4_t_end == 30.0
    assert fc.fig4_times == pytest.approx([0.0, 1.5, 2.625, 3.375, 3.75, 4.5])
    assert fc.fig5_walls == ["BS-BS", "FR-BS"]
    assert fc.fig6_walls == ["FR-BS", "QQ-QQ", "BS-BS"]
    assert fc.fig6_runs == [("FR-BS", "0.45", 1), ("FR-BS", "0.45", 2), ("BS-BS", "0.45", 2)]


def test_figure_choice_without_a_run_to_show_falls_back_to_the_study_run():
    fc = cwflow.figure_choice(_study(EXCLUDING, overrides=LONG_FR_BS, figures={
        "fig4_walls": "ZZ-ZZ", "fig5_walls": ["XX-YY"], "fig6_walls": "ZZ-ZZ"}))
    # no ZZ-ZZ run: no fig4 run, whose t_end is then the study's (1 s): the paper's times x 1/400
    assert fc.fig4_walls == "ZZ-ZZ" and fc.fig4_runs == [] and fc.fig4_t_end == 1.0
    assert fc.fig4_times == pytest.approx([0.0, 0.05, 0.0875, 0.1125, 0.125, 0.15])
    assert fc.fig5_walls == ["XX-YY"] and fc.fig6_walls == "ZZ-ZZ" and fc.fig6_runs == []
    # the schema's defaults on a grid of wall-axis designs only: the bare pair FR-BS is their first
    fc = cwflow.figure_choice(_study(AXES_ONLY))
    assert fc.fig4_walls == fc.fig6_walls == "FR-BS_hi.spacing0.003"
    assert fc.fig4_runs == [("FR-BS_hi.spacing0.003", "0.35", 1)] and fc.fig4_t_end == 1.0
    assert fc.fig6_runs == [("FR-BS_hi.spacing0.003", "0.35", 1)]
    assert fc.fig5_walls == ["FR-FR", "BS-BS"], "fig5's default pairs are not in this grid: kept as written"
