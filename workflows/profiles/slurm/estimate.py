#!/usr/bin/python3
"""Resource estimates for chutewave jobs on a cluster: N from phi, runtime from N and t_end.

Used by submit.py (one `simulate` job at a time) and from the command line for a whole study:

    /usr/bin/python3 workflows/profiles/slurm/estimate.py params/paper.yaml [--threads 16]

prints, per phi, the particle count, memory and wall time of one run and the study's total
core-hours, and

    /usr/bin/python3 workflows/profiles/slurm/estimate.py measure --chute build/bin/chute

measures the engine's throughput on this machine (run it on a compute node, then copy the
numbers into throughput.yaml).

Cost model (numbers in throughput.yaml, measured with the engine itself):
    wall time = overhead_s + packing_s_per_particle * N
                + steps * N / (rate(phi) * threads * efficiency(threads))
with steps = t_end / dt and rate(phi) the particle-steps per second of one core, linearly
interpolated between the measured phi values (denser packings have more contacts per
particle, so a step costs more).
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))  # workflows/: the chutewave_workflow package
from chutewave_workflow import cwflow  # noqa: E402  (the workflow's own grid: grid.exclude applies here too)
THROUGHPUT_FILE = HERE / "throughput.yaml"

# Engine defaults (docs/design.md §2, engine/config/config.hpp) for keys a config leaves out.
DEFAULTS = {
    "box": {"lx": 0.05, "ly": 0.05, "lz": 0.05},
    "particles": {"diameter": 0.002, "polydispersity": 0.10},
    "time": {"dt": 1.0e-6, "t_end": 1.0},
    "output": {"sample_every": 1.0e-3, "snapshots": [0.0, 0.5, 1.0]},
}


class EstimateError(ValueError):
    """A config or throughput file that cannot give an estimate; names the file and key."""


def load_throughput(path: Path = THROUGHPUT_FILE) -> dict:
    with open(path) as f:
        data = yaml.safe_load(f)
    points = data.get("particle_steps_per_core_second")
    if not isinstance(points, dict) or not points:
        raise EstimateError(f"{path}: 'particle_steps_per_core_second' must map phi to a rate")
    data["points"] = sorted((float(k), float(v)) for k, v in points.items())
    return data


def _get(cfg: dict, section: str, key: str):
    value = (cfg.get(section) or {}).get(key, DEFAULTS[section][key])
    return value


def expected_particles(phi: float, box: dict, diameter: float, polydispersity: float) -> int:
    """N with total volume phi * V; diameters uniform in [d(1-p), d(1+p)] give
    <D^3> = d^3 (1 + p^2), so one sphere has mean volume pi/6 d^3 (1 + p^2)."""
    volume = float(box["lx"]) * float(box["ly"]) * float(box["lz"])
    mean_sphere = math.pi / 6.0 * diameter**3 * (1.0 + polydispersity**2)
    return int(round(phi * volume / mean_sphere))


def rate_at(phi: float, tp: dict) -> float:
    """Particle-steps per core-second at phi: linear between measured points; below the
    first, that point's rate; above the last (the densest packings cannot be made in the
    small measuring box), the last two points' line, but never below half the last rate."""
    pts = tp["points"]
    if phi <= pts[0][0] or len(pts) == 1:
        return pts[0][1] if phi <= pts[0][0] else pts[-1][1]
    for (p0, r0), (p1, r1) in zip(pts, pts[1:]):
        if phi <= p1:
            return r0 + (r1 - r0) * (phi - p0) / (p1 - p0)
    (p0, r0), (p1, r1) = pts[-2], pts[-1]
    return max(0.5 * r1, r1 + (r1 - r0) * (phi - p1) / (p1 - p0))


def efficiency(threads: int, tp: dict) -> float:
    """Parallel efficiency of the OpenMP engine at this thread count (measured up to the
    largest listed count, held there beyond)."""
    table = sorted((int(k), float(v)) for k, v in (tp.get("parallel_efficiency") or {1: 1.0}).items())
    eff = table[0][1]
    for n, e in table:
        if threads >= n:
            eff = e
    return eff


def run_config_from(path: str | Path, wildcards: dict | None = None) -> dict:
    """A run's config from a run config file, or from a study config (its `run:` section
    with phi from the wildcards), as the simulate rule's inputs give it."""
    with open(path) as f:
        cfg = yaml.safe_load(f) or {}
    if not isinstance(cfg, dict):
        raise EstimateError(f"{path}: expected a mapping")
    if "run" in cfg and "grid" in cfg:  # a study config
        run = dict(cfg.get("run") or {})
        particles = dict(run.get("particles") or {})
        if wildcards and "phi" in wildcards:
            particles["phi"] = float(wildcards["phi"])
        run["particles"] = particles
        cfg = run
    return cfg


