"""workflows/profiles/slurm on a real single-node SLURM, with a throwaway workflow
(tests/slurm/toy) of the chutewave shape: run config -> simulate -> table.

Checks that every job ran as a SLURM job with the resources the profile computes, that the
table equals a local run's byte for byte, and that a simulate job that is preempted
(requeued) or killed the way a time limit kills (SIGTERM to every process, then a failed
state that Snakemake retries) resumes from its checkpoint rather than starting over.
"""

import json
import shutil
import subprocess
import time
from pathlib import Path

import pytest

import estimate
import status
from slurm_helpers import HERE, PROFILE, TOP, run_snakemake, tail

TOY = HERE / "toy"
SLOW = ["0.35/1", "0.35/2"]  # interrupted below: 0.35/1 requeued, 0.35/2 killed and retried


def sacct_records(cluster, names_prefix="cw."):
    """Every allocation record (requeues included, -D) as dicts, in submission order."""
    out = cluster.sacct("-D", "-X", "-n", "-P", "-o",
                        "JobIDRaw,JobName%80,State,TimelimitRaw,ReqCPUS,ReqMem")
    rows = []
    for line in out.splitlines():
        jobid, name, state, limit, cpus, mem = line.split("|")
        if name.startswith(names_prefix):
            rows.append(dict(id=jobid, name=name, state=state.split()[0], limit=int(limit),
                             cpus=int(cpus), mem=mem))
    return rows


def wait_for_log(path: Path, needle: str, proc, timeout: float):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and needle in path.read_text():
            return
        assert proc.poll() is None, f"snakemake ended (rc {proc.returncode}) before {path} showed '{needle}'"
        time.sleep(0.3)
    raise AssertionError(f"{path} did not show '{needle}' within {timeout} s")


def squeue_id(cluster, name):
    r = subprocess.run(["squeue", "-h", "-n", name, "-o", "%i %T"], capture_output=True, text=True,
                       env=cluster.env)
    parts = r.stdout.split()
    return (parts[0], parts[1]) if parts else (None, None)


def test_status_maps_slurm_states():
    # the states a time limit, a preemption and a requeue leave in sacct/scontrol
    assert status.classify("COMPLETED") == "success"
    for s in ("TIMEOUT", "PREEMPTED", "OUT_OF_MEMORY", "NODE_FAIL", "FAILED", "CANCELLED"):
        assert status.classify(s) == "failed", s
    for s in ("PENDING", "RUNNING", "REQUEUED", "SUSPENDED", "COMPLETING", None):
        assert status.classify(s) == "running", s


def test_estimate_particle_count_matches_paper():
    # paper: phi = 0.20 -> N ~ 5981, phi = 0.62 -> N ~ 18541 (50 mm box, d = 2 mm, p = 0.1);
    # the mean-volume count agrees within the spread of one polydisperse draw (2 %).
    box = {"lx": 0.05, "ly": 0.05, "lz": 0.05}
    for phi, n_paper in ((0.20, 5981), (0.62, 18541)):
        n = estimate.expected_particles(phi, box, 0.002, 0.10)
        assert abs(n - n_paper) / n_paper < 0.02, f"phi={phi}: N={n}, paper {n_paper}"


def test_estimate_leaves_out_excluded_runs(tmp_path):
    # 2 wall configurations x 2 seeds per phi; exclude BS-BS at 0.40 (2 runs) and every run at
    # 0.50: the planned grid is 4 + 2 runs, and 0.50 gets no row.
    study = tmp_path / "study.yaml"
    study.write_text(
        "grid:\n"
        "  walls: [FR-FR, BS-BS]\n"
        "  phi: [0.30, 0.40, 0.50]\n"
        "  seeds: [1, 2]\n"
        "  exclude:\n"
        "    - {walls: BS-BS, phi: 0.40}\n"
        "    - {phi: 0.50}\n"
        "run:\n"
        "  box: {lx: 0.02, ly: 0.02, lz: 0.02}\n"
        "  time: {dt: 2.0e-6, t_end: 1.0}\n")
    rows, core_hours = estimate.study_table(study, threads=1)
    assert [(round(r["phi"], 2), r["runs"]) for r in rows] == [(0.30, 4), (0.40, 2)]
    assert core_hours == pytest.approx(sum(r["seconds"] * r["runs"] for r in rows) / 3600.0)


def test_estimate_counts_the_runs_of_wall_axes():
    # params/wall-design.yaml: 24 hi-wall designs less 4 with overlapping spheres, 2 seeds, one phi
    rows, _ = estimate.study_table(TOP / "params" / "wall-design.yaml", threads=1)
    assert [r["runs"] for r in rows] == [40]


