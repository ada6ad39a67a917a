"""The real `chute` with particles.initial {file, replicate, phi, perturb} (issue 21): what
`chute validate` prints, exit code 2 naming the key for every bad key or value, and a run from a
transformed state that is stopped by a signal and resumed ending bit-for-bit equal to one that
never stopped, with its record of where the state came from."""
import hashlib
import json
import re
import signal
import subprocess
import sys

import h5py
import pytest

from robustlib import REPO, assert_identical_runs, checkpoint_step, finish, run, run_config_text, start, wait_for, write

sys.path.insert(0, str(REPO / "tests" / "output"))
import check_run_h5  # noqa: E402

BOX = 0.012


def from_text(source, t_end, nx=1, ny=1, extra="", **kw):
    """A run from `source` in a box nx x ny times the source's (12 mm cube)."""
    text = run_config_text(t_end, initial_file=source, **kw)
    text = text.replace(f"initial: {{file: {source}}}",
                        f"initial: {{file: {source}, replicate: [{nx}, {ny}]{extra}}}")
    return text.replace(f"box: {{lx: {BOX!r}, ly: {BOX!r},", f"box: {{lx: {nx * BOX!r}, ly: {ny * BOX!r},")


@pytest.fixture(scope="module")
def source(chute, tmp_path_factory):
    d = tmp_path_factory.mktemp("source")
    config = write(d / "source.yaml", run_config_text(0.02, phi=0.35, snapshots=[0.0, 0.02]))
    rc, _, err = run(chute, config, d / "source.h5")
    assert rc == 0, err[-2000:]
    with h5py.File(d / "source.h5", "r") as f:
        n = int(f.attrs["n_particles"])
        phi = float(f.attrs["phi_actual"])
    return {"path": str(d / "source.h5"), "n": n, "phi": phi}


def validate(chute, path):
    return subprocess.run([chute, "validate", str(path)], capture_output=True, text=True, timeout=60)


def test_validate_prints_the_source_and_each_operation(chute, source, tmp_path):
    cfg = write(tmp_path / "c.yaml", from_text(source["path"], 0.01, 3, 2, ", phi: 0.3, perturb: 0.05"))
    proc = validate(chute, cfg)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    n = source["n"]
    m = re.search(r"source: +t = 0.02 s, N = (\d+), phi = ([0-9.]+), box 0.012 x 0.012 x 0.012 m", out)
    assert m, out
    assert int(m.group(1)) == n and abs(float(m.group(2)) - source["phi"]) < 1e-6
    steps = re.findall(r"  (\d)\. (.+?): +N = (\d+), phi = ([0-9.]+)", out)
    assert [s[1] for s in steps] == ["replicate 3 x 2", "thin to 0.3", "perturb 0.05 m/s"], out
    assert int(steps[0][2]) == 6 * n
    assert abs(float(steps[0][3]) - source["phi"]) < 1e-6
    assert int(steps[1][2]) < 6 * n and abs(float(steps[1][3]) - 0.3) < 1e-3
    assert steps[2][2:] == steps[1][2:]
    assert f"N = {steps[1][2]}, phi reached = " in out
    want = hashlib.sha256(open(source["path"], "rb").read()).hexdigest()
    assert f"sha256:           {want}" in out
    assert "none in a run file's snapshot; they start at zero" in out


BAD = [
    ("unknown key", ", thin: 0.3", "unknown key 'particles.initial.thin'"),
    ("phi zero", ", phi: 0", "particles.initial.phi = 0 is out of range"),
    ("phi negative", ", phi: -0.2", "particles.initial.phi = -0.2 is out of range"),
    ("phi above source", ", phi: 0.5", "particles.initial.phi = 0.5 is above the solid fraction"),
    ("phi not a number", ", phi: lots", "particles.initial.phi: expected a number"),
    ("perturb negative", ", perturb: -0.1", "particles.initial.perturb = -0.1 is out of range"),
]
BAD_REPLICATE = [
    ("[2]", "particles.initial.replicate: expected two positive integers"),
    ("[1, 1, 1]", "particles.initial.replicate: expected two positive integers"),
    ("[0, 1]", "particles.initial.replicate[0] = 0 is out of range"),
    ("[1, -2]", "particles.initial.replicate[1] = -2 is out of range"),
    ("[1.5, 1]", "particles.initial.replicate[0]: expected an integer"),
    ("two", "particles.initial.replicate: expected two positive integers"),
]


