"""What a figure shows of the grid (cwflow/figchoice.py): the grid value nearest a target, fig4's
times, and each figure's wall designs and runs."""

from __future__ import annotations

import pytest

from chutewave_workflow import cwflow


def test_fig4_times_are_the_papers_once_the_run_lasts_past_them():
    assert cwflow.fig4_times([0, 20, 35, 45, 50, 60], 60.0, 400) == [0, 20, 35, 45, 50, 60]
    assert cwflow.fig4_times([0, 20, 60], 4.0, 400) == pytest.approx([0, 0.2, 0.6])


def test_scaled_snapshot_times_and_nearest_grid_value():
    assert cwflow.scaled_times([0, 20, 35, 60], 4.0, 400) == pytest.approx([0, 0.2, 0.35, 0.6])
    assert cwflow.nearest(["0.25", "0.33", "0.45"], 0.35) == "0.33"
    assert cwflow.phi_dir(0.2) == "phi0.20"
