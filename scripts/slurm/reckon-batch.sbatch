#!/bin/bash
# One shard of `reckon batch` per task of a Slurm job array: task K of an array 0..N-1 runs deployments K, K+N,
# K+2N, ... of the study (`--shard K/N`), every task writing into one output folder on a file system all nodes see.
# When the array has finished, `reckon batch --merge OUT --out OUT` writes the summary.csv a single process would
# have written (docs/batch.md, "Shards and a cluster"; tests/apps/lib/slurm_array.sh runs this very file).
#
#SBATCH --job-name=reckon-batch
#SBATCH --array=0-2
#SBATCH --cpus-per-task=2
#SBATCH --output=reckon-batch-%A_%a.log
#
# What to run comes from the environment of `sbatch`, which hands it on to every task (--export=ALL, its default):
#   RECKON_STUDY    the study: a manifest TOML, a folder of deployments or one deployment   required
#   RECKON_OUT      the output folder (shared by all tasks)                                  required
#   RECKON_SHARDS   N, the number of shards; the array must be a subset of 0..N-1            required
#   RECKON_METHODS  the methods, comma-separated                                             dcdr,smoother
#   RECKON_OPTIONS  further options of `reckon batch`, split at spaces ("--fixes-per-hour 12")  none
#   RECKON          the reckon binary                                                        reckon (on PATH)
# RECKON_SHARDS is not taken from the array's size so that one shard can be resubmitted alone (--array=1) and still
# be shard 1 of N; a resubmitted shard resumes, skipping what is up to date. Relative paths are relative to the
# submission folder (sbatch --chdir). The worker threads are the task's CPUs (--cpus-per-task, 1 if not given).
#
#   RECKON_STUDY=study.toml RECKON_OUT=out/batch RECKON_SHARDS=3 sbatch --array=0-2 scripts/slurm/reckon-batch.sbatch
#
# Exit status: reckon's (0; 3 when a deployment failed, listed in the shard's summary; 2 for a usage error, here
# too for a missing or inconsistent variable), so that `--dependency=afterok` holds the merge back on any failure.
set -euo pipefail

fail() {
  echo "reckon-batch.sbatch: $*" >&2
  exit 2
}
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || fail "not a task of a job array: submit with sbatch --array=0-(N-1)"
[ -n "${RECKON_STUDY:-}" ] || fail "RECKON_STUDY is not set: the study manifest, folder or deployment to run"
[ -n "${RECKON_OUT:-}" ] || fail "RECKON_OUT is not set: the output folder all shards write into"
[[ "${RECKON_SHARDS:-}" =~ ^[1-9][0-9]*$ ]] ||
  fail "RECKON_SHARDS='${RECKON_SHARDS:-}' is not a shard count: set it to N for an array 0..N-1"
[ "$SLURM_ARRAY_TASK_ID" -lt "$RECKON_SHARDS" ] ||
  fail "array task $SLURM_ARRAY_TASK_ID is not a shard of RECKON_SHARDS=$RECKON_SHARDS:" \
       "use --array=0-$((RECKON_SHARDS - 1))"

read -r -a options <<< "${RECKON_OPTIONS:-}"
command=("${RECKON:-reckon}" batch "$RECKON_STUDY" --method "${RECKON_METHODS:-dcdr,smoother}"
         --threads "${SLURM_CPUS_PER_TASK:-1}" --shard "$SLURM_ARRAY_TASK_ID/$RECKON_SHARDS" --out "$RECKON_OUT"
         "${options[@]}")
echo "job ${SLURM_ARRAY_JOB_ID:-?}_$SLURM_ARRAY_TASK_ID on $(hostname): ${command[*]}"
exec "${command[@]}"
