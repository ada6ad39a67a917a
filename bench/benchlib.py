"""Helpers of the chutewave benchmark (bench/run.py, bench/check_series.py).

States are particle files in the engine's CSV format (docs/design.md §2: header
x,y,z,vx,vy,vz,wx,wy,wz,radius, SI units), so `chute` reads them through
`particles: {initial: {file: ...}}` and LIGGGHTS through a data file written here
from the same numbers.
"""
from __future__ import annotations

import math
import os
import re
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

CSV_COLUMNS = ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius")

# Table 1 of the paper (the engine's defaults, engine/config/config.hpp).
TABLE1 = {"kappa_n": 1.57e6, "kappa_t": 2.06e6, "gamma_n": 0.285, "gamma_t": 0.326}

# The LIGGGHTS material of bench/liggghts/in.bench.
LIGGGHTS_MATERIAL = {"E": 1.0e8, "nu": 0.22, "e": 0.87, "mu": 0.5, "rho": 2500.0}


# The paper's system (docs/design.md §2) as the benchmark runs it.
BOX = (0.05, 0.05, 0.05)
DENSITY = 2500.0
DT = 1.0e-6


class BenchError(RuntimeError):
    """A benchmark step that cannot go on; the message says which file or command."""


# ----------------------------------------------------------------------------- states


