"""Entry point of rule branch_config (workflows/rules/branches.smk): a branch link's config.yaml.
The work is done by chutewave_workflow.write_config."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.write_config import write_config  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    write_config(sm.params.run, sm.output[0], sm.log[0], sm.params.what)