def estimate_run(cfg: dict, threads: int, tp: dict | None = None) -> dict:
    """Particles, steps, memory (MB) and wall time (s) of one run of this config."""
    tp = tp or load_throughput()
    particles = cfg.get("particles") or {}
    phi = particles.get("phi")
    if phi is None:
        raise EstimateError("particles.phi missing: cannot estimate N (initial files are not read)")
    box = {**DEFAULTS["box"], **(cfg.get("box") or {})}
    d = float(_get(cfg, "particles", "diameter"))
    p = float(_get(cfg, "particles", "polydispersity"))
    dt = float(_get(cfg, "time", "dt"))
    t_end = float(_get(cfg, "time", "t_end"))
    n = expected_particles(float(phi), box, d, p)
    steps = int(math.ceil(t_end / dt))
    threads = max(1, int(threads))
    compute_s = steps * n / (rate_at(float(phi), tp) * threads * efficiency(threads, tp))
    # start-up: packing grows with N (and with phi: the densest packings are slowest)
    seconds = float(tp.get("overhead_s", 10.0)) + n * float(tp.get("packing_s_per_particle", 0.0)) + compute_s
    # Memory: the run keeps its whole record until it writes run.h5 (docs/design.md §3).
    rows = t_end / float(_get(cfg, "output", "sample_every"))
    snaps = len(_get(cfg, "output", "snapshots") or [])
    mem = tp.get("memory", {})
    mb = (float(mem.get("base_mb", 200))
          + n * float(mem.get("per_particle_kb", 4)) / 1024.0
          + rows * float(mem.get("per_series_row_b", 200)) / 1e6
          + snaps * n * 80 / 1e6)
    return {"phi": float(phi), "n": n, "steps": steps, "threads": threads, "seconds": seconds,
            "mem_mb": mb}


def slurm_request(est: dict, attempt: int = 1, tp: dict | None = None) -> tuple[int, int]:
    """(minutes, MB) to ask SLURM for: the estimate times a safety factor, doubled for each
    retry (a job that timed out resumes from its checkpoint with more room)."""
    tp = tp or load_throughput()
    safety = float(tp.get("safety_factor", 2.0))
    minutes = math.ceil(est["seconds"] * safety * 2 ** (max(1, attempt) - 1) / 60.0)
    mem_mb = max(int(tp.get("memory", {}).get("min_mb", 1000)), int(math.ceil(est["mem_mb"] * 1.5)))
    return max(int(tp.get("min_minutes", 5)), minutes), mem_mb


def study_table(study_path: str | Path, threads: int | None = None) -> tuple[list[dict], float]:
    """One estimate per grid point (walls x phi, per seed) and the study's core-hours."""
    with open(study_path) as f:
        study = yaml.safe_load(f)
    grid = study.get("grid") or {}
    for where, g in cwflow.sub_grids(grid) if grid else [("grid", {})]:
        if not (g.get("walls") and g.get("phi") and g.get("seeds")):
            raise EstimateError(f"{study_path}: {where}.walls, {where}.phi and {where}.seeds must be non-empty")
    threads = int(threads or study.get("threads", 1))
    tp = load_throughput()
    rows, core_hours = [], 0.0
    points = cwflow.expand_grid(grid)  # wall axes, each sub-grid's exclude and their union too
    for phi in cwflow.grid_values(grid, "phi"):
        runs = sum(1 for _, _, p, _ in points if p == f"{float(phi):.2f}")
        if runs == 0:
            continue
        cfg = run_config_from(study_path, {"phi": phi})
        est = estimate_run(cfg, threads, tp)
        minutes, mem_mb = slurm_request(est, 1, tp)
        est.update(time_limit_min=minutes, request_mem_mb=mem_mb, runs=runs)
        rows.append(est)
        core_hours += est["seconds"] * threads / 3600.0 * runs
    return rows, core_hours


