#!/usr/bin/env bash
# scripts/slurm/train.sbatch without Slurm: N ranks as local processes, with the
# variables srun would set (SLURM_PROCID, SLURM_NTASKS, SLURM_JOB_NODELIST=localhost).
#   N=2 STAGE=vqvae DATA=blocks RUN=DIR [the other variables of train.sbatch] \
#     bash scripts/run_train_local.sh
# VOXSCENE defaults to build/voxscene; THREADS (default 1) is each rank's torch threads.
# Rank i's log: RUN/.rank_<i>.log. Exits non-zero when any rank fails.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/local_processes.sh"
: "${RUN:?RUN: the run folder}"
mkdir -p "$RUN"
export MASTER_PORT="${MASTER_PORT:-$((29500 + $$ % 1000))}"
pids=()
for ((i = 0; i < n; ++i)); do
  VOXSCENE_RANK_TASK=1 SLURM_PROCID=$i SLURM_NTASKS=$n SLURM_JOB_NODELIST=localhost \
    SLURM_CPUS_PER_TASK="${THREADS:-1}" bash "$root/scripts/slurm/train.sbatch" > "$RUN/.rank_$i.log" 2>&1 &
  pids+=($!)
done
wait_all "run_train_local: rank" "$RUN/.rank_" "${pids[@]}" || exit 1
tail -1 "$RUN/.rank_0.log"
