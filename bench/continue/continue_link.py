#!/usr/bin/python3
"""Continue a finished branch link from its final state under a settle rule (issue 28):
writes a run config whose particles.initial is the link's run.h5 (no thinning, no kick), whose
time section is the rule's, with the study's analysis thresholds, and the link's other settings.

usage: /usr/bin/python3 bench/continue/continue_link.py LINK_DIR OUT.yaml [--rule params/quick.yaml]
The rule is the study's FR-FR branch `run.time` (default: params/quick.yaml's first branch)."""

import argparse
import os

import yaml


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("link_dir")
    ap.add_argument("out")
    ap.add_argument("--rule", default=os.path.join(os.path.dirname(__file__), "..", "..", "params", "quick.yaml"))
    a = ap.parse_args()
    with open(os.path.join(a.link_dir, "config.yaml")) as f:
        cfg = yaml.safe_load(f)
    with open(a.rule) as f:
        study = yaml.safe_load(f)
    branch = study["branches"][0]
    time = dict(cfg["time"])
    time.update({k: v for k, v in branch["run"]["time"].items()})
    cfg["time"] = time
    cfg["analysis"] = study.get("analysis", {})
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
