"""Fixtures of the cluster tests: one real single-node SLURM for the whole session."""

import os
import shutil
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent.parent / "workflows" / "profiles" / "slurm"))

from localcluster import LocalSlurm  # noqa: E402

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
