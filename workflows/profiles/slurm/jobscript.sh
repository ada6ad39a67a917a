#!/bin/bash
# properties = {properties}
# Batch script of one Snakemake job (workflows/profiles/slurm; Snakemake fills in the
# properties and the command, so literal braces are doubled). At a time limit or on
# preemption SLURM sends SIGTERM to every process of the job, then SIGKILL KillWait seconds
# later or as soon as this script ends, whichever comes first. So the script outlives the
# job's own processes: chute, given the same SIGTERM, writes its checkpoint and exits 3, and
# only then does the script end, with Snakemake's exit status.
trap 'echo "jobscript: SIGTERM; waiting for the job to write its checkpoint" >&2' TERM
{exec_job} &
job=$!
while :; do
  wait "$job"
  rc=$?
  kill -0 "$job" 2>/dev/null || break # a trapped signal ended the wait, not the job
done
# PP and PG (parent, process group) of process $1, from /proc without forking
stat_of() {{
  local s
  {{ read -r s <"/proc/$1/stat"; }} 2>/dev/null || return 1
  s=${{s##*) }}
  set -- $s
  PP=$2 PG=$3
}}
# slurmstepd makes the batch script a process-group leader and every process of the job
# stays in that group. Wait (at most 120 s) for what is left of it, e.g. chute finishing its
# checkpoint after the shells above it were killed; our own children (sleep) do not count.
# Outside SLURM (not a group leader) there is nothing to wait for.
stat_of $$
[ "$PG" = $$ ] || exit $rc
for ((i = 0; i < 1200; i++)); do
  left=0
  for d in /proc/[0-9]*; do
    p=${{d#/proc/}}
    [ "$p" = $$ ] && continue
    stat_of "$p" || continue
    if [ "$PG" = $$ ] && [ "$PP" != $$ ]; then left=1; break; fi
  done
  [ $left = 0 ] && break
  sleep 0.1
done
exit $rc
