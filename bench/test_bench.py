"""Tests of the benchmark's own parts: /usr/bin/python3 -m pytest -q bench"""
from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import benchlib  # noqa: E402
import check_series  # noqa: E402

BENCH = Path(__file__).resolve().parent


def test_liggghts_material_reproduces_table1():
    _, h = benchlib.hertz_comparison(0.002)
    for k in ("kappa_n", "kappa_t", "gamma_n"):
        assert abs(h["rel_diff_pair"][k]) < 0.01, f"{k}: LIGGGHTS gives {h['pair'][k]:.5g}, table 1 {h['table1'][k]:.5g}"
    # Y* = E / (2 (1 - nu^2)) = 5.2543e7 Pa, R* = 0.5 mm: kappa_n = 4/3 Y* sqrt(R*) by hand.
    assert h["pair"]["kappa_n"] == pytest.approx(4 / 3 * 1e8 / (2 * (1 - 0.22**2)) * math.sqrt(5e-4), rel=1e-12)
    # LIGGGHTS's tangential damping uses S_t = 8 G* sqrt(R* delta): 19 % below table 1's gamma_t.
    assert h["rel_diff_pair"]["gamma_t"] == pytest.approx(-0.1856, abs=0.002)
    # A flat wall is a sphere of infinite radius and mass: R* = R, m* = m -> kappa x sqrt(2).
    assert h["wall"]["kappa_n"] / h["pair"]["kappa_n"] == pytest.approx(math.sqrt(2), rel=1e-12)


def test_our_collision_elastic_limit_is_hertz():
    # Hertz (Johnson 1985, §11.4): delta_max = (5 m* v^2 / (4 kappa))^{2/5},
    # t_c = 2.9432 delta_max / v for m* delta'' = -kappa delta^{3/2}.
    v0, kappa = 1.0, benchlib.TABLE1["kappa_n"]
    m_eff = 0.5 * 2500 * math.pi / 6 * 0.002**3
    tc, e = benchlib.our_collision(v0, kappa_n=kappa, gamma_n=0.0)
    delta_max = (5 * m_eff * v0**2 / (4 * kappa)) ** 0.4
    assert tc == pytest.approx(2.94324 * delta_max / v0, rel=1e-4)
    assert e == pytest.approx(1.0, abs=1e-6)


def test_our_collision_table1_matches_design_numbers():
    # docs/design.md §2: t_c ~ 84 us at 1 m/s, ~ 53 us at 10 m/s; restitution ~ 0.87 at any speed.
    tc1, e1 = benchlib.our_collision(1.0)
    tc10, e10 = benchlib.our_collision(10.0)
    assert tc1 == pytest.approx(83.8e-6, rel=2e-3)
    assert tc10 == pytest.approx(52.9e-6, rel=2e-3)
    assert e1 == pytest.approx(0.873, abs=2e-3) and e10 == pytest.approx(e1, abs=1e-5)


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="LIGGGHTS not installed")
@pytest.mark.parametrize("v0", [1.0, 10.0])
def test_liggghts_collision_matches_our_law(v0):
    tc_l, e_l = benchlib.liggghts_collision("liggghts", BENCH / "liggghts" / "in.collision", v0)
    tc_o, e_o = benchlib.our_collision(v0)
    # Constants within 0.5 % (table above) and dt = 0.1 us resolution of the contact time.
    assert tc_l == pytest.approx(tc_o, rel=5e-3), f"contact time at {v0} m/s: LIGGGHTS {tc_l}, ours {tc_o}"
    assert e_l == pytest.approx(e_o, abs=2e-3), f"restitution at {v0} m/s: LIGGGHTS {e_l}, ours {e_o}"


def _state(n=7, seed=3):
    rng = np.random.default_rng(seed)
    s = {c: rng.normal(size=n) * 1e-3 for c in benchlib.CSV_COLUMNS}
    s["z"] = rng.uniform(0.001, 0.049, n)
    s["x"] = rng.uniform(-0.02, 0.07, n)  # some outside the periodic box
    s["radius"] = rng.uniform(0.0009, 0.0011, n)
    return s


def test_state_csv_round_trip_is_exact(tmp_path):
    s = _state()
    benchlib.write_state_csv(tmp_path / "s.csv", s)
    back = benchlib.read_state_csv(tmp_path / "s.csv")
    for c in benchlib.CSV_COLUMNS:
        assert np.array_equal(back[c], s[c]), c


