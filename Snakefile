# chutewave: one study, from building the engine to an archived, provenance-tracked report.
# build -> simulate (walls x phi x seed) -> spectrum -> classify -> aggregate -> figures -> report -> archive
#   snakemake --cores 2                                   # default study, params/quick.yaml
#   snakemake --cores 2 --configfile params/smoke.yaml    # any other study
import json
import os
import sys

from snakemake.utils import min_version, validate

min_version("7.21")

# workflows/ holds the workflow's one package, chutewave_workflow, and nothing else importable.
sys.path.insert(0, os.path.join(workflow.basedir, "workflows"))
from chutewave_workflow import codedeps  # noqa: E402
from chutewave_workflow import cwflow  # noqa: E402

# The default study. A --configfile replaces it whole, so that no key of quick.yaml leaks into
# another study through Snakemake's config merging.
if not workflow.overwrite_configfiles:
    configfile: "params/quick.yaml"


validate(config, "workflows/schemas/study.schema.yaml")


include: "workflows/rules/common.smk"
include: "workflows/rules/build.smk"
include: "workflows/rules/simulate.smk"
include: "workflows/rules/analyse.smk"
include: "workflows/rules/branches.smk"
include: "workflows/rules/figures.smk"
include: "workflows/rules/report.smk"


# Everything a study produces: tables, figures, the report and its archive.
rule all:
    input:
        TABLES,
        BRANCH_TABLES,
        FIGURES,
        REPORT,
        ARCHIVE,
    default_target: True
