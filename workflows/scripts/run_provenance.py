"""Entry point of rule provenance (workflows/rules/simulate.smk): a run's provenance.json.
The work is done by chutewave_workflow.run_provenance."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.run_provenance import run_provenance  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    w = sm.wildcards
    h5 = [str(x) for x in ([sm.input.h5] if isinstance(sm.input.h5, str) else sm.input.h5)]
    run_provenance(h5[0] if h5 else None, sm.input.config, sm.params.chute, sm.output[0], w.walls, w.phi, w.seed,
                   benchmark=os.path.join(os.path.dirname(sm.input.config), "benchmark.tsv"),
                   outcome_json=sm.input.outcome, fingerprint=sm.input.fingerprint)
