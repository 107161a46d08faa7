#!/usr/bin/env bash
# A sweep as a Slurm job array: each array task runs one shard, a last step merges them.
#
#   sbatch --array=1-16 deploy/sweep-slurm.sh spec.toml out/sweep      # the shards
#   flexarm-cosim merge out/sweep/shard-*-of-16.csv --out out/sweep/sweep.csv
#
# (or chain the merge with --dependency=afterok:<array job id>). Every task needs the
# flexarm-cosim binary and the .ssp the spec names on a shared file system; FLEXARM_COSIM
# overrides the binary's path. Outside Slurm the same script runs a shard when
# SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are set by hand (the tests do that).
#SBATCH --job-name=flexarm-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=flexarm-sweep-%A_%a.log
set -euo pipefail
spec="${1:?usage: sweep-slurm.sh SPEC.toml OUT_DIR}"
out="${2:?usage: sweep-slurm.sh SPEC.toml OUT_DIR}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: SLURM_ARRAY_TASK_ID is not set}"
: "${SLURM_ARRAY_TASK_COUNT:?not an array task: SLURM_ARRAY_TASK_COUNT is not set}"
exec "${FLEXARM_COSIM:-flexarm-cosim}" sweep "$spec" --out "$out" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"
