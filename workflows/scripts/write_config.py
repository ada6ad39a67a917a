"""The branch_config job: write a run's config.yaml (docs/design.md §2) from the config the
rule computed as a parameter (JSON text, so that Snakemake reruns the job when it changes)."""


import json

import yaml

import cwflow


def write_config(run_json: str, out: str, log: str, what: str) -> None:
    cwflow.write_text_atomic(out, yaml.safe_dump(json.loads(run_json), sort_keys=False))
    with open(log, "w") as f:
        print(f"wrote {out} for {what}", file=f)


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    write_config(sm.params.run, sm.output[0], sm.log[0], sm.params.what)
