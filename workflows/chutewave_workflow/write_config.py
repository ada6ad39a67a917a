"""The branch_config job: write a run's config.yaml (docs/design.md §2) from the config the
rule computed as a parameter (JSON text, so that Snakemake reruns the job when it changes)."""


import json

import yaml

from chutewave_workflow import cwflow


def write_config(run_json: str, out: str, log: str, what: str) -> None:
    cwflow.write_text_atomic(out, yaml.safe_dump(json.loads(run_json), sort_keys=False))
    with open(log, "w") as f:
        print(f"wrote {out} for {what}", file=f)
