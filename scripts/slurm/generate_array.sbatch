#!/usr/bin/env bash
# A Slurm job array of `generate` (with retrieval) over shards of one anchors file: task
# i of n generates every n-th scene from i (`--shard i/n`) into the shared OUT folder
# (scenes are disjoint, each result folder is written atomically).
#   ANCHORS=FILE OUT=DIR [FORMAT=native] [INDEX=cad.vsidx] [MODEL=pkg] [GENERATE_FLAGS="..."] \
#     sbatch --array=0-15 scripts/slurm/generate_array.sbatch
# then scripts/slurm/evaluate.sbatch after it (--dependency=afterok:<array job id>).
# Runs as plain bash too: scripts/run_shards_local.sh sets the SLURM_ variables itself.
#SBATCH --job-name=voxscene-generate
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=voxscene-generate-%A_%a.log
set -euo pipefail
vs="${VOXSCENE:-voxscene}"
: "${ANCHORS:?ANCHORS: the anchors file}" "${OUT:?OUT: the result folder}"
: "${SLURM_ARRAY_TASK_ID:?not a job array task (sbatch --array=0-N, or scripts/run_shards_local.sh)}"
i=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:-$((${SLURM_ARRAY_TASK_MAX:?} - ${SLURM_ARRAY_TASK_MIN:-0} + 1))}
args=(generate --anchors "$ANCHORS" --anchor-format "${FORMAT:-native}" --out "$OUT" --shard "$i/$n")
# With INDEX, retrieval from it; without, voxels only (the shards would otherwise all
# import the default CAD database at once: make its index first, `assets index`).
if [[ -n "${INDEX:-}" ]]; then args+=(--retrieve "$INDEX"); else args+=(--no-retrieve); fi
[[ -n "${MODEL:-}" ]] && args+=(--model "$MODEL")
read -r -a extra <<< "${GENERATE_FLAGS:-}"
# One torch thread a scene, as many scenes at once as the task has CPUs (the default
# threads policy reads the task's CPU affinity).
mkdir -p "$OUT"
"$vs" --quiet "${args[@]}" "${extra[@]}" > "$OUT/.shard_$i-of-$n.json"
echo "voxscene generate shard $i/$n: $(cat "$OUT/.shard_$i-of-$n.json")"
