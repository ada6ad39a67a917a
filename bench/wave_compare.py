#!/usr/bin/env python3
"""Second-engine check of the waves (issue 16, item 2): one chute cell run by chute and, from the
same initial packing, by LIGGGHTS 3.8 (bench/liggghts/in.wave: table 1's constants through
LIGGGHTS's Hertz formulas; flat frictional walls, or for bumpy-smooth walls chute's own wall
spheres as fixed frictionless atoms before a smooth plane), then both series analysed by the same
`chute-analyze spectrum` and `classify`. LIGGGHTS's series (centre of mass, mean velocity, the
near-wall sums of m, m v, m v^2) are converted into a run file with the datasets chute-analyze
reads, so the two analyses are the same code.

usage: wave_compare.py --out DIR [--chute build/bin/chute] [--analyze build/bin/chute-analyze]
                       [--box 0.01 0.05 0.05] [--phi 0.5] [--seed 1] [--t-end 3.5] [--dt 2e-6]
                       [--skip 1.5] [--walls FR-FR|BS-BS|FR-BS|BD-BD|FR-BD|...] [--liggghts liggghts]

Writes DIR/chute.h5, DIR/liggghts.h5 (converted), their spectra and metrics, DIR/compare.json,
and prints a table: regime, f, f sqrt(d/g), amplitude, near-wall T of each engine."""


import argparse
import json
import math
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

BENCH = Path(__file__).resolve().parent
sys.path.insert(0, str(BENCH))
import benchlib  # noqa: E402

THERMO_COLUMNS = ["step", "xc", "yc", "zc", "vx", "vy", "vz", "ke",
                  *[f"{k}_{s}" for s in ("lo", "hi") for k in ("m", "px", "py", "pz", "ex", "ey", "ez")]]


def parse_thermo(text: str) -> dict[str, np.ndarray]:
    """The thermo table of in.wave's output as arrays by column name (THERMO_COLUMNS). Rows are
    the lines of len(THERMO_COLUMNS) numbers after the 'Step' header; a repeated step (the last
    row of a run and the first of the next) is kept once."""
    rows, on = [], False
    for line in text.splitlines():
        parts = line.split()
        if parts and parts[0] == "Step":
            on = True
            continue
        if not on:
            continue
        if len(parts) != len(THERMO_COLUMNS):
            if parts and parts[0] == "Loop":
                on = False
            continue
        try:
            vals = [float(x) for x in parts]
        except ValueError:
            continue
        if rows and vals[0] == rows[-1][0]:
            continue
        rows.append(vals)
    if not rows:
        raise benchlib.BenchError("LIGGGHTS printed no thermo rows of " + " ".join(THERMO_COLUMNS))
    a = np.array(rows)
    return {c: a[:, k] for k, c in enumerate(THERMO_COLUMNS)}


def layer_temperature(th: dict[str, np.ndarray], side: str) -> np.ndarray:
    """chute's near-wall granular temperature (mass-weighted fluctuations about the layer's own
    mean, engine/observables): (sum_k (E_k - P_k^2 / M)) / (3 M), 0 for an empty layer."""
    m = th[f"m_{side}"]
    fluct = sum(th[f"e{k}_{side}"] - np.divide(th[f"p{k}_{side}"] ** 2, m, out=np.zeros_like(m), where=m > 0)
                for k in "xyz")
    return np.divide(fluct, 3.0 * m, out=np.zeros_like(m), where=m > 0)


# Wall pairs this check runs: chute's named walls, and the bumpy-wall readings of
# params/bumpy-readings.yaml (its wall_kinds mappings, docs/walls.md), lo then hi, as chute
# config values (a JSON object is a YAML flow mapping).
def _readings() -> dict[str, str]:
    import yaml

    kinds = yaml.safe_load((BENCH.parent / "params" / "bumpy-readings.yaml").read_text())["wall_kinds"]
    return {code: json.dumps(kind) for code, kind in kinds.items() if isinstance(kind, dict)}


READINGS = _readings()
WALLS = {"FR-FR": ("flat-rough", "flat-rough"), "BS-BS": ("bumpy-smooth", "bumpy-smooth"),
         "FR-BS": ("flat-rough", "bumpy-smooth"),
         **{f"{x}-{x}": (w, w) for x, w in READINGS.items()}, **{f"FR-{x}": ("flat-rough", w) for x, w in READINGS.items()}}
# Fixed wall spheres are atoms here; a density 10^6 times the particles' makes their mass, and so
# the effective mass of a contact with them, the particle's own, as for chute's immovable spheres.
WALL_SPHERE_DENSITY = 2.5e9


