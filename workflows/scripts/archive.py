"""Entry point of rule archive (workflows/rules/report.smk): the study's RO-Crate, checksums and tarball.
The work is done by chutewave_workflow.archive."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.archive import archive  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    i = sm.input
    archive(sm.output.crate, sm.output.sums, sm.output.tar, study_cfg=sm.params.config, report_html=i.report,
            study_yaml=i.study, analysis_yaml=i.analysis, configfiles=sm.params.configfiles, tables=list(i.tables),
            figures=list(i.figures), runs=sm.params.runs, run_configs=list(i.run_configs),
            provenance=list(i.provenance), metrics=list(i.metrics), chute=sm.params.chute, analyze=sm.params.analyze)