@pytest.mark.parametrize("what,extra,message", BAD, ids=[b[0] for b in BAD])
def test_bad_value_exits_2_naming_the_key(chute, source, tmp_path, what, extra, message):
    cfg = write(tmp_path / "c.yaml", from_text(source["path"], 0.01, extra=extra))
    proc = validate(chute, cfg)
    assert proc.returncode == 2, f"{what}: exit {proc.returncode}; {proc.stderr[-500:]}"
    assert message in proc.stderr, proc.stderr[-500:]


@pytest.mark.parametrize("replicate,message", BAD_REPLICATE, ids=[b[0] for b in BAD_REPLICATE])
def test_bad_replicate_exits_2_naming_the_key(chute, source, tmp_path, replicate, message):
    text = from_text(source["path"], 0.01).replace("replicate: [1, 1]", f"replicate: {replicate}")
    proc = validate(chute, write(tmp_path / "c.yaml", text))
    assert proc.returncode == 2, proc.stderr[-500:]
    assert message in proc.stderr, proc.stderr[-500:]


def test_box_other_than_the_tiled_box_exits_2_naming_both(chute, source, tmp_path):
    text = from_text(source["path"], 0.01, 2, 1).replace("lx: 0.024", "lx: 0.025")
    proc = validate(chute, write(tmp_path / "c.yaml", text))
    assert proc.returncode == 2, proc.stderr[-500:]
    assert "box = 0.025 x 0.012 x 0.012 m is not the tiled box" in proc.stderr
    assert "its box 0.012 x 0.012 x 0.012 m times particles.initial.replicate [2, 1] = 0.024 x" in proc.stderr


@pytest.mark.parametrize("name", ["absent.h5", "absent.csv"])
def test_missing_file_exits_2_naming_it(chute, tmp_path, name):
    text = from_text(str(tmp_path / name), 0.01, extra=", phi: 0.2")
    proc = validate(chute, write(tmp_path / "c.yaml", text))
    assert proc.returncode == 2, proc.stderr[-500:]
    assert str(tmp_path / name) in proc.stderr and "particles.initial.file" in proc.stderr, proc.stderr


def test_run_from_a_transformed_state_resumes_bit_for_bit_and_records_its_origin(chute, source, tmp_path):
    text = from_text(source["path"], 0.1, 2, 1, ", phi: 0.3, perturb: 0.05", dt=2.0e-6,
                     sample_every=1.0e-3, checkpoint_every=0.05, snapshots=[0.0, 0.05, 0.1])
    cfg = write(tmp_path / "c.yaml", text)
    rc, _, err = run(chute, cfg, tmp_path / "full.h5")
    assert rc == 0, err[-2000:]
    out = tmp_path / "part.h5"
    ckpt = str(out) + ".checkpoint.h5"
    proc = start(chute, cfg, out)
    wait_for(lambda: (checkpoint_step(ckpt) or 0) > 0, 60, proc, "a checkpoint")
    proc.send_signal(signal.SIGTERM)
    rc, _, err = finish(proc, 60)
    assert rc == 3, f"expected exit 3 after SIGTERM, got {rc}:\n{err[-2000:]}"
    rc, _, err = run(chute, cfg, out, resume=True)
    assert rc == 0, f"--resume failed (exit {rc}):\n{err[-2000:]}"
    assert_identical_runs(tmp_path / "full.h5", out)

    want_sha = hashlib.sha256(open(source["path"], "rb").read()).hexdigest()
    for path in (tmp_path / "full.h5", out):
        assert check_run_h5.check(str(path)) == []
        with h5py.File(path, "r") as f:
            a = f.attrs
            assert a["initial_file"] == source["path"]
            assert a["initial_sha256"] == want_sha
            assert float(a["initial_time"]) == 0.02
            record = json.loads(a["initial_state"])
            n = int(a["n_particles"])
        assert [op["op"] for op in record["operations"]] == ["replicate", "thin", "perturb"]
        assert record["operations"][0]["n"] == 2 * source["n"]
        assert record["operations"][-1]["n"] == n
        assert record["source"] == {"kind": "packing", "phi_target": 0.35, "seed": 3}