def liggghts_walls(chute_h5, box) -> tuple[np.ndarray, tuple[int, int]]:
    """The wall spheres (x, y, z, d) of chute's run file and the in.wave plane type of each side:
    1 (frictional, flat-rough) or 2 (smooth, the plate behind a bumpy-smooth layer). Only the
    walls LIGGGHTS's two atom types can express: flat with friction 0.5, bumpy without friction.
    The spheres are the run file's own /walls/<side>_spheres where it has them (every lattice,
    and the random layer, which only the engine can rebuild), else rebuilt from the lattice's
    parameters."""
    import h5py

    with h5py.File(chute_h5, "r") as f:
        params = [json.loads(f.attrs[f"wall_{side}_params"]) for side in ("lo", "hi")]
        stored = {side: np.array(f[f"walls/{side}_spheres"]) for side in ("lo", "hi") if f"walls/{side}_spheres" in f}
    spheres, types = [], []
    for side, p, z in zip(("lo", "hi"), params, (0.0, box[2])):
        if p["geometry"] == "flat" and p["friction"] == 0.5:
            types.append(1)
        elif p["geometry"] == "bumpy" and p["friction"] == 0:
            if side not in stored and p.get("lattice") == "random":
                raise benchlib.BenchError(f"{chute_h5}: wall_{side} is a random layer and the file has no "
                                          f"/walls/{side}_spheres (written by chute since issue 22)")
            spheres.append(stored[side] if side in stored else benchlib.bumpy_wall_spheres(p, z))
            types.append(2)
        else:
            raise benchlib.BenchError(f"{chute_h5}: wall_{side} {p} is neither flat with friction 0.5 nor bumpy and "
                                      "smooth; in.wave's types express only those")
    return (np.vstack(spheres) if spheres else None), tuple(types)


def write_series_h5(path, th, dt, attrs: dict) -> None:
    """A run file (format chutewave-run/1) holding what chute-analyze reads: /series t, com, vel,
    ke, temperature_lo, temperature_hi and the root attributes d, g, seed, phi_actual, wall_lo,
    wall_hi, plus engine_version naming where the numbers came from."""
    import h5py

    tmp = Path(str(path) + ".tmp")
    with h5py.File(tmp, "w") as f:
        for k, v in attrs.items():
            f.attrs[k] = v
        s = f.create_group("series")
        s["t"] = th["step"] * dt
        s["com"] = np.column_stack([th["xc"], th["yc"], th["zc"]])
        s["vel"] = np.column_stack([th["vx"], th["vy"], th["vz"]])
        s["ke"] = th["ke"]
        s["temperature_lo"] = layer_temperature(th, "lo")
        s["temperature_hi"] = layer_temperature(th, "hi")
    tmp.replace(path)


