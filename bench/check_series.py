"""Physics-unchanged check of issue 7: a short run's /series against a stored reference.

    /usr/bin/python3 bench/check_series.py [--chute build-bench/bin/chute] [--threads 1,2]
    /usr/bin/python3 bench/check_series.py --make-reference   # once, from the engine before optimisation

The run: bench/reference/series-initial.csv (a small FR-BS chute, both wall kinds, spun up so
that particles are in contact) advanced REF_STEPS steps, /series sampled every REF_SAMPLE s.
bench/reference/series-reference.json holds the engine's /series of that run as it was before
optimisation. Every float dataset must agree to RTOL relative to the dataset's largest
magnitude (summation order may change round-off, nothing else); `contacts` must agree exactly.
Exit code 0 pass, 1 differences, 2 bad input.
"""
from __future__ import annotations

import argparse
import datetime as dt_
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import benchlib  # noqa: E402

BENCH = Path(__file__).resolve().parent
REF_DIR = BENCH / "reference"
INITIAL = REF_DIR / "series-initial.csv"
REFERENCE = REF_DIR / "series-reference.json"
REF_BOX = (0.015, 0.015, 0.015)  # about 440 particles at phi = 0.55: a small file, a short run
REF_WALLS = ("flat-rough", "bumpy-smooth")
REF_PHI = 0.55
REF_SPINUP = 0.005  # s, from the packing to the stored initial state
REF_STEPS = 1000
REF_SAMPLE = 1.0e-4  # s
RTOL = 1.0e-9


def _config(initial: Path | None = None, phi: float | None = None, t_end: float = REF_STEPS * benchlib.DT,
            snapshots: list[float] | None = None) -> str:
    return benchlib.run_config(t_end=t_end, walls=REF_WALLS, phi=phi, initial=initial, box=REF_BOX,
                               sample_every=REF_SAMPLE, snapshots=snapshots)


def read_series(h5: Path) -> dict[str, np.ndarray]:
    import h5py

    with h5py.File(h5, "r") as f:
        if "series" not in f:
            raise benchlib.BenchError(f"{h5}: no /series group")
        return {k: np.asarray(f["series"][k]) for k in f["series"]}


