#!/usr/bin/python3
"""Snakemake 7.21 `--cluster-status` command: prints `running`, `success` or `failed` for
one SLURM job id.

Asks `sacct` first (it keeps finished jobs for good) and falls back on `scontrol show job`
while the accounting database has not caught up with a fresh job (slurmdbd is written
asynchronously). A job that SLURM will run again (PENDING after a requeue, REQUEUED,
SUSPENDED, ...) is `running`; TIMEOUT, PREEMPTED (without requeue), OUT_OF_MEMORY,
NODE_FAIL, CANCELLED and FAILED are `failed`, which Snakemake retries (`restart-times`),
and a retried simulate job resumes from its checkpoint. When neither command answers
(controller restarting), it says `running` and Snakemake asks again later.
"""

import subprocess
import sys
import time

SUCCESS = {"COMPLETED"}
FAILED = {"BOOT_FAIL", "CANCELLED", "DEADLINE", "FAILED", "NODE_FAIL", "OUT_OF_MEMORY",
          "PREEMPTED", "TIMEOUT", "REVOKED", "SPECIAL_EXIT"}


def from_sacct(jobid: str) -> str | None:
    r = subprocess.run(["sacct", "-n", "-P", "-X", "-j", jobid, "-o", "State"],
                       capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        return None
    lines = [line.strip() for line in r.stdout.splitlines() if line.strip()]
    # "CANCELLED by 0" -> "CANCELLED"; a requeued job lists its latest record last
    return lines[-1].split()[0] if lines else None


def from_scontrol(jobid: str) -> str | None:
    r = subprocess.run(["scontrol", "-o", "show", "job", jobid], capture_output=True, text=True,
                       timeout=60)
    if r.returncode != 0:
        return None
    for field in r.stdout.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1]
    return None


def classify(state: str | None) -> str:
    if state in SUCCESS:
        return "success"
    if state in FAILED:
        return "failed"
    return "running"


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: status.py JOBID (called by snakemake --cluster-status)", file=sys.stderr)
        return 2
    jobid = argv[0]
    state = None
    for attempt in range(3):
        try:
            state = from_sacct(jobid)
            # sacct still says RUNNING/PENDING for a moment after the controller knows better
            if state is None or classify(state) == "running":
                state = from_scontrol(jobid) or state
        except subprocess.TimeoutExpired:
            state = None
        if state is not None:
            break
        time.sleep(2 * (attempt + 1))
    if state is None:
        print(f"status.py: job {jobid}: neither sacct nor scontrol answered; assuming running",
              file=sys.stderr)
    print(classify(state))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
