"""Entry point of rule branch_plan, branch_chain and branches_table (workflows/rules/branches.smk).
The work is done by chutewave_workflow.branch_jobs."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.branch_jobs import branch_chain, branch_plan, branches_table  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    if sm.rule == "branch_plan":
        line = branch_plan(sm.params.links, sm.output[0])
    elif sm.rule == "branch_chain":
        line = branch_chain(sm.params.links, list(sm.input.results), sm.output[0])
    elif sm.rule == "branches_table":
        line = branches_table(list(sm.input.chains), sm.output[0], sm.params.d)
    else:
        raise SystemExit(f"branch_jobs.py: no job for rule {sm.rule!r}")
    with open(sm.log[0], "w") as f:
        print(line, file=f)
