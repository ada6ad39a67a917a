"""Engine throughput benchmark (issue 7), side by side with LIGGGHTS.

    /usr/bin/python3 bench/run.py [--steps N] [--repeats 5] [--threads 1,2] [--side-by-side R] ...

1. Builds `chute` (build-bench/, Release) unless --chute names a binary.
2. Checks the physics: a short run's /series against bench/reference (check_series.py).
3. Prepares the states once (cached in bench/states/, reused by every later invocation so
   every run starts from the same particles): the paper's system (50 mm box, FR-FR) spun up
   by `chute` from packings at phi = 0.35, 0.55 and 0.62 (N = 18298 with seed 1, the paper's
   18541 within 1.3 %: the state for peak memory), and a fast flow: the phi = 0.35 state with
   v_y shifted by -20 m/s, the speed the developed flow reaches (docs/design.md §2: what a rebuild
   criterion on absolute displacement suffers from).
4. Times a fixed number of steps (per state, STEPS; --steps for all) of `chute` on 1 and 2
   threads and of LIGGGHTS (one core, same particles, same dt, through a data file written
   from the state), interleaved: every repeat runs every engine once on every state.
5. With --side-by-side R: chute on 1 thread and LIGGGHTS at the same time, one per core, then
   swapped, R times (side_by_side()).
6. Prints and writes bench/out/<stamp>/report.md and results.json: particle-steps/s (median,
   min, max; wall and CPU time, start-up subtracted), peak RSS, ours / LIGGGHTS and 2 / 1
   threads paired per repeat, and with --profile where the time goes.
"""
from __future__ import annotations

import argparse
import datetime as dt_
import hashlib
import json
import math
import os
import platform
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import benchlib  # noqa: E402
import check_series  # noqa: E402

BENCH = Path(__file__).resolve().parent
TOP = BENCH.parent
BOX = benchlib.BOX
DENSITY = benchlib.DENSITY
DT = benchlib.DT
FAST_VY = -20.0

# name -> recipe. "phi": spun up by chute from a packing at that solid fraction;
# "from" + "boost_vy": another state with a uniform v_y added.
# Released at the default 0.01 m/s, a phi = 0.35 packing stays a cold gas in free fall
# (about 50 contacts among 10^4 particles after 0.05 s); the developed flow is collisional.
# The spin-up therefore starts agitated (release_speed, a run-config key) and lets collisions
# and walls work on it for --spinup seconds.
RELEASE_SPEED = 0.5  # m/s
STATES = {
    "phi0.35": {"phi": 0.35, "release_speed": RELEASE_SPEED},
    "phi0.55": {"phi": 0.55, "release_speed": RELEASE_SPEED},
    "fast": {"from": "phi0.35", "boost_vy": FAST_VY},
    "phi0.62": {"phi": 0.62, "release_speed": RELEASE_SPEED},
}
# Steps per timed run (--steps overrides): enough that every chute run steps for at least ~0.7 s
# on 2 threads, several times its start-up (0.1 s, and its spread of +-0.02 s is what the start-up
# subtraction cannot remove). At 3000 steps the dilute states stepped for 0.3 s on 2 threads and
# their 2-thread figure wandered by 20 % between repeats.
STEPS = {"phi0.35": 10000, "phi0.55": 5000, "fast": 10000, "phi0.62": 3000}


def log(msg: str) -> None:
    print(msg, flush=True)


# ------------------------------------------------------------------------------ chute


def build_chute(build_dir: Path, jobs: int) -> Path:
    """Configures (once) and builds only the `chute` target in our own build directory."""
    if not (build_dir / "CMakeCache.txt").exists():
        log(f"bench: configuring {build_dir} (Release)")
        subprocess.run(["cmake", "-S", str(TOP), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                        "-DCHUTEWAVE_BUILD_TESTS=OFF"], check=True, stdout=subprocess.DEVNULL)
    log(f"bench: building chute in {build_dir} (-j{jobs})")
    subprocess.run(["cmake", "--build", str(build_dir), "--target", "chute", f"-j{jobs}"], check=True,
                   stdout=subprocess.DEVNULL)
    return build_dir / "bin" / "chute"


def chute_version(chute: Path) -> str:
    proc = subprocess.run([str(chute), "--version"], capture_output=True, text=True)
    return (proc.stdout + proc.stderr).strip()


