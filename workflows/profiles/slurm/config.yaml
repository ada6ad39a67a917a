# Snakemake 7.21 profile: every job of a study becomes one SLURM batch job.
#   snakemake --profile workflows/profiles/slurm --configfile params/paper.yaml
# Account and partition come from sbatch's environment (export SBATCH_ACCOUNT=...,
# SBATCH_PARTITION=...); see docs/cluster.md for why --cluster and not --slurm.
cluster: submit.py              # sbatch wrapper: threads, memory, wall time per job
cluster-status: status.py       # sacct, falling back on scontrol
jobscript: jobscript.sh         # outlives the job's processes, so chute's SIGTERM checkpoint completes
cluster-cancel: scancel         # Ctrl-C cancels the submitted jobs
cluster-cancel-nargs: 50
jobs: 200                       # jobs queued at once
cores: 1024                     # cores in use at once over all jobs (also what workflow.cores is)
max-jobs-per-second: 5
max-status-checks-per-second: 5
latency-wait: 60                # shared file systems show outputs late
restart-times: 2                # a timed-out or preempted simulate job resumes from its checkpoint
rerun-incomplete: true
keep-going: true
printshellcmds: true
default-resources:
  - mem_mb=1000
  - runtime=30*attempt          # minutes; simulate gets its own from estimate.py
  - cw_attempt=attempt          # lets submit.py scale simulate's wall time on a retry
# Rules whose threads or memory the workflow sizes for one machine (threads: workflow.cores).
set-threads:
  - build_chute=2
  - build_chute_analyze=2
set-resources:
  - build_chute:mem_mb=4000
  - build_chute_analyze:mem_mb=2000
