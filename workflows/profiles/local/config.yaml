# Local profile: `snakemake --profile workflows/profiles/local [--configfile params/<study>.yaml]`.
# All cores of this machine; simulate jobs use `threads` of the study config each.
cores: all
printshellcmds: true
rerun-incomplete: true
keep-going: true
show-failed-logs: true
