"""Entry point of rule report (workflows/rules/report.smk): the study's self-contained HTML report.
The work is done by chutewave_workflow.report."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.report import _one, build_report  # noqa: E402

if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    build_report(sm.input.template, sm.output[0], study_cfg=sm.params.config, configfiles=sm.params.configfiles,
                 study_yaml=sm.input.study, analysis_yaml=sm.input.analysis, regimes_csv=sm.input.regimes,
                 frequencies_csv=sm.input.frequencies, figure_files=list(sm.input.figures),
                 provenance_files=list(sm.input.provenance), chute=sm.params.chute, analyze=sm.params.analyze,
                 metrics_files=list(sm.input.metrics), wall_design_csv=sm.input.wall_design,
                 branches_csv=_one(sm.input.branches), branch_summary_csv=_one(sm.input.branch_summary),
                 animation_files=list(sm.input.animations), readings_csv=sm.input.readings,
                 fingerprint_file=sm.input.fingerprint)
