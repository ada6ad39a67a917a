"""The smoke study (params/smoke.yaml) through workflows/profiles/slurm on a real local SLURM,
against the same study run locally: every simulate job must have run as a SLURM job (sacct)
with the CPUs and the wall time the profile computes, and the tables must be the same.

The engine binaries come from the build that tests/run-all.sh makes (build/, or
$CHUTEWAVE_BUILD_DIR); both runs use copies of the same two binaries in copies of the tree.
"""

import csv
import io
import os
import re
import shutil
import subprocess
from pathlib import Path

import estimate
from slurm_helpers import PROFILE, TOP, run_snakemake, tail

STUDY = "smoke"
TABLES = [f"results/{STUDY}/tables/regimes.csv", f"results/{STUDY}/tables/frequencies.csv"]
# wall_time_s is how long a run took (provenance), not a result: it differs between any two
# runs of the same study, so it is the one column left out of the comparison.
VARYING = {"wall_time_s"}


def copy_tree(dst: Path, build_dir: Path) -> Path:
    """The working tree's files (tracked and untracked, not ignored) and the two binaries,
    stamped newer than every source so that no build job runs."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=TOP,
                           check=True, capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src = TOP / rel
        if src.is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)
    (dst / "build" / "bin").mkdir(parents=True, exist_ok=True)
    for b in ("chute", "chute-analyze"):
        shutil.copy2(build_dir / "bin" / b, dst / "build" / "bin" / b)
        os.utime(dst / "build" / "bin" / b)
    return dst


def table_rows(path: Path) -> list[dict]:
    return [{k: v for k, v in row.items() if k not in VARYING}
            for row in csv.DictReader(io.StringIO(path.read_text()))]


def compare_tables(local: Path, remote: Path) -> None:
    """Every results/<study>/tables/*.csv equal in both trees: byte for byte where the table
    has no VARYING column, else row for row without it."""
    tables = sorted(p.name for p in (local / f"results/{STUDY}/tables").glob("*.csv"))
    assert tables == sorted(p.name for p in (remote / f"results/{STUDY}/tables").glob("*.csv"))
    assert {Path(t).name for t in TABLES} <= set(tables), tables
    for name in tables:
        lo, cl = (d / f"results/{STUDY}/tables" / name for d in (local, remote))
        columns = set(csv.DictReader(io.StringIO(lo.read_text())).fieldnames or [])
        if columns & VARYING:
            assert len(table_rows(lo)) > 0 and table_rows(lo) == table_rows(cl), (
                f"{name} differs between the local and the SLURM run:\nlocal:\n{lo.read_text()}\nslurm:\n{cl.read_text()}")
        else:
            assert lo.read_bytes() == cl.read_bytes(), (
                f"{name} differs between the local and the SLURM run:\nlocal:\n{lo.read_text()}\nslurm:\n{cl.read_text()}")


def test_smoke_study_on_slurm_matches_local_run(slurm, tmp_path):
    build_dir = Path(os.environ.get("CHUTEWAVE_BUILD_DIR", TOP / "build"))
    for b in ("chute", "chute-analyze"):
        assert (build_dir / "bin" / b).is_file(), (
            f"{build_dir / 'bin' / b} missing: build the engine first (tests/run-all.sh does), "
            "or point CHUTEWAVE_BUILD_DIR at a build folder")
    local = copy_tree(tmp_path / "local", build_dir)
    remote = copy_tree(tmp_path / "cluster", build_dir)
    study = ["--configfile", f"params/{STUDY}.yaml"]

    r = run_snakemake([*TABLES, "--cores", "2", *study], local, slurm.env, 1800)
    assert r.returncode == 0, "local smoke run failed:\n" + tail(r.stdout + r.stderr)
    # the session's cluster may have run other tests' jobs: count only those after this point
    before = max([int(j) for j in slurm.sacct("-X", "-n", "-P", "-o", "JobIDRaw").split()] or [0])
    r = run_snakemake([*TABLES, "--profile", str(PROFILE), *study], remote, slurm.env, 2400)
    assert r.returncode == 0, "smoke run through the SLURM profile failed:\n" + tail(r.stdout + r.stderr)
    assert "Submitted job" in r.stdout + r.stderr and "external jobid" in r.stdout + r.stderr

    compare_tables(local, remote)

    # Every simulate job of the grid ran as a SLURM job, once, and completed.
    runs = [(row["walls"], row["phi"], row["seed"]) for row in
            csv.DictReader(io.StringIO((local / TABLES[0]).read_text()))]
    assert len(runs) == 20, f"smoke grid is 3 walls x 3 phi x 2 seeds and FR-BR at one phi x 2 seeds, table has {len(runs)} rows"
    # every job Snakemake submitted must be in the accounting before it is read
    submitted = {int(j) for j in re.findall(r"with external jobid '(\d+)", r.stdout + r.stderr)}
    assert submitted, "no external job ids in Snakemake's output:\n" + tail(r.stdout + r.stderr)
    slurm.wait_accounted(job_ids=submitted)
    out = slurm.sacct("-X", "-n", "-P", "-o", "JobIDRaw,JobName%80,State,ReqCPUS,TimelimitRaw,ElapsedRaw")
    jobs = {}
    for line in out.splitlines():
        jobid, name, state, cpus, limit, elapsed = line.split("|")
        if int(jobid) <= before:
            continue
        jobs.setdefault(name, []).append((jobid, state, int(cpus), int(limit), int(elapsed)))
    # a branch's source is a grid run simulated by simulate_first (the same job, first)
    for name in [n for n in jobs if n.startswith("cw.simulate_first.")]:
        jobs.setdefault("cw.simulate." + name.split(".", 2)[2], []).extend(jobs.pop(name))
    expected = {f"cw.simulate.{w}.{p}.{s}" for w, p, s in runs}
    got = {n for n in jobs if n.startswith("cw.simulate.")}
    assert got == expected, f"simulate jobs in sacct: missing {expected - got}, unexpected {got - expected}"
    threads = 1  # params/smoke.yaml: threads
    for name in sorted(expected):
        (jobid, state, cpus, limit, elapsed), = jobs[name]
        w, rest = name.split(".", 2)[2].split(".", 1)  # cw.simulate.FR-BS.0.35.1
        p, s = rest.rsplit(".", 1)
        cfg = estimate.run_config_from(remote / f"results/{STUDY}/runs/{w}/phi{p}/seed{s}/config.yaml")
        minutes, _ = estimate.slurm_request(estimate.estimate_run(cfg, threads), 1)
        assert (state, cpus, limit) == ("COMPLETED", threads, minutes), (
            f"{name} (job {jobid}): {state}, {cpus} CPUs, {limit} min; expected COMPLETED, {threads}, {minutes}")
        assert elapsed < limit * 60, f"{name}: ran {elapsed} s, over its {limit} min limit"
    # The rest of the DAG ran there too: one SLURM job per rule instance.
    assert {n.split(".")[1] for n in jobs} >= {"run_config", "simulate", "spectrum", "classify",
                                                "provenance", "aggregate"}, sorted(jobs)
