"""slab_modes.py on synthetic snapshots with known slab phases and amplitudes."""

import numpy as np
import pytest

import slab_modes


def synthetic(phases, amps, f=17.0, n_per_slab=40, lx=0.05, nt=200, dt=0.004, seed=3):
    """Particles in len(phases) x-slabs; slab j's particles all sit at z = 0.025 + amps[j] sin(2 pi f t + phases[j])
    plus a fixed per-particle offset (zero mean over the slab)."""
    rng = np.random.default_rng(seed)
    ns = len(phases)
    x = np.concatenate([rng.uniform(j * lx / ns + 1e-6, (j + 1) * lx / ns - 1e-6, n_per_slab) for j in range(ns)])
    slab = np.repeat(np.arange(ns), n_per_slab)
    off = rng.normal(0, 0.002, x.size)
    for j in range(ns):
        off[slab == j] -= off[slab == j].mean()
    radii = np.full(x.size, 0.001)
    t = np.arange(nt) * dt
    pos = []
    for tk in t:
        z = 0.025 + off + np.asarray(amps)[slab] * np.sin(2 * np.pi * f * tk + np.asarray(phases)[slab])
        pos.append(np.column_stack([x + 3 * lx * (tk > 0.3), np.zeros_like(x), z]))  # x wrapped once: periodic
    return t, pos, [radii] * nt, lx


def test_slab_series_recovers_each_slab_centre():
    t, pos, r, lx = synthetic([0, 0, 0, 0, 0], [1e-3] * 5)
    z = slab_modes.slab_series(t, pos, r, lx, 5)
    expect = 0.025 + 1e-3 * np.sin(2 * np.pi * 17.0 * t)
    assert z.shape == (len(t), 5)
    np.testing.assert_allclose(z, np.repeat(expect[:, None], 5, axis=1), atol=1e-12)


def test_in_phase_slabs_are_coherent():
    t, pos, r, lx = synthetic([0.0] * 5, [1e-3] * 5)
    slabs = slab_modes.slab_series(t, pos, r, lx, 5)
    whole = slab_modes.slab_series(t, pos, r, lx, 1)[:, 0]
    f0, rows = slab_modes.coherence(t, slabs, whole)
    assert f0 == pytest.approx(17.0, rel=0.01)
    for row in rows:
        assert row["correlation"] == pytest.approx(1.0, abs=1e-9)
        assert row["phase_rad"] == pytest.approx(0.0, abs=1e-6)
        assert row["amplitude_ratio"] == pytest.approx(1.0, rel=1e-6)


def test_phase_and_amplitude_of_each_slab():
    # two slabs lead by 90 deg, one is in antiphase, amplitudes differ: the whole box's
    # component is their mean, and each slab's phase and amplitude are measured against it
    phases = np.array([0.0, 0.0, np.pi / 2, np.pi / 2, np.pi])
    amps = np.array([1e-3, 1e-3, 1e-3, 1e-3, 0.5e-3])
    t, pos, r, lx = synthetic(phases, amps)
    slabs = slab_modes.slab_series(t, pos, r, lx, 5)
    whole = slab_modes.slab_series(t, pos, r, lx, 1)[:, 0]
    _, rows = slab_modes.coherence(t, slabs, whole)
    ref = np.mean(amps * np.exp(1j * phases))
    for j, row in enumerate(rows):
        want = amps[j] * np.exp(1j * phases[j]) / ref
        assert row["phase_rad"] == pytest.approx(np.angle(want), abs=0.02), j
        assert row["amplitude_ratio"] == pytest.approx(abs(want), rel=0.02), j
    assert rows[4]["correlation"] < 0 < rows[0]["correlation"]
