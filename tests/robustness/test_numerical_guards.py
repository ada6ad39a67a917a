"""Issue 5: each numerical guard triggered on purpose stops the run with exit code 4 and a
diagnostic naming step, time, particle and what happened, and leaves no run.h5 that looks
complete (the last good checkpoint is kept)."""
import hashlib
import json
import os
import re

import h5py
import numpy as np

from robustlib import (checkpoint_step, kill, looks_complete, run, run_config_text, start,
                      wait_for, write)

R = 0.001  # particle radius, m (d = 2 mm)
HEADER = "x,y,z,vx,vy,vz,wx,wy,wz,radius\n"


def particles_csv(path, rows):
    text = HEADER + "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows)
    return write(path, text)


def bulk(n=6, box=0.012):
    """A few well separated particles at rest in the middle of the box."""
    rows = []
    for k in range(n):
        rows.append([0.002 + 0.004 * (k % 3), 0.003 + 0.005 * (k // 3), 0.006, 0, 0, 0, 0, 0, 0, R])
    return rows


def run_csv(chute, tmp_path, rows, t_end=0.002, **kw):
    csv = particles_csv(tmp_path / "particles.csv", rows)
    config = write(tmp_path / "config.yaml",
                   run_config_text(t_end, initial_file=csv, snapshots=[0.0, t_end],
                                   sample_every=1e-4, **kw))
    out = tmp_path / "run.h5"
    rc, _, err = run(chute, config, out)
    return rc, err, out


def assert_guard(rc, err, out, *words):
    assert rc == 4, f"expected exit 4 (numerical failure), got {rc}; stderr:\n{err[-2000:]}"
    low = err.lower()
    for w in ("step", "particle") + words:
        assert w in low, f"diagnostic lacks '{w}':\n{err[-2000:]}"
    assert re.search(r"\bt\s*=\s*[-+0-9.e]+", low), f"diagnostic does not name the time:\n{err[-2000:]}"
    assert not looks_complete(out), "a run.h5 that looks complete was left after exit 4"


def test_particle_placed_inside_the_wall(chute, tmp_path):
    rows = bulk() + [[0.006, 0.006, -0.0004, 0, 0, 0, 0, 0, 0, R]]  # centre below z = 0
    rc, err, out = run_csv(chute, tmp_path, rows)
    assert_guard(rc, err, out, "outside")
    assert "particle 6" in err.lower(), f"diagnostic should name particle 6:\n{err}"


def test_particles_overlapping_beyond_the_bound(chute, tmp_path):
    # Overlap 0.8 mm = 40 % of d > the 30 % bound.
    rows = bulk() + [[0.006, 0.0105, 0.003, 0, 0, 0, 0, 0, 0, R],
                     [0.006, 0.0105, 0.0042, 0, 0, 0, 0, 0, 0, R]]
    rc, err, out = run_csv(chute, tmp_path, rows)
    assert_guard(rc, err, out, "overlap")


def test_particle_shot_through_the_wall(chute, tmp_path):
    # 3000 m/s towards the lo wall: 3 mm per step, so it either overlaps the wall far beyond the
    # bound or jumps through it within two steps.
    rows = bulk() + [[0.006, 0.0105, 0.0045, 0, 0, -3000.0, 0, 0, 0, R]]
    rc, err, out = run_csv(chute, tmp_path, rows)
    assert_guard(rc, err, out)
    assert any(w in err.lower() for w in ("overlap", "left the box", "outside")), err[-2000:]


def test_coincident_particles(chute, tmp_path):
    # Two centres at the same point: the contact normal is 0/0; the guard must catch it, not
    # let NaN spread into the state.
    rows = bulk() + [[0.006, 0.0105, 0.004, 0, 0, 0, 0, 0, 0, R]] * 2
    rc, err, out = run_csv(chute, tmp_path, rows)
    assert_guard(rc, err, out)
    assert any(w in err.lower() for w in ("nan", "finite", "overlap")), err[-2000:]


def test_nan_in_a_checkpoint_stops_the_resumed_run_and_keeps_the_checkpoint(chute, tmp_path):
    """NaN/Inf guard: a checkpoint whose state was corrupted to NaN is resumed; the run stops
    with exit 4 naming the particle, and the checkpoint file is left exactly as it was."""
    config = write(tmp_path / "config.yaml", run_config_text(1.0, checkpoint_every=0.05))
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    proc = start(chute, config, out)
    wait_for(lambda: checkpoint_step(ckpt) is not None, 60, proc, "a checkpoint")
    kill(proc)
    with h5py.File(ckpt, "r+") as f:
        v = f["state/velocity"][()]
        v[3, 1] = np.nan
        f["state/velocity"][...] = v
    with open(ckpt, "rb") as f:
        before = hashlib.sha256(f.read()).hexdigest()
    rc, _, err = run(chute, config, out, resume=True)
    assert_guard(rc, err, out)
    assert "nan" in err.lower() or "finite" in err.lower(), f"diagnostic should say NaN:\n{err}"
    assert "particle 3" in err.lower(), f"diagnostic should name particle 3:\n{err}"
    # the JSON diagnostic (docs/engine.md) tells the NaN from a particle outside the walls
    diag = json.loads(err.rstrip("\n").rsplit("\n", 1)[-1])
    assert (diag["kind"], diag["step"], diag["particle"], diag["velocity"][1]) == ("not-finite", 0, 3, "nan"), diag
    with open(ckpt, "rb") as f:
        assert hashlib.sha256(f.read()).hexdigest() == before, "the last checkpoint was changed"


def test_non_finite_value_in_particles_file_is_refused(chute, tmp_path):
    rows = bulk() + [[0.006, 0.006, 0.006, float("nan"), 0, 0, 0, 0, 0, R]]
    rc, err, out = run_csv(chute, tmp_path, rows)
    assert rc in (2, 4), f"NaN in the particles file: expected exit 2 or 4, got {rc}:\n{err[-2000:]}"
    assert "particles.csv" in err or "particle 6" in err.lower(), err[-2000:]
    assert not looks_complete(out)
    assert not os.path.exists(out)