def read_state_csv(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Reads a particles CSV; the header must be exactly CSV_COLUMNS."""
    path = Path(path)
    with path.open() as f:
        header = f.readline().strip()
    if tuple(h.strip() for h in header.split(",")) != CSV_COLUMNS:
        raise BenchError(f"{path}: header is '{header}', expected '{','.join(CSV_COLUMNS)}'")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(CSV_COLUMNS):
        raise BenchError(f"{path}: rows have {data.shape[1]} columns, expected {len(CSV_COLUMNS)}")
    return {c: data[:, k].copy() for k, c in enumerate(CSV_COLUMNS)}


def write_state_csv(path: str | os.PathLike, state: dict[str, np.ndarray]) -> None:
    """Writes a particles CSV with 17 significant digits (doubles round-trip exactly)."""
    path = Path(path)
    cols = np.column_stack([state[c] for c in CSV_COLUMNS])
    tmp = path.with_name(path.name + ".tmp")
    np.savetxt(tmp, cols, delimiter=",", fmt="%.17g", header=",".join(CSV_COLUMNS), comments="")
    tmp.replace(path)


def export_last_snapshot(h5_path: str | os.PathLike) -> tuple[dict[str, np.ndarray], float]:
    """The snapshot with the largest t of a run file (docs/design.md §3: /snapshots/<index>/)."""
    import h5py

    with h5py.File(h5_path, "r") as f:
        if "snapshots" not in f or len(f["snapshots"]) == 0:
            raise BenchError(f"{h5_path}: no /snapshots in the run file")
        groups = [f["snapshots"][k] for k in f["snapshots"]]
        last = max(groups, key=lambda g: float(g.attrs["t"]))
        pos, vel, om = (np.asarray(last[k]) for k in ("position", "velocity", "omega"))
        state = {
            "x": pos[:, 0], "y": pos[:, 1], "z": pos[:, 2],
            "vx": vel[:, 0], "vy": vel[:, 1], "vz": vel[:, 2],
            "wx": om[:, 0], "wy": om[:, 1], "wz": om[:, 2],
            "radius": np.asarray(last["radius"]),
        }
        return state, float(last.attrs["t"])


def export_snapshot(h5_path: str | os.PathLike, t: float) -> tuple[dict[str, np.ndarray], float]:
    """The snapshot of a run file nearest time t, as a state and its time."""
    import h5py

    with h5py.File(h5_path, "r") as f:
        if "snapshots" not in f or len(f["snapshots"]) == 0:
            raise BenchError(f"{h5_path}: no /snapshots in the run file")
        g = min((f["snapshots"][k] for k in f["snapshots"]), key=lambda g: abs(float(g.attrs["t"]) - t))
        pos, vel, om = (np.asarray(g[k]) for k in ("position", "velocity", "omega"))
        state = {"x": pos[:, 0], "y": pos[:, 1], "z": pos[:, 2], "vx": vel[:, 0], "vy": vel[:, 1], "vz": vel[:, 2],
                 "wx": om[:, 0], "wy": om[:, 1], "wz": om[:, 2], "radius": np.asarray(g["radius"])}
        return state, float(g.attrs["t"])


def boosted(state: dict[str, np.ndarray], dvy: float) -> dict[str, np.ndarray]:
    """The same particles with dvy added to every v_y (a uniform downward flow)."""
    out = {k: v.copy() for k, v in state.items()}
    out["vy"] = out["vy"] + dvy
    return out


def state_summary(state: dict[str, np.ndarray], box: tuple[float, float, float]) -> dict:
    r = state["radius"]
    volume = float(np.sum(4.0 / 3.0 * math.pi * r**3))
    return {
        "n": int(r.size),
        "phi": volume / (box[0] * box[1] * box[2]),
        "mean_v": [float(np.mean(state[c])) for c in ("vx", "vy", "vz")],
        # Velocity fluctuation about the mean: what the relative-displacement rebuild
        # criterion of docs/design.md §2 sees.
        "rms_dv": float(np.sqrt(np.mean(sum((state[c] - np.mean(state[c])) ** 2
                                            for c in ("vx", "vy", "vz"))))),
    }


def write_liggghts_data(path: str | os.PathLike, state: dict[str, np.ndarray],
                        box: tuple[float, float, float], density: float,
                        wall_spheres: np.ndarray | None = None, wall_density: float | None = None,
                        types: int = 1) -> None:
    """LIGGGHTS data file for atom_style granular: Atoms 'id type diameter density x y z',
    Velocities 'id vx vy vz wx wy wz'. Coordinates are wrapped into the periodic x-y box.
    Particles are type 1. wall_spheres, rows (x, y, z, diameter), are type 2 at rest (a bumpy
    wall's fixed spheres, given wall_density); `types` is how many atom types the file declares
    (in.bench has 1, in.wave 2), and the z extent reaches past the walls by the largest wall
    sphere so that spheres centred on a wall plane lie inside it."""
    n = state["radius"].size
    lx, ly, lz = box
    x = np.mod(state["x"], lx)
    y = np.mod(state["y"], ly)
    z = state["z"]
    outside = np.flatnonzero((z <= 0.0) | (z >= lz))
    if outside.size:
        raise BenchError(f"{path}: particle {outside[0]} has its centre at z = {z[outside[0]]!r}, "
                         f"outside the walls (0, {lz!r})")
    walls = np.zeros((0, 4)) if wall_spheres is None else np.asarray(wall_spheres, float).reshape(-1, 4)
    if walls.size and (wall_density is None or types < 2):
        raise BenchError(f"{path}: wall spheres need a wall_density and types >= 2 (got {wall_density}, {types})")
    margin = float(walls[:, 3].max()) if walls.size else 0.0
    nw = walls.shape[0]
    ids = np.arange(1, n + nw + 1)
    with open(path, "w") as f:
        f.write("chutewave benchmark state (bench/benchlib.py)\n\n")
        f.write(f"{n + nw} atoms\n{types} atom types\n\n")
        f.write(f"0 {lx!r} xlo xhi\n0 {ly!r} ylo yhi\n{-margin!r} {lz + margin!r} zlo zhi\n\nAtoms\n\n")
        atoms = np.column_stack([ids[:n], np.ones(n), 2.0 * state["radius"], np.full(n, density), x, y, z])
        if nw:
            atoms = np.vstack([atoms, np.column_stack([ids[n:], np.full(nw, 2.0), walls[:, 3], np.full(nw, wall_density),
                                                       np.mod(walls[:, 0], lx), np.mod(walls[:, 1], ly), walls[:, 2]])])
        np.savetxt(f, atoms, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g"])
        f.write("\nVelocities\n\n")
        vel = np.column_stack([ids[:n]] + [state[c] for c in ("vx", "vy", "vz", "wx", "wy", "wz")])
        if nw:
            vel = np.vstack([vel, np.column_stack([ids[n:]] + [np.zeros(nw)] * 6)])
        np.savetxt(f, vel, fmt=["%d"] + ["%.17g"] * 6)


def bumpy_wall_spheres(params: dict, z_wall: float) -> np.ndarray:
    """Centres and diameters (x, y, z, d) of a bumpy wall's spheres as the engine places them
    (engine/walls/bumpy_wall.hpp): rows k at y = k ay, sphere m of a row at x = (m + s_k) ax with
    s_k = 1/2 on odd rows of a hex lattice, all in the wall plane. params is the run file's
    wall_lo_params / wall_hi_params."""
    nx, ny, ax, ay = int(params["nx"]), int(params["ny"]), float(params["ax"]), float(params["ay"])
    hex_ = params.get("lattice", "hex") == "hex"
    rows = [((m + (0.5 if hex_ and k % 2 else 0.0)) * ax, k * ay, z_wall, float(params["diameter"]))
            for k in range(ny) for m in range(nx)]
    return np.array(rows, float)


# ------------------------------------------------------------------ LIGGGHTS's constants


def liggghts_hertz(E: float, nu: float, e: float, rho: float, d: float, wall: bool = False) -> dict:
    """Constants of our law (docs/design.md §2) that LIGGGHTS's `model hertz tangential history`
    realises for two spheres of diameter d (or one sphere on a wall when wall=True).

    LIGGGHTS 3.8, normal_model_hertz.h: Y* = E/(2(1-nu^2)), G* = E/(4(2-nu)(1+nu)),
    beta = ln e / sqrt(ln^2 e + pi^2), k_n = 4/3 Y* sqrt(R* delta), k_t = 8 G* sqrt(R* delta),
    gamma_{n,t} = -2 sqrt(5/6) beta sqrt(S_{n,t} m*), S_n = 2 Y* sqrt(R* delta),
    S_t = 8 G* sqrt(R* delta), with R* = R_i R_j/(R_i+R_j), m* = m_i m_j/(m_i+m_j)
    (wall: R* = R_i, m* = m_i). Written as kappa delta^{3/2}, gamma delta^{1/4} v:
    kappa_n = 4/3 Y* sqrt(R*), kappa_t = 8 G* sqrt(R*),
    gamma_n = 2 sqrt(5/6) |beta| sqrt(2 Y* sqrt(R*) m*), gamma_t likewise with 8 G*.
    """
    y_eff = E / (2.0 * (1.0 - nu * nu))
    g_eff = E / (4.0 * (2.0 - nu) * (1.0 + nu))
    beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi**2)
    r = 0.5 * d
    m = rho * math.pi / 6.0 * d**3
    r_eff, m_eff = (r, m) if wall else (0.5 * r, 0.5 * m)
    sq = math.sqrt(r_eff)
    c = 2.0 * math.sqrt(5.0 / 6.0) * abs(beta)
    return {
        "kappa_n": 4.0 / 3.0 * y_eff * sq,
        "kappa_t": 8.0 * g_eff * sq,
        "gamma_n": c * math.sqrt(2.0 * y_eff * sq * m_eff),
        "gamma_t": c * math.sqrt(8.0 * g_eff * sq * m_eff),
    }


def hertz_comparison(d: float = 0.002) -> tuple[list[str], dict]:
    """Lines comparing table 1 with what the LIGGGHTS material implies, and the numbers."""
    mat = LIGGGHTS_MATERIAL
    pair = liggghts_hertz(mat["E"], mat["nu"], mat["e"], mat["rho"], d)
    wall = liggghts_hertz(mat["E"], mat["nu"], mat["e"], mat["rho"], d, wall=True)
    lines = [
        f"LIGGGHTS material E={mat['E']:g} Pa nu={mat['nu']} e={mat['e']} mu={mat['mu']} "
        f"rho={mat['rho']:g} kg/m^3, nominal d={d:g} m:",
        f"  {'constant':8s} {'table 1':>10s} {'LIGGGHTS pair':>14s} {'rel.diff':>9s} "
        f"{'LIGGGHTS wall':>14s} {'wall/table':>10s}",
    ]
    rel = {}
    for k, ref in TABLE1.items():
        rel[k] = pair[k] / ref - 1.0
        lines.append(f"  {k:8s} {ref:10.4g} {pair[k]:14.4g} {100 * rel[k]:+8.2f}% "
                     f"{wall[k]:14.4g} {wall[k] / ref:10.3f}")
    lines.append("  (kappa_n, kappa_t, gamma_n match table 1 within 1 %; LIGGGHTS's gamma_t and its"
                 " flat-wall constants, which use R* = R and m* = m, differ from ours: the cost per"
                 " contact is the same, the trajectories are not)")
    return lines, {"pair": pair, "wall": wall, "table1": dict(TABLE1), "rel_diff_pair": rel}


# ------------------------------------------------------------------------ run config


def run_config(*, t_end: float, walls: tuple[str, str] = ("flat-rough", "flat-rough"),
               phi: float | None = None, initial: Path | None = None, seed: int = 1,
               box: tuple[float, float, float] = BOX, sample_every: float | None = None,
               snapshots: list[float] | None = None, release_speed: float | None = None) -> str:
    """A run config (docs/design.md §2 keys). Output is kept to a minimum in timed runs so that
    the timing measures the dynamics, not HDF5."""
    if (phi is None) == (initial is None):
        raise ValueError("give exactly one of phi and initial")
    particles = f"{{diameter: 0.002, polydispersity: 0.10, density: {DENSITY:g}, "
    if release_speed is not None:
        particles += f"release_speed: {release_speed!r}, "
    particles += f"phi: {phi!r}}}" if phi is not None else f"initial: {{file: '{initial}'}}}}"
    sample = sample_every if sample_every is not None else t_end
    snaps = snapshots if snapshots is not None else [t_end]
    return (
        f"seed: {seed}\n"
        f"box: {{lx: {box[0]!r}, ly: {box[1]!r}, lz: {box[2]!r}}}\n"
        f"walls: {{lo: {walls[0]}, hi: {walls[1]}}}\n"
        f"particles: {particles}\n"
        f"time: {{dt: {DT!r}, t_end: {t_end!r}}}\n"
        f"output: {{sample_every: {sample!r}, profile_every: {t_end!r}, "
        f"snapshots: [{', '.join(repr(s) for s in snaps)}], checkpoint_every: 1.0e9}}\n"
    )


# ---------------------------------------------------------------------------- timing


_RSS_RE = re.compile(r"Maximum resident set size \(kbytes\):\s*(\d+)")
_USER_RE = re.compile(r"User time \(seconds\):\s*([0-9.]+)")
_SYS_RE = re.compile(r"System time \(seconds\):\s*([0-9.]+)")
_LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_BUILDS_RE = re.compile(r"Neighbor list builds = (\d+)")
_PART_RE = re.compile(r"^(Pair|Neigh|Comm|Outpt|Other|Modify)\s+time \(%\) = \S+ \(([0-9.eE+-]+)\)", re.M)


def run_timed(cmd: list[str], cwd: str | os.PathLike | None = None,
              env: dict | None = None, timeout: float | None = None) -> dict:
    """Runs cmd under /usr/bin/time -v; returns wall seconds (perf_counter around the
    process), user + sys CPU seconds, peak RSS in MiB, exit code and the captured output."""
    with tempfile.NamedTemporaryFile("r", suffix=".time", delete=False) as tf:
        time_file = tf.name
    try:
        t0 = time.perf_counter()
        proc = subprocess.run(["/usr/bin/time", "-v", "-o", time_file] + cmd, cwd=cwd, env=env,
                              capture_output=True, text=True, timeout=timeout)
        wall = time.perf_counter() - t0
        report = Path(time_file).read_text()
    finally:
        os.unlink(time_file)
    m = _RSS_RE.search(report)
    u, s = _USER_RE.search(report), _SYS_RE.search(report)
    return {
        "wall_s": wall,
        "cpu_s": float(u.group(1)) + float(s.group(1)) if u and s else float("nan"),
        "rss_mib": int(m.group(1)) / 1024.0 if m else float("nan"),
        "rc": proc.returncode,
        "stdout": proc.stdout,
        "stderr": proc.stderr,
    }


def study_run_at(cfg: dict, dt_us: float, seconds: float) -> dict:
    """A study's run config made a plain run of `seconds` at dt = `dt_us` µs, in place: no settle
    rule, /series every 1 ms (a whole number of steps at 1, 2, 2.5, 4, 5 µs), snapshots at the
    ends only, no profile window, no analysis block (the drivers analyse it themselves)."""
    cfg["time"] = {"dt": dt_us * 1e-6, "t_end": seconds}
    out = cfg["output"]
    out["sample_every"] = 1.0e-3
    out["snapshots"] = [0.0, seconds]
    for key in ("profile_window", "profile_window_every"):
        out.pop(key, None)
    cfg.pop("analysis", None)
    return cfg


def run_chute_resumable(chute: str | os.PathLike, config: str | os.PathLike, run_h5: str | os.PathLike,
                        log: str | os.PathLike, threads: int = 1) -> float:
    """`chute run CONFIG --out RUN.h5`, resumed from RUN.h5's checkpoint where an interrupted
    attempt left one, its output appended to `log`; the wall seconds. CalledProcessError when
    chute fails (the drivers' runs are resumable: a second invocation picks them up)."""
    resume = ["--resume"] if os.path.exists(f"{run_h5}.checkpoint.h5") else []
    t0 = time.time()
    with open(log, "a") as out:
        subprocess.run([str(chute), "run", str(config), "--out", str(run_h5), "--threads", str(threads), *resume],
                       stdout=out, stderr=subprocess.STDOUT, check=True)
    return time.time() - t0


def parse_liggghts_log(text: str) -> dict:
    """Loop time, steps, atoms and neighbour-list builds from LIGGGHTS's screen output."""
    m = _LOOP_RE.search(text)
    if not m:
        raise BenchError("LIGGGHTS printed no 'Loop time of ...' line; its output ends:\n"
                         + text[-2000:])
    b = _BUILDS_RE.search(text)
    return {"loop_s": float(m.group(1)), "procs": int(m.group(2)), "steps": int(m.group(3)),
            "atoms": int(m.group(4)), "neigh_builds": int(b.group(1)) if b else None,
            "breakdown_pct": {k: float(v) for k, v in _PART_RE.findall(text)}}


def perf_profile(cmd: list[str], data_file: str | os.PathLike, env: dict | None = None,
                 limit: float = 1.0) -> list[tuple[float, str]]:
    """Flat profile of one process with `perf record` (sampling, no call graphs):
    [(percent, symbol)] for symbols above limit percent."""
    rec = subprocess.run(["perf", "record", "-q", "-F", "499", "-o", str(data_file), "--"] + cmd,
                         capture_output=True, text=True, env=env)
    if rec.returncode != 0:
        raise BenchError(f"perf record {' '.join(cmd)} failed (exit {rec.returncode}):\n{rec.stderr[-2000:]}")
    rep = subprocess.run(["perf", "report", "-i", str(data_file), "--stdio", "--sort", "symbol",
                          "--percent-limit", str(limit)], capture_output=True, text=True)
    acc: dict[str, float] = {}
    for line in rep.stdout.splitlines():
        m = re.match(r"\s*([0-9.]+)%\s+\[[.k]\]\s+(.*\S)", line)
        if m:
            # Same-named clones (OpenMP outlined bodies) are summed; perf's empty columns dropped.
            sym = re.sub(r"(\s+-)+$", "", m.group(2))
            acc[sym] = acc.get(sym, 0.0) + float(m.group(1))
    return sorted(((p, s) for s, p in acc.items()), reverse=True)


def stats(values: list[float]) -> dict:
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "n": len(values)}


# ------------------------------------------------------------- head-on collision check


def our_collision(v0: float, kappa_n: float = TABLE1["kappa_n"], gamma_n: float = TABLE1["gamma_n"],
                  d: float = 0.002, rho: float = 2500.0, h: float = 2e-9) -> tuple[float, float]:
    """Contact time and restitution of our normal law (docs/design.md §2) for two spheres of
    diameter d meeting head-on at relative speed v0: m* delta'' = -max(0, kappa_n delta^{3/2}
    + gamma_n delta^{1/4} delta'), integrated with classical RK4 from delta = 0 until the
    spheres part (delta back to 0)."""
    m_eff = 0.5 * rho * math.pi / 6.0 * d**3

    def acc(dl: float, u: float) -> float:
        dl = max(dl, 0.0)
        return -max(0.0, kappa_n * dl**1.5 + gamma_n * dl**0.25 * u) / m_eff

    dl, u, t = 0.0, v0, 0.0
    while True:
        a1 = acc(dl, u)
        a2 = acc(dl + 0.5 * h * u, u + 0.5 * h * a1)
        a3 = acc(dl + 0.5 * h * (u + 0.5 * h * a1), u + 0.5 * h * a2)
        a4 = acc(dl + h * (u + 0.5 * h * a2), u + h * a3)
        dl_new = dl + h * (u + h / 6.0 * (a1 + a2 + a3))
        u_new = u + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
        if dl_new <= 0.0 and t > 0.0:
            # Linear interpolation of the crossing inside the last step.
            frac = dl / (dl - dl_new)
            return t + frac * h, -(u + frac * (u_new - u)) / v0
        dl, u, t = dl_new, u_new, t + h


def liggghts_collision(liggghts: str, input_file: str | os.PathLike, v0: float,
                       dt: float = 1e-7) -> tuple[float, float]:
    """Contact time and restitution that LIGGGHTS gives for the same collision
    (bench/liggghts/in.collision prints the gap and relative velocity every step)."""
    proc = subprocess.run([liggghts, "-in", str(Path(input_file).resolve()), "-var", "v", repr(v0),
                           "-var", "dt", repr(dt), "-log", "none"],
                          capture_output=True, text=True, cwd=tempfile.gettempdir())
    rows = [line.split()[1:3] for line in proc.stdout.splitlines() if line.startswith("TRACE ")]
    if proc.returncode != 0 or not rows:
        raise BenchError(f"{input_file}: LIGGGHTS failed (exit {proc.returncode}):\n"
                         + (proc.stdout + proc.stderr)[-2000:])
    gaps = np.array([float(r[0]) for r in rows])
    if gaps[-1] <= 0.0:
        raise BenchError(f"{input_file}: the spheres were still in contact at the end of the run")
    return float(np.count_nonzero(gaps < 0.0)) * dt, float(rows[-1][1]) / v0
