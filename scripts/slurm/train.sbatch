#!/usr/bin/env bash
# Data-parallel training over several nodes: one rank a Slurm task, torch.distributed
# (Gloo over TCP) between them. voxscene reads its rank from SLURM_PROCID, the world
# from SLURM_NTASKS and rank 0's host from SLURM_JOB_NODELIST (train/launch.h); each
# rank reads its share of every batch (BATCH blocks), rank 0 writes RUN (atomic
# checkpoints), and RESUME=1 makes every rank continue from RUN/checkpoint.pt.
#   STAGE=vqvae|ldm DATA=blocks RUN=DIR [VQVAE=DIR (ldm)] [CONFIG=file] [STEPS=N] [BATCH=B] \
#   [RESUME=1] [SEED=0] [TRAIN_FLAGS="..."] sbatch --nodes=4 scripts/slurm/train.sbatch
# The batch script starts the ranks with srun; each task runs this script again with
# VOXSCENE_RANK_TASK=1. scripts/run_train_local.sh runs it as N local processes.
#SBATCH --job-name=voxscene-train
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --mem=32G
#SBATCH --time=24:00:00
#SBATCH --output=voxscene-train-%j.log
set -euo pipefail
vs="${VOXSCENE:-voxscene}"
: "${STAGE:?STAGE: vqvae or ldm}" "${DATA:?DATA: the block folder}" "${RUN:?RUN: the run folder}"
# One port a job, the same on every rank.
export MASTER_PORT="${MASTER_PORT:-$((20000 + ${SLURM_JOB_ID:-0} % 20000))}"
if [[ -z "${VOXSCENE_RANK_TASK:-}" ]]; then
  # The batch step: one task a rank; a failing rank ends the job.
  VOXSCENE_RANK_TASK=1 exec srun --kill-on-bad-exit=1 bash "$0"
fi
args=(--threads "${SLURM_CPUS_PER_TASK:-0}" --seed "${SEED:-0}")
[[ -n "${CONFIG:-}" ]] && args+=(--config "$CONFIG")
args+=("train-$STAGE" --data "$DATA" --out "$RUN")
[[ $STAGE == ldm ]] && args+=(--vqvae "${VQVAE:?VQVAE: the VQ-VAE run folder}")
[[ -n "${STEPS:-}" ]] && args+=(--steps "$STEPS")
[[ -n "${BATCH:-}" ]] && args+=(--batch "$BATCH")
[[ "${RESUME:-0}" == 1 ]] && args+=(--resume)
read -r -a extra <<< "${TRAIN_FLAGS:-}"
exec "$vs" "${args[@]}" "${extra[@]}"
