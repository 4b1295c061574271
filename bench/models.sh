#!/usr/bin/env bash
# VQ-VAE and LDM throughput (training step, encode/decode, DDIM sampling per object)
# next to the Conv3d peak measured in the same run, for each CPU config.
#   bench/models.sh [THREADS (default: all cores)]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
bench_build voxscene_bench_models
for cfg in room_cpu shelf_cpu; do
  classes=21; [[ $cfg == shelf_cpu ]] && classes=16
  echo "== configs/$cfg.json"
  "$build/bench/voxscene_bench_models" --config "$root/configs/$cfg.json" --threads "${1:-0}" --classes "$classes"
done
