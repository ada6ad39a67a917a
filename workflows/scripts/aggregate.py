"""Entry point of rule aggregate (workflows/rules/analyse.smk): tables/regimes.csv, frequencies.csv and wall_design.csv.
The work is done by chutewave_workflow.aggregate."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.aggregate import aggregate  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    aggregate(sm.params.runs, list(sm.input.metrics), list(sm.input.provenance), sm.output.regimes, sm.output.frequencies,
              sm.output.wall_design, designs=dict(sm.params.designs))
