"""Provenance: when, on which host, from which commit and with which binaries a file was made, and
the root attributes of a run file."""

import datetime as _dt
import os
import platform
import socket
import subprocess
import sys

RUN_FORMAT = "chutewave-run/1"  # the root attribute `format` of a run.h5 this workflow reads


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
