"""Atomic writes (cwflow/atomicio.py): a writer that fails leaves the old file and no temporary one."""

from __future__ import annotations

import json
import os

import pytest

from chutewave_workflow import cwflow


def test_atomic_write_leaves_old_file_when_writer_fails(tmp_path):
    p = tmp_path / "x.json"
    cwflow.write_json_atomic(p, {"a": 1})
    with pytest.raises(RuntimeError):
        with cwflow.atomic_path(p) as tmp:
            open(tmp, "w").write("partial")
            raise RuntimeError("crash while writing")
    assert json.loads(p.read_text()) == {"a": 1}
    assert os.listdir(tmp_path) == ["x.json"], "temporary file left behind"
