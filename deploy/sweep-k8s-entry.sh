#!/usr/bin/env bash
# The container command of deploy/sweep-k8s-job.yaml: a Kubernetes Indexed Job gives each pod
# JOB_COMPLETION_INDEX (0-based); the shard is that index + 1 of SWEEP_SHARDS (the Job's
# completions). SWEEP_SPEC and SWEEP_OUT name the spec and the output folder (a shared volume).
set -euo pipefail
: "${JOB_COMPLETION_INDEX:?not an indexed job pod: JOB_COMPLETION_INDEX is not set}"
: "${SWEEP_SHARDS:?SWEEP_SHARDS (the number of completions) is not set}"
exec "${FLEXARM_COSIM:-flexarm-cosim}" sweep "${SWEEP_SPEC:?}" --out "${SWEEP_OUT:?}" \
  --shard "$((JOB_COMPLETION_INDEX + 1))/${SWEEP_SHARDS}"