def analyse(analyze: Path, h5: Path, study: Path, out: Path) -> dict:
    spec = out.with_suffix(".spectrum.h5")
    metrics = out.with_suffix(".metrics.json")
    for cmd in ([str(analyze), "spectrum", str(h5), "--out", str(spec), "--config", str(study)],
                [str(analyze), "classify", str(h5), str(spec), "--out", str(metrics), "--config", str(study)]):
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            raise benchlib.BenchError(f"{' '.join(cmd)} failed ({res.returncode}): {res.stderr[-2000:]}")
    return json.loads(metrics.read_text())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--chute", type=Path, default=BENCH.parent / "build" / "bin" / "chute")
    ap.add_argument("--analyze", type=Path, default=BENCH.parent / "build" / "bin" / "chute-analyze")
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("--box", type=float, nargs=3, default=[0.01, 0.05, 0.05])
    ap.add_argument("--phi", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--t-end", type=float, default=3.5)
    ap.add_argument("--dt", type=float, default=2.0e-6)
    ap.add_argument("--skip", type=float, default=1.5, help="s of transient before the analysis window")
    ap.add_argument("--layer", type=float, default=0.004, help="near-wall layer, m (chute's output.wall_layer)")
    ap.add_argument("--skin", type=float, default=4.0e-4, help="LIGGGHTS neighbour skin, m")
    ap.add_argument("--walls", choices=sorted(WALLS), default="FR-FR", help="wall pair (lo-hi)")
    ap.add_argument("--only", choices=["chute", "liggghts"], help="run one engine only (the other's files must exist)")
    a = ap.parse_args(argv)
    out = a.out
    out.mkdir(parents=True, exist_ok=True)
    box = tuple(a.box)
    every = int(round(1.0e-3 / a.dt))
    steps = int(round(a.t_end / a.dt))
    cfg = out / "chute.yaml"
    cfg.write_text(
        f"seed: {a.seed}\nbox: {{lx: {box[0]!r}, ly: {box[1]!r}, lz: {box[2]!r}}}\n"
        f"walls: {{lo: {WALLS[a.walls][0]}, hi: {WALLS[a.walls][1]}}}\n"
        f"particles: {{phi: {a.phi!r}}}\n"
        f"time: {{dt: {a.dt!r}, t_end: {a.t_end!r}}}\n"
        f"output: {{sample_every: 1.0e-3, wall_layer: {a.layer!r}, profile_every: {a.t_end!r}, "
        f"snapshots: [0.0, {a.t_end!r}], checkpoint_every: 600}}\n")
    study = out / "analysis.yaml"
    study.write_text(f"analysis:\n  skip: {a.skip!r}\n")  # the analysis: section of a study config
    timing = {}
    if a.only != "liggghts":
        t0 = time.time()
        res = subprocess.run([str(a.chute), "run", str(cfg), "--out", str(out / "chute.h5"), "--resume"],
                             capture_output=True, text=True)
        if res.returncode != 0:
            raise benchlib.BenchError(f"chute run failed ({res.returncode}): {res.stderr[-2000:]}")
        timing["chute_wall_s"] = time.time() - t0
    if a.only != "chute":
        lig = shutil.which(a.liggghts)
        if lig is None:
            raise benchlib.BenchError(f"{a.liggghts}: not installed (Debian: apt-get install liggghts)")
        state, t_snap = benchlib.export_snapshot(out / "chute.h5", 0.0)
        data = out / "liggghts.data"
        spheres, wtypes = liggghts_walls(out / "chute.h5", box)
        benchlib.write_liggghts_data(data, state, box, benchlib.DENSITY, wall_spheres=spheres,
                                     wall_density=WALL_SPHERE_DENSITY, types=2)
        t0 = time.time()
        res = subprocess.run([lig, "-in", str(BENCH / "liggghts" / "in.wave"), "-var", "data", str(data),
                              "-var", "steps", str(steps), "-var", "every", str(every), "-var", "skin", repr(a.skin),
                              "-var", "dt", repr(a.dt), "-var", "lz", repr(box[2]), "-var", "layer", repr(a.layer),
                              "-var", "wtype_lo", str(wtypes[0]), "-var", "wtype_hi", str(wtypes[1])],
                             capture_output=True, text=True, cwd=out)
        (out / "liggghts.log").write_text(res.stdout + res.stderr)
        if res.returncode != 0:
            raise benchlib.BenchError(f"LIGGGHTS failed ({res.returncode}); log {out / 'liggghts.log'}")
        timing["liggghts_wall_s"] = time.time() - t0
        import h5py

        with h5py.File(out / "chute.h5", "r") as f:
            attrs = {k: f.attrs[k] for k in ("d", "g", "seed", "phi_actual", "n_particles", "wall_lo", "wall_hi")}
        attrs.update(format="chutewave-run/1",
                     engine_version="LIGGGHTS 3.8.0 (Debian), series converted by bench/wave_compare.py",
                     dt=a.dt, box=np.array(box))
        write_series_h5(out / "liggghts.h5", parse_thermo(res.stdout), a.dt, attrs)
    d = 0.002
    rows = {}
    for eng in ("chute", "liggghts"):
        m = analyse(a.analyze, out / f"{eng}.h5", study, out / eng)
        rows[eng] = {k: m.get(k) for k in ("regime", "frequency_hz", "scaled_frequency", "amplitude_m", "prominence",
                                           "mean_vy_final", "temperature_lo_final", "temperature_hi_final")}
    summary = {"box": box, "walls": a.walls, "phi": a.phi, "seed": a.seed, "t_end": a.t_end, "dt": a.dt, "skip": a.skip,
               "engines": rows, "timing": timing}
    f_c, f_l = rows["chute"]["frequency_hz"], rows["liggghts"]["frequency_hz"]
    if f_c and f_l:
        summary["frequency_ratio_liggghts_over_chute"] = f_l / f_c
    (out / "compare.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"{'engine':9} {'regime':12} {'f (Hz)':>8} {'f sqrt(d/g)':>11} {'A/d':>7} {'v_y (m/s)':>9} {'T_lo':>9} {'T_hi':>9}")
    for eng, r in rows.items():
        def num(x, fmt):
            return format(x, fmt) if isinstance(x, (int, float)) else "-"
        print(f"{eng:9} {r['regime']:12} {num(r['frequency_hz'], '8.3f')} {num(r['scaled_frequency'], '11.4f')} "
              f"{num((r['amplitude_m'] or 0) / d, '7.3f')} {num(r['mean_vy_final'], '9.2f')} "
              f"{num(r['temperature_lo_final'], '9.3g')} {num(r['temperature_hi_final'], '9.3g')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
