"""Fixtures of the cluster tests: one real single-node SLURM for the whole session."""

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
TOP = HERE.parent.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(TOP / "workflows" / "profiles" / "slurm"))

from localcluster import LocalSlurm  # noqa: E402

PROFILE = TOP / "workflows" / "profiles" / "slurm"
DAEMONS = ("mariadb-install-db", "mariadbd", "munged", "mungekey", "slurmdbd", "slurmctld",
           "slurmd", "sbatch", "sacct", "snakemake")


@pytest.fixture(scope="session")
def slurm():
    """A running cluster; stopped (daemons killed by pid, temp dir removed) after the session,
    also when a test fails (the context manager's exit, and atexit as a last resort)."""
    if os.geteuid() != 0:
        pytest.skip("the local SLURM cluster runs slurmd as root; run the suite as root (CI does)")
    missing = [d for d in DAEMONS if shutil.which(d) is None]
    assert not missing, f"missing {missing}: run workflows/setup-debian.sh (slurm-wlm, munge, slurmdbd, mariadb-server)"
    with LocalSlurm() as cluster:
        yield cluster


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
