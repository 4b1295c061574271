#!/usr/bin/env bash
# The Slurm batch run without Slurm: the same scripts/slurm/*.sbatch, as N local
# processes (SLURM_ARRAY_TASK_ID/COUNT set here as Slurm sets them), then the merge.
#   N=4 ANCHORS=FILE OUT=DIR [FORMAT INDEX MODEL GENERATE_FLAGS EVALUATE_FLAGS VOXSCENE] \
#     bash scripts/run_shards_local.sh
# VOXSCENE defaults to build/voxscene. Each shard's log: OUT/.shard_<i>.log.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/local_processes.sh"
: "${OUT:?OUT: the result folder}"
mkdir -p "$OUT"
pids=()
for ((i = 0; i < n; ++i)); do
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=$n bash "$root/scripts/slurm/generate_array.sbatch" \
    > "$OUT/.shard_$i.log" 2>&1 &
  pids+=($!)
done
wait_all "run_shards_local: shard" "$OUT/.shard_" "${pids[@]}" || exit 1
bash "$root/scripts/slurm/evaluate.sbatch"
