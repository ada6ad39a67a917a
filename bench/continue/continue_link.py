#!/usr/bin/python3
"""Continue a finished branch link from its final state under a settle rule (issue 28):
writes a run config whose particles.initial is the link's run.h5 (no thinning, no kick), whose
time section is the rule's, with the study's analysis thresholds, and the link's other settings.

usage: /usr/bin/python3 bench/continue/continue_link.py LINK_DIR OUT.yaml [--rule params/quick.yaml]
                                                     [--fixed T]
The rule is the study's first branch's `run.time` (default: params/quick.yaml's, FR-FR). With
--fixed T the state runs T seconds without a settle rule instead, so that any rule can be replayed
on it afterwards (`chute settle`, bench/continue/window_stats.py)."""

import argparse
import os

import yaml


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("link_dir")
    ap.add_argument("out")
    ap.add_argument("--rule", default=os.path.join(os.path.dirname(__file__), "..", "..", "params", "quick.yaml"))
    ap.add_argument("--fixed", type=float, help="run this many seconds, without a settle rule")
    a = ap.parse_args()
    with open(os.path.join(a.link_dir, "config.yaml")) as f:
        cfg = yaml.safe_load(f)
    with open(a.rule) as f:
        study = yaml.safe_load(f)
    branch = study["branches"][0]
    time = dict(cfg["time"])
    if a.fixed:
        time.pop("settle", None)
        time["t_end"] = a.fixed
        cfg.pop("analysis", None)
    else:
        time.update(branch["run"]["time"])
        cfg["analysis"] = study.get("analysis", {})
    cfg["time"] = time
    cfg["particles"]["initial"] = {"file": os.path.abspath(os.path.join(a.link_dir, "run.h5"))}
    # the state's own times: start and the rule's shortest run
    cfg["output"]["snapshots"] = [0.0, float(time["t_end"])]
    cfg["output"].pop("profile_window", None)
    cfg["output"].pop("profile_window_every", None)
    with open(a.out, "w") as f:
        yaml.safe_dump(cfg, f, sort_keys=True)
    print(f"{a.out}: {a.link_dir}/run.h5 continued with time = {time}")


if __name__ == "__main__":
    main()
