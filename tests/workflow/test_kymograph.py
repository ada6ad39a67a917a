"""fig10 (issue 23, item 3): the kymograph reads the engine's /profiles_window of the oscillating
run fig3 shows, says how many profiles it has per period, and falls back to /profiles."""

from __future__ import annotations

import h5py
import numpy as np
from conftest import write_metrics, write_run_h5

from chutewave_workflow.figs import fig10_kymograph as k10


def _with_profiles(h5, group, t, bins=6, lz=0.012, freq=3.0):
    with h5py.File(h5, "a") as f:
        g = f.create_group(group)
        g["z_edges"] = np.linspace(0.0, lz, bins + 1)
        g["t"] = t
        z = 0.5 * (g["z_edges"][1:] + g["z_edges"][:-1])
        # a plug that moves across the gap at freq: phi peaks where z_COM is
        centre = lz / 2 + 2e-3 * np.sin(2 * np.pi * freq * t)
        g["phi"] = 0.5 * np.exp(-((z[None, :] - centre[:, None]) / 2e-3) ** 2)
        g["vy"] = -1.0 - 0.1 * np.arange(bins)[None, :] - 0.01 * t[:, None]  # a value per cell
        g["temperature"] = np.zeros((len(t), bins))


def _capture(monkeypatch):
    seen = {}

    def fake_save(fig, png, pdf, prov):
        import matplotlib.pyplot as plt

        from matplotlib.collections import QuadMesh

        # each panel's cells: the values drawn, shaped (z cells, t cells), and their edges
        meshes = []
        for ax in fig.axes:
            for c in ax.collections if ax.get_ylabel() == "z / d" else ():  # not the colour bars
                if isinstance(c, QuadMesh):
                    corners = c.get_coordinates()  # (z edges, t edges, 2): (t, z) of each corner
                    values = np.ma.getdata(c.get_array()).reshape(corners.shape[0] - 1, corners.shape[1] - 1)
                    meshes.append({"values": values, "t_edges": corners[0, :, 0], "z_edges": corners[:, 0, 1]})
        seen.update(title=fig.axes[0].get_title(), texts=[t.get_text() for ax in fig.axes for t in ax.texts],
                    n_axes=len(fig.axes), prov=prov, meshes=meshes)
        plt.close(fig)

    monkeypatch.setattr(k10, "save_figure", fake_save)
    return seen


def test_kymograph_of_the_oscillating_run_from_its_window_profiles(tmp_path, monkeypatch):
    runs = []
    for phi, regime, f in ((0.35, "steady", None), (0.50, "oscillatory", 3.0)):
        d = tmp_path / f"results/u/runs/FR-FR/phi{phi:.2f}/seed1"
        h5 = write_run_h5(d / "run.h5", walls="FR-FR", phi=phi, t_end=2.0, freq=3.0)
        write_metrics(d / "metrics.json", "FR-FR", phi, 1, regime, f)
        runs.append(("FR-FR", str(h5), str(d / "metrics.json")))
    _with_profiles(runs[1][1], "profiles", np.arange(0.5, 2.01, 0.5))
    _with_profiles(runs[1][1], "profiles_window", np.arange(1.0, 2.0, 0.01))  # 33 profiles per 1/3 s period
    choice = k10.kymograph_choice(runs)
    assert choice == runs[1], "the oscillating run, not the steady one first in the list"
    prof = k10.read_profiles(choice[1])
    assert prof["group"] == "profiles_window" and prof["phi"].shape == (100, 6)
    seen = _capture(monkeypatch)
    k10.fig10_kymograph(choice, "x.png", "x.pdf", {"command": ""})
    assert "/profiles_window, 33.3 profiles per period of 0.333 s" in seen["title"], seen["title"]
    assert "too coarse" not in seen["title"] and seen["prov"]["runs"] == [["FR-FR", "0.50", 1]]
    assert seen["n_axes"] == 4, "two panels, each with its colour bar"
    # the cells are the run's window profiles, read back from the file itself: cell (z bin k,
    # time j) holds profile j's value in bin k; z in units of d (2 mm), t edges halfway between
    # the profiles' times (0.01 s apart)
    with h5py.File(runs[1][1], "r") as f:
        g = f["profiles_window"]
        t, phi, vy, z_edges = g["t"][()], g["phi"][()], g["vy"][()], g["z_edges"][()]
    assert len(seen["meshes"]) == 2, seen["meshes"]
    for mesh, stored in zip(seen["meshes"], (phi, vy)):
        assert mesh["values"].shape == (6, 100)
        np.testing.assert_array_equal(mesh["values"], stored.T)
        np.testing.assert_allclose(mesh["z_edges"], z_edges / 0.002, rtol=1e-12)
        np.testing.assert_allclose(mesh["t_edges"], np.append(t - 0.005, t[-1] + 0.005), rtol=1e-9)
    # the phi panel's plug: at t = 1.0 s (sin(6 pi) = 0) phi peaks in the middle bins at 0.5 e^-0.25
    np.testing.assert_allclose(seen["meshes"][0]["values"][2:4, 0], 0.5 * np.exp(-0.25), rtol=1e-9)


def test_kymograph_says_when_profiles_are_too_coarse_and_when_there_is_nothing(tmp_path, monkeypatch):
    d = tmp_path / "results/u/runs/FR-FR/phi0.50/seed1"
    h5 = write_run_h5(d / "run.h5", walls="FR-FR", phi=0.5, t_end=2.0)
    write_metrics(d / "metrics.json", "FR-FR", 0.5, 1, "oscillatory", 3.0)
    _with_profiles(h5, "profiles", np.arange(0.2, 2.01, 0.2))  # 1.7 profiles per period
    seen = _capture(monkeypatch)
    k10.fig10_kymograph(("FR-FR", str(h5), str(d / "metrics.json")), "x.png", "x.pdf", {"command": ""})
    assert "/profiles, 1.7 profiles per period" in seen["title"] and "set output.profile_window" in seen["title"]
    k10.fig10_kymograph(None, "x.png", "x.pdf", {"command": ""})
    assert seen["texts"] == ["this study has no run of fig3's wall configurations: nothing to draw in space and time"]
