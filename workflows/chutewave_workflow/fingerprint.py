"""Fingerprints of the two binaries (issue 29): the SHA-256 of what each computes on a fixed
reference set, so that a simulation or an analysis depends on the numbers its binary computes
and not on the binary's bytes or its sources.

    fingerprint.py chute BINARY --set workflows/fingerprint/chute --out F.json --check C.json
    fingerprint.py analyze BINARY --set workflows/fingerprint/analyze --out F.json --check C.json

F.json holds the fingerprint and the list of what it covers, and is rewritten only when that
content changes: a rebuilt binary that computes the same numbers leaves it, and its time stamp,
as they were, so Snakemake (which compares time stamps) reruns nothing after it. C.json is the
record of this check (the binary's hash, when, how long), written every time; it is the
checkpoint's declared output, and F.json is read through common.smk's fingerprint_file().
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import yaml

FORMAT = "chutewave-fingerprint/1"
# Root attributes that describe the making of a file rather than its numbers: times of day, wall
# time, host, the commit and whether the tree was dirty, the version label, the compiler (what it
# compiles to is in the numbers).
MAKING_ATTRS = frozenset({"created", "started", "finished", "wall_time_s", "host", "git_commit", "git_dirty",
                          "engine_version", "compiler", "compiler_flags", "initial_file", "initial_sha256"})
# initial_state (a JSON attribute) names its source file and the hash of the source's bytes,
# which hold the source's own times of day: both are left out, the source's numbers are not.
JSON_ATTRS = frozenset({"initial_state"})
JSON_MAKING_KEYS = frozenset({"file", "sha256"})
# Keys of metrics.json that name files, their hashes or times rather than numbers (inputs, provenance).
MAKING_KEYS = frozenset({"inputs", "provenance", "created", "git_commit", "git_dirty", "engine_version",
                         "compiler", "compiler_flags", "host"})


class FingerprintError(RuntimeError):
    pass


def _feed_value(h, value, workdir: str) -> None:
    """Bytes of an attribute or dataset value, with the work directory's path (which a run file
    carries in initial_state and config paths) replaced by a fixed name."""
    if isinstance(value, bytes):
        value = value.decode("utf-8", "surrogateescape")
    if isinstance(value, str):
        h.update(b"s" + value.replace(workdir, "<ref>").encode("utf-8", "surrogateescape"))
        return
    a = np.asarray(value)
    if a.dtype.kind in "OSU":
        for v in a.ravel():
            _feed_value(h, v, workdir)
        return
    h.update(f"{a.dtype.str}{a.shape}".encode())
    h.update(np.ascontiguousarray(a).tobytes())


def h5_digest(path: str, workdir: str = "\0") -> str:
    """SHA-256 of every group, dataset and attribute of an HDF5 file, in name order, leaving out
    the root attributes of MAKING_ATTRS."""
    h = hashlib.sha256()
    with h5py.File(path, "r") as f:
        def attrs(obj, root):
            for k in sorted(obj.attrs.keys()):
                if root and k in MAKING_ATTRS:
                    continue
                h.update(b"a" + k.encode())
                v = obj.attrs[k]
                if root and k in JSON_ATTRS:
                    v = json.dumps(_strip(json.loads(v), JSON_MAKING_KEYS), sort_keys=True)
                _feed_value(h, v, workdir)

        attrs(f, True)
        names = []
        f.visit(names.append)
        for name in sorted(names):
            obj = f[name]
            h.update(b"n" + name.encode())
            if isinstance(obj, h5py.Dataset):
                _feed_value(h, obj[()], workdir)
            attrs(obj, False)
    return h.hexdigest()


def _strip(v, keys: frozenset, workdir: str = "\0"):
    """v without the keys at any depth, the work directory's path replaced by a fixed name."""
    if isinstance(v, dict):
        return {k: _strip(x, keys, workdir) for k, x in v.items() if k not in keys}
    if isinstance(v, list):
        return [_strip(x, keys, workdir) for x in v]
    return v.replace(workdir, "<ref>") if isinstance(v, str) else v


