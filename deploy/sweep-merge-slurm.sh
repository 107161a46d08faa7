#!/usr/bin/env bash
# The merge of a sweep run by deploy/sweep-slurm.sh, chained after its array:
#
#   sbatch --dependency=afterok:<array job id> deploy/sweep-merge-slurm.sh OUT_DIR
#
# (--kill-on-invalid-dep=yes is set below: the merge ends at once when a task failed, where
# Slurm would otherwise keep it pending for ever, DependencyNeverSatisfied.)
# Writes OUT_DIR/sweep.csv, sweep.parquet and sweep.svg, or fails naming the missing or foreign
# shards (nothing written). Log: OUT_DIR/flexarm-merge-<job>.log. FLEXARM_COSIM overrides the
# binary's path.
#SBATCH --job-name=flexarm-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=/dev/null
#SBATCH --kill-on-invalid-dep=yes
set -euo pipefail
out="${1:?usage: sweep-merge-slurm.sh OUT_DIR}"
log="$out/flexarm-merge-${SLURM_JOB_ID:-local}.log"
fail() { echo "sweep-merge-slurm.sh: $2" | tee -a "$log" >&2; exit "$1"; }
bin="${FLEXARM_COSIM:-flexarm-cosim}"
command -v "$bin" >/dev/null 2>&1 \
  || fail 127 "the binary '$bin' is not found: put flexarm-cosim on PATH or set FLEXARM_COSIM to its path"
shopt -s nullglob
shards=("$out"/shard-*-of-*.csv)
(( ${#shards[@]} > 0 )) || fail 2 "no shard-*-of-*.csv in $out"
exec "$bin" merge "${shards[@]}" --out "$out/sweep.csv" >>"$log" 2>&1
