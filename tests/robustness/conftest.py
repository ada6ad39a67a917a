"""Fixtures of the issue-5 robustness tests: the real `chute` binary and the batch config loader.

The binary is $CHUTE_BIN, else <repo>/build/bin/chute (what tests/run-all.sh builds). A missing
binary is a test failure, not a skip: these tests are the evidence that runs survive faults.
"""
import os
from pathlib import Path

import pytest

from robustlib import chute_path


@pytest.fixture(scope="session")
def chute():
    path = chute_path()
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"chute binary not found at {path}: build it (bash tests/run-all.sh does) "
                    f"or point CHUTE_BIN at it")
    return str(path)


@pytest.fixture(scope="session")
def config_fuzz():
    path = Path(os.environ.get("CHUTE_CONFIG_FUZZ_BIN", chute_path().parent / "chute-config-fuzz"))
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"chute-config-fuzz not found at {path}: it is built beside chute from "
                    f"tests/output/config_fuzz.cpp; or set CHUTE_CONFIG_FUZZ_BIN")
    return str(path)
