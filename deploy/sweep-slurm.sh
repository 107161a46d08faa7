#!/usr/bin/env bash
# A sweep as a Slurm job array: each array task runs one shard; a merge, chained after the
# array, checks that the shards are one whole sweep and writes what an unsharded run writes.
#
#   jid=$(sbatch --parsable --array=1-16 deploy/sweep-slurm.sh spec.toml out/sweep)
#   sbatch --dependency=afterok:$jid deploy/sweep-merge-slurm.sh out/sweep
#
# Any range works (--array=0-15, 1-31:2, 1-16%4): task ids map to shards 1..N in order, N the
# range's length; a list (--array=1,5,9) is refused. The merge script sets
# --kill-on-invalid-dep=yes, so it fails at once when a task failed (without it, it would wait
# for ever, DependencyNeverSatisfied).
# Every task needs the flexarm-cosim binary and the .ssp the spec names on a shared file
# system; FLEXARM_COSIM overrides the binary's path. Each task's log is
# OUT_DIR/flexarm-sweep-<job>_<task>.log. Outside Slurm the same script runs a shard when the
# SLURM_ARRAY_* variables are set by hand (the tests do that). docs/master.md, "Sweeps on a
# cluster".
#SBATCH --job-name=flexarm-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=/dev/null
set -euo pipefail
usage="usage: sweep-slurm.sh SPEC.toml OUT_DIR (as a task of an sbatch --array)"
spec="${1:?$usage}"
out="${2:?$usage}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: SLURM_ARRAY_TASK_ID is not set ($usage)}"
: "${SLURM_ARRAY_TASK_COUNT:?not an array task: SLURM_ARRAY_TASK_COUNT is not set}"
min="${SLURM_ARRAY_TASK_MIN:-1}"
max="${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_COUNT}"
step="${SLURM_ARRAY_TASK_STEP:-1}"
mkdir -p "$out"
log="$out/flexarm-sweep-${SLURM_ARRAY_JOB_ID:-local}_${SLURM_ARRAY_TASK_ID}.log"
fail() { echo "sweep-slurm.sh: $2" | tee -a "$log" >&2; exit "$1"; }
shards=$(( (max - min) / step + 1 ))
if (( step < 1 || (SLURM_ARRAY_TASK_ID - min) % step != 0 || shards != SLURM_ARRAY_TASK_COUNT )); then
  fail 2 "task ids ${min}-${max}:${step} with ${SLURM_ARRAY_TASK_COUNT} tasks are not one range A-B[:S]; submit --array=A-B or A-B:S"
fi
shard=$(( (SLURM_ARRAY_TASK_ID - min) / step + 1 ))
bin="${FLEXARM_COSIM:-flexarm-cosim}"
command -v "$bin" >/dev/null 2>&1 \
  || fail 127 "the binary '$bin' is not found: put flexarm-cosim on PATH or set FLEXARM_COSIM to its path"
exec "$bin" sweep "$spec" --out "$out" --shard "${shard}/${shards}" >>"$log" 2>&1
