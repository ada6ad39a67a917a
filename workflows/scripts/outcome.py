"""Entry point of rule unresolved (workflows/rules/simulate.smk), and the simulate jobs' `outcome.py record` command.
The work is done by chutewave_workflow.outcome."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.outcome import main, unresolved_record  # noqa: E402

if __name__ == "__main__":
    if "snakemake" in globals():
        sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
        unresolved_record(sm.input.outcome, sm.input.config, sm.output[0])
    else:
        sys.exit(main())
