"""Shared helpers of the chutewave workflow: run paths, per-run configs, hashes, atomic writes,
provenance records. Imported by the Snakefile's rules and by the scripts; no defaults live here
(they are in workflows/schemas/study.schema.yaml)."""


import copy
import datetime as _dt
import hashlib
import json
import os
import platform
import socket
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

RUN_FORMAT = "chutewave-run/1"


class StudyError(ValueError):
    """A study config that the schema accepts but that cannot be expanded into runs."""


# ---- names and paths ------------------------------------------------------------------------


def phi_dir(phi: float) -> str:
    """Directory name of a solid fraction: design §5 uses two decimals."""
    return f"phi{float(phi):.2f}"


def run_dir(study: str, walls: str, phi: float, seed: int) -> str:
    return f"results/{study}/runs/{walls}/{phi_dir(phi)}/seed{int(seed)}"


def run_label(walls: str, phi, seed) -> str:
    return f"walls={walls} phi={float(phi):.2f} seed={int(seed)}"


def grid_runs(config: dict) -> list[tuple[str, str, int]]:
    """Every run of the grid as (walls, phi string with 2 decimals, seed), in grid order."""
    check_grid(config)
    g = config["grid"]
    return [(w, f"{float(p):.2f}", int(s)) for w in g["walls"] for p in g["phi"] for s in g["seeds"]
            if not any(excluded(x, w, p, s) for x in g.get("exclude", []))]


def excluded(rule: dict, walls: str, phi, seed) -> bool:
    """Whether one grid.exclude entry (walls, phi, seed; each optional) matches this run."""
    return (rule.get("walls", walls) == walls and f"{float(rule.get('phi', phi)):.2f}" == f"{float(phi):.2f}"
            and int(rule.get("seed", seed)) == int(seed))


def check_grid(config: dict) -> None:
    kinds = config["wall_kinds"]
    for w in config["grid"]["walls"]:
        lo, _, hi = w.partition("-")
        for code in (lo, hi):
            if code not in kinds:
                raise StudyError(
                    f"grid.walls: wall code {code!r} in {w!r} is not in wall_kinds "
                    f"(known: {', '.join(sorted(kinds))})"
                )
    for x in config["grid"].get("exclude", []):
        if "walls" in x and x["walls"] not in config["grid"]["walls"]:
            raise StudyError(f"grid.exclude: walls {x['walls']!r} is not in grid.walls {config['grid']['walls']}")
        if "phi" in x and f"{float(x['phi']):.2f}" not in {f"{float(p):.2f}" for p in config["grid"]["phi"]}:
            raise StudyError(f"grid.exclude: phi {x['phi']} is not in grid.phi {config['grid']['phi']}")
    names = [f"{float(p):.2f}" for p in config["grid"]["phi"]]
    if len(set(names)) != len(names):
        raise StudyError(f"grid.phi: values {config['grid']['phi']} collide at 2 decimals (run directories phi<x.xx>)")


def walls_kinds(config: dict, walls: str) -> tuple[str, str]:
    lo, _, hi = walls.partition("-")
    return config["wall_kinds"][lo], config["wall_kinds"][hi]


def make_run_config(config: dict, walls: str, phi: float, seed: int) -> dict:
    """The config.yaml of one run (design §2): the study's run settings plus grid values."""
    check_grid(config)
    run = copy.deepcopy(config["run"])
    lo, hi = walls_kinds(config, walls)
    particles = dict(run.get("particles", {}))
    particles["phi"] = round(float(phi), 2)
    out = {"seed": int(seed), "walls": {"lo": lo, "hi": hi}}
    for key in ("box",):
        if key in run:
            out[key] = run[key]
    out["particles"] = particles
    for key in ("contact", "bumpy", "gravity", "time", "output"):
        if key in run:
            out[key] = run[key]
    return out


def nearest(values, target: float):
    """The grid value nearest the target (figures pick their run this way)."""
    values = list(values)
    if not values:
        raise StudyError("empty list")
    return min(values, key=lambda v: (abs(float(v) - float(target)), float(v)))


def scaled_times(times_paper, t_end: float, paper_t_end: float) -> list[float]:
    """Design §5: fig4's paper times scaled to the study's t_end."""
    return [float(t) * float(t_end) / float(paper_t_end) for t in times_paper]


# ---- files ----------------------------------------------------------------------------------


def sha256_file(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


@contextmanager
def atomic_path(path):
    """Yields a temporary name beside `path`; renames it to `path` only if the block completes,
    so a crash never leaves a file that looks complete (issue 5)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text_atomic(path, text: str) -> None:
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)


def write_json_atomic(path, obj) -> None:
    write_text_atomic(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")


def file_record(path) -> dict:
    p = Path(path)
    return {"path": str(path), "sha256": sha256_file(p), "bytes": p.stat().st_size}


# ---- provenance -----------------------------------------------------------------------------


def now_iso() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def iso_mtime(path) -> str:
    return _dt.datetime.fromtimestamp(os.path.getmtime(path), _dt.timezone.utc).isoformat(timespec="seconds")


def git_info(repo=".") -> dict:
    """Commit of the working tree and whether it differs from it (tracked files only)."""
    def git(*args):
        return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True, check=True).stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.CalledProcessError):
        return {"commit": "unknown", "dirty": None}
    return {"commit": commit, "dirty": dirty}


def snakemake_version() -> str:
    try:
        import snakemake

        return snakemake.__version__
    except Exception:  # noqa: BLE001 - the version is informative only
        return "unknown"


def environment() -> dict:
    return {
        "host": socket.gethostname(),
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "snakemake": snakemake_version(),
    }


def binary_version(binary) -> dict:
    """`chute --version` / `chute-analyze --version`, kept verbatim plus parsed `key: value` lines."""
    try:
        res = subprocess.run([str(binary), "--version"], capture_output=True, text=True, timeout=30)
        text = (res.stdout + res.stderr).strip()
    except OSError as e:
        return {"text": f"not runnable: {e}"}
    fields = {}
    for line in text.splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip() and " " not in key.strip():
            fields[key.strip()] = value.strip()
    return {"text": text, **fields}


def h5_root_attrs(path) -> dict:
    """Root attributes of a run file as plain Python values."""
    import h5py
    import numpy as np

    out = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            if isinstance(v, bytes):
                v = v.decode()
            elif isinstance(v, np.ndarray):
                v = [x.decode() if isinstance(x, bytes) else x.item() for x in v.ravel()]
            elif isinstance(v, np.generic):
                v = v.item()
            out[k] = v
    return out


def study_configfiles(workflow) -> list[str]:
    files = list(workflow.overwrite_configfiles or []) or list(workflow.configfiles)
    return [os.path.relpath(f) for f in files]
