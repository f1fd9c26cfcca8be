#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A jointbench suite as a Slurm job array: task i of N runs
#   jointbench run SUITE --shard i/N --out results/shard-i
# and a final job, started when every task has succeeded, runs
#   jointbench merge results/merged results/shard-*
# See bench/README-cluster.md.
#
# Submit from the folder that is to hold results/ (the jobs start there):
#   bench/slurm_suite.sh SUITE.yaml N [SBATCH_OPTION...]
#   e.g. bench/slurm_suite.sh data/suites/full.yaml 16 --partition=cpu --time=02:00:00
# SUITE may also be --quick, the built-in CI suite (`jointbench run --quick`), or --default, the
# built-in default suite (`jointbench run` without a suite file).
# The SBATCH_OPTIONs go to both sbatch calls and override the defaults below.
# Environment: JOINTBENCH (the binary; default ./build/jointbench, else jointbench on PATH),
# RESULTS (default results), ARRAY_LIMIT (at most this many tasks at once), DRY_RUN=1 (print
# the sbatch commands instead of submitting).
#
# Each task runs one shard sequentially on one core (times are measured without sharing the
# core; `jobs` = 1 in runs.csv). The script is also the job body: sbatch runs it again as
# `slurm_suite.sh task ...` and `slurm_suite.sh merge ...`.
#SBATCH --job-name=jointbench
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --requeue
set -euo pipefail

die() {
  echo "slurm_suite.sh: $*" >&2
  exit 2
}

# One array task: shard SLURM_ARRAY_TASK_ID of N. A requeued task (preemption, node failure)
# finds its shard folder started and resumes it: finished rows are kept.
run_task() {
  local suite=$1 n=$2 jb=$3 results=$4
  local i=${SLURM_ARRAY_TASK_ID:?run_task outside a Slurm array task}
  local out="$results/shard-$i"
  local resume=()
  if [[ -s "$out/runs.csv" ]]; then resume=(--resume); fi
  echo "jointbench shard $i/$n on $(hostname) at $(date -Is)"
  local what=("$suite")
  case "$suite" in
    --quick) what=(--quick) ;;
    --default) what=() ;;
  esac
  local rc=0
  "$jb" run ${what[@]+"${what[@]}"} --shard "$i/$n" --out "$out" ${resume[@]+"${resume[@]}"} ||
    rc=$?
  # Exit status 1 means that some runs did not converge: that is a result (runs.csv says
  # which), not a failure of the task. 2 (bad input) or a crash fails it, and the merge job
  # is then cancelled instead of merging an incomplete suite.
  if ((rc >= 2)); then exit "$rc"; fi
  exit 0
}

run_merge() {
  local jb=$1 results=$2
  echo "jointbench merge on $(hostname) at $(date -Is)"
  "$jb" merge "$results/merged" "$results"/shard-*
}

# A shard folder numbered N or more is left over from a submission with more shards: merging
# it would mix two suites' partitions.
check_results_folder() {
  local results=$1 n=$2 d
  if [[ -d "$results/merged" && -n "$(ls -A "$results/merged")" ]]; then
    die "$results/merged exists and is not empty: move it away (or set RESULTS) first"
  fi
  for d in "$results"/shard-*; do
    [[ -e "$d" ]] || continue
    local i=${d##*/shard-}
    if ! [[ "$i" =~ ^[0-9]+$ ]] || ((i >= n)); then
      die "$d is not one of shard-0..shard-$((n - 1)): left over from another submission?"
    fi
  done
}

submit() {
  local suite=$1 n=$2
  shift 2
  [[ "$suite" == --quick || "$suite" == --default || -f "$suite" ]] ||
    die "suite file '$suite' not found (or give --quick, --default for a built-in suite)"
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, got '$n'"
  local jb=${JOINTBENCH:-}
  if [[ -z "$jb" ]]; then
    if [[ -x ./build/jointbench ]]; then jb=$PWD/build/jointbench; else jb=jointbench; fi
  fi
  command -v "$jb" >/dev/null || die "jointbench binary '$jb' not found (set JOINTBENCH)"
  local results=${RESULTS:-results}
  check_results_folder "$results" "$n"
  mkdir -p "$results"  # Slurm does not create the folder of --output
  local sbatch=(sbatch)
  if [[ "${DRY_RUN:-0}" == 1 ]]; then sbatch=(echo sbatch); fi
  local array="0-$((n - 1))${ARRAY_LIMIT:+%$ARRAY_LIMIT}"
  local array_id
  array_id=$("${sbatch[@]}" --parsable --array="$array" --job-name=jointbench-suite \
    --output="$results/slurm-%A_%a.out" "$@" "$0" task "$suite" "$n" "$jb" "$results")
  array_id=${array_id%%;*}  # --parsable prints JOBID or JOBID;CLUSTER
  [[ "${DRY_RUN:-0}" == 1 ]] && { echo "$array_id"; array_id=ARRAY_JOB_ID; }
  local merge_id
  merge_id=$("${sbatch[@]}" --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
    --job-name=jointbench-merge --output="$results/slurm-merge-%j.out" "$@" \
    "$0" merge "$jb" "$results")
  [[ "${DRY_RUN:-0}" == 1 ]] && { echo "$merge_id"; return; }
  echo "submitted array job $array_id ($n shards) and merge job ${merge_id%%;*}"
  echo "results: $results/shard-0..$((n - 1)), merged into $results/merged"
}

case "${1:-}" in
  task) shift; run_task "$@" ;;
  merge) shift; run_merge "$@" ;;
  "" | -h | --help) sed -n '3,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *)
    (($# >= 2)) || die "usage: slurm_suite.sh SUITE.yaml|--quick|--default N [SBATCH_OPTION...]"
    submit "$@"
    ;;
esac
