"""run.h5 of a real `chute run`, read with h5py: the layout of docs/design.md §3 (checked by
tests/output/check_run_h5.py, including run.xdmf), and /series values recomputed independently
from the /snapshots taken at the same instants (mass-weighted com, mean velocity, kinetic
energy, granular temperature of the box and of the wall slabs)."""
import math
import sys

import h5py
import numpy as np
import pytest

from robustlib import REPO, checkpoint_step, kill, run, run_config_text, start, wait_for, write

sys.path.insert(0, str(REPO / "tests" / "output"))
import check_run_h5  # noqa: E402

T_END, SAMPLE, PROFILE, DENSITY, LAYER = 0.004, 5.0e-4, 0.002, 2500.0, 0.004


@pytest.fixture(scope="module")
def run_file(chute, tmp_path_factory):
    d = tmp_path_factory.mktemp("runfile")
    config = write(d / "config.yaml",
                   run_config_text(T_END, sample_every=SAMPLE, profile_every=PROFILE,
                                   snapshots=[0.0, 0.002, T_END]))
    rc, _, err = run(chute, config, d / "run.h5")
    assert rc == 0, err[-2000:]
    return str(d / "run.h5")


def test_layout_and_xdmf(run_file):
    with h5py.File(run_file, "r") as f:
        n = int(f.attrs["n_particles"])
    errors = check_run_h5.check(run_file, snapshots=3, particles=n, bins=6, windows=2)
    assert not errors, "\n".join(errors)


def snapshot_observables(g):
    r = g["radius"][()]
    m = DENSITY * 4.0 / 3.0 * math.pi * r**3
    x, v = g["position"][()], g["velocity"][()]

    def temperature(sel):
        if not sel.any():
            return 0.0
        u = (m[sel, None] * v[sel]).sum(0) / m[sel].sum()
        return float((m[sel] * ((v[sel] - u) ** 2).sum(1)).sum() / (3 * m[sel].sum()))

    everything = np.ones(len(r), bool)
    return {
        "com": (m[:, None] * x).sum(0) / m.sum(),
        "vel": (m[:, None] * v).sum(0) / m.sum(),
        "ke": float(0.5 * (m * (v**2).sum(1)).sum()),
        "temperature": temperature(everything),
        "temperature_lo": temperature(x[:, 2] <= LAYER),
        "temperature_hi": temperature(x[:, 2] >= 0.012 - LAYER),
    }


def test_series_rows_agree_with_snapshots_taken_at_the_same_time(run_file):
    with h5py.File(run_file, "r") as f:
        t = f["series/t"][()]
        assert len(t) >= round(T_END / SAMPLE), f"only {len(t)} series rows"
        np.testing.assert_allclose(np.diff(t), SAMPLE, rtol=1e-9, err_msg="rows not every sample_every")
        checked = 0
        for k in f["snapshots"]:
            g = f["snapshots"][k]
            rows = np.flatnonzero(np.isclose(t, g.attrs["t"], rtol=0, atol=1e-12))
            if len(rows) == 0:
                continue
            i, want = rows[0], snapshot_observables(g)
            for name in ("com", "vel"):
                np.testing.assert_allclose(f["series"][name][i], want[name], rtol=1e-12, atol=1e-15,
                                           err_msg=f"/series/{name} at t = {t[i]}")
            for name in ("ke", "temperature", "temperature_lo", "temperature_hi"):
                assert f["series"][name][i] == pytest.approx(want[name], rel=1e-9, abs=1e-18), (
                    f"/series/{name} at t = {t[i]}")
            checked += 1
        assert checked >= 2, "no snapshot coincides with a /series row"


def test_early_flow_falls_freely(run_file):
    """Released from near rest: for the first milliseconds the mean flow velocity is -g t
    (docs/design.md §5, measured with LIGGGHTS to 0.1 %), whatever the walls do to a few particles."""
    with h5py.File(run_file, "r") as f:
        t, vy = f["series/t"][()], f["series/vel"][:, 1]
        g = float(f.attrs["g"])
    assert g == pytest.approx(9.81)
    np.testing.assert_allclose(vy - vy[0], -g * (t - t[0]), atol=0.02 * g * T_END,
                               err_msg="mean vy does not follow free fall")


def test_profiles_conserve_volume_and_fall_with_the_flow(run_file):
    """Exact sphere-slab volumes: the bins' mean solid fraction is phi_actual (only the slivers of
    spheres pressed into a wall are lost). Each window's vy is that of free fall at the mean time
    of the samples it averages (samples after the window's start up to its end)."""
    with h5py.File(run_file, "r") as f:
        phi, t_win, vy = f["profiles/phi"][()], f["profiles/t"][()], f["profiles/vy"][()]
        phi_actual, g = float(f.attrs["phi_actual"]), float(f.attrs["g"])
    np.testing.assert_allclose(t_win, [PROFILE, 2 * PROFILE], rtol=1e-12)
    np.testing.assert_allclose(phi.mean(axis=1), phi_actual, rtol=2e-3,
                               err_msg="bin-averaged solid fraction differs from phi_actual")
    for w, t_end in enumerate(t_win):
        samples = np.arange(t_end - PROFILE + SAMPLE, t_end + SAMPLE / 2, SAMPLE)
        # Per bin, ~20 particles keep the random release velocities (scale 0.01 m/s) about the
        # fall; across the 6 bins that noise averages down to ~1 mm/s.
        want = -g * samples.mean()
        np.testing.assert_allclose(vy[w], want, atol=0.01, err_msg=f"window {w}: vy profile")
        assert abs(vy[w].mean() - want) < 0.003, (
            f"window {w}: bin-mean vy {vy[w].mean():.5f} m/s, free fall {want:.5f} m/s")


@pytest.mark.parametrize("source", ["run", "checkpoint"])
def test_run_starts_from_the_last_snapshot_of_a_run_or_a_checkpoint(run_file, chute, tmp_path,
                                                                    source):
    """particles.initial.file = an HDF5 run (its last snapshot) or checkpoint (its state)."""
    if source == "run":
        start_file = run_file
        with h5py.File(run_file, "r") as f:
            last = max(f["snapshots"], key=lambda k: f["snapshots"][k].attrs["t"])
            want = {n: f["snapshots"][last][n][()] for n in ("position", "velocity", "omega", "radius")}
    else:
        config = write(tmp_path / "long.yaml", run_config_text(1.0, checkpoint_every=0.05))
        out = tmp_path / "long.h5"
        start_file = str(out) + ".checkpoint.h5"
        proc = start(chute, config, out)
        wait_for(lambda: checkpoint_step(start_file) is not None, 60, proc, "a checkpoint")
        kill(proc)
        with h5py.File(start_file, "r") as f:
            want = {n: f["state"][n][()] for n in ("position", "velocity", "omega", "radius")}
    config = write(tmp_path / "config.yaml",
                   run_config_text(0.001, initial_file=start_file, snapshots=[0.0, 0.001]))
    rc, _, err = run(chute, config, tmp_path / "run.h5")
    assert rc == 0, err[-2000:]
    with h5py.File(tmp_path / "run.h5", "r") as f:
        assert int(f.attrs["n_particles"]) == len(want["radius"])
        first = f["snapshots/0"]
        assert first.attrs["t"] == 0.0
        for name, value in want.items():
            assert np.array_equal(first[name][()], value), f"{name} not carried over from {source}"
