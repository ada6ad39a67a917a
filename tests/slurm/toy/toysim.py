#!/usr/bin/python3
"""Stand-in for `chute run` in the profile test (tests/slurm/test_profile.py): the same
checkpoint contract at a toy's cost, so the profile's retry and requeue paths can be tested
before (and independently of) the engine.

Integrates a damped, driven oscillator x'' = -w^2 x - c x' + sin(t) with velocity Verlet
(steps from the run config's time.t_end / time.dt, initial x from the seed), sleeping
`toy.step_sleep` seconds a step so a test can stop it midway. On SIGTERM it writes
<OUT>.checkpoint.json (atomically) and exits 3, like chute; `--resume` continues from that
checkpoint, so a resumed run ends with bit-identical numbers (floats kept as hex).
`toy.checkpoint_delay` seconds pass before the checkpoint is written, as for a big run.
"""

import argparse
import json
import math
import os
import signal
import sys
import time

import yaml

stop = False


def on_term(signum, frame):
    global stop
    stop = True


def save(path, state):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(state, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("config")
    ap.add_argument("--out", required=True)
    ap.add_argument("--resume", action="store_true")
    args = ap.parse_args(argv)
    cfg = yaml.safe_load(open(args.config))
    dt = float(cfg["time"]["dt"])
    steps = int(round(float(cfg["time"]["t_end"]) / dt))
    sleep = float(cfg.get("toy", {}).get("step_sleep", 0.0))
    w2, c = 4.0 * cfg["particles"]["phi"], 0.1
    ckpt = args.out + ".checkpoint.json"
    state = {"step": 0, "x": float(cfg["seed"]).hex(), "v": (0.0).hex(), "resumed_at": []}
    if args.resume and os.path.exists(ckpt):
        state = json.load(open(ckpt))
        state["resumed_at"].append(state["step"])
        print(f"toysim: resuming at step {state['step']} from {ckpt}", flush=True)
    signal.signal(signal.SIGTERM, on_term)
    x, v = float.fromhex(state["x"]), float.fromhex(state["v"])
    for k in range(state["step"], steps):
        if stop:
            # as slow as a real checkpoint of a big run: the batch script must wait for it
            time.sleep(float(cfg.get("toy", {}).get("checkpoint_delay", 0.0)))
            state.update(step=k, x=x.hex(), v=v.hex())
            save(ckpt, state)
            print(f"toysim: SIGTERM at step {k}, checkpoint written", flush=True)
            return 3
        t = k * dt
        a = -w2 * x - c * v + math.sin(t)
        x += v * dt + 0.5 * a * dt * dt
        a_new = -w2 * x - c * v + math.sin(t + dt)
        v += 0.5 * (a + a_new) * dt
        if sleep:
            time.sleep(sleep)
            if k % 100 == 0:
                print(f"toysim: step {k}", flush=True)
    result = {"phi": cfg["particles"]["phi"], "seed": cfg["seed"], "x": repr(x), "v": repr(v),
              "steps": steps, "resumed_at": state["resumed_at"],
              "slurm_job": os.environ.get("SLURM_JOB_ID", "")}
    save(args.out, result)
    if os.path.exists(ckpt):
        os.remove(ckpt)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
