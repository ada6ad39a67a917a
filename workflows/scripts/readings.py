"""Entry point of rule readings (workflows/rules/analyse.smk): tables/readings.csv.
The work is done by chutewave_workflow.readings."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.readings import write_readings  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    with open(sm.log[0], "w") as log:
        branches = list(sm.input.branches)
        rows = write_readings(sm.input.regimes, sm.input.frequencies, sm.output[0], sm.params.wall_kinds,
                              sm.params.phi_asym, branches[0] if branches else None)
        print(f"wrote {sm.output[0]}: {len(rows)} reading(s): {', '.join(r['reading'] for r in rows) or 'none'}", file=log)
