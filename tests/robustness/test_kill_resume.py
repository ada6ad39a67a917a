"""Issue 5: a real `chute` process killed (SIGKILL at several points, including in the middle
of a checkpoint write) or stopped by SIGTERM/SIGINT, then resumed with --resume, ends with
/series, /profiles and /snapshots bit-for-bit equal to a run that never stopped."""
import os
import random
import signal
import time

import h5py
import numpy as np
import pytest

from robustlib import (assert_identical_runs, datasets, checkpoint_step, finish, kill, looks_complete, run,
                      run_config_text, start, wait_for, write)

TARGET_SECONDS = 3.0  # wall time of the reference run: long enough to be killed several times


@pytest.fixture(scope="module")
def study(chute, tmp_path_factory):
    """Calibrates t_end so that the reference run takes about TARGET_SECONDS on this machine,
    then runs the uninterrupted references (1 and 2 threads)."""
    d = tmp_path_factory.mktemp("calibrate")
    t_probe = 0.02
    cfg = write(d / "probe.yaml", run_config_text(t_probe))
    t0 = time.monotonic()
    rc, _, err = run(chute, cfg, d / "probe.h5")
    wall = time.monotonic() - t0
    assert rc == 0, f"probe run failed (exit {rc}):\n{err[-2000:]}"
    t_end = min(2.0, max(t_probe, round(t_probe * TARGET_SECONDS / wall, 2)))
    text = run_config_text(t_end)
    refs = {}
    for threads in (1, 2):
        rd = tmp_path_factory.mktemp(f"reference{threads}")
        config = write(rd / "config.yaml", text)
        t0 = time.monotonic()
        rc, _, err = run(chute, config, rd / "run.h5", threads=threads)
        assert rc == 0, f"reference run ({threads} threads) failed (exit {rc}):\n{err[-2000:]}"
        refs[threads] = (str(rd / "run.h5"), time.monotonic() - t0)
    return {"text": text, "t_end": t_end, "refs": refs}


def test_references_are_reproducible_and_not_trivial(study, chute, tmp_path):
    """Same config, seed and thread count: identical data (the premise of every test below)."""
    config = write(tmp_path / "config.yaml", study["text"])
    rc, _, err = run(chute, config, tmp_path / "run.h5", threads=1)
    assert rc == 0, err[-2000:]
    assert_identical_runs(study["refs"][1][0], tmp_path / "run.h5")


def test_sigkill_at_several_points_then_resume_is_bit_identical(study, chute, tmp_path):
    config = write(tmp_path / "config.yaml", study["text"])
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    ref, ref_wall = study["refs"][1]
    rng = random.Random(5)
    # Kill 0 lands before the first checkpoint can exist (--resume then starts afresh); the
    # others right after a checkpoint landed and at random moments between checkpoints.
    proc = start(chute, config, out)
    time.sleep(0.05)
    rc, _, _ = kill(proc)
    assert rc == -signal.SIGKILL and not looks_complete(out)
    last_step = checkpoint_step(ckpt) or -1
    delays = [0.0, rng.uniform(0.05, 0.25) * ref_wall, rng.uniform(0.05, 0.25) * ref_wall]
    finished = False
    for k, delay in enumerate(delays, start=1):
        proc = start(chute, config, out, resume=True)
        wait_for(lambda: (checkpoint_step(ckpt) or -1) > last_step, 60, proc,
                 f"a new checkpoint after kill {k - 1}")
        time.sleep(delay)
        if proc.poll() is not None:  # finished before this kill point
            rc, _, err = finish(proc)
            assert rc == 0, f"resumed run failed (exit {rc}):\n{err[-2000:]}"
            finished = True
            break
        rc, _, _ = kill(proc)
        assert rc == -signal.SIGKILL, f"kill {k}: expected death by SIGKILL, got exit {rc}"
        assert not looks_complete(out), f"kill {k}: a run.h5 that looks complete exists"
        step = checkpoint_step(ckpt)
        assert step is not None and step > last_step, (
            f"kill {k}: checkpoint missing or not advancing (step {step}, previous {last_step})")
        last_step = step
    assert last_step > 0, "no kill landed after a checkpoint: the test exercised nothing"
    if not finished:
        rc, _, err = run(chute, config, out, resume=True)
        assert rc == 0, f"final resume failed (exit {rc}):\n{err[-2000:]}"
    assert_identical_runs(ref, out)


