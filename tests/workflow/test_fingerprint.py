"""workflows/scripts/fingerprint.py (issue 29): what the digest leaves out, and a fingerprint file
that keeps its bytes and time stamp while the numbers stay the same."""

from __future__ import annotations

import json
import os

import h5py
import numpy as np
import yaml
from conftest import REPO, write_run_h5

from chutewave_workflow import fingerprint


def test_digest_ignores_the_making_and_sees_every_number(tmp_path):
    a = write_run_h5(tmp_path / "a.h5")
    b = write_run_h5(tmp_path / "b.h5")
    with h5py.File(a, "a") as f:  # built from a clean tree
        f.attrs["git_dirty"] = 0
    with h5py.File(b, "a") as f:  # another host, day, commit, wall time and a dirty tree: the same numbers
        f.attrs["host"], f.attrs["created"], f.attrs["git_commit"] = "elsewhere", "2027-01-01T00:00:00Z", "f" * 40
        f.attrs["wall_time_s"], f.attrs["git_dirty"] = 99.0, 1
    assert fingerprint.h5_digest(str(a)) == fingerprint.h5_digest(str(b))
    with h5py.File(b, "a") as f:  # one sample of one series one ulp off
        com = f["series/com"][()]
        com[10, 2] = np.nextafter(com[10, 2], 1.0)
        f["series/com"][...] = com
    assert fingerprint.h5_digest(str(a)) != fingerprint.h5_digest(str(b))
    with h5py.File(a, "a") as f:  # a number among the root attributes counts too
        f.attrs["phi_actual"] = 0.352
    c = write_run_h5(tmp_path / "c.h5")
    assert fingerprint.h5_digest(str(a)) != fingerprint.h5_digest(str(c))


def test_initial_state_counts_its_numbers_not_its_file(tmp_path):
    paths = []
    for k, (file, sha) in enumerate([("/x/run.h5", "1" * 64), ("/y/other.h5", "2" * 64)]):
        p = write_run_h5(tmp_path / f"{k}.h5")
        with h5py.File(p, "a") as f:
            f.attrs["initial_state"] = json.dumps({"file": file, "sha256": sha, "n": 40, "phi": 0.35})
            f.attrs["initial_sha256"] = sha
        paths.append(str(p))
    assert fingerprint.h5_digest(paths[0]) == fingerprint.h5_digest(paths[1])
    with h5py.File(paths[1], "a") as f:
        f.attrs["initial_state"] = json.dumps({"file": "/y/other.h5", "sha256": "2" * 64, "n": 39, "phi": 0.35})
    assert fingerprint.h5_digest(paths[0]) != fingerprint.h5_digest(paths[1])


def test_fingerprint_file_is_rewritten_only_when_it_changes(tmp_path):
    out, check, binary = tmp_path / "f.json", tmp_path / "c.json", tmp_path / "bin"
    binary.write_bytes(b"a binary")
    rec = {"format": fingerprint.FORMAT, "tool": "chute", "sha256": "a" * 64, "runs": [{"config": "x.yaml"}]}
    assert fingerprint.update(str(out), str(check), rec, str(binary), 1.0) is True
    os.utime(out, ns=(1_000_000_000, 1_000_000_000))
    binary.write_bytes(b"a rebuilt binary")
    assert fingerprint.update(str(out), str(check), dict(rec), str(binary), 1.0) is False
    assert out.stat().st_mtime_ns == 1_000_000_000, "an unchanged fingerprint was rewritten"
    assert json.load(open(check))["changed"] is False
    assert fingerprint.update(str(out), str(check), {**rec, "sha256": "b" * 64}, str(binary), 1.0) is True
    assert out.stat().st_mtime_ns != 1_000_000_000 and fingerprint.read(str(out))["sha256"] == "b" * 64


def test_reference_set_names_its_configs_and_covers_the_study_paths():
    runs = fingerprint.chute_set(str(REPO / "workflows/fingerprint/chute"))
    cfgs = {r["config"]: yaml.safe_load(open(REPO / "workflows/fingerprint/chute" / r["config"])) for r in runs}
    walls = [w for c in cfgs.values() for w in c["walls"].values()]
    lattices = {w.get("lattice", "hex") for w in walls if isinstance(w, dict) and w["geometry"] == "bumpy"}
    assert lattices == {"hex", "square", "random"}
    assert {w.get("fit") for w in walls if isinstance(w, dict)} >= {"stretch", "compress", "nearest"}
    assert {w.get("rows") for w in walls if isinstance(w, dict)} >= {"x", "y"}
    assert {r["threads"] for r in runs} == {1, 2} and any(r.get("resume") for r in runs)
    initial = [c["particles"]["initial"] for c in cfgs.values() if "initial" in c["particles"]]
    assert initial and set(initial[0]) == {"file", "replicate", "phi", "perturb"}