def timed(argv: list[str], log: Path) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of one command. CPU time (user + system) measures what one
    core costs even on a machine shared with other work; wall time is needed for threads > 1
    and means something only on an otherwise idle node."""
    t0 = time.monotonic()
    with open(log, "w") as out:
        proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        last = "\n".join(Path(log).read_text(errors="replace").splitlines()[-5:])
        raise EstimateError(f"{' '.join(argv)} failed:\n{last}")
    return usage.ru_utime + usage.ru_stime, wall


def measure(chute: str, phis: list[float], box_m: float, steps: tuple[int, int], workdir: Path,
            threads: int = 1, wall: bool = False) -> dict:
    """Throughput of `chute --threads T` at each phi from two runs of the same config that
    differ only in their number of steps, so packing and I/O cancel:
    rate = N (s2 - s1) / (t2 - t1), with t the CPU time, or the wall time if `wall`.
    Returns {phi: (N, rate, seconds of the shorter run)}."""
    out = {}
    for phi in phis:
        cpu, n = [], None
        for s in steps:
            t_end = s * 1.0e-6
            cfg = {"seed": 1, "box": {"lx": box_m, "ly": box_m, "lz": box_m},
                   "particles": {"phi": phi}, "time": {"dt": 1.0e-6, "t_end": t_end},
                   "output": {"sample_every": t_end / 10, "profile_every": t_end / 2,
                              "snapshots": [t_end], "checkpoint_every": 1.0e6}}
            path = workdir / f"measure-{phi:.2f}-{s}.yaml"
            path.write_text(yaml.safe_dump(cfg))
            c, w = timed([chute, "run", str(path), "--out", str(path.with_suffix(".h5")),
                          "--threads", str(threads)], path.with_suffix(".log"))
            cpu.append(w if wall else c)
            if n is None:
                import h5py
                with h5py.File(path.with_suffix(".h5"), "r") as f:
                    n = int(f.attrs["n_particles"])
        if cpu[1] <= cpu[0]:
            raise EstimateError(f"phi {phi}: the longer run took no more CPU ({cpu}); use more steps")
        out[phi] = (n, n * (steps[1] - steps[0]) / (cpu[1] - cpu[0]), cpu[0])
    return out


def main_measure(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="estimate.py measure",
                                 description="measure chute's throughput (for throughput.yaml)")
    ap.add_argument("--chute", default="build/bin/chute")
    ap.add_argument("--phi", type=float, nargs="+", default=[0.20, 0.35, 0.62])
    ap.add_argument("--box", type=float, default=0.025, help="cube side, m (default 0.025)")
    ap.add_argument("--steps", type=int, nargs=2, default=[1000, 5000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1],
                    help="thread counts; more than 1 gives parallel efficiencies from wall "
                         "time, so run it alone on a node (e.g. as an exclusive SLURM job)")
    args = ap.parse_args(argv)
    results = {}
    with tempfile.TemporaryDirectory(prefix="cw-measure-") as tmp:
        try:
            results[1] = measure(args.chute, args.phi, args.box, tuple(args.steps), Path(tmp))
            walls = {}
            for t in sorted(set([1] + args.threads)) if len(set(args.threads) - {1}) else []:
                walls[t] = measure(args.chute, args.phi, args.box, tuple(args.steps), Path(tmp), t, True)
        except (OSError, EstimateError) as e:
            print(f"estimate: {e}", file=sys.stderr)
            return 1
    print(f"# {args.chute}, {args.box * 1000:g} mm box, {args.steps[0]} vs {args.steps[1]} steps")
    print("particle_steps_per_core_second:")
    for phi, (n, rate, t0) in results[1].items():
        print(f"  {phi:.2f}: {rate:.3g}    # N = {n}; {t0:.1f} CPU s for the {args.steps[0]}-step run")
    if walls:
        print("parallel_efficiency:    # wall-time rate over threads x the 1-thread wall-time rate, mean over phi")
        print("  1: 1.0")
        for t in sorted(walls)[1:]:
            eff = [walls[t][p][1] / (t * walls[1][p][1]) for p in args.phi]
            print(f"  {t}: {sum(eff) / len(eff):.2f}")
    return 0


def main(argv: list[str]) -> int:
    if argv and argv[0] == "measure":
        return main_measure(argv[1:])
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", help="params/<study>.yaml")
    ap.add_argument("--threads", type=int, help="threads per run (default: the study's 'threads')")
    args = ap.parse_args(argv)
    try:
        rows, core_hours = study_table(args.study, args.threads)
    except (OSError, EstimateError, yaml.YAMLError) as e:
        print(f"estimate: {e}", file=sys.stderr)
        return 2
    print(f"{'phi':>5} {'N':>7} {'steps':>11} {'threads':>7} {'runs':>4} {'hours/run':>9} "
          f"{'--time':>8} {'--mem':>7}")
    for r in rows:
        print(f"{r['phi']:5.2f} {r['n']:7d} {r['steps']:11d} {r['threads']:7d} {r['runs']:4d} "
              f"{r['seconds'] / 3600:9.2f} {r['time_limit_min']:7d}m {r['request_mem_mb']:6d}M")
    print(f"total: {core_hours:.1f} core-hours ({sum(r['runs'] for r in rows)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
