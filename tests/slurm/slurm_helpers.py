"""Helpers of the cluster tests (paths, running snakemake). Kept out of conftest.py so
that the test modules import them by a name no other test folder uses."""

import subprocess
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TOP = HERE.parent.parent
PROFILE = TOP / "workflows" / "profiles" / "slurm"


def run_snakemake(args, cwd, env, timeout, log_name="snakemake.log"):
    """snakemake ARGS in CWD; returns the CompletedProcess, its output saved in CWD/LOG_NAME."""
    t0 = time.monotonic()
    r = subprocess.run(["snakemake", *args], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=timeout)
    (Path(cwd) / log_name).write_text(r.stdout + r.stderr)
    r.elapsed = time.monotonic() - t0
    return r


def tail(text, n=60):
    return "\n".join(text.splitlines()[-n:])