def test_state_csv_bad_header_names_file(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("x,y,z,vx,vy,vz,radius\n0,0,0,0,0,0,0.001\n")
    with pytest.raises(benchlib.BenchError, match="bad.csv: header"):
        benchlib.read_state_csv(p)


def test_liggghts_data_file(tmp_path):
    s = _state()
    p = tmp_path / "s.data"
    benchlib.write_liggghts_data(p, s, (0.05, 0.05, 0.05), 2500.0)
    text = p.read_text().split("\n")
    assert f"{len(s['x'])} atoms" in text
    a = text.index("Atoms") + 2
    atoms = np.array([[float(v) for v in line.split()] for line in text[a:a + len(s["x"])]])
    assert np.array_equal(atoms[:, 0], np.arange(1, 8))
    assert np.array_equal(atoms[:, 2], 2 * s["radius"])
    assert np.all((atoms[:, 4] >= 0) & (atoms[:, 4] < 0.05))
    assert np.allclose(atoms[:, 4], np.mod(s["x"], 0.05), rtol=0, atol=1e-15)
    v = text.index("Velocities") + 2
    vel = np.array([[float(x) for x in line.split()] for line in text[v:v + len(s["x"])]])
    assert np.array_equal(vel[:, 2], s["vy"]) and np.array_equal(vel[:, 6], s["wz"])


def test_liggghts_data_refuses_particle_outside_walls(tmp_path):
    s = _state()
    s["z"][2] = 0.0501
    with pytest.raises(benchlib.BenchError, match="particle 2"):
        benchlib.write_liggghts_data(tmp_path / "s.data", s, (0.05, 0.05, 0.05), 2500.0)


def test_series_compare_tolerance():
    ref = {"t": np.linspace(0, 1e-3, 11), "ke": np.linspace(1.0, 2.0, 11),
           "vel": np.column_stack([np.zeros(11), -np.linspace(0, 0.01, 11), np.zeros(11)]),
           "contacts": np.arange(11.0)}
    same = {k: v.copy() for k, v in ref.items()}
    same["ke"] = same["ke"] * (1 + 1e-12)
    ok, worst, _ = check_series.compare(same, ref)
    assert ok and 0 < worst < 1e-11
    off = {k: v.copy() for k, v in ref.items()}
    off["vel"][5, 1] *= 1 + 1e-6
    ok, worst, lines = check_series.compare(off, ref)
    assert not ok and any("vel" in line and "DIFFERS" in line for line in lines)
    count = {k: v.copy() for k, v in ref.items()}
    count["contacts"][3] += 1
    assert not check_series.compare(count, ref)[0]
    missing = {k: v for k, v in ref.items() if k != "ke"}
    assert not check_series.compare(missing, ref)[0]


def test_stats_median_min_max():
    assert benchlib.stats([3.0, 1.0, 2.0, 5.0, 4.0]) == {"median": 3.0, "min": 1.0, "max": 5.0, "n": 5}


def test_ratios_are_paired_per_repeat():
    # Three repeats; the machine is twice as slow during repeat 2 for both engines. Throughputs
    # (N = 1000, 101 steps: work 1e5 particle-steps, start-up 0.1 s): t1 1e6, 5e5, 1e6 and t2
    # 2e6, 1e6, 1.6e6 -> paired 2 / 1 ratios 2.0, 2.0, 1.6 (median 2.0); the ratio of the
    # medians would be 1.6e6 / 1e6 = 1.6.
    import run

    def recs(stepping):
        return [{"wall_s": 0.1 + w, "cpu_s": 0.1 + w, "rss_mib": 10.0} for w in stepping]

    startup = [{"wall_s": 0.1, "cpu_s": 0.1, "rss_mib": 10.0}] * 3
    runs = {("s", "chute-t1"): recs([0.1, 0.2, 0.1]), ("s", "chute-t2"): recs([0.05, 0.1, 0.0625])}
    startups = {k: startup for k in runs}
    rows = run.summarise(["s"], ["chute-t1", "chute-t2"], runs, startups, {"s": {"summary": {"n": 1000}}},
                         {"s": 101})
    t2 = next(r for r in rows if r["engine"] == "chute-t2")
    assert t2["psps"]["median"] == pytest.approx(1.6e6)
    assert t2["speedup_vs_t1"]["median"] == pytest.approx(2.0)
    assert t2["speedup_vs_t1"]["min"] == pytest.approx(1.6)
    assert t2["speedup_vs_t1"]["n"] == 3


def _chute() -> Path | None:
    import os

    for p in (os.environ.get("CHUTE"), BENCH.parent / "build" / "bin" / "chute",
              BENCH.parent / "build-bench" / "bin" / "chute"):
        if p and Path(p).exists():
            return Path(p)
    return None


@pytest.mark.skipif(_chute() is None, reason="no chute binary (build/ or build-bench/, or $CHUTE)")
def test_series_matches_engine_before_optimisation(tmp_path):
    res = check_series.check(_chute(), threads=[1, 2], workdir=tmp_path)
    assert res["ok"], "\n".join(res["lines"])


# ---- the second-engine check of the waves (bench/wave_compare.py)

import wave_compare  # noqa: E402


def test_wave_thermo_parse_keeps_rows_once_and_stops_at_loop():
    cols = wave_compare.THERMO_COLUMNS
    row = lambda step: " ".join(str(float(step + k)) for k in range(len(cols)))  # noqa: E731
    text = "\n".join(["LIGGGHTS (3.8.0)", "    Step x y", row(0), row(500), "Loop time of 1 on 1 procs",
                      "    Step x y", row(500), row(1000), "WARNING: something", "Loop time of 1 on 1 procs", row(9)])
    th = wave_compare.parse_thermo(text)
    assert list(th["step"]) == [0.0, 500.0, 1000.0]
    assert list(th["zc"]) == [3.0, 503.0, 1003.0]
    with pytest.raises(benchlib.BenchError, match="no thermo rows"):
        wave_compare.parse_thermo("nothing here")


def test_wave_layer_temperature_is_chutes_mass_weighted_definition():
    rng = np.random.default_rng(3)
    m = rng.uniform(1e-5, 2e-5, 50)
    v = rng.normal(0.0, 0.3, (50, 3)) + [0.0, -5.0, 0.0]
    # Two passes, as engine/observables does: the layer's mean, then fluctuations about it.
    mean = (m[:, None] * v).sum(0) / m.sum()
    want = (m[:, None] * (v - mean) ** 2).sum() / (3 * m.sum())
    th = {"m_lo": np.array([m.sum(), 0.0])}
    for k, c in enumerate("xyz"):
        th[f"p{c}_lo"] = np.array([(m * v[:, k]).sum(), 0.0])
        th[f"e{c}_lo"] = np.array([(m * v[:, k] ** 2).sum(), 0.0])
    got = wave_compare.layer_temperature(th, "lo")
    assert got[0] == pytest.approx(want, rel=1e-10)
    assert got[1] == 0.0, "an empty layer has temperature 0, as in chute"


@pytest.mark.skipif(shutil.which("liggghts") is None or _chute() is None, reason="needs LIGGGHTS and a chute build")
@pytest.mark.parametrize("walls", ["FR-FR", "BS-BS", "BD-BD"])
def test_wave_conversion_reproduces_chutes_first_series_row(tmp_path, walls):
    """LIGGGHTS's step 0, read from chute's initial packing and converted, gives chute's own
    first /series row: centre of mass, mean velocity and near-wall temperatures; with
    bumpy-smooth walls the fixed wall spheres are atoms too and must stay out of all of these."""
    import h5py

    lo, hi = wave_compare.WALLS[walls]
    cfg = tmp_path / "c.yaml"
    cfg.write_text(f"seed: 4\nbox: {{lx: 0.012, ly: 0.012, lz: 0.012}}\nwalls: {{lo: {lo}, hi: {hi}}}\n"
                   "particles: {phi: 0.3, release_speed: 0.5}\ntime: {dt: 2.0e-6, t_end: 0.002}\n"
                   "output: {sample_every: 1.0e-3, wall_layer: 0.003, profile_every: 0.002, snapshots: [0.0]}\n")
    subprocess.run([str(_chute()), "run", str(cfg), "--out", str(tmp_path / "c.h5")], check=True, capture_output=True)
    state, _ = benchlib.export_snapshot(tmp_path / "c.h5", 0.0)
    spheres, wtypes = wave_compare.liggghts_walls(tmp_path / "c.h5", (0.012, 0.012, 0.012))
    assert (spheres is None) == (walls == "FR-FR") and wtypes == {"FR-FR": (1, 1), "BS-BS": (2, 2), "BD-BD": (2, 2)}[walls]
    if walls == "BS-BS":  # the run file's spheres are the lattice's, as benchlib rebuilds them
        with h5py.File(tmp_path / "c.h5", "r") as f:
            hi = json.loads(f.attrs["wall_hi_params"])
        np.testing.assert_allclose(spheres[len(spheres) // 2:], benchlib.bumpy_wall_spheres(hi, 0.012), rtol=0, atol=1e-15)
    if walls == "BD-BD":  # a random layer, from the run file: polydisperse spheres in both wall planes
        assert spheres[:, 3].min() < spheres[:, 3].max() and set(spheres[:, 2]) == {0.0, 0.012}
    benchlib.write_liggghts_data(tmp_path / "l.data", state, (0.012, 0.012, 0.012), benchlib.DENSITY, wall_spheres=spheres,
                                 wall_density=wave_compare.WALL_SPHERE_DENSITY, types=2)
    res = subprocess.run(["liggghts", "-in", str(BENCH / "liggghts" / "in.wave"), "-var", "data", str(tmp_path / "l.data"),
                          "-var", "steps", "0", "-var", "every", "500", "-var", "skin", "4e-4", "-var", "dt", "2e-6",
                          "-var", "lz", "0.012", "-var", "layer", "0.003", "-var", "wtype_lo", str(wtypes[0]),
                          "-var", "wtype_hi", str(wtypes[1])], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stdout[-2000:]
    n_atoms = int(re.search(r"(\d+) atoms", (tmp_path / "l.data").read_text()).group(1))
    assert n_atoms == state["radius"].size + (0 if spheres is None else len(spheres))
    th = wave_compare.parse_thermo(res.stdout)
    with h5py.File(tmp_path / "c.h5", "r") as f:
        s = f["series"]
        com, vel = s["com"][0], s["vel"][0]
        t_lo, t_hi = s["temperature_lo"][0], s["temperature_hi"][0]
    assert th["zc"][0] == pytest.approx(com[2], rel=1e-9)
    assert th["vy"][0] == pytest.approx(vel[1], abs=1e-9)
    assert wave_compare.layer_temperature(th, "lo")[0] == pytest.approx(t_lo, rel=1e-6)
    assert wave_compare.layer_temperature(th, "hi")[0] == pytest.approx(t_hi, rel=1e-6)
    assert t_lo > 0.01, "test setup: the release speed should give a near-wall temperature"


def test_onset_finds_when_the_flow_leaves_free_fall():
    import onset

    g = 9.81
    t = np.arange(0.0, 3.0, 1e-3)
    vy = -g * t
    # From 1.2 s the walls hold the flow back: its acceleration drops to 0.2 g.
    late = t > 1.2
    vy[late] = -g * 1.2 - 0.2 * g * (t[late] - 1.2)
    te = onset.engagement_time(t, vy, g)
    # Over the 0.1 s before t the acceleration is g (before 1.2 s) and 0.2 g (after): it falls
    # below g/2 once 5/8 of the window lies after 1.2 s.
    assert te == pytest.approx(1.2 + 0.0625, abs=2e-3)
    assert onset.engagement_time(t, -g * t, g) is None, "exact free fall never engages"
    # A fast release's first collisions slow the flow by a fixed amount: no engagement.
    kicked = -g * t + np.where(t > 0.01, 0.06, 0.6 * t / 0.01 * 0.1)
    assert onset.engagement_time(t, kicked, g) is None
    noisy = -g * t + np.where(t < 0.005, 0.01, 0.0)  # release-velocity noise at the start only
    assert onset.engagement_time(t, noisy, g) is None


def test_wall_touches_count_only_samples_after_the_given_time():
    import onset

    t = np.arange(0.0, 2.0, 0.1)  # 20 samples, 10 of them at t >= 1
    force = np.zeros((20, 3))
    force[3] = [0.0, 1e-3, 0.0]  # touched early only: does not count
    assert onset.wall_touches(t, force, 1.0) == (0.0, None)
    force[[12, 15]] = [[1e-6, 0.0, 0.0], [0.0, 0.0, -2.0]]
    share, last = onset.wall_touches(t, force, 1.0)
    assert share == pytest.approx(0.2) and last == pytest.approx(1.5)
    assert onset.wall_touches(t, force, 5.0) == (0.0, None), "nothing after the end of the run"


def test_bumpy_wall_spheres_follow_the_engines_lattice():
    # the paper's wall in the default study's chute: 5 x 10 spheres, rows 2 mm apart, odd rows shifted
    p = {"geometry": "bumpy", "friction": 0, "diameter": 0.002, "lattice": "hex", "nx": 5, "ny": 10, "ax": 0.002, "ay": 0.002}
    s = benchlib.bumpy_wall_spheres(p, 0.05)
    assert s.shape == (50, 4) and np.all(s[:, 2] == 0.05) and np.all(s[:, 3] == 0.002)
    assert s[0, :2].tolist() == [0.0, 0.0] and s[5, :2].tolist() == pytest.approx([0.001, 0.002])
    # nearest neighbours across the periodic box: never closer than ax or the hex row distance
    dx = np.abs(s[:, None, 0] - s[None, :, 0]); dx = np.minimum(dx, 0.01 - dx)
    dy = np.abs(s[:, None, 1] - s[None, :, 1]); dy = np.minimum(dy, 0.02 - dy)
    dist = np.hypot(dx, dy)[~np.eye(50, dtype=bool)]
    assert dist.min() == pytest.approx(0.002)
    square = benchlib.bumpy_wall_spheres(dict(p, lattice="square"), 0.0)
    assert square[5, :2].tolist() == pytest.approx([0.0, 0.002])
