#!/usr/bin/python3
"""Snakemake 7.21 `--cluster` command: submits one job script to SLURM with sbatch and
prints the SLURM job id (the external id that status.py and `scancel` are given).

What each job asks for:
- CPUs: the job's threads (`--cpus-per-task`, one task on one node).
- memory and wall time: for the rules in ESTIMATED (simulate, and simulate_first, the
  same job for the runs that start first: the branches' sources and the longest grid runs), from N and t_end of the run's
  config through estimate.py and the engine's measured throughput (throughput.yaml), doubled
  for each retry (their `runtime`/`mem_mb` resources are not used; tune throughput.yaml);
  for every other rule, its `mem_mb` and `runtime` (minutes) resources, which the profile's
  default-resources fill in where the rule has none.
- account, partition, QoS: from the resources `slurm_account`, `slurm_partition`,
  `slurm_qos` when a rule or `--set-resources` gives them, else from sbatch's own
  environment variables SBATCH_ACCOUNT, SBATCH_PARTITION, SBATCH_QOS.
- `slurm_extra`: passed through verbatim (e.g. `--constraint=avx2`).
Jobs are requeueable (`--requeue`): a preempted simulate job restarts and resumes from its
checkpoint, as a retried one does.
"""

import json
import math
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import estimate  # noqa: E402  (the profile's own module, beside this file)

ESTIMATED = {"simulate", "simulate_first"}
LOG_DIR = Path(".snakemake") / "slurm-logs"


def read_job_properties(jobscript: str) -> dict:
    """The job's properties, from the `# properties = {json}` line Snakemake writes into
    every job script (what snakemake.utils.read_job_properties reads, without importing
    Snakemake for each of a study's thousands of submissions)."""
    with open(jobscript) as f:
        for line in f:
            m = re.match(r"# properties = (.*)", line)
            if m:
                return json.loads(m.group(1))
    raise SystemExit(f"submit.py: {jobscript} has no '# properties = ' line")


def job_name(props: dict) -> str:
    """cw.<rule>.<wildcard values> (what `sacct --name` and `squeue` show)."""
    wc = props.get("wildcards") or {}
    parts = [props.get("rule", props.get("groupid", "group"))] + [str(v) for v in wc.values()]
    return re.sub(r"[^A-Za-z0-9._=+-]", "_", "cw." + ".".join(parts))


def slurm_minutes(text: str) -> int | None:
    """A SLURM time limit ("infinite", "2-00:00:00", "12:00:00", "30:00", "45") in minutes."""
    text = text.strip()
    if text.lower() in ("infinite", "unlimited", "n/a", ""):
        return None
    days, _, hms = text.rpartition("-")
    parts = [int(x) for x in hms.split(":")]
    if days:  # days-hours[:minutes[:seconds]]
        h, m, sec = (parts + [0, 0])[:3]
    elif len(parts) == 3:  # hours:minutes:seconds
        h, m, sec = parts
    else:  # minutes[:seconds]
        h, m, sec = 0, parts[0], (parts + [0])[1]
    return (int(days or 0) * 24 + h) * 60 + m + math.ceil(sec / 60)


def partition_max_minutes(partition: str | None) -> int | None:
    """MaxTime of the partition the job goes to (the default one when none is named)."""
    r = subprocess.run(["sinfo", "-h", "-o", "%P %l"], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    for line in r.stdout.splitlines():
        name, limit = line.split()
        if (partition and name.rstrip("*") == partition) or (not partition and name.endswith("*")):
            return slurm_minutes(limit)
    return None


def resources_for(props: dict) -> tuple[int, int, str]:
    """(minutes, MB, where the numbers came from)."""
    res = props.get("resources") or {}
    attempt = int(res.get("cw_attempt", 1))
    if props.get("rule") in ESTIMATED:
        configs = [f for f in props.get("input", []) if f.endswith((".yaml", ".yml"))]
        for path in configs:
            try:
                cfg = estimate.run_config_from(path, props.get("wildcards"))
                est = estimate.estimate_run(cfg, int(props.get("threads", 1)))
            except (OSError, ValueError, estimate.EstimateError, estimate.yaml.YAMLError) as e:
                print(f"submit.py: no estimate from {path}: {e}", file=sys.stderr)
                continue
            # The estimate wins over runtime/mem_mb: those are the profile's defaults here.
            minutes, mem_mb = estimate.slurm_request(est, attempt)
            note = f"estimate N={est['n']} steps={est['steps']} attempt={attempt}"
            # Longer than the partition allows: run to its limit; the time limit's SIGTERM
            # makes chute checkpoint and the retry resumes (rule simulate's `retries`).
            cap = partition_max_minutes(res.get("slurm_partition") or os.environ.get("SBATCH_PARTITION"))
            if cap is not None and minutes > cap:
                minutes, note = cap, note + f", capped at the partition's MaxTime {cap} min"
            return minutes, mem_mb, note
    minutes = int(res.get("runtime", 60))
    mem_mb = int(res.get("mem_mb", 1000))
    return max(1, math.ceil(minutes)), mem_mb, "resources"


def sbatch_args(props: dict) -> list[str]:
    res = props.get("resources") or {}
    minutes, mem_mb, source = resources_for(props)
    name = job_name(props)
    log_dir = LOG_DIR / str(props.get("rule", "group"))
    log_dir.mkdir(parents=True, exist_ok=True)
    args = ["sbatch", "--parsable", f"--job-name={name}", "--nodes=1", "--ntasks=1",
            f"--cpus-per-task={int(props.get('threads', 1))}", f"--mem={mem_mb}M",
            f"--time={minutes}", f"--output={log_dir / (name + '.%j.log')}", "--requeue",
            f"--chdir={os.getcwd()}"]
    for key, opt in (("slurm_account", "--account"), ("slurm_partition", "--partition"),
                     ("slurm_qos", "--qos")):
        if res.get(key):
            args.append(f"{opt}={res[key]}")
    if res.get("slurm_extra"):
        args += shlex.split(str(res["slurm_extra"]))
    print(f"submit.py: {name}: {minutes} min, {mem_mb} MB ({source})", file=sys.stderr)
    return args


def main(argv: list[str]) -> int:
    if not argv:
        print("usage: submit.py JOBSCRIPT (called by snakemake --cluster)", file=sys.stderr)
        return 2
    jobscript = argv[-1]
    props = read_job_properties(jobscript)
    r = subprocess.run(sbatch_args(props) + [jobscript], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"submit.py: sbatch failed ({r.returncode}): {r.stderr.strip()}", file=sys.stderr)
        return r.returncode
    # --parsable prints "jobid" or "jobid;cluster"
    print(r.stdout.strip().split(";")[0])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