def run_chute(chute: Path, config: Path, out: Path, threads: int, timeout: float | None = None,
              prefix: list[str] | None = None) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    res = benchlib.run_timed((prefix or []) + [str(chute), "run", str(config), "--out", str(out), "--threads",
                                               str(threads)], env=env, timeout=timeout)
    if res["rc"] != 0:
        raise benchlib.BenchError(f"chute run {config} --threads {threads} failed (exit {res['rc']}):\n"
                                  + (res["stdout"] + res["stderr"])[-3000:])
    return res


# ----------------------------------------------------------------------------- states


def prepare_states(names: list[str], chute: Path | None, states_dir: Path, spinup: float,
                   threads: int, rebuild: bool) -> dict[str, dict]:
    """Makes (or reuses) every state named and those they derive from; returns their meta."""
    states_dir.mkdir(parents=True, exist_ok=True)
    metas: dict[str, dict] = {}

    def make(name: str) -> dict:
        if name in metas:
            return metas[name]
        recipe = dict(STATES[name])
        if "phi" in recipe:
            recipe["spinup_s"] = spinup
        else:
            # A derived state is remade whenever the state it comes from changes.
            make(recipe["from"])
            recipe["from_sha256"] = hashlib.sha256((states_dir / f"{recipe['from']}.csv").read_bytes()).hexdigest()
        csv, meta_path = states_dir / f"{name}.csv", states_dir / f"{name}.json"
        if not rebuild and csv.exists() and meta_path.exists():
            meta = json.loads(meta_path.read_text())
            if meta.get("recipe") == recipe or chute is None:
                log(f"bench: state {name}: cached {csv.relative_to(TOP)} (N = {meta['summary']['n']}; "
                    f"{meta['made_by']})")
                metas[name] = meta
                return meta
            log(f"bench: state {name}: cached recipe {meta.get('recipe')} differs from {recipe}, remaking")
        if "from" in recipe:
            base = metas[recipe["from"]]
            state = benchlib.boosted(benchlib.read_state_csv(states_dir / f"{recipe['from']}.csv"),
                                     recipe["boost_vy"])
            meta = {"recipe": recipe, "made_by": f"state {recipe['from']} with v_y + {recipe['boost_vy']} m/s",
                    "engine": base["engine"]}
        else:
            if chute is None:
                raise benchlib.BenchError(f"state {name} must be made by chute; none given")
            cfg = states_dir / f"spinup-{name}.yaml"
            h5 = states_dir / f"spinup-{name}.h5"
            cfg.write_text(benchlib.run_config(t_end=spinup, phi=recipe["phi"], sample_every=spinup / 50,
                                               snapshots=[spinup], release_speed=recipe["release_speed"]))
            run_log = states_dir / f"spinup-{name}.log"
            log(f"bench: state {name}: spinning up phi = {recipe['phi']} for {spinup} s with chute "
                f"({threads} threads; one-off, cached afterwards; progress in {run_log.relative_to(TOP)})")
            with run_log.open("w") as lf:
                t0 = time.perf_counter()
                rc = subprocess.run([str(chute), "run", str(cfg), "--out", str(h5), "--threads", str(threads)],
                                    stdout=lf, stderr=subprocess.STDOUT,
                                    env=dict(os.environ, OMP_NUM_THREADS=str(threads))).returncode
                res = {"wall_s": time.perf_counter() - t0}
            if rc != 0:
                raise benchlib.BenchError(f"chute run {cfg} failed (exit {rc}); see {run_log}")
            state, t = benchlib.export_last_snapshot(h5)
            meta = {"recipe": recipe, "made_by": f"chute run {cfg.name} (last snapshot, t = {t} s)",
                    "engine": chute_version(chute), "spinup_wall_s": res["wall_s"],
                    "spinup_series_end": series_end(h5)}
        benchlib.write_state_csv(csv, state)
        meta["summary"] = benchlib.state_summary(state, BOX)
        meta_path.write_text(json.dumps(meta, indent=1) + "\n")
        s = meta["summary"]
        log(f"bench: state {name}: N = {s['n']}, phi = {s['phi']:.4f}, mean v_y = {s['mean_v'][1]:.4g} m/s, "
            f"rms fluctuation = {s['rms_dv']:.3g} m/s -> {csv.relative_to(TOP)}")
        metas[name] = meta
        return meta

    for n in names:
        make(n)
    return metas


