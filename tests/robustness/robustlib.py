"""Helpers of the issue-5 robustness tests: where the real `chute` binary is, small run configs,
process control and bit-exact comparison of run files. (A module of its own rather than
conftest.py, which pytest imports under the shared name "conftest" beside tests/slurm's.)
"""
import os
import signal
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def chute_path():
    return Path(os.environ.get("CHUTE_BIN", REPO / "build" / "bin" / "chute"))


def run_config_text(t_end, *, box=0.012, phi=0.3, walls=("flat-rough", "bumpy-smooth"), seed=3,
                    dt=1.0e-6, sample_every=5.0e-4, profile_every=None, checkpoint_every=0.2,
                    snapshots=None, initial_file=None, gravity=(0.0, -9.81, 0.0), profile_bins=6):
    """A small run: a cube of side `box` (6 d by default) holding ~120 particles at phi = 0.3."""
    if profile_every is None:
        profile_every = 10 * sample_every
    if snapshots is None:
        snapshots = [0.0, round(t_end / 2, 9), t_end]
    source = f"initial: {{file: {initial_file}}}" if initial_file else f"phi: {phi}"
    snaps = ", ".join(repr(float(s)) for s in snapshots)
    g = ", ".join(repr(float(x)) for x in gravity)
    return f"""seed: {seed}
box: {{lx: {box!r}, ly: {box!r}, lz: {box!r}}}
walls: {{lo: {walls[0]}, hi: {walls[1]}}}
particles:
  diameter: 0.002
  polydispersity: 0.1
  density: 2500.0
  {source}
  release_speed: 0.01
gravity: [{g}]
time: {{dt: {dt!r}, t_end: {t_end!r}}}
output:
  sample_every: {sample_every!r}
  wall_layer: 0.004
  profile_bins: {profile_bins}
  profile_every: {profile_every!r}
  snapshots: [{snaps}]
  checkpoint_every: {checkpoint_every!r}
"""


def write(path, text):
    Path(path).write_text(text)
    return str(path)


def start(chute, config, out, *, threads=1, resume=False, env=None):
    cmd = [chute, "run", str(config), "--out", str(out), "--threads", str(threads)]
    if resume:
        cmd.append("--resume")
    full_env = dict(os.environ)
    # libgomp spins at barriers by default; on a CI machine shared with other jobs a spinning
    # thread that lost its core stalls every step (measured: 2 threads 20x slower than 1 under
    # load). Passive waiting changes timing only, never results.
    full_env.setdefault("OMP_WAIT_POLICY", "passive")
    full_env.update(env or {})
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=full_env)


def finish(proc, timeout=120):
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        pytest.fail(f"chute did not finish within {timeout} s (hang?); stderr tail:\n{err[-2000:]}")
    return proc.returncode, out, err


def run(chute, config, out, **kw):
    timeout = kw.pop("timeout", 120)
    return finish(start(chute, config, out, **kw), timeout)


def wait_for(predicate, timeout, proc=None, what="condition"):
    """Polls predicate every 5 ms; fails if proc exits first or the timeout passes."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return
        if proc is not None and proc.poll() is not None:
            _, err = proc.communicate()
            pytest.fail(f"chute exited (code {proc.returncode}) before {what}; stderr:\n{err[-2000:]}")
        time.sleep(0.005)
    pytest.fail(f"timed out after {timeout} s waiting for {what}")


def kill(proc, sig=signal.SIGKILL):
    proc.send_signal(sig)
    return finish(proc, 60)


def checkpoint_step(path):
    """Step count of a complete checkpoint file (h5py), or None if it is not a complete one."""
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") != "chutewave-checkpoint/1":
                return None
            return int(f.attrs["step"])
    except (OSError, KeyError):
        return None


def datasets(path, groups=("series", "profiles", "snapshots")):
    """Every dataset under the given groups as {name: (dtype, shape, bytes)}, plus snapshot t."""
    found = {}
    with h5py.File(path, "r") as f:
        for g in groups:
            def visit(name, obj, g=g):
                if isinstance(obj, h5py.Dataset):
                    arr = obj[()]
                    found[f"{g}/{name}"] = (str(arr.dtype), arr.shape, np.ascontiguousarray(arr).tobytes())
                elif isinstance(obj, h5py.Group) and "t" in obj.attrs:
                    found[f"{g}/{name}@t"] = ("attr", (), np.float64(obj.attrs["t"]).tobytes())
            f[g].visititems(visit)
        found["config_sha256"] = ("attr", (), f.attrs["config_sha256"].encode())
    return found


def assert_identical_runs(reference, candidate):
    a, b = datasets(reference), datasets(candidate)
    assert sorted(a) == sorted(b), f"dataset names differ: {sorted(set(a) ^ set(b))}"
    differ = [name for name in a if a[name] != b[name]]
    assert not differ, (f"{len(differ)} datasets differ from the uninterrupted run "
                        f"(first: {differ[:5]})")
    with h5py.File(reference, "r") as f:
        assert f["series/t"].shape[0] > 0 and len(f["snapshots"]) > 0, "reference run holds no data"


def looks_complete(path):
    """True if path is an HDF5 file with a chutewave format attribute (a finished file)."""
    if not os.path.exists(path):
        return False
    try:
        with h5py.File(path, "r") as f:
            return "format" in f.attrs
    except OSError:
        return False