def run_once(chute: Path, threads: int, workdir: Path) -> dict[str, np.ndarray]:
    workdir.mkdir(parents=True, exist_ok=True)
    cfg = workdir / "series-check.yaml"
    cfg.write_text(_config(initial=INITIAL))
    h5 = workdir / f"series-check-t{threads}.h5"
    proc = subprocess.run([str(chute), "run", str(cfg), "--out", str(h5), "--threads", str(threads)],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise benchlib.BenchError(f"chute run {cfg} --threads {threads} failed (exit {proc.returncode}):\n"
                                  + (proc.stdout + proc.stderr)[-3000:])
    return read_series(h5)


def compare(got: dict[str, np.ndarray], ref: dict[str, np.ndarray], rtol: float = RTOL) -> tuple[bool, float, list[str]]:
    """Dataset by dataset: the largest |got - ref| over the dataset's largest |ref|."""
    ok, worst, lines = True, 0.0, []
    for name in sorted(ref):
        r = np.asarray(ref[name], dtype=float)
        if name not in got:
            ok = False
            lines.append(f"  {name}: missing from the run's /series")
            continue
        g = np.asarray(got[name], dtype=float)
        if g.shape != r.shape:
            ok = False
            lines.append(f"  {name}: shape {g.shape}, reference {r.shape}")
            continue
        diff = float(np.max(np.abs(g - r))) if r.size else 0.0
        if name == "contacts":
            bad = diff != 0.0
            lines.append(f"  {name:16s} largest difference {diff:g} (must be 0){'  <-- DIFFERS' if bad else ''}")
        else:
            scale = float(np.max(np.abs(r))) if r.size else 0.0
            rel = diff / scale if scale > 0.0 else diff
            worst = max(worst, rel)
            bad = not rel <= rtol
            lines.append(f"  {name:16s} largest relative difference {rel:.3g}{'  <-- DIFFERS' if bad else ''}")
        ok = ok and not bad
    for name in sorted(set(got) - set(ref)):
        lines.append(f"  {name}: new dataset, not in the reference (not compared)")
    return ok, worst, lines


def load_reference(path: Path = REFERENCE) -> tuple[dict, dict[str, np.ndarray]]:
    if not path.exists():
        raise benchlib.BenchError(f"{path}: no reference; make it once with "
                                  "'/usr/bin/python3 bench/check_series.py --make-reference'")
    doc = json.loads(path.read_text())
    return doc["meta"], {k: np.asarray(v, dtype=float) for k, v in doc["series"].items()}


def check(chute: Path, threads: list[int], workdir: Path | None = None, rtol: float = RTOL) -> dict:
    if workdir is None:
        # the runs are thrown away after the comparison (they were left in /tmp before)
        with tempfile.TemporaryDirectory(prefix="chutewave-series-check-") as tmp:
            return check(chute, threads, Path(tmp), rtol)
    meta, ref = load_reference()
    lines = [f"/series reference check ({REF_STEPS} steps from {INITIAL.relative_to(BENCH.parent)}, "
             f"reference made by {meta.get('engine', '?')}, tolerance {rtol:g} relative):"]
    ok_all, worst_all = True, 0.0
    for t in threads:
        got = run_once(chute, t, workdir)
        ok, worst, detail = compare(got, ref, rtol)
        lines.append(f" threads {t}: {'PASS' if ok else 'FAIL'}")
        lines += detail
        ok_all, worst_all = ok_all and ok, max(worst_all, worst)
    return {"ok": ok_all, "max_rel": worst_all, "rtol": rtol, "threads": threads, "lines": lines}


def make_reference(chute: Path, force: bool, note: str = "") -> None:
    if REFERENCE.exists() and not force:
        raise benchlib.BenchError(f"{REFERENCE} exists: it is the engine before optimisation; "
                                  "pass --force to replace it")
    REF_DIR.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix="chutewave-series-ref-"))
    cfg = work / "spinup.yaml"
    cfg.write_text(_config(phi=REF_PHI, t_end=REF_SPINUP, snapshots=[REF_SPINUP]))
    h5 = work / "spinup.h5"
    proc = subprocess.run([str(chute), "run", str(cfg), "--out", str(h5), "--threads", "1"],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise benchlib.BenchError(f"chute run {cfg} failed (exit {proc.returncode}):\n{proc.stdout}{proc.stderr}")
    state, t = benchlib.export_last_snapshot(h5)
    benchlib.write_state_csv(INITIAL, state)
    series = run_once(chute, 1, work)
    other = run_once(chute, 2, work)
    ok, worst, lines = compare(other, series)
    print("threads 2 against threads 1 (the round-off a change of summation order makes):")
    print("\n".join(lines))
    version = subprocess.run([str(chute), "--version"], capture_output=True, text=True).stdout.strip()
    doc = {
        "meta": {"engine": version + (f" [{note}]" if note else ""), "created": dt_.datetime.now(dt_.timezone.utc).isoformat(timespec="seconds"),
                 "threads": 1, "steps": REF_STEPS, "sample_every": REF_SAMPLE, "box": REF_BOX,
                 "walls": REF_WALLS, "initial": f"{INITIAL.name}: phi {REF_PHI} packing run {REF_SPINUP} s "
                 f"(snapshot t = {t})", "n_particles": int(state["radius"].size),
                 "threads2_vs_threads1_max_rel": worst},
        # repr-exact floats: json writes the shortest string that reads back the same double.
        "series": {k: np.asarray(v).tolist() for k, v in series.items()},
    }
    REFERENCE.write_text(json.dumps(doc, indent=0) + "\n")
    print(f"wrote {INITIAL} ({state['radius'].size} particles) and {REFERENCE}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--chute", type=Path, default=BENCH.parent / "build-bench" / "bin" / "chute")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--rtol", type=float, default=RTOL)
    ap.add_argument("--make-reference", action="store_true")
    ap.add_argument("--force", action="store_true", help="with --make-reference: replace the reference")
    ap.add_argument("--note", default="", help="with --make-reference: what engine source made it")
    args = ap.parse_args(argv)
    if not args.chute.exists():
        raise benchlib.BenchError(f"{args.chute}: no chute binary (build it or pass --chute)")
    if args.make_reference:
        make_reference(args.chute.resolve(), args.force, args.note)
        return 0
    res = check(args.chute.resolve(), [int(t) for t in args.threads.split(",") if t], rtol=args.rtol)
    print("\n".join(res["lines"]))
    return 0 if res["ok"] else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except benchlib.BenchError as exc:
        print(f"check_series: error: {exc}", file=sys.stderr)
        sys.exit(2)