def test_toy_workflow_through_profile(slurm, tmp_path):
    local, remote = tmp_path / "local", tmp_path / "cluster"
    shutil.copytree(TOY, local)
    shutil.copytree(TOY, remote)

    r = run_snakemake(["--cores", "2"], local, slurm.env, 180)
    assert r.returncode == 0, "local toy run failed:\n" + tail(r.stdout + r.stderr)

    log = open(remote / "snakemake.log", "w")
    proc = subprocess.Popen(
        ["snakemake", "--profile", str(PROFILE), "--config", f"slow_runs={json.dumps(SLOW)}"],
        cwd=remote, env=slurm.env, stdout=log, stderr=subprocess.STDOUT)
    try:
        run_dir = {s: remote / "results/toy/runs" / f"phi{s.split('/')[0]}" / f"seed{s.split('/')[1]}"
                   for s in SLOW}
        for s in SLOW:
            wait_for_log(run_dir[s] / "simulate.log", "step 300", proc, 120)
        # Preemption with requeue: SLURM kills the job and queues the same job id again
        # (held 120 s by SLURM's requeue delay, which the test lifts).
        requeued, _ = squeue_id(slurm, "cw.simulate.0.35.1")
        subprocess.run(["scontrol", "requeue", requeued], check=True, env=slurm.env)
        # A time limit: SIGTERM to every process of the job, then the job ends failed;
        # Snakemake retries it (restart-times) with attempt 2.
        killed, _ = squeue_id(slurm, "cw.simulate.0.35.2")
        subprocess.run(["scancel", "--signal=TERM", "--full", killed], check=True, env=slurm.env)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            jid, state = squeue_id(slurm, "cw.simulate.0.35.1")
            if jid == requeued and state == "PENDING":
                subprocess.run(["scontrol", "update", f"JobId={jid}", "StartTime=now"],
                               check=True, env=slurm.env)
                break
            time.sleep(0.5)
        rc = proc.wait(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
        log.close()
    smk = (remote / "snakemake.log").read_text()
    assert rc == 0, "cluster toy run failed:\n" + tail(smk)

    table = "results/toy/tables/summary.csv"
    assert (remote / table).read_bytes() == (local / table).read_bytes(), (
        f"tables differ:\nlocal:\n{(local / table).read_text()}\ncluster:\n{(remote / table).read_text()}")

    slurm.wait_accounted()
    rows = sacct_records(slurm)
    sim = [r for r in rows if r["name"].startswith("cw.simulate.")]
    expected = {f"cw.simulate.{p}.{s}" for p in ("0.2", "0.35") for s in (1, 2)}
    assert {r["name"] for r in sim} == expected, f"simulate jobs in sacct: {sim}"
    for name in expected:
        last = [r for r in sim if r["name"] == name][-1]
        assert last["state"] == "COMPLETED", f"{name}: last sacct record {last}"
    # The local rules (run_config, aggregate) stayed off the cluster.
    assert {r["name"].split(".")[1] for r in rows} == {"simulate"}, rows

    # Resources: CPUs = the rule's threads; wall time and memory from estimate.py.
    for r in sim:
        phi, seed = r["name"].split(".", 2)[2].rsplit(".", 1)
        cfg = estimate.run_config_from(remote / f"results/toy/runs/phi{phi}/seed{seed}/config.yaml")
        est = estimate.estimate_run(cfg, 1)
        attempt = 2 if (r["name"] == "cw.simulate.0.35.2" and r["id"] != killed) else 1
        minutes, mem_mb = estimate.slurm_request(est, attempt)
        assert (r["cpus"], r["limit"], r["mem"]) == (1, minutes, f"{mem_mb}M"), (
            f"{r}: expected 1 CPU, {minutes} min, {mem_mb}M (attempt {attempt})")

    pre = [r for r in sim if r["name"] == "cw.simulate.0.35.1"]
    assert [r["state"] for r in pre] == ["REQUEUED", "COMPLETED"] and {r["id"] for r in pre} == {requeued}, pre
    ret = [r for r in sim if r["name"] == "cw.simulate.0.35.2"]
    assert [r["state"] for r in ret] == ["FAILED", "COMPLETED"] and ret[0]["id"] == killed, ret
    assert ret[1]["limit"] > ret[0]["limit"], f"the retry got no more wall time: {ret}"

    for s, jobid in (("0.35/1", requeued), ("0.35/2", ret[1]["id"])):
        result = json.loads((run_dir[s] / "run.json").read_text())
        assert result["slurm_job"] == jobid, f"{s}: ran in SLURM job {result['slurm_job']}, sacct says {jobid}"
        assert len(result["resumed_at"]) == 1 and 0 < result["resumed_at"][0] < 2000, (
            f"{s}: not resumed from a checkpoint: {result}")
        assert not (run_dir[s] / "run.json.checkpoint.json").exists(), f"{s}: checkpoint left behind"


def test_submit_reads_slurm_time_limits():
    import submit

    cases = {"infinite": None, "UNLIMITED": None, "2-00:00:00": 2880, "12:00:00": 720,
             "30:00": 30, "45": 45, "1-12": 2160, "1-12:30": 2190, "0:30": 1}
    for text, minutes in cases.items():
        assert submit.slurm_minutes(text) == minutes, f"{text!r} -> {submit.slurm_minutes(text)}, expected {minutes}"
