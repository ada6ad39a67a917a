"""Entry point of rule every figure rule (workflows/rules/figures.smk).
The work is done by chutewave_workflow.figures."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.figures import run  # noqa: E402

if __name__ == "__main__":
    run(snakemake)  # noqa: F821 - injected by Snakemake's script directive