def series_end(h5: Path) -> dict:
    """The last /series row of a run: shows that a spun-up state is in contact and flowing."""
    import h5py

    with h5py.File(h5, "r") as f:
        s = f["series"]
        out = {}
        for k in ("t", "contacts", "max_overlap", "temperature"):
            if k in s:
                out[k] = float(np.asarray(s[k])[-1])
        if "vel" in s:
            out["vel"] = [float(v) for v in np.asarray(s["vel"])[-1]]
        return out


# ------------------------------------------------------------------------------- main


def parse_args(argv: list[str] | None) -> tuple[argparse.Namespace, list[int], list[str], dict[str, int]]:
    """The options, and from them the chute thread counts, the states and each state's steps."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=None,
                    help="time steps per timed run, every state (default per state: "
                         + ", ".join(f"{k} {v}" for k, v in STEPS.items()) + ")")
    ap.add_argument("--repeats", type=int, default=5, help="timed runs per state and engine (default 5)")
    ap.add_argument("--threads", default="1,2", help="chute thread counts (default 1,2)")
    ap.add_argument("--states", default=",".join(STATES), help=f"states to time (default {','.join(STATES)})")
    ap.add_argument("--spinup", type=float, default=0.05, help="spin-up time of the states, s (default 0.05)")
    ap.add_argument("--spinup-threads", type=int, default=1,
                    help="threads of the one-off spin-up runs (default 1: the machine may be shared)")
    ap.add_argument("--rebuild-states", action="store_true", help="remake the cached states")
    ap.add_argument("--chute", type=Path, help="use this chute binary instead of building build-bench/")
    ap.add_argument("--build-dir", type=Path, default=TOP / "build-bench")
    ap.add_argument("--jobs", type=int, default=2, help="build jobs (default 2)")
    ap.add_argument("--liggghts", default="liggghts", help="LIGGGHTS binary (default: liggghts on PATH)")
    # 0.4 mm was LIGGGHTS's fastest of 0.1, 0.2, 0.4 and 0.8 mm on the fast and phi = 0.55
    # states (CPU time of 500 steps): the comparison gives LIGGGHTS its best skin.
    ap.add_argument("--liggghts-skin", type=float, default=4.0e-4,
                    help="LIGGGHTS neighbour skin, m (default 4e-4 = 0.2 d)")
    ap.add_argument("--baseline-chute", type=Path,
                    help="also time this chute binary (1 thread, engine 'base-t1'), e.g. a build "
                         "from before an optimisation, interleaved with the others")
    ap.add_argument("--no-liggghts", action="store_true", help="time chute only")
    ap.add_argument("--no-chute", action="store_true",
                    help="time LIGGGHTS only, on states already cached in bench/states/")
    ap.add_argument("--skip-check", action="store_true", help="skip the /series reference check")
    ap.add_argument("--prepare-only", action="store_true", help="make the states, time nothing")
    ap.add_argument("--profile", action="store_true",
                    help="after timing, a perf profile of one 1-thread chute run per state")
    ap.add_argument("--side-by-side", type=int, default=0, metavar="R",
                    help="after timing, R more repeats of chute on 1 thread and LIGGGHTS run at the same time, "
                         "one per core (taskset), then with the cores swapped: a ratio measured under the same "
                         "machine load, the two cores' speeds cancelling (default 0: skip)")
    ap.add_argument("--out", type=Path, default=BENCH / "out")
    args = ap.parse_args(argv)

    threads = [] if args.no_chute else [int(t) for t in args.threads.split(",") if t]
    names = [s for s in args.states.split(",") if s]
    for n in names:
        if n not in STATES:
            ap.error(f"--states: unknown state '{n}'; valid: {', '.join(STATES)}")
    if (args.steps is not None and args.steps < 1) or args.repeats < 1:
        ap.error("--steps and --repeats must be at least 1")
    steps_of = {n: args.steps if args.steps is not None else STEPS[n] for n in names}
    return args, threads, names, steps_of


def make_out_dir(base: Path) -> Path:
    """base/<UTC stamp>/, this invocation's output folder."""
    stamp = dt_.datetime.now(dt_.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    out = base / stamp
    out.mkdir(parents=True, exist_ok=True)
    log(f"bench: output in {out}")
    log("bench: the machine may be shared; timings are noisy (load average "
        f"{' '.join(f'{x:.2f}' for x in os.getloadavg())} at start)")
    return out


def hertz_check() -> dict:
    """LIGGGHTS's contact constants against table 1, logged."""
    lines, hertz = benchlib.hertz_comparison()
    for line in lines:
        log(line)
    return hertz


def find_liggghts(args: argparse.Namespace) -> str | None:
    """The LIGGGHTS binary to time, or None (--no-liggghts, or not installed)."""
    liggghts = None if args.no_liggghts else shutil.which(args.liggghts)
    if args.no_liggghts:
        log("bench: LIGGGHTS skipped (--no-liggghts)")
    elif liggghts is None:
        log(f"bench: LIGGGHTS skipped: '{args.liggghts}' is not installed (Debian: apt-get install liggghts)")
    return liggghts


def collision_check(liggghts: str | None) -> list[dict]:
    """A head-on collision at 1 and 10 m/s in LIGGGHTS and in our contact law (none without LIGGGHTS)."""
    collision = []
    if liggghts:
        for v0 in (1.0, 10.0):
            tc_l, e_l = benchlib.liggghts_collision(liggghts, BENCH / "liggghts" / "in.collision", v0)
            tc_o, e_o = benchlib.our_collision(v0)
            collision.append({"v0": v0, "tc_liggghts": tc_l, "e_liggghts": e_l, "tc_ours": tc_o, "e_ours": e_o})
            log(f"  head-on collision at {v0:g} m/s: contact time LIGGGHTS {tc_l * 1e6:.2f} us, our law "
                f"{tc_o * 1e6:.2f} us; restitution LIGGGHTS {e_l:.4f}, our law {e_o:.4f}")
    return collision


def find_chute(args: argparse.Namespace) -> tuple[Path | None, str]:
    """The chute binary (--chute, else built in --build-dir) and its version; None with --no-chute."""
    if args.no_chute:
        return None, "not run (--no-chute)"
    chute = args.chute.resolve() if args.chute else build_chute(args.build_dir.resolve(), args.jobs)
    if not chute.exists():
        raise benchlib.BenchError(f"{chute}: no chute binary")
    version = chute_version(chute)
    log(f"bench: chute: {chute} ({version})")
    return chute, version


def series_check(chute: Path | None, skip: bool, threads: list[int], out: Path) -> dict | None:
    """The /series reference check (check_series.py), or None when skipped or without chute."""
    if chute is None or skip:
        return None
    check = check_series.check(chute, threads=threads, workdir=out / "series-check")
    for line in check["lines"]:
        log(line)
    return check


def write_inputs(names: list[str], steps_of: dict[str, int], out: Path,
                 liggghts: str | None) -> tuple[dict, dict]:
    """Timed-run inputs, written once: the timed run and a 1-step run that measures start-up
    (reading the state, building lists, writing output; LIGGGHTS: MPI and input parsing).
    Returns chute's configs by (state, steps) and LIGGGHTS's data files by state."""
    cfgs, datas = {}, {}
    for n in names:
        for steps in (1, steps_of[n]):
            cfgs[(n, steps)] = out / f"{n}-{steps}.yaml"
            cfgs[(n, steps)].write_text(benchlib.run_config(t_end=steps * DT,
                                                            initial=BENCH / "states" / f"{n}.csv"))
        if liggghts:
            datas[n] = out / f"{n}.data"
            benchlib.write_liggghts_data(datas[n], benchlib.read_state_csv(BENCH / "states" / f"{n}.csv"),
                                         BOX, DENSITY)
    return cfgs, datas


def baseline_chute(path: Path | None) -> Path | None:
    """--baseline-chute, checked and logged."""
    if path is None:
        return None
    baseline = path.resolve()
    if not baseline.exists():
        raise benchlib.BenchError(f"--baseline-chute {baseline}: no such binary")
    log(f"bench: baseline chute: {baseline} ({chute_version(baseline)})")
    return baseline


def engines_to_time(threads: list[int], liggghts: str | None, baseline: Path | None) -> list[str]:
    """chute-t<threads>..., base-t1 after them with a baseline, then liggghts."""
    engines = [f"chute-t{t}" for t in threads] + (["liggghts"] if liggghts else [])
    if baseline is not None:
        engines.insert(len(threads), "base-t1")
    if not engines:
        raise benchlib.BenchError("nothing to time: no chute (--no-chute) and no LIGGGHTS")
    return engines


class EngineRunner:
    """One timed run of an engine on a state: runner(engine, state, steps, cpu=None), pinned to
    cpu when given. Returns run_timed's record without the process's output."""

    def __init__(self, chute: Path | None, baseline: Path | None, liggghts: str | None, liggghts_skin: float,
                 cfgs: dict, datas: dict, metas: dict[str, dict], out: Path):
        self.chute, self.baseline, self.liggghts, self.liggghts_skin = chute, baseline, liggghts, liggghts_skin
        self.cfgs, self.datas, self.metas, self.out = cfgs, datas, metas, out

    def __call__(self, e: str, n: str, steps: int, cpu: int | None = None) -> dict:
        prefix = ["taskset", "-c", str(cpu)] if cpu is not None else []
        res = self._liggghts(n, steps, prefix) if e == "liggghts" else self._chute(e, n, steps, cpu, prefix)
        del res["stdout"], res["stderr"]
        return res

    def _liggghts(self, n: str, steps: int, prefix: list[str]) -> dict:
        npart = self.metas[n]["summary"]["n"]
        data = self.datas[n]
        res = benchlib.run_timed(prefix + [self.liggghts, "-in", str(BENCH / "liggghts" / "in.bench"),
                                           "-var", "data", str(data), "-var", "steps", str(steps),
                                           "-var", "skin", repr(self.liggghts_skin), "-var", "dt", repr(DT),
                                           "-var", "lz", repr(BOX[2]), "-log", "none"],
                                 cwd=self.out, env=dict(os.environ, OMP_NUM_THREADS="1"))
        if res["rc"] != 0:
            raise benchlib.BenchError(f"LIGGGHTS on {data} failed (exit {res['rc']}):\n"
                                      + (res["stdout"] + res["stderr"])[-3000:])
        lg = benchlib.parse_liggghts_log(res["stdout"])
        if lg["atoms"] != npart:
            raise benchlib.BenchError(f"LIGGGHTS on {n} ended with {lg['atoms']} atoms, started with {npart}")
        res.update(liggghts_loop_s=lg["loop_s"], neigh_builds=lg["neigh_builds"],
                   breakdown_pct=lg["breakdown_pct"])
        return res

    def _chute(self, e: str, n: str, steps: int, cpu: int | None, prefix: list[str]) -> dict:
        h5 = self.out / f"{n}-{e}-{steps}{'' if cpu is None else f'-cpu{cpu}'}.h5"
        res = run_chute(self.baseline if e.startswith("base-") else self.chute, self.cfgs[(n, steps)], h5,
                        int(e.split("-t")[1]), prefix=prefix)
        h5.unlink()
        h5.with_suffix(".xdmf").unlink(missing_ok=True)
        return res


def time_engines(names: list[str], engines: list[str], run_engine, metas: dict[str, dict],
                 steps_of: dict[str, int], repeats: int) -> tuple[dict, dict]:
    """Every repeat runs every engine once on every state: its start-up (1 step) and its timed run.
    Returns the timed runs and the start-ups by (state, engine)."""
    runs: dict[tuple[str, str], list[dict]] = {(n, e): [] for n in names for e in engines}
    startups: dict[tuple[str, str], list[dict]] = {(n, e): [] for n in names for e in engines}
    log("bench: timing " + ", ".join(f"{n} {steps_of[n]}" for n in names) + " steps (and 1 step for "
        f"start-up) x {repeats} repeats, interleaved over {len(names)} states x {len(engines)} engines")
    for rep in range(repeats):
        for n in names:
            npart = metas[n]["summary"]["n"]
            for e in engines:
                startups[(n, e)].append(run_engine(e, n, 1))
                rec = run_engine(e, n, steps_of[n])
                runs[(n, e)].append(rec)
                log(f"  [{rep + 1}/{repeats}] {n:8s} {e:9s} process {rec['wall_s']:7.3f} s "
                    f"(1 step: {startups[(n, e)][-1]['wall_s']:.3f} s), CPU {rec['cpu_s']:7.3f} s, "
                    f"RSS {rec['rss_mib']:.0f} MiB, {npart * steps_of[n] / rec['wall_s']:.4g} particle-steps/s "
                    "before start-up subtraction")
    return runs, startups


def profile_chute(chute: Path, names: list[str], cfgs: dict, steps_of: dict[str, int], out: Path) -> dict:
    """--profile: where a 1-thread chute run's time goes, per state (perf); {} without perf."""
    profiles = {}
    if shutil.which("perf") is None:
        log("bench: --profile skipped: perf is not installed (Debian: linux-perf)")
        return profiles
    for n in names:
        h5 = out / f"{n}-profile.h5"
        profiles[n] = benchlib.perf_profile(
            [str(chute), "run", str(cfgs[(n, steps_of[n])]), "--out", str(h5), "--threads", "1"],
            out / f"{n}.perf.data", env=dict(os.environ, OMP_NUM_THREADS="1"))
        h5.unlink(missing_ok=True)
        h5.with_suffix(".xdmf").unlink(missing_ok=True)
    return profiles


def write_outputs(out: Path, report: str, results: dict) -> None:
    """report.md and results.json in out, and the report on stdout."""
    (out / "report.md").write_text(report)
    (out / "results.json").write_text(json.dumps(results, indent=1) + "\n")
    log("")
    log(report)
    log(f"bench: report in {out / 'report.md'}")


def main(argv: list[str] | None = None) -> int:
    args, threads, names, steps_of = parse_args(argv)
    out = make_out_dir(args.out)
    hertz = hertz_check()
    liggghts = find_liggghts(args)
    collision = collision_check(liggghts)
    chute, version = find_chute(args)
    check = series_check(chute, args.skip_check, threads, out)
    metas = prepare_states(names, chute, BENCH / "states", args.spinup, args.spinup_threads,
                           args.rebuild_states)
    if args.prepare_only:
        return 0

    cfgs, datas = write_inputs(names, steps_of, out, liggghts)
    baseline = baseline_chute(args.baseline_chute)
    engines = engines_to_time(threads, liggghts, baseline)
    run_engine = EngineRunner(chute, baseline, liggghts, args.liggghts_skin, cfgs, datas, metas, out)
    runs, startups = time_engines(names, engines, run_engine, metas, steps_of, args.repeats)

    results = summarise(names, engines, runs, startups, metas, steps_of)
    side = {}
    if args.side_by_side and liggghts and "chute-t1" in engines:
        side = side_by_side(names, run_engine, startups, metas, steps_of, args.side_by_side)
    profiles = profile_chute(chute, names, cfgs, steps_of, out) if args.profile and chute is not None else {}
    report = format_report(results, hertz, collision, check, version, args, profiles, steps_of, side)
    write_outputs(out, report, {
        "host": socket.gethostname(), "platform": platform.platform(), "cpu_count": os.cpu_count(),
        "chute": version, "steps": steps_of, "repeats": args.repeats, "dt": DT,
        "liggghts_skin": args.liggghts_skin, "states": {n: metas[n] for n in names},
        "hertz": hertz, "collision": collision, "series_check": check and {k: v for k, v in check.items() if k != "lines"},
        "results": results, "side_by_side": side, "profiles": profiles, "raw": {f"{n}/{e}": {"runs": r, "startup": startups[(n, e)]}
                                    for (n, e), r in runs.items()},
        "load_end": os.getloadavg(),
    })
    return 0 if check is None or check["ok"] else 1


def summarise(names, engines, runs, startups, metas, steps_of) -> list[dict]:
    """Per state and engine: throughput = N x (steps - 1) / (wall(steps) - median wall(1 step)),
    the same start-up subtraction for both engines; CPU time (user + sys) likewise.
    Ratios between engines are paired: the two engines' runs of one repeat ran back to back, so
    each repeat gives a ratio measured under the same machine load, and the report gives their
    median (min, max); the slow spells of a shared machine last longer than a repeat and cancel."""
    rows = []
    for n in names:
        npart = metas[n]["summary"]["n"]
        work = npart * (steps_of[n] - 1)
        per: dict[str, dict] = {}
        per_rep: dict[str, list] = {}
        for e in engines:
            st_wall = benchlib.stats([r["wall_s"] for r in startups[(n, e)]])["median"]
            st_cpu = benchlib.stats([r["cpu_s"] for r in startups[(n, e)]])["median"]
            per_rep[e] = [work / (r["wall_s"] - st_wall) if r["wall_s"] > st_wall else None
                          for r in runs[(n, e)]]
            psps = [v for v in per_rep[e] if v is not None]
            cpu = [work / (r["cpu_s"] - st_cpu) for r in runs[(n, e)] if r["cpu_s"] > st_cpu]
            if not psps:
                raise benchlib.BenchError(f"{n}/{e}: no timed run took longer than its start-up; "
                                          "raise --steps")
            row = {"state": n, "n": npart, "engine": e, "steps": steps_of[n], "psps": benchlib.stats(psps),
                   "cpu_psps": benchlib.stats(cpu)["median"] if cpu else float("nan"),
                   "startup_s": st_wall, "rss_mib_max": max(r["rss_mib"] for r in runs[(n, e)]),
                   "valid_runs": len(psps)}
            if e == "liggghts":
                row["liggghts_loop_psps"] = benchlib.stats(
                    [npart * steps_of[n] / r["liggghts_loop_s"] for r in runs[(n, e)]])["median"]
                row["neigh_builds"] = runs[(n, e)][0]["neigh_builds"]
                row["breakdown_pct"] = runs[(n, e)][0]["breakdown_pct"]
            per[e] = row
            rows.append(row)

        def paired(a: str, b: str) -> dict | None:
            r = [x / y for x, y in zip(per_rep[a], per_rep[b]) if x is not None and y is not None]
            return benchlib.stats(r) if r else None

        lig = per.get("liggghts")
        for e, row in per.items():
            if e == "liggghts":
                continue
            if lig:
                row["ratio_vs_liggghts"] = paired(e, "liggghts")
                row["cpu_ratio_vs_liggghts"] = row["cpu_psps"] / lig["cpu_psps"]
            if e.startswith("chute-t") and e != "chute-t1" and "chute-t1" in per:
                row["speedup_vs_t1"] = paired(e, "chute-t1")
            if e == "chute-t1" and "base-t1" in per:
                row["speedup_vs_baseline"] = paired(e, "base-t1")
    return rows


def side_by_side(names, run_engine, startups, metas, steps_of, repeats: int) -> dict:
    """chute (1 thread) and LIGGGHTS at the same time, one per core, then swapped. Each repeat
    gives sqrt(r_a r_b) of the two ours / LIGGGHTS ratios: a core that runs slower for a while
    slows each engine once. When chute finishes first, LIGGGHTS runs on alone for the rest,
    which favours it."""
    import concurrent.futures as cf

    out = {}
    for n in names:
        npart = metas[n]["summary"]["n"]
        work = npart * (steps_of[n] - 1)
        st = {e: benchlib.stats([r["wall_s"] for r in startups[(n, e)]])["median"] for e in ("chute-t1", "liggghts")}
        ratios = []
        for rep in range(repeats):
            r = []
            for ours_cpu, lig_cpu in ((0, 1), (1, 0)):
                with cf.ThreadPoolExecutor(2) as pool:
                    fo = pool.submit(run_engine, "chute-t1", n, steps_of[n], ours_cpu)
                    fl = pool.submit(run_engine, "liggghts", n, steps_of[n], lig_cpu)
                    ro, rl = fo.result(), fl.result()
                r.append((work / (ro["wall_s"] - st["chute-t1"])) / (work / (rl["wall_s"] - st["liggghts"])))
            ratios.append(math.sqrt(r[0] * r[1]))
            log(f"  side by side [{rep + 1}/{repeats}] {n:8s} ours / LIGGGHTS {r[0]:.2f} (chute on cpu 0), "
                f"{r[1]:.2f} (on cpu 1): {ratios[-1]:.2f}")
        out[n] = benchlib.stats(ratios)
    return out


def format_report(results, hertz, collision, check, version, args, profiles, steps_of, side=None) -> str:
    def ratio_text(r: dict | None) -> str:
        return f"{r['median']:.2f} ({r['min']:.2f}-{r['max']:.2f})" if r else ""

    out = [f"# chutewave benchmark ({dt_.datetime.now(dt_.timezone.utc):%Y-%m-%d %H:%M} UTC)", "",
           f"chute: {version}; host {socket.gethostname()} ({os.cpu_count()} CPUs; load average at the end "
           f"{os.getloadavg()[0]:.2f}: a shared machine makes timings noisy); steps of {DT:g} s: "
           + ", ".join(f"{n} {k}" for n, k in steps_of.items()) + "; "
           f"{args.repeats} interleaved repeats; LIGGGHTS: one process, skin {args.liggghts_skin:g} m.", "",
           "| state | N | engine | particle-steps/s median | min | max | ours / LIGGGHTS | 2 thr / 1 thr "
           "| CPU-time p-s/s | ours / LIGGGHTS (CPU) | start-up s | peak RSS MiB |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        p = r["psps"]
        ratio = ratio_text(r.get("ratio_vs_liggghts"))
        cratio = f"{r['cpu_ratio_vs_liggghts']:.2f}" if "cpu_ratio_vs_liggghts" in r else ""
        sp = ratio_text(r.get("speedup_vs_t1"))
        out.append(f"| {r['state']} | {r['n']} | {r['engine']} | {p['median']:.4g} | {p['min']:.4g} | "
                   f"{p['max']:.4g} | {ratio} | {sp} | {r['cpu_psps']:.4g} | {cratio} | {r['startup_s']:.2f} | "
                   f"{r['rss_mib_max']:.0f} |")
    out += ["", "particle-steps/s = N x (steps - 1) / (process wall time - median wall time of a 1-step run), "
            "the same start-up subtraction for both engines; CPU-time column: the same with user + sys time "
            "(less sensitive to other jobs on the machine). Peak RSS from /usr/bin/time -v. Ratios (ours / "
            "LIGGGHTS, 2 thr / 1 thr, against the baseline) are paired: one per repeat, from the two engines' runs "
            "back to back; median (min-max) over the repeats."]
    base = [r for r in results if "speedup_vs_baseline" in r]
    if base:
        out.append("chute-t1 / base-t1 (this engine against the baseline binary): " + ", ".join(
            f"{r['state']} {ratio_text(r['speedup_vs_baseline'])}" for r in base) + ".")
    lig = [r for r in results if r["engine"] == "liggghts"]
    if lig:
        out.append("LIGGGHTS's own 'Loop time' gives " + ", ".join(
            f"{r['state']} {r['liggghts_loop_psps']:.4g}" for r in lig) + " particle-steps/s; neighbour-list builds "
            "per run: " + ", ".join(f"{r['state']} {r['neigh_builds']}" for r in lig) + ".")
    if lig:
        out.append("Where LIGGGHTS's time goes (its timer breakdown, %): " + "; ".join(
            f"{r['state']}: " + ", ".join(f"{k} {v:.0f}" for k, v in r["breakdown_pct"].items()) for r in lig))
    for n, rows in profiles.items():
        out.append(f"Where chute's time goes, {n}, 1 thread (perf, % of samples): "
                   + ", ".join(f"{sym} {p:.1f}" for p, sym in rows[:8]))
    if side:
        out.append("Side by side (chute on 1 thread and LIGGGHTS at the same time, one per core, then swapped; "
                   f"{args.side_by_side} repeats), ours / LIGGGHTS: " + ", ".join(
                       f"{n} {r['median']:.2f} ({r['min']:.2f}-{r['max']:.2f})" for n, r in side.items()) + ".")
    out.append("")
    if check is not None:
        out.append(f"/series reference check: {'PASS' if check['ok'] else 'FAIL'} "
                   f"(largest relative difference {check['max_rel']:.3g}, tolerance {check['rtol']:g})")
    for c in collision:
        out.append(f"Head-on collision at {c['v0']:g} m/s: t_c LIGGGHTS {c['tc_liggghts'] * 1e6:.2f} us vs our law "
                   f"{c['tc_ours'] * 1e6:.2f} us; e {c['e_liggghts']:.4f} vs {c['e_ours']:.4f}")
    rel = hertz["rel_diff_pair"]
    out.append("LIGGGHTS constants vs table 1: " + ", ".join(f"{k} {100 * v:+.2f}%" for k, v in rel.items()))
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    try:
        sys.exit(main())
    except benchlib.BenchError as exc:
        print(f"bench: error: {exc}", file=sys.stderr)
        sys.exit(2)