def json_digest(path: str, workdir: str = "\0") -> str:
    """SHA-256 of a JSON file's content (sorted keys), leaving out MAKING_KEYS at any depth."""
    with open(path) as f:
        text = json.dumps(_strip(json.load(f), MAKING_KEYS | JSON_MAKING_KEYS, workdir), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _run(cmd: list[str], cwd: str, what: str) -> None:
    res = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if res.returncode != 0:
        raise FingerprintError(f"{what}: {' '.join(cmd)} exited {res.returncode}:\n{(res.stdout + res.stderr)[-2000:]}")


def _stop_and_resume(chute: str, config: str, out: str, threads: int, cwd: str) -> int:
    """Runs config, stops it with SIGTERM once it has stepped (exit 3, a checkpoint written) and
    resumes it to the end; returns how many tries the stop took (a run that ended first is
    started again with a shorter wait)."""
    base = [chute, "run", config, "--out", out, "--threads", str(threads)]
    for attempt, wait in enumerate((0.3, 0.15, 0.08, 0.04, 0.02), start=1):
        for f in (out, out + ".checkpoint.h5"):
            if os.path.exists(f):
                os.remove(f)
        p = subprocess.Popen(base, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(wait)
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate()
        if p.returncode == 3 and os.path.exists(out + ".checkpoint.h5"):
            _run(base + ["--resume"], cwd, f"resuming {config}")
            return attempt
        if p.returncode not in (0, 3, -signal.SIGTERM):
            raise FingerprintError(f"{config}: chute exited {p.returncode} before the stop:\n{err[-2000:]}")
    raise FingerprintError(f"{config}: no SIGTERM landed inside the run in 5 tries; make the run longer")


def chute_set(set_dir: str) -> list[dict]:
    """The runs of the engine's reference set (set.yaml), each checked to name an existing config."""
    manifest = os.path.join(set_dir, "set.yaml")
    with open(manifest) as f:
        runs = yaml.safe_load(f)["runs"]
    for r in runs:
        if not os.path.isfile(os.path.join(set_dir, r["config"])):
            raise FingerprintError(f"{manifest}: config {r['config']} is not in {set_dir}")
    return runs


def chute_fingerprint(chute: str, set_dir: str) -> dict:
    """Runs the reference set with chute in a scratch directory; the fingerprint and per run digest."""
    chute = os.path.abspath(chute)
    runs = chute_set(set_dir)
    out_runs = []
    with tempfile.TemporaryDirectory(prefix="chute-fingerprint-") as work:
        for name in sorted(os.listdir(set_dir)):
            if name.endswith(".yaml") and name != "set.yaml":
                shutil.copy(os.path.join(set_dir, name), work)
        for r in runs:
            stem = os.path.splitext(r["config"])[0]
            out = os.path.join(work, stem + (".resumed.h5" if r.get("resume") else ".h5"))
            threads = int(r.get("threads", 1))
            if r.get("resume"):
                _stop_and_resume(chute, r["config"], out, threads, work)
            else:
                _run([chute, "run", r["config"], "--out", out, "--threads", str(threads)], work, r["config"])
            out_runs.append({"config": r["config"], "threads": threads, "resume": bool(r.get("resume")),
                             "sha256": h5_digest(out, work), "series_sha256": _series_digest(out)})
    # Determinism (docs/engine.md): a stopped and resumed run on another thread count ends equal
    # to the uninterrupted run of its config. A binary that breaks this is refused here.
    for r in out_runs:
        if r["resume"]:
            plain = next((x for x in out_runs if x["config"] == r["config"] and not x["resume"]), None)
            if plain and plain["series_sha256"] != r["series_sha256"]:
                raise FingerprintError(f"{r['config']}: the run stopped and resumed on {r['threads']} threads differs "
                                       f"from the uninterrupted run on {plain['threads']} in /series")
    return {"format": FORMAT, "tool": "chute", "sha256": _combine(out_runs), "runs": out_runs}


def _series_digest(path: str) -> str:
    h = hashlib.sha256()
    with h5py.File(path, "r") as f:
        for k in sorted(f["series"].keys()):
            h.update(k.encode())
            _feed_value(h, f["series"][k][()], "\0")
    return h.hexdigest()


def _combine(runs: list[dict]) -> str:
    return hashlib.sha256(json.dumps(runs, sort_keys=True).encode()).hexdigest()


# ---- chute-analyze ---------------------------------------------------------------------------

def write_series(path: str, s: dict) -> None:
    """A run file of analysis/series.yaml's entry s: z_COM oscillating at freq_hz with amplitude
    amp_m decaying at decay_per_s, the flow accelerating to vy_final, in the run format of docs/design.md §3."""
    t = np.arange(0.0, s["t_end"] + s["dt_sample"] / 2, s["dt_sample"])
    n, box, d = 40, (0.012, 0.012, 0.012), 0.002
    com = np.tile(np.array(box) / 2, (len(t), 1))
    com[:, 2] += s["amp_m"] * np.exp(-s["decay_per_s"] * t) * np.sin(2 * np.pi * s["freq_hz"] * t)
    vel = np.zeros((len(t), 3))
    vel[:, 1] = s["vy_final"] * (1 - np.exp(-t / s["vy_tau_s"]))
    # white noise of known deviation (a flow's z_COM and <v_y> fluctuate; the estimates' errors
    # rest on it), seeded per series so that the files are the same every time
    noise = np.random.default_rng(sum(map(ord, s["name"])))
    com[:, 2] += s.get("z_noise_m", 0.0) * noise.standard_normal(len(t))
    vel[:, 1] += s.get("vy_noise", 0.0) * noise.standard_normal(len(t))
    tlo, thi = (s[k] * (1 - np.exp(-t / 0.3)) for k in ("t_lo", "t_hi"))
    config = f"seed: 1\nparticles:\n  phi: {s['phi']}\n"
    with h5py.File(path, "w") as f:
        a = f.attrs
        for k, v in {"format": "chutewave-run/1", "engine_version": "0", "git_commit": "0" * 40,
                     "created": "", "host": "", "config_yaml": config,
                     "config_sha256": hashlib.sha256(config.encode()).hexdigest(), "wall_lo": "flat-rough",
                     "wall_hi": "bumpy-smooth", "compiler": "", "compiler_flags": "", "started": "",
                     "finished": ""}.items():
            a[k] = v
        a["threads"], a["seed"], a["n_particles"] = np.int64(1), np.uint64(1), np.int64(n)
        a["phi_actual"], a["dt"], a["d"], a["g"], a["wall_time_s"] = float(s["phi"]), 1e-6, d, 9.81, 0.0
        a["box"] = np.array(box)
        g = f.create_group("series")
        g["t"], g["com"], g["vel"] = t, com, vel
        g["ke"] = 0.5 * vel[:, 1] ** 2
        g["temperature"], g["temperature_lo"], g["temperature_hi"] = 0.5 * (tlo + thi), tlo, thi
        g["wall_force_lo"] = g["wall_force_hi"] = np.zeros((len(t), 3))
        g["contacts"] = np.zeros(len(t), dtype=np.int64)
        g["max_overlap"] = np.zeros(len(t))
        rng = np.random.default_rng(1)
        sg = f.create_group("snapshots").create_group("0")
        sg.attrs["t"] = float(t[-1])
        sg["position"] = rng.uniform(0, 1, (n, 3)) * np.array(box)
        sg["velocity"], sg["omega"] = np.zeros((n, 3)), np.zeros((n, 3))
        sg["radius"] = np.full(n, d / 2)


def analyze_fingerprint(analyze: str, set_dir: str) -> dict:
    """Runs chute-analyze spectrum and classify on the reference series (series.yaml), checks each
    known answer (regime, and frequency within freq_tol of the series' own), and digests the outputs."""
    analyze = os.path.abspath(analyze)
    with open(os.path.join(set_dir, "series.yaml")) as f:
        ref = yaml.safe_load(f)
    out_runs = []
    with tempfile.TemporaryDirectory(prefix="analyze-fingerprint-") as work:
        cfg = os.path.join(work, "analysis.yaml")
        with open(cfg, "w") as f:
            yaml.safe_dump({"analysis": ref["analysis"]}, f)
        for s in ref["series"]:
            h5, spec, met = (os.path.join(work, f"{s['name']}.{e}") for e in ("h5", "spectrum.h5", "metrics.json"))
            write_series(h5, s)
            _run([analyze, "spectrum", h5, "--out", spec, "--config", cfg], work, f"spectrum of {s['name']}")
            _run([analyze, "classify", h5, spec, "--out", met, "--config", cfg], work, f"classify of {s['name']}")
            with open(met) as f:
                m = json.load(f)
            if m["regime"] != s["regime"] or not m.get("decided"):
                raise FingerprintError(f"reference series {s['name']}: chute-analyze classifies it {m['regime']} "
                                       f"({'decided' if m.get('decided') else 'undecided: ' + ' '.join(m.get('open', []))}), "
                                       f"known answer {s['regime']}, decided ({os.path.join(set_dir, 'series.yaml')})")
            if s["regime"] in ("oscillatory", "decaying") and abs(m["frequency_hz"] - s["freq_hz"]) > s["freq_tol_hz"]:
                raise FingerprintError(f"reference series {s['name']}: frequency {m['frequency_hz']} Hz, "
                                       f"known answer {s['freq_hz']} +- {s['freq_tol_hz']} Hz")
            out_runs.append({"series": s["name"], "regime": m["regime"], "spectrum_sha256": h5_digest(spec, work),
                             "metrics_sha256": json_digest(met, work)})
    return {"format": FORMAT, "tool": "chute-analyze", "sha256": _combine(out_runs), "runs": out_runs}


# ---- the files -------------------------------------------------------------------------------

def read(path: str) -> dict:
    with open(path) as f:
        rec = json.load(f)
    if rec.get("format") != FORMAT or not isinstance(rec.get("sha256"), str):
        raise ValueError(f"{path}: not a fingerprint file (format {rec.get('format')!r}, expected {FORMAT!r})")
    return rec


def update(out: str, check: str, rec: dict, binary: str, seconds: float) -> bool:
    """Writes out only when its content differs from rec (True then); writes the check record always."""
    changed = True
    if os.path.exists(out):
        try:
            changed = read(out) != rec
        except (OSError, ValueError):
            changed = True
    if changed:
        _write_atomic(out, json.dumps(rec, indent=1, sort_keys=True) + "\n")
    _write_atomic(check, json.dumps({"fingerprint": rec["sha256"], "tool": rec["tool"], "changed": changed,
                                     "binary": binary, "binary_sha256": _sha256_file(binary),
                                     "seconds": round(seconds, 2), "checked": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())},
                                    indent=1) + "\n")
    return changed


def _sha256_file(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for b in iter(lambda: f.read(1 << 20), b""):
            h.update(b)
    return h.hexdigest()


def _write_atomic(path: str, text: str) -> None:
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tool", choices=("chute", "analyze"))
    ap.add_argument("binary")
    ap.add_argument("--set", required=True, help="the reference set's folder")
    ap.add_argument("--out", required=True, help="the fingerprint file (rewritten only when it changes)")
    ap.add_argument("--check", required=True, help="this check's record (always written)")
    a = ap.parse_args(argv)
    t0 = time.monotonic()
    try:
        rec = (chute_fingerprint if a.tool == "chute" else analyze_fingerprint)(a.binary, a.set)
    except FingerprintError as e:
        print(f"fingerprint of {a.binary}: {e}", file=sys.stderr)
        return 1
    seconds = time.monotonic() - t0
    changed = update(a.out, a.check, rec, a.binary, seconds)
    print(f"{a.binary}: fingerprint {rec['sha256']} over {len(rec['runs'])} reference runs in {seconds:.1f} s; "
          f"{a.out} {'rewritten' if changed else 'unchanged (kept with its time stamp)'}")
    return 0