def test_sigkill_during_checkpoint_write_keeps_previous_checkpoint(study, chute, tmp_path):
    config = write(tmp_path / "config.yaml", study["text"])
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    tmp = ckpt + ".tmp"
    # The writer pauses half-way through each checkpoint (after /state, before the record).
    proc = start(chute, config, out, env={"CHUTEWAVE_TEST_CHECKPOINT_PAUSE": "1.0"})
    wait_for(lambda: checkpoint_step(ckpt) is not None, 60, proc, "the first checkpoint")
    first = checkpoint_step(ckpt)
    with open(ckpt, "rb") as f:
        first_bytes = f.read()
    wait_for(lambda: os.path.exists(tmp), 60, proc, "the second checkpoint write to begin")
    time.sleep(0.3)
    assert os.path.exists(tmp), "the checkpoint write finished before the kill"
    rc, _, _ = kill(proc)
    assert rc == -signal.SIGKILL
    assert checkpoint_step(ckpt) == first, "the previous checkpoint did not survive"
    with open(ckpt, "rb") as f:
        assert f.read() == first_bytes, "the previous checkpoint was modified"
    assert not looks_complete(out)
    rc, _, err = run(chute, config, out, resume=True)
    assert rc == 0, f"resume after a kill mid-checkpoint failed (exit {rc}):\n{err[-2000:]}"
    assert not os.path.exists(tmp), "the half-written temporary was left behind"
    assert_identical_runs(study["refs"][1][0], out)


@pytest.mark.parametrize("sig,threads", [(signal.SIGTERM, 2), (signal.SIGINT, 1)])
def test_signal_writes_checkpoint_exits_3_and_resume_is_identical(study, chute, tmp_path, sig,
                                                                  threads):
    config = write(tmp_path / "config.yaml", study["text"])
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    ref, ref_wall = study["refs"][threads]
    # Stop after the first /series rows exist in memory, before any periodic checkpoint could.
    proc = start(chute, config, out, threads=threads)
    time.sleep(0.4 * ref_wall)
    assert proc.poll() is None, "run finished before the signal"
    proc.send_signal(sig)
    rc, _, err = finish(proc, 60)
    assert rc == 3, f"{signal.Signals(sig).name}: expected exit 3, got {rc}:\n{err[-2000:]}"
    step = checkpoint_step(ckpt)
    assert step is not None and step > 0, "no complete checkpoint after the signal"
    assert not looks_complete(out), "a run.h5 that looks complete exists after the signal"
    rc, _, err = run(chute, config, out, threads=threads, resume=True)
    assert rc == 0, f"resume failed (exit {rc}):\n{err[-2000:]}"
    assert_identical_runs(ref, out)


def test_one_ulp_change_in_a_checkpoint_is_detected(study, chute, tmp_path):
    """The comparison above is exact, not lenient: nudging one velocity component of the
    checkpointed state by one unit in the last place makes the finished run differ."""
    config = write(tmp_path / "config.yaml", study["text"])
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    proc = start(chute, config, out)
    wait_for(lambda: checkpoint_step(ckpt) is not None, 60, proc, "a checkpoint")
    kill(proc)
    with h5py.File(ckpt, "r+") as f:
        v = f["state/velocity"][()]
        v[0, 2] = np.nextafter(v[0, 2], np.inf)
        f["state/velocity"][...] = v
    rc, _, err = run(chute, config, out, resume=True)
    assert rc == 0, err[-2000:]
    a, b = datasets(study["refs"][1][0]), datasets(out)
    assert sorted(a) == sorted(b)
    assert any(a[k] != b[k] for k in a), "a 1-ulp perturbation went unnoticed by the comparison"


def test_sigkill_while_writing_run_file_leaves_no_run_file_and_resume_finishes(study, chute,
                                                                              tmp_path):
    """The final run.h5 is written under run.h5.tmp and renamed: killed half-way (the writer is
    held after the root attributes), there is no run.h5, the last checkpoint is still there,
    and --resume produces the run file bit-identically."""
    config = write(tmp_path / "config.yaml", study["text"])
    out = tmp_path / "run.h5"
    ckpt = str(out) + ".checkpoint.h5"
    proc = start(chute, config, out, env={"CHUTEWAVE_TEST_RUN_FILE_PAUSE": "30"})
    wait_for(lambda: os.path.exists(str(out) + ".tmp"), 120, proc, "run.h5.tmp to appear")
    rc, _, _ = kill(proc)
    assert rc == -signal.SIGKILL
    assert not os.path.exists(out), "run.h5 exists although its writer was killed half-way"
    assert checkpoint_step(ckpt) is not None, "the last checkpoint is gone"
    rc, _, err = run(chute, config, out, resume=True)
    assert rc == 0, err[-2000:]
    assert not os.path.exists(str(out) + ".tmp")
    assert_identical_runs(study["refs"][1][0], out)


def test_results_do_not_depend_on_thread_count(study):
    """engine/integrator/simulation.hpp: each particle sums its pair forces in a fixed order,
    so 1 and 2 threads give the same bits (docs/engine.md, "Determinism": results match across thread counts)."""
    assert_identical_runs(study["refs"][1][0], study["refs"][2][0])
